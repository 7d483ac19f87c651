// world::Roster, the agents that fly the run's UAVs: when an agent is up, the rule that starts the
// flight (every agent up with the current route, or the start timeout), an agent gone, and the
// grants of a running run taking effect. No DDS, no sleeps (`now` given).
#include "swarmnet/world/command_book.hpp"
#include "swarmnet/world/fault_book.hpp"
#include "swarmnet/world/roster.hpp"
#include "swarmnet/world/run.hpp"
#include "swarmnet/world/slot_authority.hpp"

#include "far_apart.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::world;

namespace {

using Verdict = Roster::Start::Verdict;

struct Fixture {
  Run run{swarmnet::testing::farApart(3)};
  SlotAuthority slots{run.sim()};
  CommandBook commands{run.sim()};
  FaultBook faults;
  Roster roster{slots, run, faults, commands};

  /// Agent `nonce` (of process `process`) asks for UAV id, with route `route`; as the glue does.
  void request(std::uint64_t nonce, std::uint32_t id, std::uint32_t route = 0, std::uint64_t process = 77) {
    const auto d = slots.request({nonce, id, 0});
    if (d.granted && slots.holder(d.id) == nonce) {
      roster.heard(d.id, nonce, route, process);
    }
  }
  void route(std::uint32_t version, std::uint32_t picture) {
    RouteData r;
    r.version = version;
    r.picture_version = picture;
    run.onRoute(r);
  }
};

} // namespace

TEST_CASE("roster: an agent is up once its slot's holder was heard", "[roster]") {
  Fixture f;
  CHECK_FALSE(f.roster.up(1));
  CHECK(f.roster.process(1) == 0);
  CHECK(f.slots.request({0x11, 1, 0}).granted);
  CHECK_FALSE(f.roster.up(1)); // granted, not heard
  CHECK(f.roster.heard(1, 0x11, 0, 77));
  CHECK_FALSE(f.roster.heard(1, 0x11, 0, 77)); // the same holder again: nothing new
  CHECK(f.roster.up(1));
  CHECK(f.roster.process(1) == 77);
  f.slots.holderLost(0x11);
  CHECK_FALSE(f.roster.up(1));
}

TEST_CASE("roster: the flight starts with every agent up with the current route, or at the timeout", "[roster]") {
  Fixture f;
  f.run.setTold(1);
  f.route(0xA, 1);
  f.request(0x11, 1, 0xA);
  f.request(0x22, 2, 0xA);
  Roster::Start s = f.roster.start(1.0, 30.0);
  CHECK(s.verdict == Verdict::Wait);
  CHECK(s.up == 2);
  CHECK(s.ready == 2);
  f.request(0x33, 3, 0); // up, without the route
  s = f.roster.start(2.0, 30.0);
  CHECK(s.verdict == Verdict::Wait);
  CHECK(s.up == 3);
  CHECK(s.ready == 2);
  f.request(0x33, 3, 0xA);
  CHECK(f.roster.start(3.0, 30.0).verdict == Verdict::Go);

  // A new picture: the route is not current until one planned on it comes.
  f.run.setTold(2);
  s = f.roster.start(4.0, 30.0);
  CHECK(s.verdict == Verdict::Wait);
  CHECK(s.ready == 0);
  CHECK(f.roster.start(30.0, 30.0).verdict == Verdict::Timeout);
  f.route(0xB, 2);
  CHECK(f.roster.start(5.0, 30.0).ready == 0); // the agents have route 0xA
  for (std::uint64_t n = 1; n <= 3; ++n) {
    f.request(0x11 * n, static_cast<std::uint32_t>(n), 0xB);
  }
  CHECK(f.roster.start(6.0, 30.0).verdict == Verdict::Go);
}

TEST_CASE("roster: at the start the UAVs without an agent are absent, and say why", "[roster]") {
  Fixture f;
  f.request(0x11, 1);
  FaultBook::Fault crash;
  crash.record.kind = FaultKind::Crash;
  crash.record.uav_id = 3;
  crash.detail = "SIGSEGV";
  f.faults.add(crash, f.run);
  CHECK(f.roster.start(31.0, 30.0).verdict == Verdict::Timeout); // no route either
  CHECK(f.roster.startFlight() == std::vector<std::uint32_t>{2, 3});
  CHECK(f.run.sim().status(1) == UavStatus::Active);
  CHECK(f.run.sim().status(2) == UavStatus::Absent);
  CHECK(f.run.lossReason(2) == "its agent never came");
  CHECK(f.run.lossReason(3) == "its agent crashed (SIGSEGV) before the start");
}

TEST_CASE("roster: an agent gone loses the UAV it flew, one gone before the start does not", "[roster]") {
  Fixture f;
  f.request(0x11, 1);
  f.request(0x22, 2);
  f.request(0x33, 3);
  auto g = f.roster.gone(0x33, "left", 0.5, 0);
  REQUIRE(g);
  CHECK(g->id == 3);
  CHECK_FALSE(g->was_flying);
  CHECK(f.roster.startFlight() == std::vector<std::uint32_t>{3});
  f.slots.setRunning(true);

  FaultBook::Fault kill;
  kill.record.kind = FaultKind::Kill;
  kill.record.uav_id = 2;
  kill.wall_time_ns = 1000000000;
  f.faults.add(kill, f.run);
  g = f.roster.gone(0x22, "lost its liveliness", 2.0, 1250000000);
  REQUIRE(g);
  CHECK(g->id == 2);
  CHECK(g->was_flying);
  REQUIRE(g->fault != nullptr);
  CHECK(g->fault->record.detection_delay_s == Approx(0.25));
  CHECK(f.run.sim().status(2) == UavStatus::Lost);
  CHECK(f.run.lossReason(2) == "agent lost its liveliness");
  CHECK_FALSE(f.roster.gone(0x99, "left", 2.0, 0)); // held nothing
  REQUIRE(f.slots.tenures().size() == 3);
  CHECK(f.slots.tenures()[1].id == 2);
  CHECK(f.slots.tenures()[1].released_s == Approx(2.0)); // at `now`
}

TEST_CASE("roster: a running run's grants take effect at the boundary: taken back, or a late join", "[roster]") {
  Fixture f;
  f.run.sim().setGracePeriod(5.0);
  f.request(0x11, 1);
  f.request(0x22, 2);
  f.roster.startFlight(); // UAV 3 absent
  f.slots.setRunning(true);
  f.commands.offer({1, 0, 1, 0}, true);
  REQUIRE(f.commands.tickOf(1) == 0);
  f.roster.gone(0x11, "lost its liveliness", 1.0, 0);
  f.run.sim().step();

  f.request(0x44, 1); // a restarted agent, within the grace period
  f.request(0x55, 3); // the absent UAV's agent, late
  CHECK(f.run.sim().status(1) == UavStatus::Lost); // not before the boundary
  const std::vector<Roster::Join> joins = f.roster.joins(0);
  REQUIRE(joins.size() == 2);
  CHECK(joins[0].id == 1);
  CHECK(joins[0].reclaimed);
  CHECK(joins[1].id == 3);
  CHECK(joins[1].late);
  CHECK(f.run.sim().flying(1));
  CHECK(f.run.sim().flying(3));
  CHECK(f.commands.tickOf(1) == -1); // no command yet from its new agent
  CHECK(f.roster.joins(0).empty());
}
