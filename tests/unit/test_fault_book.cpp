// world::FaultBook, the faults injected into a run and what the world saw of each: which fault a
// loss or a take-back answers, its detection delay, a crash naming the loss (before or after it),
// and what a fault the world cannot see says at the end. No DDS, no sleeps (wall times given).
#include "swarmnet/world/fault_book.hpp"
#include "swarmnet/world/run.hpp"

#include "far_apart.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

using namespace swarmnet;
using namespace swarmnet::world;

namespace {

constexpr std::int64_t kSecond = 1000000000; ///< [ns]

FaultBook::Fault fault(FaultKind kind, std::uint32_t id, double t, std::int64_t wall_ns,
                       const std::string& detail = "") {
  FaultBook::Fault f;
  f.record.kind = kind;
  f.record.uav_id = id;
  f.record.t_injected = t;
  f.record.outcome = "not detected";
  f.wall_time_ns = wall_ns;
  f.detail = detail;
  return f;
}

struct Fixture {
  Run run{swarmnet::testing::farApart(2)};
  FaultBook book;
  Fixture() {
    run.sim().activate(1);
    run.sim().activate(2);
    run.sim().setGracePeriod(5.0);
    for (int i = 0; i < 10; ++i) {
      run.sim().step(); // t = 1 s
    }
  }
  /// UAV id's agent is gone now (what Roster::gone does): the fault it answers.
  const FaultBook::Fault* lose(std::uint32_t id, std::int64_t wall_ns) {
    run.markLost(id, "agent lost its liveliness");
    return book.onLost(id, run, wall_ns);
  }
};

} // namespace

TEST_CASE("fault book: a loss answers the newest open kill, then a pause, then a crash", "[fault_book]") {
  Fixture f;
  f.book.add(fault(FaultKind::Pause, 1, 0.5, 10 * kSecond), f.run);
  f.book.add(fault(FaultKind::Kill, 1, 0.8, 11 * kSecond), f.run);
  f.book.add(fault(FaultKind::Kill, 2, 0.8, 11 * kSecond), f.run);
  REQUIRE(f.book.open(FaultKind::Kill, 1) != nullptr);

  const FaultBook::Fault* k = f.lose(1, 13 * kSecond + 500000000);
  REQUIRE(k != nullptr);
  CHECK(k->record.kind == FaultKind::Kill);
  CHECK(k->record.t_detected == Approx(1.0));
  CHECK(k->record.detection_delay_s == Approx(2.5));
  CHECK(k->record.outcome == "lost, detected 2.500 s after the kill");
  CHECK(f.book.open(FaultKind::Kill, 1) == nullptr);
  CHECK(f.run.lossReason(1) == "agent lost its liveliness"); // a kill does not rename the loss

  f.run.sim().reclaim(1);
  const FaultBook::Fault* p = f.lose(1, 14 * kSecond);
  REQUIRE(p != nullptr);
  CHECK(p->record.kind == FaultKind::Pause);
  CHECK(p->record.detection_delay_s == Approx(4.0));

  f.run.sim().reclaim(1);
  CHECK(f.lose(1, 15 * kSecond) == nullptr); // nothing open for it
}

TEST_CASE("fault book: a crash names the loss, told before or after it", "[fault_book]") {
  Fixture f;
  // Before: the loss answers it and takes its name.
  f.book.add(fault(FaultKind::Crash, 1, 0.9, 10 * kSecond, "SIGSEGV"), f.run);
  CHECK(f.book.open(FaultKind::Crash, 1)->record.outcome == "agent crashed (SIGSEGV)");
  const FaultBook::Fault* c = f.lose(1, 11 * kSecond);
  REQUIRE(c != nullptr);
  CHECK(f.run.lossReason(1) == "agent crashed (SIGSEGV)");
  CHECK(c->record.outcome == "lost, detected 1.000 s after the crash");

  // After (the launcher told it once the lease had run out): the loss is named again, at its time.
  f.lose(2, 12 * kSecond);
  f.run.sim().step(); // t = 1.1 s
  f.book.add(fault(FaultKind::Crash, 2, 0.95, 12 * kSecond, "SIGKILL"), f.run);
  CHECK(f.run.lossReason(2) == "agent crashed (SIGKILL)");
  CHECK(f.book.open(FaultKind::Crash, 2) == nullptr); // detected: at the loss
  const auto records = f.book.records(std::nullopt);
  REQUIRE(records.size() == 2);
  CHECK(records[1].t_detected == Approx(1.0));
  CHECK(records[1].outcome == "lost at t = 1.00 s: its agent crashed (SIGKILL)");
}

TEST_CASE("fault book: a take-back answers a restart, else a resume", "[fault_book]") {
  Fixture f;
  f.book.add(fault(FaultKind::Resume, 1, 0.5, 10 * kSecond), f.run);
  f.book.add(fault(FaultKind::Restart, 1, 0.6, 10 * kSecond), f.run);
  const FaultBook::Fault* r = f.book.onReclaimed(1, f.run, 12 * kSecond);
  REQUIRE(r != nullptr);
  CHECK(r->record.kind == FaultKind::Restart);
  CHECK(r->record.outcome == "the restarted agent took its UAV back");
  CHECK(r->record.detection_delay_s == Approx(2.0));
  r = f.book.onReclaimed(1, f.run, 12 * kSecond);
  REQUIRE(r != nullptr);
  CHECK(r->record.outcome == "the agent took its UAV back");
  CHECK(f.book.onReclaimed(1, f.run, 12 * kSecond) == nullptr);
}

TEST_CASE("fault book: why a UAV is absent, and what unseen faults say at the end", "[fault_book]") {
  Fixture f;
  f.book.add(fault(FaultKind::Crash, 2, 0.0, 0, "SIGABRT"), f.run);
  CHECK(f.book.absentReason(1) == "its agent never came");
  CHECK(f.book.absentReason(2) == "its agent crashed (SIGABRT) before the start");

  f.book.add(fault(FaultKind::KillPlanner, 0, 0.5, 0), f.run);
  f.book.add(fault(FaultKind::Kill, 1, 0.5, 0), f.run);
  f.book.add(fault(FaultKind::KillWorld, 0, 0.5, 0), f.run); // the world sees no fault of its own
  auto records = f.book.records(std::nullopt);
  REQUIRE(records.size() == 4);
  CHECK(records[1].outcome == "no route was ever published");
  CHECK(records[2].outcome == "not detected: the UAV was not flying (or the run ended first)");
  CHECK(records[3].outcome == "not detected"); // as it was told
  RouteData route;
  route.version = 0xB;
  records = f.book.records(route);
  CHECK(records[1].outcome == "the swarm kept route 0x0000000b");
}
