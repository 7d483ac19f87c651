// The live threat picture: events applied at their times, threats moving in closed form.
#include "swarmnet/world/threat_picture.hpp"

#include "threat_events.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <random>

using swarmnet::Threat;
using swarmnet::ThreatEvent;
using swarmnet::Vec2;
using swarmnet::world::ThreatPicture;

namespace {
constexpr auto add = swarmnet::test::addThreat;
constexpr auto removeAt = swarmnet::test::removeThreat;
constexpr auto move = swarmnet::test::moveThreat;
} // namespace

TEST_CASE("threat picture: events take effect at their time, versions count them", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}, {Vec2(50, 0), 5}}, {add(5.0, 3, Vec2(20, 20), 4), removeAt(9.0, 1)});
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
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {removeAt(1.0, 2)}), std::invalid_argument);
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {add(1.0, 3, Vec2(5, 5), 1)}), std::invalid_argument);
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {removeAt(2.0, 1), move(1.0, 1, Vec2(1, 0))}), std::invalid_argument);
}

// ---- threatHistory: what the pictures draw ---------------------------------------------------------
using swarmnet::world::ThreatHistory;
using swarmnet::world::threatHistory;

namespace {
/// The point of a track at `i`, checked to 1e-12.
void checkPoint(const ThreatHistory& h, std::size_t i, double t, Vec2 c) {
  INFO("T" << h.id << " point " << i);
  REQUIRE(i < h.track.size());
  CHECK(h.track[i].first == Approx(t).margin(1e-12));
  CHECK(h.track[i].second.x() == Approx(c.x()).margin(1e-12));
  CHECK(h.track[i].second.y() == Approx(c.y()).margin(1e-12));
}
} // namespace

TEST_CASE("threatHistory: added, removed and moving threats with their tracks", "[threat_picture]") {
  // T1 never changes; T2 moves north at 2 m/s from 3 to 5 s, then stops; T3 appears at 2 s moving
  // east at 1 m/s and is removed at 7 s; T4 appears at 4 s and moves west at 1 m/s from 8 s.
  const std::vector<ThreatEvent> events = {
      add(2.0, 3, Vec2(0, 0), 3),       move(2.0, 3, Vec2(1, 0)), move(3.0, 2, Vec2(0, 2)),
      add(4.0, 4, Vec2(20, 20), 2),     move(5.0, 2, Vec2::Zero()), removeAt(7.0, 3),
      move(8.0, 4, Vec2(-1, 0))};
  const auto h = threatHistory({{Vec2(100, 100), 5}, {Vec2(-10, 0), 4}}, events, 10.0);
  REQUIRE(h.size() == 3);

  CHECK(h[0].id == 2);
  CHECK(h[0].radius == 4);
  CHECK_FALSE(h[0].added);
  CHECK(h[0].t_appeared == 0.0);
  CHECK(h[0].t_removed < 0.0);
  REQUIRE(h[0].track.size() == 4); // start, starts moving, stops, the end
  checkPoint(h[0], 0, 0.0, Vec2(-10, 0));
  checkPoint(h[0], 1, 3.0, Vec2(-10, 0));
  checkPoint(h[0], 2, 5.0, Vec2(-10, 4));
  checkPoint(h[0], 3, 10.0, Vec2(-10, 4));

  CHECK(h[1].id == 3);
  CHECK(h[1].radius == 3);
  CHECK(h[1].added);
  CHECK(h[1].t_appeared == 2.0);
  CHECK(h[1].t_removed == 7.0);
  REQUIRE(h[1].track.size() == 2); // appearance (already moving), removal
  checkPoint(h[1], 0, 2.0, Vec2(0, 0));
  checkPoint(h[1], 1, 7.0, Vec2(5, 0));

  CHECK(h[2].id == 4);
  CHECK(h[2].added);
  CHECK(h[2].t_appeared == 4.0);
  CHECK(h[2].t_removed < 0.0);
  REQUIRE(h[2].track.size() == 3);
  checkPoint(h[2], 0, 4.0, Vec2(20, 20));
  checkPoint(h[2], 1, 8.0, Vec2(20, 20));
  checkPoint(h[2], 2, 10.0, Vec2(18, 20));
}

TEST_CASE("threatHistory: a threat that never moves is one point, later events do not count", "[threat_picture]") {
  const std::vector<Threat> initial = {{Vec2(0, 0), 10}, {Vec2(50, 0), 5}, {Vec2(-50, 0), 5}};
  // T1 removed at 3 s; T4 added at 6 s; T2 starts moving at the end (10 s): no motion before it;
  // T3 moves and T5 appears after the end.
  const std::vector<ThreatEvent> events = {removeAt(3.0, 1), add(6.0, 4, Vec2(5, 5), 1),
                                           move(10.0, 2, Vec2(3, 0)), move(11.0, 3, Vec2(1, 1)),
                                           add(12.0, 5, Vec2(9, 9), 1)};
  const auto h = threatHistory(initial, events, 10.0);
  REQUIRE(h.size() == 2);
  CHECK(h[0].id == 1);
  CHECK_FALSE(h[0].added);
  CHECK(h[0].t_removed == 3.0);
  REQUIRE(h[0].track.size() == 1);
  checkPoint(h[0], 0, 0.0, Vec2(0, 0));
  CHECK(h[1].id == 4);
  CHECK(h[1].added);
  CHECK(h[1].t_appeared == 6.0);
  CHECK(h[1].t_removed < 0.0);
  REQUIRE(h[1].track.size() == 1);
  checkPoint(h[1], 0, 6.0, Vec2(5, 5));

  CHECK(threatHistory(initial, {}, 10.0).empty());
  CHECK(threatHistory(initial, events, std::numeric_limits<double>::quiet_NaN()).empty());
  // Everything by 20 s: T2 and T3 move, T5 is there too.
  CHECK(threatHistory(initial, events, 20.0).size() == 5);
}

TEST_CASE("threatHistory: ids skip a threat added and removed at the same time", "[threat_picture]") {
  const auto h = threatHistory({{Vec2(0, 0), 1}}, {add(1.0, 2, Vec2(5, 0), 1), removeAt(1.0, 2), add(2.0, 3, Vec2(9, 0), 2)}, 5.0);
  REQUIRE(h.size() == 1); // T2 was never in a picture
  CHECK(h[0].id == 3);
  CHECK(h[0].t_appeared == 2.0);
  CHECK(h[0].radius == 2);
}

TEST_CASE("threatHistory: the track interpolated linearly is the picture's centre", "[threat_picture][property]") {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<ThreatEvent> events;
    double t = 0.0;
    for (int k = 0; k < 5; ++k) {
      t += 0.5 + (u(rng) + 5.0) / 2.0;
      events.push_back(move(t, 1, Vec2(u(rng), u(rng))));
    }
    const double end = t + 2.0;
    const auto h = threatHistory({{Vec2(u(rng), u(rng)), 5}}, events, end);
    REQUIRE(h.size() == 1);
    REQUIRE(h[0].track.size() == 7); // start, 5 changes, end
    ThreatPicture picture({{h[0].track[0].second, 5}}, events);
    for (double s = 0.0; s <= end; s += 0.25) {
      picture.update(s);
      std::size_t i = 1;
      while (i + 1 < h[0].track.size() && h[0].track[i].first < s) {
        ++i;
      }
      const auto& [ta, ca] = h[0].track[i - 1];
      const auto& [tb, cb] = h[0].track[i];
      const Vec2 c = ca + (cb - ca) * ((s - ta) / (tb - ta));
      CHECK(c.x() == Approx(picture.threats()[0].disc.center.x()).margin(1e-9));
      CHECK(c.y() == Approx(picture.threats()[0].disc.center.y()).margin(1e-9));
    }
  }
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

TEST_CASE("SimWorld: a threat that pops up ahead is entered, the same flight without it is clean",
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
      s.events = {removeAt(removal, 2)};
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

TEST_CASE("SimWorld: a threat appearing on a UAV is not an entry, coming back into it is",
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
