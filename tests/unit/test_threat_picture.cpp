// The live threat picture: events applied at their times, threats moving in closed form.
#include "swarmnet/world/threat_picture.hpp"

#include <catch2/catch.hpp>

#include <random>

using swarmnet::Threat;
using swarmnet::ThreatEvent;
using swarmnet::Vec2;
using swarmnet::world::ThreatPicture;

namespace {
ThreatEvent add(double t, std::uint32_t id, Vec2 c, double r) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Add;
  e.id = id;
  e.threat = {c, r};
  return e;
}
ThreatEvent remove(double t, std::uint32_t id) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Remove;
  e.id = id;
  return e;
}
ThreatEvent move(double t, std::uint32_t id, Vec2 v) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Move;
  e.id = id;
  e.velocity = v;
  return e;
}
} // namespace

TEST_CASE("threat picture: events take effect at their time, versions count them", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}, {Vec2(50, 0), 5}}, {add(5.0, 3, Vec2(20, 20), 4), remove(9.0, 1)});
  REQUIRE(f.threats().size() == 2);
  CHECK(f.version() == 1);
  CHECK(f.pendingEvents() == 2);
  CHECK_FALSE(f.update(4.95));
  CHECK(f.threats().size() == 2);
  // A tick time that rounds a hair below the event's time still counts (100 * 0.05 in binary).
  CHECK(f.update(5.0 - 1e-12));
  REQUIRE(f.threats().size() == 3);
  CHECK(f.version() == 2);
  CHECK(f.threats()[2].id == 3);
  CHECK(f.threats()[2].disc.center == Vec2(20, 20));
  CHECK(f.threats()[2].disc.radius == 4);
  CHECK_FALSE(f.update(8.0));
  CHECK(f.update(9.0));
  REQUIRE(f.threats().size() == 2);
  CHECK(f.threats()[0].id == 2); // threat 1 is gone, the others keep their ids
  CHECK(f.threats()[1].id == 3);
  CHECK(f.version() == 3);
  CHECK(f.pendingEvents() == 0);
  CHECK_THROWS_AS(f.update(8.0), std::invalid_argument); // time runs forwards only
}

TEST_CASE("threat picture: two events at the same time are one update", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}}, {add(2.0, 2, Vec2(30, 0), 3), add(2.0, 3, Vec2(60, 0), 3)});
  CHECK(f.update(2.0));
  CHECK(f.threats().size() == 3);
  CHECK(f.version() == 3);
}

TEST_CASE("threat picture: a moving threat's centre is c0 + v (t - t0), piecewise", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}}, {move(1.0, 1, Vec2(2, -1)), move(4.0, 1, Vec2(0, 3)), move(6.0, 1, Vec2::Zero())});
  f.update(0.5);
  CHECK(f.threats()[0].disc.center == Vec2(0, 0));
  CHECK_FALSE(f.moving());
  f.update(3.0); // 2 s at (2, -1)
  CHECK(f.moving());
  CHECK(f.threats()[0].disc.center.x() == Approx(4.0).margin(1e-12));
  CHECK(f.threats()[0].disc.center.y() == Approx(-2.0).margin(1e-12));
  f.update(5.5); // 3 s at (2, -1), then 1.5 s at (0, 3)
  CHECK(f.threats()[0].disc.center.x() == Approx(6.0).margin(1e-12));
  CHECK(f.threats()[0].disc.center.y() == Approx(-3.0 + 4.5).margin(1e-12));
  f.update(100.0); // stopped at t = 6: (6, -3 + 6)
  CHECK_FALSE(f.moving());
  CHECK(f.threats()[0].disc.center.x() == Approx(6.0).margin(1e-12));
  CHECK(f.threats()[0].disc.center.y() == Approx(3.0).margin(1e-12));
  CHECK(f.threats()[0].disc.radius == 10);
}

TEST_CASE("threat picture: the picture does not depend on the steps it is asked at", "[threat_picture][property]") {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<ThreatEvent> events;
    double t = 0.0;
    for (int k = 0; k < 6; ++k) {
      t += 0.5 + (u(rng) + 5.0) / 2.0;
      events.push_back(move(t, 1 + static_cast<std::uint32_t>(k % 2), Vec2(u(rng), u(rng))));
    }
    const std::vector<Threat> initial{{Vec2(u(rng), u(rng)), 5}, {Vec2(u(rng), u(rng)), 7}};
    ThreatPicture coarse(initial, events), fine(initial, events);
    const double end = t + 3.0;
    for (double s = 0.0; s <= end; s += 0.001) {
      fine.update(s);
    }
    fine.update(end);
    coarse.update(end);
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(fine.threats()[i].disc.center.x() == Approx(coarse.threats()[i].disc.center.x()).margin(1e-9));
      CHECK(fine.threats()[i].disc.center.y() == Approx(coarse.threats()[i].disc.center.y()).margin(1e-9));
    }
    CHECK(fine.version() == coarse.version());
  }
}

TEST_CASE("threat picture: events that name no threat are refused", "[threat_picture]") {
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {remove(1.0, 2)}), std::invalid_argument);
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {add(1.0, 3, Vec2(5, 5), 1)}), std::invalid_argument);
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {remove(2.0, 1), move(1.0, 1, Vec2(1, 0))}), std::invalid_argument);
}

// ---- SimWorld judges hazards against the live picture --------------------------------------------
#include "swarmnet/world/sim_world.hpp"

namespace {
using swarmnet::Scenario;
using swarmnet::world::Hazard;
using swarmnet::world::SimWorld;

/// One UAV from (0, 0) east at 2 m a step (40 m/s, dt 0.05): x = 2 k at tick k; threat 1 far away.
Scenario eastbound(std::vector<ThreatEvent> events) {
  Scenario s;
  s.world.dt = 0.05;
  s.world.duration = 10.0;
  s.target = Vec2(1000, 0);
  s.behavior.max_speed = 40.0;
  s.behavior.max_accel = 1.0e6;
  s.threats = {{Vec2(0, 500), 5.0}};
  s.uavs = {Vec2(0, 0)};
  s.events = std::move(events);
  return s;
}

/// Flies `steps` steps east (or hovering, when east is false); every hazard.
std::vector<Hazard> fly(SimWorld& w, int steps, bool east = true) {
  w.activate(1);
  w.setCommand(1, east ? Vec2(1.0e6, 0) : Vec2::Zero());
  std::vector<Hazard> all;
  for (int i = 0; i < steps; ++i) {
    const auto ev = w.step();
    all.insert(all.end(), ev.begin(), ev.end());
  }
  return all;
}
} // namespace

TEST_CASE("SimWorld: a threat that pops up ahead is entered; the same flight without it is clean",
          "[threat_picture][dynamics]") {
  // Threat 2 appears at t = 0.5 s (tick 10, x = 20) at x = 30, radius 2: the step 26 -> 28 ends
  // on its rim (2 m, not strictly inside), the step 28 -> 30 enters it, to its centre.
  SimWorld w(eastbound({add(0.5, 2, Vec2(30, 0), 2.0)}));
  const auto hits = fly(w, 20);
  REQUIRE(hits.size() == 1);
  CHECK(hits[0].kind == Hazard::Kind::ThreatEntry);
  CHECK(hits[0].other_id == 2);
  CHECK(hits[0].position.x() == Approx(30.0).margin(1e-9));
  CHECK(hits[0].depth == Approx(2.0).margin(1e-9));
  CHECK(w.report().threat_entries_total == 1);
  CHECK(w.report().min_threat_clearance < 0.0);
  CHECK(w.threatPicture().version() == 2);

  SimWorld clean(eastbound({}));
  CHECK(fly(clean, 20).empty());
  // Appearing after the UAV went by: nothing.
  SimWorld late(eastbound({add(1.0, 2, Vec2(30, 0), 2.0)}));
  CHECK(fly(late, 20).empty());
  CHECK(late.report().min_threat_clearance > 0.0);
}

TEST_CASE("SimWorld: a threat removed before the UAV gets there is not entered", "[threat_picture][dynamics]") {
  auto with = [](double removal) {
    Scenario s = eastbound({});
    s.threats.push_back({Vec2(30, 0), 2.0}); // threat 2, on the way
    if (removal >= 0) {
      s.events = {remove(removal, 2)};
    }
    SimWorld w(s);
    return fly(w, 20).size();
  };
  CHECK(with(-1) == 1);   // never removed: entered
  CHECK(with(0.5) == 0);  // gone at x = 20
  CHECK(with(0.7) == 0);  // gone at tick 14 (x = 28), before the step 28 -> 30 reaches it
  CHECK(with(0.65) == 0); // tick 13 (x = 26)
  CHECK(with(0.70001) == 1); // still there for the step 28 -> 30: entered
}

TEST_CASE("SimWorld: a moving threat that runs over a hovering UAV is an entry", "[threat_picture][dynamics]") {
  // Threat 2 from (-21, 0), radius 2, moving east at 40 m/s (2 m a step) from t = 0: its centre is
  // at -21 + 2 k at tick k; the step 9 -> 10 brings it from 3 m to 1 m of the hovering UAV at (0, 0).
  Scenario s = eastbound({move(0.0, 2, Vec2(40, 0))});
  s.threats.push_back({Vec2(-21, 0), 2.0});
  SimWorld w(s);
  const auto hits = fly(w, 15, false);
  REQUIRE(hits.size() == 1);
  CHECK(hits[0].other_id == 2);
  CHECK(hits[0].depth == Approx(1.0).margin(1e-9));
  CHECK(hits[0].position == Vec2(0, 0));
  CHECK(w.body(1).position == Vec2(0, 0));
  const auto& live = w.threatPicture().threats();
  REQUIRE(live.size() == 2);
  CHECK(live[1].disc.center.x() == Approx(-21.0 + 40.0 * 0.75).margin(1e-9)); // 15 ticks
}

TEST_CASE("SimWorld: a threat appearing on a UAV is not an entry; coming back into it is",
          "[threat_picture][dynamics]") {
  // Threat 2 appears at t = 0.1 (x = 4) centred at (5, 0), radius 3: the UAV is inside as it
  // appears, flies out (x = 8 at tick 4), then turns back west and re-enters.
  SimWorld w(eastbound({add(0.1, 2, Vec2(5, 0), 3.0)}));
  auto hits = fly(w, 5); // x = 10, out of the disc
  CHECK(hits.empty());
  w.setCommand(1, Vec2(-1.0e6, 0));
  std::vector<Hazard> back;
  for (int i = 0; i < 3; ++i) {
    const auto ev = w.step();
    back.insert(back.end(), ev.begin(), ev.end());
  }
  REQUIRE(back.size() == 1);
  CHECK(back[0].other_id == 2);
}
