// world::Run, the run core swarm-world and swarm-sim both drive: the rule that ends the flight, the
// routes and replans it records, and the report and scene it assembles. No DDS.
#include "swarmnet/world/run.hpp"

#include "swarmnet/interest.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using swarmnet::Scenario;
using swarmnet::Vec2;
using swarmnet::world::Run;

namespace {

/// Three UAVs west of a target 60 m away, no threats, 30 s.
Scenario field() {
  Scenario s;
  s.name = "run-core";
  s.world.dt = 0.05;
  s.world.duration = 30.0;
  s.world.collision_radius = 1.0;
  s.world.target_radius = 10.0;
  s.target = {60.0, 0.0};
  s.uavs = {{0.0, 0.0}, {0.0, 8.0}, {0.0, -8.0}};
  return s;
}

/// Flies every flying UAV toward the target (a damped pull, clamped by the airframe) until the
/// run's end rule says the flight ends; `before_tick` runs first each tick. The end reason.
template <class F>
std::string fly(Run& run, F before_tick, Vec2 goal_offset = Vec2::Zero()) {
  auto& sim = run.sim();
  for (int guard = 0; guard < 100000; ++guard) {
    before_tick(sim);
    for (const std::uint32_t id : sim.flyingIds()) {
      const auto& b = sim.body(id);
      sim.setCommand(id, 0.5 * (run.scenario().target + goal_offset - b.position) - 2.0 * b.velocity);
    }
    sim.step();
    const std::string end = run.endReason();
    if (!end.empty()) {
      return end;
    }
  }
  return "never ended";
}

void activateAll(Run& run) {
  for (std::uint32_t id = 1; id <= run.sim().uavCount(); ++id) {
    run.sim().activate(id);
  }
}

} // namespace

TEST_CASE("the run's end: all arrived, every UAV still flying arrived, every agent gone, time limit", "[run]") {
  SECTION("all arrived") {
    Run run(field());
    activateAll(run);
    CHECK(run.endReason().empty()); // nothing flown yet, the time not up
    const std::string end = fly(run, [](auto&) {});
    CHECK(end == "all arrived");
    CHECK(run.sim().arrivedCount() == 3);
    const auto report = run.report(end, 1.25);
    CHECK(report.end_reason == "all arrived");
    CHECK(report.wall_time_s == 1.25);
    CHECK(report.success);
  }
  SECTION("a UAV lost in flight, the others arrive: every UAV still flying arrived (a success)") {
    Run run(field());
    activateAll(run);
    const std::string end = fly(run, [](auto& sim) {
      if (sim.tick() == 40 && sim.flying(3)) {
        sim.markLost(3); // its agent is gone at 2 s, as the world takes a lapsed lease
      }
    });
    CHECK(end == "every UAV still flying arrived");
    CHECK(run.sim().arrivedCount() == 2);
    CHECK(run.sim().lostCount() == 1);
    const auto report = run.report(end, 0.5);
    CHECK(report.end_reason == end);
    CHECK(report.success);
  }
  SECTION("every agent gone") {
    Run run(field());
    activateAll(run);
    const std::string end = fly(run, [](auto& sim) {
      if (sim.tick() == 10) {
        for (std::uint32_t id = 1; id <= 3; ++id) {
          sim.markLost(id);
        }
      }
    });
    CHECK(end == "every agent is gone");
    CHECK(run.sim().tick() == 11); // the step after the losses ends it
    CHECK_FALSE(run.report(end, 0.0).success);
  }
  SECTION("time limit: a goal off the target is never reached") {
    Run run(field());
    activateAll(run);
    const std::string end = fly(run, [](auto&) {}, Vec2(0.0, 200.0));
    CHECK(end == "time limit");
    CHECK(run.sim().time() == Approx(30.0).margin(1e-9));
    CHECK_FALSE(run.report(end, 0.0).success);
  }
}

TEST_CASE("the run's routes: versions recorded once, an older picture's route refused, replans answered", "[run]") {
  Run run(field());
  swarmnet::RouteData a;
  a.version = 11;
  a.waypoints = {{0, 0}, {30, 5}, {60, 0}};
  a.length = 61.0;
  a.cost = 7.0;
  a.mode = "safe";
  a.voronoi_edges = {{{10, 10}, {20, 20}}};
  CHECK(run.onRoute(a));
  CHECK(run.onRoute(a)); // the same again: taken, recorded once
  REQUIRE(run.routes().size() == 1);
  CHECK(run.routes()[0].reason == "mission");
  CHECK(run.knownRoute(11) != nullptr);
  CHECK(run.knownRoute(12) == nullptr);

  swarmnet::SwarmPicture p;
  p.version = 2;
  p.reason = "T3 added";
  p.t = 1.5;
  p.tick = 30;
  run.addReplan(p);
  REQUIRE(run.replans().size() == 1);
  CHECK(run.replans()[0].route_version == 0); // no route on it yet

  swarmnet::RouteData b = a;
  b.version = 22;
  b.picture_version = 2;
  b.reason = "T3 added";
  b.waypoints = {{0, 0}, {30, -5}, {60, 0}};
  CHECK(run.onRoute(b));
  CHECK(run.replans()[0].route_version == 22);
  CHECK(run.route()->version == 22);
  // A restarted planner's plan of the mission (picture 0) after picture 2's: not taken.
  CHECK_FALSE(run.onRoute(a));
  CHECK(run.route()->version == 22);
  REQUIRE(run.routes().size() == 2);

  const auto report = run.report("all arrived", 0.0);
  CHECK(report.route.present);
  CHECK(report.route.version == 22);
  CHECK(report.route.mode == "safe");
  CHECK(report.routes.size() == 2);
  CHECK(report.replans.size() == 1);
  const auto scene = run.scene(10.0);
  CHECK(scene.route == b.waypoints);
  REQUIRE(scene.earlier_routes.size() == 1);
  CHECK(scene.earlier_routes[0] == a.waypoints);
  CHECK(scene.voronoi_edges.size() == 1);
  CHECK(scene.starts == run.scenario().uavs);
  CHECK(scene.target_radius == 10.0);
}

TEST_CASE("the run's route is current when it answers the newest picture told", "[run]") {
  Scenario s = field();
  Run run(s);
  CHECK(run.told() == 0);
  CHECK_FALSE(run.routeCurrent()); // no route yet
  swarmnet::RouteData a;
  a.version = 0xA;
  a.picture_version = 1;
  run.setTold(1);
  run.onRoute(a);
  CHECK(run.routeCurrent());
  run.setTold(2);
  CHECK_FALSE(run.routeCurrent()); // planned on picture 1
  CHECK(run.routePicture(0xA) == 1);
  CHECK(run.routePicture(0xB) == 0); // never had
  swarmnet::RouteData b = a;
  b.version = 0xB;
  b.picture_version = 2;
  run.onRoute(b);
  CHECK(run.routeCurrent());
  CHECK(run.routePicture(0xB) == 2);

  s.planner.replan = false; // nothing replanned: any route is current
  Run fixed(s);
  fixed.onRoute(a);
  fixed.setTold(3);
  CHECK(fixed.routeCurrent());
}

TEST_CASE("the run's reach lists: the flying UAVs within reach, decided at each call", "[run]") {
  Scenario s = field();
  const double r = swarmnet::interest::reach(s); // the neighbour range (sense radius or safety reach) + 2 v_max dt
  // UAV 2 is 0.5 R from UAV 1, UAV 3 0.7 R from UAV 2 and 1.2 R from UAV 1.
  s.uavs = {{0.0, 0.0}, {0.5 * r, 0.0}, {1.2 * r, 0.0}};
  Run run(s);
  for (std::uint32_t id = 1; id <= 3; ++id) {
    run.sim().activate(id);
  }
  CHECK(run.reach(1) == nullptr); // not decided yet
  run.reachTick();
  REQUIRE(run.reach(1) != nullptr);
  CHECK(*run.reach(1) == std::vector<std::uint32_t>{2});
  CHECK(*run.reach(2) == std::vector<std::uint32_t>{1, 3});
  CHECK(*run.reach(3) == std::vector<std::uint32_t>{2});
  run.sim().markLost(3); // within the tick: out at the next call
  CHECK(run.reach(3) == nullptr);
  run.reachTick();
  CHECK(*run.reach(2) == std::vector<std::uint32_t>{1});
  run.sim().step();
  CHECK(run.reach(1) == nullptr); // decided at the tick before
}
