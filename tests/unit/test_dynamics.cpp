#include "swarmnet/world/dynamics.hpp"
#include "swarmnet/world/sim_world.hpp"

#include <catch2/catch.hpp>

#include <limits>

using namespace swarmnet;
using namespace swarmnet::world;

TEST_CASE("point-mass step: semi-implicit Euler with limits", "[dynamics]") {
  const Limits lim{20.0, 10.0};
  Body b{Vec2(0, 0), Vec2(10, 0)};
  // a = (0, 4): v = (10, 0.2), x = v * dt.
  auto n = step(b, Vec2(0, 4), 0.05, lim);
  CHECK(n.velocity.isApprox(Vec2(10, 0.2)));
  CHECK(n.position.isApprox(Vec2(0.5, 0.01)));
  // Acceleration demand beyond the limit is clamped to 10 m/s^2 in its direction.
  n = step(Body{}, Vec2(30, 40), 0.1, lim);
  CHECK(n.velocity.isApprox(Vec2(0.6, 0.8)));
  // Speed clamped to 20 m/s.
  n = step(Body{Vec2::Zero(), Vec2(19.9, 0)}, Vec2(10, 0), 1.0, lim);
  CHECK(n.velocity.norm() == Approx(20.0));
  // A non-finite demand counts as zero.
  n = step(b, Vec2(std::numeric_limits<double>::quiet_NaN(), 0), 0.05, lim);
  CHECK(n.velocity == Vec2(10, 0));
  CHECK(n.position.isApprox(Vec2(0.5, 0)));
}

TEST_CASE("threat entries: crossing in counts once, starting inside does not", "[dynamics]") {
  const std::vector<Threat> threats{{Vec2(0, 0), 10.0}};
  const std::vector<Vec2> starts{Vec2(0, 0), Vec2(-20, 0)};
  HazardMonitor m(threats, 1.0, starts);
  const std::vector<bool> present{true, true};
  // UAV 1 leaves its start threat, UAV 2 approaches.
  CHECK(m.update({Vec2(5, 0), Vec2(-15, 0)}, present).empty());
  CHECK(m.update({Vec2(11, 0), Vec2(-12, 0)}, present).empty());
  auto ev = m.update({Vec2(12, 0), Vec2(-9, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::ThreatEntry);
  CHECK(ev[0].uav_id == 2);
  CHECK(ev[0].other_id == 1);
  CHECK(ev[0].depth == Approx(1.0));
  CHECK(m.update({Vec2(12, 0), Vec2(-8, 0)}, present).empty()); // still inside: no new event
  // UAV 1 re-enters: that is an entry.
  ev = m.update({Vec2(9, 0), Vec2(-8, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].uav_id == 1);
}

TEST_CASE("collisions: once per approach", "[dynamics]") {
  HazardMonitor m({}, 1.0, {Vec2(0, 0), Vec2(5, 0)});
  const std::vector<bool> present{true, true};
  CHECK(m.update({Vec2(0, 0), Vec2(1.5, 0)}, present).empty());
  auto ev = m.update({Vec2(0, 0), Vec2(0.5, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::Collision);
  CHECK(ev[0].depth == Approx(0.5));
  CHECK(m.update({Vec2(0, 0), Vec2(0.4, 0)}, present).empty());
  CHECK(m.update({Vec2(0, 0), Vec2(2, 0)}, present).empty());
  CHECK(m.update({Vec2(0, 0), Vec2(0.9, 0)}, present).size() == 1);
  // An absent UAV takes no part.
  CHECK(m.update({Vec2(0, 0), Vec2(0, 0)}, {true, false}).empty());
}

TEST_CASE("SimWorld: arrival latches, lost UAVs stop, the run finishes", "[dynamics]") {
  Scenario s;
  s.world.dt = 0.1;
  s.world.duration = 10.0;
  s.world.target_radius = 2.0;
  s.target = Vec2(10, 0);
  s.uavs = {Vec2(0, 0), Vec2(0, 5), Vec2(0, -5)};
  SimWorld w(s);
  w.activate(1);
  w.activate(2);
  w.markAbsent(3);
  CHECK(w.status(3) == UavStatus::Absent);
  CHECK(w.flyingIds() == std::vector<std::uint32_t>{1, 2});
  // UAV 1 accelerates toward the target; UAV 2 is lost at t = 0.5 s.
  w.setCommand(1, Vec2(10, 0));
  for (int i = 0; i < 5; ++i) {
    w.step();
  }
  w.markLost(2);
  CHECK(w.status(2) == UavStatus::Lost);
  const Vec2 p2 = w.body(2).position;
  while (!w.finished() && !w.timeUp()) {
    w.step();
  }
  CHECK(w.finished());
  CHECK(w.status(1) == UavStatus::Arrived);
  CHECK(w.body(2).position == p2); // a lost UAV no longer moves
  const auto r = w.report();
  CHECK(r.arrived_count == 1);
  CHECK_FALSE(r.success);
  CHECK(r.uavs[1].lost_time_s == Approx(0.5));
  CHECK(r.uavs[0].arrival_time_s > 0.0);
  // Arrival: the first tick within 2 m of (10, 0). x(t) under 10 m/s^2, clamped at 20 m/s, from rest.
  double x = 0, v = 0, t = 0;
  while (std::abs(10 - x) > 2.0) {
    v = std::min(v + 10 * 0.1, 20.0);
    x += v * 0.1;
    t += 0.1;
  }
  CHECK(r.uavs[0].arrival_time_s == Approx(t).margin(1e-9));
  CHECK(r.uavs[0].path_length == Approx(w.body(1).position.x()));
}
