#include "swarmnet/world/dynamics.hpp"
#include "swarmnet/world/hazards.hpp"
#include "swarmnet/world/metrics.hpp"
#include "swarmnet/world/sim_world.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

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

namespace {

/// A tolerance that means something: 1e-9 relative to the hand-computed value (1e-12 m absolute
/// near zero).
Approx tight(double v) { return Approx(v).epsilon(1e-9).margin(1e-12); }

/// Feeds a HazardMonitor tick by tick, keeping the previous positions (the starts first).
struct Ticker {
  HazardMonitor monitor;
  std::vector<Vec2> last;
  Ticker(std::vector<Threat> threats, double radius, const std::vector<Vec2>& starts)
      : monitor(std::move(threats), radius, starts), last(starts) {}
  std::vector<Hazard> to(const std::vector<Vec2>& next, const std::vector<bool>& present) {
    auto ev = monitor.update(last, next, present);
    last = next;
    return ev;
  }
};

} // namespace

TEST_CASE("closest approach within a step", "[dynamics][hazards]") {
  // Head-on on parallel lines 0.5 m apart, 2 m each per step: closest at mid-step, 0.5 m.
  Approach a = closestApproach(Vec2(-1, 0), Vec2(1, 0), Vec2(1, 0.5), Vec2(-1, 0.5));
  CHECK(a.t == tight(0.5));
  CHECK(a.distance == tight(0.5));
  // Moving apart: the start is the closest instant.
  a = closestApproach(Vec2(0, 0), Vec2(-1, 0), Vec2(2, 0), Vec2(3, 0));
  CHECK(a.t == 0.0);
  CHECK(a.distance == tight(2.0));
  // Closing but not yet at the closest point: the end.
  a = closestApproach(Vec2(0, 0), Vec2(1, 0), Vec2(10, 3), Vec2(9, 3));
  CHECK(a.t == 1.0);
  CHECK(a.distance == tight(std::hypot(8.0, 3.0))); // (1, 0) - (9, 3)
  // Same velocity (zero relative motion): constant distance, no NaN, t = 0.
  a = closestApproach(Vec2(0, 0), Vec2(5, 5), Vec2(3, 4), Vec2(8, 9));
  CHECK(a.t == 0.0);
  CHECK(a.distance == tight(5.0));
  a = closestApproach(Vec2(1, 1), Vec2(1, 1), Vec2(1, 1), Vec2(1, 1));
  CHECK(a.t == 0.0);
  CHECK(a.distance == 0.0);
  // A point: the distance from it to the segment (foot of the perpendicular at 30 % of the way).
  a = closestApproach(Vec2(-3, 2), Vec2(7, 2), Vec2(0, -1));
  CHECK(a.t == tight(0.3));
  CHECK(a.distance == tight(3.0));
  a = closestApproach(Vec2(4, 4), Vec2(4, 4), Vec2(1, 0)); // zero-length segment
  CHECK(a.distance == tight(5.0));
}

TEST_CASE("threat entries: crossing in counts once, starting inside does not", "[dynamics]") {
  const std::vector<Threat> threats{{Vec2(0, 0), 10.0}};
  Ticker m(threats, 1.0, {Vec2(0, 0), Vec2(-20, 0)});
  const std::vector<bool> present{true, true};
  // UAV 1 leaves its start threat, UAV 2 approaches.
  CHECK(m.to({Vec2(5, 0), Vec2(-15, 0)}, present).empty());
  CHECK(m.to({Vec2(11, 0), Vec2(-12, 0)}, present).empty());
  auto ev = m.to({Vec2(12, 0), Vec2(-9, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::ThreatEntry);
  CHECK(ev[0].uav_id == 2);
  CHECK(ev[0].other_id == 1);
  CHECK(ev[0].depth == tight(1.0));
  CHECK(ev[0].position == Vec2(-9, 0)); // deepest at the end of the step
  CHECK(m.to({Vec2(12, 0), Vec2(-8, 0)}, present).empty()); // still inside: no new event
  // UAV 1 re-enters: that is an entry.
  ev = m.to({Vec2(9, 0), Vec2(-8, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].uav_id == 1);
  CHECK(ev[0].depth == tight(1.0));
}

TEST_CASE("threat entries: a segment that clips a disc between ticks", "[dynamics][hazards]") {
  const std::vector<Threat> threats{{Vec2(0, 0), 10.0}};
  Ticker m(threats, 1.0, {Vec2(-5, 9.7)});
  const std::vector<bool> present{true};
  // Both tick positions are outside (sqrt(25 + 9.7^2) = 10.9 m > 10 m): a tick-instant check sees nothing.
  REQUIRE(Vec2(-5, 9.7).norm() > 10.0);
  REQUIRE(Vec2(5, 9.7).norm() > 10.0);
  auto ev = m.to({Vec2(5, 9.7)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::ThreatEntry);
  CHECK(ev[0].uav_id == 1);
  CHECK(ev[0].other_id == 1);
  CHECK(ev[0].depth == tight(0.3));
  CHECK(ev[0].position.x() == tight(0.0));
  CHECK(ev[0].position.y() == tight(9.7));
  // It ended outside: the next step outside is quiet, a second pass is a second entry.
  CHECK(m.to({Vec2(6, 9.7)}, present).empty());
  ev = m.to({Vec2(-6, 9.9)}, present);
  REQUIRE(ev.size() == 1);
  // Distance from the centre to the line through (6, 9.7) along (-12, 0.2): |6 * 0.2 + 9.7 * 12| / |(-12, 0.2)|.
  CHECK(ev[0].depth == tight(10.0 - 117.6 / std::sqrt(144.04)));
  // An absent UAV takes no part.
  CHECK(m.to({Vec2(6, 9.7)}, {false}).empty());
}

TEST_CASE("threat entries: starting inside and leaving is not an entry, re-entering is", "[dynamics][hazards]") {
  const std::vector<Threat> threats{{Vec2(0, 0), 10.0}, {Vec2(100, 0), 5.0}};
  Ticker m(threats, 1.0, {Vec2(2, 0)});
  const std::vector<bool> present{true};
  CHECK(m.to({Vec2(6, 0)}, present).empty());  // still inside its start disc
  CHECK(m.to({Vec2(15, 0)}, present).empty()); // out in one step (the segment starts inside)
  CHECK(m.to({Vec2(15, 3)}, present).empty());
  // Straight through the disc within one step: an entry (deepest at 3 m from the centre), and it
  // ends outside.
  auto ev = m.to({Vec2(-15, 3)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].other_id == 1);
  CHECK(ev[0].depth == tight(7.0));
  CHECK(ev[0].position.x() == tight(0.0));
  CHECK(ev[0].position.y() == tight(3.0));
  CHECK(m.to({Vec2(-15, 4)}, present).empty());
  // In and staying in: one entry, then quiet.
  ev = m.to({Vec2(-9, 4)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].depth == tight(10.0 - std::hypot(9.0, 4.0)));
  CHECK(m.to({Vec2(-5, 4)}, present).empty());
  CHECK(m.to({Vec2(-5, 0)}, present).empty());
}

TEST_CASE("collisions: once per approach", "[dynamics]") {
  Ticker m({}, 1.0, {Vec2(0, 0), Vec2(5, 0)});
  const std::vector<bool> present{true, true};
  CHECK(m.to({Vec2(0, 0), Vec2(1.5, 0)}, present).empty());
  auto ev = m.to({Vec2(0, 0), Vec2(0.5, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::Collision);
  CHECK(ev[0].uav_id == 1);
  CHECK(ev[0].other_id == 2);
  CHECK(ev[0].depth == tight(0.5));
  CHECK(m.to({Vec2(0, 0), Vec2(0.4, 0)}, present).empty());
  // The step out starts 0.4 m apart: still the same approach.
  CHECK(m.to({Vec2(0, 0), Vec2(2, 0)}, present).empty());
  // A whole step >= the radius apart: separated.
  CHECK(m.to({Vec2(0, 0), Vec2(2.5, 0)}, present).empty());
  ev = m.to({Vec2(0, 0), Vec2(0.9, 0)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].depth == tight(0.1));
  // An absent UAV takes no part (and resets the pair).
  CHECK(m.to({Vec2(0, 0), Vec2(0, 0)}, {true, false}).empty());
  CHECK(m.to({Vec2(0, 0), Vec2(0.2, 0)}, present).size() == 1);
}

TEST_CASE("collisions: two UAVs crossing between ticks", "[dynamics][hazards]") {
  // Head-on on lines 0.5 m apart, 2 m per step each (2 x 20 m/s over 0.05 s).
  const std::vector<Vec2> starts{Vec2(-1, 0), Vec2(1, 0.5)};
  const std::vector<Vec2> ends{Vec2(1, 0), Vec2(-1, 0.5)};
  // At both ticks they are sqrt(4.25) = 2.06 m apart, beyond the 1 m radius: the old check missed it.
  REQUIRE((starts[0] - starts[1]).norm() > 1.0);
  REQUIRE((ends[0] - ends[1]).norm() > 1.0);
  Ticker m({}, 1.0, starts);
  const std::vector<bool> present{true, true};
  auto ev = m.to(ends, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::Collision);
  CHECK(ev[0].uav_id == 1);
  CHECK(ev[0].other_id == 2);
  CHECK(ev[0].depth == tight(0.5));        // closest 0.5 m apart, at mid-step
  CHECK(ev[0].position.x() == tight(0.0)); // UAV 1 at mid-step
  CHECK(ev[0].position.y() == tight(0.0));
  // Moving on apart: that step stays >= 1 m apart, the pair is separated again.
  CHECK(m.to({Vec2(3, 0), Vec2(-3, 0.5)}, present).empty());
  // Crossing back: a new approach.
  ev = m.to({Vec2(-1, 0), Vec2(1, 0.5)}, present);
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].depth == tight(0.5));
  // Crossing again at once: the previous step came within the radius (mid-step), so this is still
  // the same approach (a pair is separated only after a whole step >= the radius apart).
  CHECK(m.to({Vec2(1, 0), Vec2(-1, 0.5)}, present).empty());

  // The running minimum separation is the closest approach, below every tick-instant distance.
  HazardMonitor fresh({}, 1.0, starts);
  double min_sep = std::numeric_limits<double>::infinity();
  fresh.update(starts, ends, present, &min_sep);
  CHECK(min_sep == tight(0.5));
  fresh.update(ends, {Vec2(3, 0), Vec2(-3, 0.5)}, present, &min_sep);
  CHECK(min_sep == tight(0.5));
  // Wrong sizes are an error, not a silent read past the end.
  CHECK_THROWS_AS(fresh.update(starts, ends, {true}), std::invalid_argument);
}

namespace {

/// A random swarm step: `n` UAVs around `origin` in a box of `side` metres, each moving at most
/// `max_step` metres; some share a start, some do not move, about one in eight is absent.
struct RandomStep {
  std::vector<Vec2> prev, next;
  std::vector<bool> present;
};

RandomStep randomStep(std::mt19937_64& rng, std::size_t n, const Vec2& origin, double side, double max_step) {
  std::uniform_real_distribution<double> pos(0.0, side);
  std::uniform_real_distribution<double> mv(-max_step, max_step);
  std::uniform_int_distribution<int> pick(0, 15);
  RandomStep s;
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 p = origin + Vec2(pos(rng), pos(rng));
    const int kind = pick(rng);
    if (kind == 0 && i > 0) {
      p = s.prev[i - 1]; // same start as the previous UAV
    }
    const Vec2 d = kind == 1 ? Vec2(Vec2::Zero()) : Vec2(mv(rng), mv(rng));
    s.prev.push_back(p);
    s.next.push_back(p + d);
    s.present.push_back(kind != 2 && kind != 3);
  }
  return s;
}

bool samePairs(const std::vector<PairApproach>& a, const std::vector<PairApproach>& b) {
  if (a.size() != b.size()) {
    return false;
  }
  for (std::size_t k = 0; k < a.size(); ++k) {
    // Bit for bit: the same pairs, in the same order, with the same values.
    if (a[k].i != b[k].i || a[k].j != b[k].j || a[k].approach.t != b[k].approach.t ||
        a[k].approach.distance != b[k].approach.distance) {
      return false;
    }
  }
  return true;
}

/// The monitor's collision rules over all pairs, written out plainly (reference for the grid).
struct ReferenceCollisions {
  double radius;
  std::set<std::pair<std::size_t, std::size_t>> colliding;
  double min_sep = std::numeric_limits<double>::infinity();

  std::vector<Hazard> update(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                             const std::vector<bool>& present) {
    std::vector<Hazard> out;
    std::set<std::pair<std::size_t, std::size_t>> now;
    for (std::size_t i = 0; i < prev.size(); ++i) {
      for (std::size_t j = i + 1; j < prev.size(); ++j) {
        if (!present[i] || !present[j]) {
          continue;
        }
        const Approach a = closestApproach(prev[i], next[i], prev[j], next[j]);
        min_sep = std::min(min_sep, a.distance);
        if (a.distance < radius) {
          if (colliding.count({i, j}) == 0) {
            const Vec2 p = a.t >= 1.0 ? next[i] : a.t <= 0.0 ? prev[i] : Vec2(prev[i] + a.t * (next[i] - prev[i]));
            out.push_back(Hazard{Hazard::Kind::Collision, static_cast<std::uint32_t>(i + 1),
                                 static_cast<std::uint32_t>(j + 1), p, radius - a.distance});
          }
          now.insert({i, j});
        }
      }
    }
    colliding = now;
    return out;
  }
};

} // namespace

TEST_CASE("swept pairs: the grid finds exactly what all pairs find", "[dynamics][hazards]") {
  std::mt19937_64 rng(20240607);
  std::size_t found_close = 0;
  std::size_t found_within = 0;
  // Dense and sparse swarms (the grid's dense table of cells and its sorted list: 200 UAVs over 10 km),
  // near the origin and far from it (rounding in the cell indices),
  // with small and large steps.
  const struct {
    Vec2 origin;
    double side, max_step;
  } setups[] = {{Vec2(0, 0), 60.0, 1.0}, {Vec2(-30, -30), 200.0, 2.0}, {Vec2(1e5, -2e5), 80.0, 1.5},
                {Vec2(0, 0), 20.0, 0.05}, {Vec2(5, 5), 500.0, 30.0}, {Vec2(0, 0), 1e4, 0.5}};
  for (const auto& su : setups) {
    for (int step = 0; step < 6; ++step) {
      const RandomStep s = randomStep(rng, 200, su.origin, su.side, su.max_step);
      for (double within : {1.0, 3.7, 0.25, 25.0}) {
        const auto grid = sweptPairsWithin(s.prev, s.next, s.present, within);
        const auto brute = sweptPairsWithinBruteForce(s.prev, s.next, s.present, within);
        REQUIRE(samePairs(grid, brute));
        (within == 1.0 ? found_close : found_within) += brute.size();
        bool sane = true;
        for (const auto& p : brute) {
          sane = sane && p.i < p.j && s.present[p.i] && s.present[p.j] && p.approach.distance < within &&
                 p.approach.t >= 0.0 && p.approach.t <= 1.0;
        }
        CHECK(sane);
      }
    }
  }
  // The comparison meant something: close pairs were there to find.
  CHECK(found_close > 50);
  CHECK(found_within > 1000);
  // Degenerate inputs.
  const std::vector<Vec2> two{Vec2(0, 0), Vec2(0.5, 0)};
  CHECK(sweptPairsWithin(two, two, {true, true}, 0.0).empty());
  CHECK(sweptPairsWithin(two, two, {true, true}, std::numeric_limits<double>::quiet_NaN()).empty());
  CHECK(sweptPairsWithin(two, two, {true, true}, std::numeric_limits<double>::infinity()).size() == 1);
  CHECK(sweptPairsWithin(two, two, {true, false}, 10.0).empty());
  CHECK_THROWS_AS(sweptPairsWithin(two, two, {true}, 1.0), std::invalid_argument);
}

TEST_CASE("hazard monitor: grid collisions and minimum separation equal the all-pairs rules",
          "[dynamics][hazards]") {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 30);
  const std::size_t n = 200;
  const double radius = 1.0;
  const double dt = 0.05;
  // A random walk of 200 UAVs at up to 20 m/s in a 70 m square: many close approaches.
  std::vector<Vec2> pos(n), vel(n);
  std::uniform_real_distribution<double> where(0.0, 70.0);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i] = Vec2(where(rng), where(rng));
    vel[i] = 20.0 * Vec2(unit(rng), unit(rng)) / std::sqrt(2.0);
  }
  HazardMonitor monitor({}, radius, pos);
  ReferenceCollisions ref{radius, {}};
  ref.update(pos, pos, std::vector<bool>(n, true)); // the starts: initial condition
  double min_sep = minSeparation(pos);
  ref.min_sep = min_sep;
  std::vector<bool> present(n, true);
  std::size_t events = 0;
  for (int k = 0; k < 40; ++k) {
    std::vector<Vec2> next(n);
    for (std::size_t i = 0; i < n; ++i) {
      vel[i] = clampNorm(vel[i] + 10.0 * dt * Vec2(unit(rng), unit(rng)), 20.0);
      next[i] = pos[i] + vel[i] * dt;
      if (pick(rng) == 0) {
        present[i] = !present[i];
      }
    }
    const auto got = monitor.update(pos, next, present, &min_sep);
    const auto want = ref.update(pos, next, present);
    REQUIRE(got.size() == want.size());
    for (std::size_t e = 0; e < got.size(); ++e) {
      CHECK(got[e].uav_id == want[e].uav_id);
      CHECK(got[e].other_id == want[e].other_id);
      CHECK(got[e].depth == want[e].depth);
      CHECK(got[e].position == want[e].position);
    }
    REQUIRE(min_sep == ref.min_sep); // exact: the grid skips only pairs that cannot lower it
    events += got.size();
    pos = next;
  }
  CHECK(events > 5);
  CHECK(min_sep < radius);
}

TEST_CASE("SimWorld: min separation is the closest approach between ticks", "[dynamics][hazards]") {
  Scenario s;
  s.world.dt = 0.05;
  s.world.duration = 10.0;
  s.world.collision_radius = 1.0;
  s.target = Vec2(1000, 0);
  s.behavior.max_speed = 20.0;
  s.behavior.max_accel = 1000.0;
  // Two UAVs on lines 0.5 m apart; one step at full demand brings both to 20 m/s toward each other.
  s.uavs = {Vec2(-1.5, 0), Vec2(1.5, 0.5)};
  SimWorld w(s);
  w.activate(1);
  w.activate(2);
  w.setCommand(1, Vec2(1000, 0));
  w.setCommand(2, Vec2(-1000, 0));
  w.step(); // tick 1: (-0.5, 0) and (0.5, 0.5), both at 20 m/s
  CHECK(w.body(1).position.x() == tight(-0.5));
  CHECK(w.body(2).position.x() == tight(0.5));
  w.setCommand(1, Vec2::Zero());
  w.setCommand(2, Vec2::Zero());
  auto ev = w.step(); // tick 2: (0.5, 0) and (-0.5, 0.5): they crossed at mid-step, 0.5 m apart
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == Hazard::Kind::Collision);
  CHECK(ev[0].depth == tight(0.5));
  for (int i = 0; i < 3; ++i) {
    w.step();
  }
  // Every tick-instant distance: sqrt(3^2 + 0.25), sqrt(1 + 0.25) twice, then growing by 2 m a tick.
  double tick_min = std::numeric_limits<double>::infinity();
  std::vector<std::vector<Vec2>> at_tick;
  for (const auto& smp : w.samples()) {
    const auto k = static_cast<std::size_t>(std::lround(smp.t / s.world.dt));
    at_tick.resize(std::max(at_tick.size(), k + 1));
    at_tick[k].push_back(smp.position);
  }
  REQUIRE(at_tick.size() == 6);
  for (const auto& p : at_tick) {
    REQUIRE(p.size() == 2);
    tick_min = std::min(tick_min, (p[0] - p[1]).norm());
  }
  CHECK(tick_min == tight(std::sqrt(1.25)));
  CHECK(minSeparation(at_tick[2]) == tight(std::sqrt(1.25)));
  const auto r = w.report();
  CHECK(r.min_separation == tight(0.5));
  CHECK(r.min_separation < tick_min);
  CHECK(r.collisions == 1);
  REQUIRE(r.hits.size() == 1);
  CHECK(r.hits[0].kind == HitKind::Collision);
  CHECK(r.hits[0].t == tight(0.1));
}

TEST_CASE("SimWorld: threat clearance over the step, not counting the way out of a start threat",
          "[dynamics][hazards]") {
  Scenario s;
  s.world.dt = 0.05;
  s.world.duration = 10.0;
  s.target = Vec2(1000, 0);
  s.behavior.max_speed = 40.0; // 2 m per step
  s.behavior.max_accel = 1000.0;
  s.behavior.safety_margin = 0.4;
  // T1: UAV 1 starts at its centre. T2: UAV 2 passes 1.8 m from its centre (0.2 m inside), at
  // mid-step between the ticks at x = 99 and x = 101, where it is sqrt(1 + 1.8^2) = 2.06 m away.
  s.threats = {{Vec2(0, 0), 0.5}, {Vec2(100, 0), 2.0}};
  s.uavs = {Vec2(0, 0), Vec2(93, 1.8)};
  REQUIRE((Vec2(99, 1.8) - s.threats[1].center).norm() > 2.0);
  REQUIRE((Vec2(101, 1.8) - s.threats[1].center).norm() > 2.0);
  SimWorld w(s);
  w.activate(1);
  w.activate(2);
  w.setCommand(1, Vec2(0, -1000)); // 2 m per step away from T1 (and from T2)
  w.setCommand(2, Vec2(1000, 0));  // 2 m per step: x = 95, 97, 99, 101, ...
  w.step();
  CHECK(w.body(1).position.y() == tight(-2.0));
  CHECK(w.body(2).position.x() == tight(95.0));
  // UAV 1 is 2 m from T1's centre, out by 1.5 >= the margin 0.4: only that end point counts (the
  // segment from the centre is its way out, not a clearance of -0.5).
  CHECK(w.report().min_threat_clearance == tight(1.5));
  std::vector<Hazard> all;
  for (int i = 0; i < 5; ++i) {
    const auto ev = w.step();
    all.insert(all.end(), ev.begin(), ev.end());
  }
  const auto r = w.report();
  CHECK(r.min_threat_clearance == tight(-0.2)); // 1.8 - 2, between ticks
  REQUIRE(all.size() == 1);
  CHECK(all[0].kind == Hazard::Kind::ThreatEntry);
  CHECK(all[0].uav_id == 2);
  CHECK(all[0].other_id == 2);
  CHECK(all[0].depth == tight(0.2));
  CHECK(all[0].position.x() == tight(100.0));
  REQUIRE(r.hits.size() == 1);
  CHECK(r.hits[0].t == tight(0.2)); // reported at the end of the step 99 -> 101 (tick 4)
  CHECK(r.threat_entries_total == 1);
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

TEST_CASE("SimWorld: per UAV and tick, what the safety filter did to the command applied to reach it", "[dynamics][safety]") {
  Scenario s;
  s.world.dt = 0.1;
  s.world.duration = 10.0;
  s.target = Vec2(100, 0);
  s.uavs = {Vec2(0, 0), Vec2(0, 5), Vec2(0, -5)};
  SimWorld w(s);
  for (std::uint32_t id = 1; id <= 3; ++id) {
    w.activate(id);
  }
  const auto notesAt = [&](double t) { // id -> note of the samples at time t
    std::map<std::uint32_t, SafetyNote> out;
    for (const TrajectorySample& smp : w.samples()) {
      if (smp.t == t) {
        out[smp.id] = smp.safety;
      }
    }
    return out;
  };
  // Tick 0 is the start: no command applied yet, whatever is held.
  w.setCommand(1, Vec2(1, 0), SafetyNote{0.75, SafetyNote::kNone});
  w.setCommand(2, Vec2(1, 0));
  w.setCommand(3, Vec2(1, 0), SafetyNote{0.0, SafetyNote::kThreats});
  CHECK_FALSE(w.appliedSafety(1).changed());
  w.step();
  REQUIRE(notesAt(0.0).size() == 3);
  for (const auto& [id, n] : notesAt(0.0)) {
    CHECK_FALSE(n.changed());
  }
  // The step to tick 1 applied UAV 1's changed command, UAV 2's own, UAV 3's relaxed one.
  CHECK(w.appliedSafety(1).change == 0.75);
  CHECK(w.appliedSafety(1).relaxed == SafetyNote::kNone);
  CHECK_FALSE(w.appliedSafety(2).changed());
  CHECK(w.appliedSafety(3).relaxed == SafetyNote::kThreats);
  auto at1 = notesAt(w.time());
  CHECK(at1[1].change == 0.75);
  CHECK_FALSE(at1[2].changed());
  CHECK(at1[3].relaxed == SafetyNote::kThreats);
  CHECK(w.latestSample()->intervening == 2);
  // A command held (no new one: realtime) is applied, and marked, again; a new plain one clears it.
  w.setCommand(3, Vec2(0, 1));
  w.step();
  CHECK(w.appliedSafety(1).change == 0.75);
  CHECK_FALSE(w.appliedSafety(3).changed());
  CHECK(w.latestSample()->intervening == 1);
  // A lost UAV flies no command of its agent (it brakes to a hover): no mark, and no sample.
  w.markLost(1);
  w.step();
  CHECK_FALSE(w.appliedSafety(1).changed());
  CHECK(notesAt(w.time()).count(1) == 0);
  CHECK(w.latestSample()->intervening == 0);
  CHECK(w.report().safety_filter.ticks_changed == 3); // as the marks: U1 twice, U3 once
}

namespace {
/// Four UAVs at 10 m/s on a 10 s clock of 0.1 s ticks, the target at (target_x, 0): the timeline tests' field.
Scenario timelineField(double target_x) {
  Scenario s;
  s.world.dt = 0.1;
  s.world.duration = 10.0;
  s.world.collision_radius = 1.0;
  s.world.target_radius = 3.0;
  s.target = Vec2(target_x, 0);
  s.behavior.max_speed = 10.0;
  s.behavior.max_accel = 1000.0;
  s.behavior.sense_radius = 5.0;
  return s;
}
} // namespace

TEST_CASE("SimWorld: a measurement left for later is the one taken at the step, whatever happens between", "[dynamics][timeline]") {
  Scenario s = timelineField(8);
  s.behavior.safety_margin = 1.0;
  s.threats = {{Vec2(0, 0), 2.0}, {Vec2(4, 5), 1.5}}; // UAV 1 starts inside T1: leaving it
  s.uavs = {Vec2(0, 0), Vec2(1, 2), Vec2(-3, 1), Vec2(2, -2)};
  SimWorld now(s), later(s);
  for (SimWorld* w : {&now, &later}) {
    for (std::uint32_t id = 1; id <= 3; ++id) {
      w->activate(id);
    }
  }
  for (int k = 0; k < 30; ++k) {
    for (SimWorld* w : {&now, &later}) {
      for (std::uint32_t id = 1; id <= 3; ++id) {
        w->setCommand(id, Vec2(40.0 - 10.0 * id, k % 4 == 0 ? 15.0 : -5.0 * id));
      }
      w->setCommand(4, Vec2(10, 10));
    }
    now.step(SimWorld::Measure::Now);
    later.step(SimWorld::Measure::Later);
    CHECK(later.measurePending());
    // What the world does between a step and its measurement: a UAV joins, one is lost.
    if (k == 5) {
      now.activate(4);
      later.activate(4);
    }
    if (k == 12) {
      now.markLost(2);
      later.markLost(2);
    }
    if (k == 20) {
      CHECK_THROWS_WITH(later.report(), Catch::Contains("measurement of tick 21 is pending"));
    }
    if (k % 2 == 0) {
      later.measure(); // else the next step takes it
      CHECK_FALSE(later.measurePending());
    }
  }
  later.measure();
  const RunReport a = now.report();
  const RunReport b = later.report();
  REQUIRE(a.timeline.size() == 31);
  REQUIRE(b.timeline.size() == a.timeline.size());
  for (std::size_t k = 0; k < a.timeline.size(); ++k) {
    INFO("tick " << k);
    CHECK(b.timeline[k].t == a.timeline[k].t);
    CHECK(b.timeline[k].active == a.timeline[k].active);
    CHECK(b.timeline[k].arrived == a.timeline[k].arrived);
    CHECK(b.timeline[k].order == a.timeline[k].order);
    CHECK(b.timeline[k].min_separation == a.timeline[k].min_separation);
    CHECK(b.timeline[k].min_clearance == a.timeline[k].min_clearance);
  }
  CHECK(a.timeline[3].active == 3);
  CHECK(a.timeline[8].active == 4);  // U4 joined after step 6
  CHECK(a.timeline[20].active == 3); // U2 lost after step 13
  CHECK(b.min_threat_clearance == a.min_threat_clearance);
  CHECK(b.min_separation == a.min_separation);
  CHECK(b.order.mean() == a.order.mean());
}

TEST_CASE("SimWorld: the timeline has one sample per recorded tick, as computeMetrics of that tick", "[dynamics][timeline]") {
  Scenario s = timelineField(6);
  s.threats = {{Vec2(5, 8), 2.0}, {Vec2(-4, -6), 1.5}};
  s.uavs = {Vec2(0, 0), Vec2(1, 2), Vec2(-3, 1), Vec2(9, -1)};
  SimWorld w(s);
  CHECK(w.latestSample() == nullptr);
  for (std::uint32_t id = 1; id <= 3; ++id) {
    w.activate(id); // U4 never comes: not flying, not in the metrics
  }
  const std::vector<Vec2> demand = {Vec2(30, 0), Vec2(20, -10), Vec2(5, 40)};
  for (int k = 0; k < 12; ++k) {
    for (std::uint32_t id = 1; id <= 3; ++id) {
      w.setCommand(id, k % 3 == 0 ? demand[id - 1] : Vec2(-demand[id - 1].y(), demand[id - 1].x()) * 0.3);
    }
    w.step();
    REQUIRE(w.latestSample() != nullptr);
    CHECK(w.latestSample()->t == w.time());
  }
  // The trajectory samples of each tick, recomputed independently.
  std::vector<double> times;
  std::vector<std::vector<Vec2>> pos, vel;
  for (const TrajectorySample& smp : w.samples()) {
    if (times.empty() || times.back() != smp.t) {
      times.push_back(smp.t);
      pos.emplace_back();
      vel.emplace_back();
    }
    pos.back().push_back(smp.position);
    vel.back().push_back(smp.velocity);
  }
  const auto& tl = w.timeline();
  REQUIRE(tl.size() == 13); // tick 0 and 12 steps
  REQUIRE(tl.size() == times.size());
  bool some_arrived = false;
  for (std::size_t k = 0; k < tl.size(); ++k) {
    INFO("tick " << k);
    const SwarmMetrics m = computeMetrics(pos[k], vel[k], s.behavior.sense_radius, s.world.collision_radius);
    CHECK(tl[k].t == times[k]);
    CHECK(tl[k].order == m.order);
    CHECK(tl[k].safety == m.safety);
    CHECK(tl[k].union_ == m.union_);
    CHECK(tl[k].connectivity == m.connectivity); // 3 UAVs: sampled every tick
    CHECK(tl[k].min_separation == minSeparation(pos[k]));
    CHECK(tl[k].min_clearance == minThreatClearance(pos[k], s.threats));
    CHECK(tl[k].active == 3);
    std::uint32_t arrived = 0;
    for (const Vec2& p : pos[k]) {
      arrived += (p - s.target).norm() <= s.world.target_radius ? 1 : 0;
    }
    CHECK(tl[k].arrived <= 3);
    CHECK(tl[k].arrived >= arrived); // arrival latches: a UAV may have flown on out of the circle
    some_arrived = some_arrived || tl[k].arrived > 0;
  }
  CHECK(some_arrived);
  CHECK(tl.back().arrived == w.arrivedCount());
  const RunReport r = w.report();
  REQUIRE(r.timeline.size() == tl.size());
  CHECK(r.timeline.back().t == tl.back().t);
  // The run's minima are true minima over the steps: never above the instants'.
  for (const TimelineSample& x : tl) {
    CHECK(r.min_separation <= x.min_separation);
    CHECK(r.min_threat_clearance <= x.min_clearance);
  }

  SECTION("one UAV: no separation; no threat: no clearance") {
    Scenario one = s;
    one.threats.clear();
    one.uavs = {Vec2(0, 0)};
    SimWorld w1(one);
    w1.activate(1);
    w1.step();
    REQUIRE(w1.timeline().size() == 2);
    CHECK(std::isinf(w1.latestSample()->min_separation));
    CHECK(std::isinf(w1.latestSample()->min_clearance));
    CHECK(w1.latestSample()->active == 1);
  }
}

TEST_CASE("pairs within: the same pairs and distances as the swept search of a standing swarm, in any order",
          "[dynamics][hazards]") {
  std::mt19937_64 rng(2312);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t found = 0;
  for (int k = 0; k < 40; ++k) {
    std::vector<Vec2> at(300);
    std::vector<bool> present(at.size());
    for (std::size_t i = 0; i < at.size(); ++i) {
      at[i] = Vec2(u(rng), u(rng)) * 400.0 - Vec2(100.0, 50.0);
      present[i] = u(rng) > 0.1;
    }
    const double within = 5.0 + 40.0 * u(rng);
    auto got = pairsWithin(at, present, within);
    const auto want = sweptPairsWithinBruteForce(at, at, present, within);
    std::sort(got.begin(), got.end(), [](const PairApproach& a, const PairApproach& b) {
      return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    REQUIRE(got.size() == want.size());
    for (std::size_t n = 0; n < got.size(); ++n) {
      REQUIRE(got[n].i == want[n].i);
      REQUIRE(got[n].j == want[n].j);
      REQUIRE(got[n].approach.distance == want[n].approach.distance); // bit for bit
    }
    found += got.size();
  }
  CHECK(found > 10000);
  CHECK_THROWS_AS(pairsWithin(std::vector<Vec2>(3), std::vector<bool>(2), 1.0), std::invalid_argument);
}
