// What the world tells the swarm of the threats (SimWorld::takePicture, swarm_picture.hpp): when a
// picture is due, what it holds, and that a reader's closed form gives the world's own centres.
#include "swarmnet/swarm_picture.hpp"
#include "swarmnet/world/sim_world.hpp"

#include "threat_events.hpp"

#include <catch2/catch.hpp>

#include <random>

using swarmnet::Scenario;
using swarmnet::ThreatEvent;
using swarmnet::Vec2;
using swarmnet::world::SimWorld;

namespace {
constexpr auto addAt = swarmnet::test::addThreat;
constexpr auto moveAt = swarmnet::test::moveThreat;

/// Two UAVs from (0, 0) and (0, 4) east at 2 m a step (dt 0.05); threat 1 far away, radius 4.
Scenario twoEastbound(std::vector<ThreatEvent> events) {
  Scenario s;
  s.world.dt = 0.05;
  s.world.duration = 20.0;
  s.target = Vec2(1000, 0);
  s.behavior.max_speed = 40.0;
  s.behavior.max_accel = 1.0e6;
  s.threats = {{Vec2(0, 500), 4.0}};
  s.uavs = {Vec2(0, 0), Vec2(0, 4)};
  s.events = std::move(events);
  return s;
}

void stepEast(SimWorld& w, int steps) {
  for (int i = 0; i < steps; ++i) {
    w.setCommand(1, Vec2(1.0e6, 0));
    w.setCommand(2, Vec2(1.0e6, 0));
    w.step();
  }
}
} // namespace

TEST_CASE("takePicture: version 1 at the start, a new one at an event's tick, from the flying UAVs' centroid",
          "[swarm_picture]") {
  SimWorld w(twoEastbound({addAt(0.5, 2, Vec2(60, 30), 3.0)}));
  auto p1 = w.takePicture();
  REQUIRE(p1);
  CHECK(p1->version == 1);
  CHECK(p1->tick == 0);
  CHECK(p1->reason == "start");
  CHECK(p1->replan_from == Vec2(0, 2)); // swarmStart: the centroid of the starts
  REQUIRE(p1->threats.size() == 1);
  CHECK(p1->threats[0].id == 1);
  CHECK(p1->threats[0].base == Vec2(0, 500));
  CHECK(p1->threats[0].radius == 4.0);
  CHECK_FALSE(w.takePicture()); // nothing changed
  w.activate(1);
  w.activate(2);
  for (int k = 1; k < 10; ++k) {
    stepEast(w, 1);
    CHECK_FALSE(w.takePicture());
  }
  stepEast(w, 1); // tick 10, t = 0.5 s: T2 is there
  auto p2 = w.takePicture();
  REQUIRE(p2);
  CHECK(p2->version == 2);
  CHECK(p2->tick == 10);
  CHECK(p2->t == Approx(0.5));
  CHECK(p2->reason == "T2 added");
  // Both UAVs at x = 2 m a step for 10 steps (max speed 40 m/s), y = 0 and 4: centroid (20, 2).
  CHECK(p2->replan_from.x() == Approx(20.0).margin(1e-9));
  CHECK(p2->replan_from.y() == Approx(2.0).margin(1e-12));
  REQUIRE(p2->threats.size() == 2);
  CHECK(p2->threats[1].id == 2);
  CHECK(p2->threats[1].base == Vec2(60, 30));
  CHECK(p2->threats[1].base_t == 0.5);
  CHECK_FALSE(w.takePicture());
  // A lost UAV leaves the centroid.
  w.markLost(2);
  CHECK(w.flyingCentroid() == w.body(1).position);
}

TEST_CASE("takePicture: a moving threat is told again each replan_motion of its radius", "[swarm_picture]") {
  // T1 (radius 4) moves at 1 m/s from t = 0: with replan_motion 0.5, a new picture each 2 m, that
  // is each 2 s = 40 ticks (the first at the tick where it has moved >= 2 m).
  Scenario s = twoEastbound({moveAt(0.0, 1, Vec2(1, 0))});
  s.planner.replan_motion = 0.5;
  SimWorld w(s);
  auto p1 = w.takePicture();
  REQUIRE(p1);
  CHECK(p1->reason == "start, T1 moving at (1.00, 0.00) m/s");
  CHECK(p1->moving());
  std::vector<std::uint64_t> ticks;
  w.activate(1);
  w.activate(2);
  for (int k = 1; k <= 200; ++k) {
    w.setCommand(1, Vec2::Zero());
    w.setCommand(2, Vec2::Zero());
    w.step();
    if (auto p = w.takePicture()) {
      ticks.push_back(p->tick);
      CHECK(p->reason.rfind("T1 moved 2.0 m", 0) == 0);
    }
  }
  // 2 m is reached at t = 2 s; tick 40's time 40 * 0.05 may round a hair below 2.0: 40 or 41.
  REQUIRE(ticks.size() == 5);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    CHECK(ticks[i] >= 40 * (i + 1));
    CHECK(ticks[i] <= 40 * (i + 1) + 1 * (i + 1));
  }
  // Twice the fraction, half as many pictures.
  s.planner.replan_motion = 1.0;
  SimWorld v(s);
  v.takePicture();
  int told = 0;
  for (int k = 1; k <= 200; ++k) {
    v.step();
    told += v.takePicture() ? 1 : 0;
  }
  CHECK(told == 2);
}

TEST_CASE("a picture's closed form gives the world's own centres, bit for bit", "[swarm_picture][property]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 20; ++trial) {
    Scenario s = twoEastbound({moveAt(0.0, 1, Vec2(u(rng), u(rng))), addAt(0.35, 2, Vec2(u(rng) * 20, u(rng) * 20), 2.0),
                               moveAt(0.8, 2, Vec2(u(rng), u(rng))), moveAt(1.3, 1, Vec2(u(rng), u(rng)))});
    s.planner.replan_motion = 0.1;
    SimWorld w(s);
    swarmnet::SwarmPicture told = *w.takePicture();
    for (int k = 1; k <= 60; ++k) {
      w.step();
      if (auto p = w.takePicture()) {
        told = *p;
      }
      // What an agent computes from the newest picture is where the world judges the threats.
      const auto discs = told.discsAt(w.time());
      const auto& live = w.threatPicture().threats();
      REQUIRE(discs.size() == live.size());
      for (std::size_t i = 0; i < live.size(); ++i) {
        CHECK(discs[i].center.x() == live[i].disc.center.x());
        CHECK(discs[i].center.y() == live[i].disc.center.y());
        CHECK(discs[i].radius == live[i].disc.radius);
      }
    }
  }
}
