// world::CommandBook, the world's hold of the agents' commands: which are taken, the lock-step
// tick rule (a tick is flown once every flying UAV's command for it is in) and the replan rule (a
// replan is flown once every flying UAV's command was computed on it). No DDS, no sleeps.
#include "swarmnet/world/command_book.hpp"
#include "swarmnet/world/run.hpp"

#include "far_apart.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::world;

namespace {

using Verdict = CommandBook::Verdict;

struct Fixture {
  Run run{swarmnet::testing::farApart(3)};
  SimWorld& sim = run.sim();
  CommandBook book{run.sim()};
  Fixture() {
    for (std::uint32_t id = 1; id <= 3; ++id) {
      sim.activate(id);
    }
  }
  /// A command of UAV id for the current tick.
  Verdict answer(std::uint32_t id, std::uint32_t picture = 1, std::uint32_t route = 0, bool lockstep = true) {
    return book.offer({id, sim.tick(), picture, route}, lockstep);
  }
  /// A route of `version` planned on `picture`.
  void route(std::uint32_t version, std::uint32_t picture) {
    RouteData r;
    r.version = version;
    r.picture_version = picture;
    run.onRoute(r);
  }
  /// A new threat picture `version` at the current tick: a replan asked for.
  void picture(std::uint32_t version) {
    SwarmPicture p;
    p.version = version;
    p.tick = sim.tick();
    p.t = sim.time();
    p.reason = "T9 added";
    run.addReplan(p);
    run.setTold(version);
  }
};

} // namespace

TEST_CASE("command book: a tick completes only when every flying UAV's command for it is in", "[command_book]") {
  Fixture f;
  f.book.recount();
  CHECK_FALSE(f.book.complete());
  CHECK(f.book.awaitedIds() == std::vector<std::uint32_t>{1, 2, 3});
  CHECK(f.answer(2) == Verdict::Taken);
  CHECK(f.answer(2) == Verdict::Taken); // the same tick again: counted once
  CHECK(f.answer(1) == Verdict::Taken);
  CHECK_FALSE(f.book.complete());
  CHECK(f.book.awaitedIds() == std::vector<std::uint32_t>{3});
  CHECK(f.answer(3) == Verdict::Taken);
  CHECK(f.book.complete());
  CHECK(f.book.awaitedIds().empty());

  f.sim.step(); // tick 1: every command is for tick 0 now
  f.book.recount();
  CHECK_FALSE(f.book.complete());
  CHECK(f.book.awaited(1));
  CHECK(f.book.tickOf(1) == 0);
}

TEST_CASE("command book: a lost UAV is not awaited, one that rejoins is", "[command_book]") {
  Fixture f;
  f.sim.markLost(2);
  f.book.recount();
  CHECK(f.book.awaitedIds() == std::vector<std::uint32_t>{1, 3});
  f.answer(1);
  f.answer(3);
  CHECK(f.book.complete());

  CHECK(f.sim.reclaim(2));
  f.book.rejoin(2);
  CHECK(f.book.tickOf(2) == -1);
  f.book.recount(); // counted as it is now: UAV 2 flies again, without a command
  CHECK_FALSE(f.book.complete());
  CHECK(f.book.awaitedIds() == std::vector<std::uint32_t>{2});
}

TEST_CASE("command book: early and late commands", "[command_book]") {
  Fixture f;
  f.book.recount();
  // For tick 1 at tick 0: no agent can answer a frame not yet sent.
  CHECK(f.book.offer({1, 1, 1, 0}, true) == Verdict::Early);
  CHECK(f.book.late() == 0);
  f.answer(1);
  f.answer(2);
  f.answer(3);
  f.sim.step();
  f.sim.step(); // tick 2
  f.book.recount();
  // Lock-step: a command for tick 1 at tick 2 answers a re-offered frame: late, not taken.
  CHECK(f.book.offer({1, 1, 1, 0}, true) == Verdict::Late);
  CHECK(f.book.late() == 1);
  CHECK(f.book.tickOf(1) == 0);
  // Realtime: it is the newest of UAV 1, so it is taken (it counts nothing down: not this tick's)...
  CHECK(f.book.offer({1, 1, 1, 0}, false) == Verdict::Taken);
  CHECK(f.book.tickOf(1) == 1);
  CHECK(f.book.awaited(1));
  // ...and one older than the newest is overtaken: late.
  CHECK(f.book.offer({1, 0, 1, 0}, false) == Verdict::Late);
  CHECK(f.book.late() == 2);
  CHECK(f.book.tickOf(1) == 1);
}

TEST_CASE("command book: a replan is flown when every flying UAV's command was computed on it", "[command_book]") {
  Fixture f; // planner.replan is on by default
  REQUIRE(f.run.scenario().planner.replan);
  f.route(0xA, 1);
  f.run.setTold(1);
  for (int i = 0; i < 5; ++i) {
    f.sim.step();
  }
  f.picture(2); // at tick 5
  for (std::uint32_t id = 1; id <= 3; ++id) {
    f.answer(id, 2, 0xA); // on the new picture, but the old route
  }
  CHECK(f.book.noteFlown(f.run).empty()); // no route on picture 2 yet
  f.route(0xB, 2);
  REQUIRE(f.run.replans()[0].route_version == 0xB);
  CHECK(f.book.noteFlown(f.run).empty()); // every command was computed on route 0xA (picture 1)

  f.sim.step();
  f.sim.step(); // tick 7
  f.answer(1, 2, 0xB);
  f.answer(2, 3, 0xB); // a newer picture is as good
  f.answer(3, 1, 0xB); // computed before the picture reached it
  CHECK(f.book.noteFlown(f.run).empty());
  f.sim.markLost(3); // a lost UAV is not waited for
  const std::vector<std::size_t> flown = f.book.noteFlown(f.run);
  REQUIRE(flown == std::vector<std::size_t>{0});
  const ReplanRecord& p = f.run.replans()[0];
  CHECK(p.tick_flown == 7);
  CHECK(p.t_flown == Approx(0.7));
  CHECK(p.latency_ticks == 2);
  CHECK(f.book.noteFlown(f.run).empty()); // flown once
}

TEST_CASE("command book: without replanning a replan is flown on the picture alone", "[command_book]") {
  Scenario s = swarmnet::testing::farApart(3);
  s.planner.replan = false;
  Run run(s);
  CommandBook book(run.sim());
  run.sim().activate(1);
  SwarmPicture p;
  p.version = 2;
  run.addReplan(p); // at tick 0
  CHECK(book.noteFlown(run).empty()); // UAV 1 has no command
  book.offer({1, 0, 1, 0}, true);
  CHECK(book.noteFlown(run).empty()); // computed on picture 1
  book.offer({1, 0, 2, 0}, true);
  CHECK(book.noteFlown(run) == std::vector<std::size_t>{0});
  CHECK(run.replans()[0].latency_ticks == 0);
}

TEST_CASE("command book: the applied commands' timing and the late count go to the report", "[command_book]") {
  Fixture f;
  f.answer(1);
  f.answer(2); // UAV 3 has none: stale from its first step
  f.book.onStep();
  f.sim.step();
  f.book.offer({1, 0, 1, 0}, true); // late
  f.book.onStep();
  CommsRecord c;
  f.book.record(c);
  // Timed are the applied commands that answer a tick: UAVs 1 and 2 at both steps (UAV 3 has none).
  CHECK(c.applied == 4);
  CHECK(c.late == 1);
  CHECK(c.age_median == 0); // ages 0, 0 at tick 0; 1, 1 at tick 1 (the command of tick 0 again)
  CHECK(c.age_max == 1);
  CHECK(c.stale_max == 2); // UAV 3: 1, 2 steps without one; UAVs 1, 2: 0, then 1
  CHECK_FALSE(CommandBook::tooLate(c));
  c.stale_max = CommandTiming::kStaleBound + 1;
  CHECK(CommandBook::tooLate(c));
}
