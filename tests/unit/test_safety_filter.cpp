// SafetyFilter (agent/include/swarmnet/agent/safety_filter.hpp, issue 24): the QP against an
// independent solver, hand-computed barriers and half-planes (one case per constraint kind: a
// threat, a moving threat, a UAV inside a disc, a pair, a stale neighbour), the relaxations, the
// invariance law on the world's own integrator (world::step) and its swept hazard check
// (world::closestApproach), the safety reach, and Steering (the behaviours, then the filter).
#include "swarmnet/agent/safety_filter.hpp"
#include "swarmnet/agent/steering.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/world/dynamics.hpp"
#include "swarmnet/world/hazards.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::agent;

namespace {

constexpr double kAmax = 4.0, kVmax = 8.0, kDt = 0.05;

SafetyFilter filterOf(double gain = 1.0) {
  SafetyFilter f;
  SafetyParams p;
  p.gain = gain;
  f.setParams(p);
  f.setLimits(kAmax, kVmax, kDt);
  return f;
}

/// Dykstra's alternating projections onto the half-planes: converges to the projection of x on
/// their intersection (an independent check of closestFeasible).
Vec2 dykstra(const Vec2& x, const std::vector<HalfPlane>& planes) {
  Vec2 u = x;
  std::vector<Vec2> inc(planes.size(), Vec2::Zero());
  for (int it = 0; it < 20000; ++it) {
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const Vec2 y = u + inc[i];
      const HalfPlane& h = planes[i];
      const double gap = h.c - h.g.dot(y);
      const Vec2 proj = gap > 0.0 ? Vec2(y + gap / h.g.squaredNorm() * h.g) : y;
      inc[i] = y - proj;
      u = proj;
    }
  }
  return u;
}

world::Limits limits() {
  world::Limits l;
  l.max_accel = kAmax;
  l.max_speed = kVmax;
  return l;
}

} // namespace

TEST_CASE("safety filter: the 2-variable QP is the projection on the half-planes", "[safety]") {
  std::mt19937_64 rng(2412);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int active = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 inside(3 * u(rng), 3 * u(rng)); // every half-plane holds it: the set is not empty
    std::vector<HalfPlane> planes;
    const int m = 1 + static_cast<int>(rng() % 6);
    for (int i = 0; i < m; ++i) {
      const Vec2 g = Vec2(u(rng), u(rng)).normalized() * (0.5 + std::abs(u(rng)));
      planes.push_back(HalfPlane{g, g.dot(inside) - 2.0 * std::abs(u(rng))});
    }
    const Vec2 desired(8 * u(rng), 8 * u(rng));
    const auto got = closestFeasible(desired, planes);
    REQUIRE(got);
    INFO("case " << k << ": got " << got->transpose());
    // Optimal: feasible, and got - desired a non-negative combination of the active normals (KKT).
    std::vector<Vec2> normals;
    for (const HalfPlane& h : planes) {
      CHECK(h.g.dot(*got) >= h.c - 1e-9);
      if (std::abs(h.g.dot(*got) - h.c) < 1e-7) {
        normals.push_back(h.g);
      }
    }
    const Vec2 r = *got - desired;
    if (normals.empty()) {
      CHECK(r.norm() < 1e-12);
    } else if (normals.size() == 1) {
      CHECK(std::abs(r.x() * normals[0].y() - r.y() * normals[0].x()) < 1e-9); // parallel
      CHECK(r.dot(normals[0]) >= -1e-12);                                     // and along it
    } else if (normals.size() == 2) {
      const double det = normals[0].x() * normals[1].y() - normals[0].y() * normals[1].x();
      CHECK(std::abs(det) > 1e-12);
      const double l0 = (r.x() * normals[1].y() - r.y() * normals[1].x()) / det;
      const double l1 = (normals[0].x() * r.y() - normals[0].y() * r.x()) / det;
      CHECK(l0 >= -1e-9);
      CHECK(l1 >= -1e-9);
    }
    // And an independent solver agrees (Dykstra converges slowly where two lines meet at a narrow
    // angle: a looser tolerance).
    CHECK((*got - dykstra(desired, planes)).norm() < 1e-3);
    active += r.norm() > 1e-9 ? 1 : 0;
  }
  CHECK(active > 100); // most cases had an active constraint, not just the unconstrained optimum
  // Two half-planes that exclude each other: nothing.
  CHECK_FALSE(closestFeasible(Vec2(0, 0), {HalfPlane{Vec2(1, 0), 1.0}, HalfPlane{Vec2(-1, 0), 1.0}}));
}

TEST_CASE("safety filter: the barrier and its half-plane, by hand", "[safety]") {
  const SafetyFilter f = filterOf();
  const double a = kAmax * std::cos(M_PI / 16.0);
  CHECK(f.braking() == Approx(a).epsilon(1e-15));
  SafetyFilter::Obstacle threat;
  threat.radius = 5.0; // + 1 m margin: D = 6
  threat.threat = true;
  // 10 m out, closing at 2 m/s: s = 4, B = 4 - 4 / (2 a).
  CHECK(f.barrier(Vec2(10, 0), Vec2(-2, 0), threat) == Approx(4.0 - 4.0 / (2.0 * a)).epsilon(1e-12));
  // Gain 1: y* = a dt - sqrt(a^2 dt^2 + 2 a s), the half-plane u.x >= (y* + 2) / dt.
  const HalfPlane h = f.constraint(Vec2(10, 0), Vec2(-2, 0), threat);
  CHECK(h.g.x() == Approx(1.0));
  CHECK(h.g.y() == Approx(0.0).margin(1e-15));
  const double y_star = a * kDt - std::sqrt(a * a * kDt * kDt + 2.0 * a * 4.0);
  CHECK(h.c == Approx((y_star + 2.0) / kDt).epsilon(1e-12));
  // 0.13 m outside the grown disc, closing at 1 m/s: B = 0.13 - 1 / (2 a) = 0.0026 >= 0, just. The
  // command must push out, and braking (a along n) is enough.
  CHECK(f.barrier(Vec2(6.13, 0), Vec2(-1, 0), threat) == Approx(0.13 - 1.0 / (2.0 * a)).epsilon(1e-9));
  const HalfPlane tight = f.constraint(Vec2(6.13, 0), Vec2(-1, 0), threat);
  const double y_tight = a * kDt - std::sqrt(a * a * kDt * kDt + 2.0 * a * 0.13);
  CHECK(tight.c == Approx((y_tight + 1.0) / kDt).epsilon(1e-9)); // about 3.35 m/s^2
  CHECK(tight.c > 0.0);
  CHECK(tight.c <= a);
  // A pair shares it: half each, with both brakes (2 a).
  SafetyFilter::Obstacle uav;
  uav.position = Vec2(3, 0);
  uav.radius = 1.0; // + 0.5 m: D = 1.5
  uav.shared = true;
  CHECK(f.barrier(Vec2(0, 0), Vec2(2, 0), uav) == Approx(1.5 - 4.0 / (4.0 * a)).epsilon(1e-12));
  const HalfPlane pair = f.constraint(Vec2(0, 0), Vec2(2, 0), uav);
  const double y_pair = 2 * a * kDt - std::sqrt(4 * a * a * kDt * kDt + 2 * 2 * a * 1.5);
  CHECK(pair.g.x() == Approx(-1.0));
  CHECK(pair.c == Approx(0.5 * (y_pair + 2.0) / kDt).epsilon(1e-12));
}

TEST_CASE("safety filter: far from every constraint the command is not touched", "[safety]") {
  const SafetyFilter f = filterOf();
  SafetyFilter::Obstacle threat;
  threat.position = Vec2(100, 100);
  threat.radius = 10;
  threat.threat = true;
  const Vec2 desired(7.0, -9.0); // beyond a_max: the world clamps it, the filter leaves it
  const auto ans = f.filter(desired, Vec2(0, 0), Vec2(5, 0), {threat});
  CHECK_FALSE(ans.changed);
  CHECK(ans.acceleration == desired);
}

TEST_CASE("safety filter: invariance on the world's integrator, threats and pairs", "[safety][property]") {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SafetyFilter f = filterOf(0.3);
  int pushed = 0;
  for (int k = 0; k < 10000; ++k) {
    INFO("case " << k);
    // A threat disc and a UAV near it, in a state that can still brake clear (B >= 0).
    SafetyFilter::Obstacle threat;
    threat.radius = 2.0 + 8.0 * std::abs(u(rng));
    threat.threat = true;
    Vec2 p, v;
    do {
      p = Vec2(u(rng), u(rng)) * (threat.radius + 12.0);
      v = Vec2(u(rng), u(rng)) * kVmax;
    } while (v.norm() > kVmax || f.barrier(p, v, threat) < 0.0);
    world::Body b{p, v};
    for (int t = 0; t < 40; ++t) {
      const Vec2 desired = (threat.position - b.position).normalized() * kAmax * (1.0 + u(rng)); // toward it
      const auto ans = f.filter(desired, b.position, b.velocity, {threat});
      REQUIRE_FALSE(ans.relaxed_threats);
      pushed += ans.changed ? 1 : 0;
      const world::Body next = world::step(b, ans.acceleration, kDt, limits());
      const world::Approach swept = world::closestApproach(b.position, next.position, threat.position);
      REQUIRE(swept.distance >= threat.radius + 1.0 - 1e-9); // the grown disc, over the whole step
      REQUIRE(f.barrier(next.position, next.velocity, threat) >= -1e-9);
      b = next;
    }
  }
  CHECK(pushed > 10000); // the filter acted, often: the law was tested where it bites
  for (int k = 0; k < 2000; ++k) {
    INFO("pair " << k);
    // Two flying UAVs, each filtering its own command against the other (half each).
    world::Body a{Vec2(u(rng), u(rng)) * 10.0, Vec2(u(rng), u(rng)) * kVmax * 0.7};
    world::Body c{Vec2(u(rng), u(rng)) * 10.0, Vec2(u(rng), u(rng)) * kVmax * 0.7};
    auto as = [](const world::Body& x) {
      SafetyFilter::Obstacle o;
      o.position = x.position;
      o.velocity = x.velocity;
      o.radius = 1.0;
      o.shared = true;
      return o;
    };
    if (f.barrier(a.position, a.velocity, as(c)) < 0.0) {
      continue;
    }
    for (int t = 0; t < 40; ++t) {
      const Vec2 da = (c.position - a.position).normalized() * kAmax, dc = -da; // head-on, both
      const auto ra = f.filter(da, a.position, a.velocity, {as(c)});
      const auto rc = f.filter(dc, c.position, c.velocity, {as(a)});
      const world::Body na = world::step(a, ra.acceleration, kDt, limits());
      const world::Body nc = world::step(c, rc.acceleration, kDt, limits());
      const world::Approach swept = world::closestApproach(a.position, na.position, c.position, nc.position);
      REQUIRE(swept.distance >= 1.5 - 1e-9);
      REQUIRE(f.barrier(na.position, na.velocity, as(nc)) >= -1e-9);
      a = na;
      c = nc;
    }
  }
}

TEST_CASE("safety filter: inside a grown disc the half-plane asks for no worse, by hand", "[safety]") {
  const SafetyFilter f = filterOf(0.5);
  const double a = f.braking();
  SafetyFilter::Obstacle threat;
  threat.radius = 5.0; // D = 6
  threat.threat = true;
  // 4 m from the centre (s = -2), closing at 1 m/s: B = -2 - 1 / (2 a) < 0. The target is B itself
  // (min(B, (1 - gamma) B)), so room = s - B = 1 / (2 a) and y* = a dt - sqrt(a^2 dt^2 + 1).
  const double b = -2.0 - 1.0 / (2.0 * a);
  CHECK(f.barrier(Vec2(4, 0), Vec2(-1, 0), threat) == Approx(b).epsilon(1e-12));
  const HalfPlane h = f.constraint(Vec2(4, 0), Vec2(-1, 0), threat);
  const double y_star = a * kDt - std::sqrt(a * a * kDt * kDt + 1.0);
  CHECK(h.g.x() == Approx(1.0));
  CHECK(h.c == Approx((y_star + 1.0) / kDt).epsilon(1e-12)); // about 2.1 m/s^2 outward
  CHECK(h.c <= a); // braking meets it: never infeasible alone
  // Opening already (w = +1): y* = 0, n.u >= -1 / dt: anything but reversing harder than that.
  const HalfPlane open = f.constraint(Vec2(4, 0), Vec2(1, 0), threat);
  CHECK(open.c == Approx(-1.0 / kDt).epsilon(1e-12));
  // Gain 0.5 outside: target (1 - 0.5) B. 10 m out at rest: s = B = 4, room = 2.
  const HalfPlane g = f.constraint(Vec2(10, 0), Vec2(0, 0), threat);
  CHECK(g.c == Approx((a * kDt - std::sqrt(a * a * kDt * kDt + 2.0 * a * 2.0)) / kDt).epsilon(1e-12));
}

TEST_CASE("safety filter: a moving threat, by hand", "[safety]") {
  const SafetyFilter f = filterOf();
  const double a = f.braking();
  SafetyFilter::Obstacle threat;
  threat.radius = 5.0; // D = 6
  threat.threat = true;
  threat.velocity = Vec2(3, 0); // coming at the UAV, which hovers 10 m east of it
  // w = n.(v - v_threat) = -3: B = 4 - 9 / (2 a); gain 1: target min(B, 0) = 0 (B > 0), room = s = 4.
  CHECK(f.barrier(Vec2(10, 0), Vec2(0, 0), threat) == Approx(4.0 - 9.0 / (2.0 * a)).epsilon(1e-12));
  const HalfPlane h = f.constraint(Vec2(10, 0), Vec2(0, 0), threat);
  const double y_star = a * kDt - std::sqrt(a * a * kDt * kDt + 2.0 * a * 4.0);
  CHECK(h.c == Approx((y_star + 3.0) / kDt).epsilon(1e-12));
  // The same threat standing still asks for less: its own motion is what the UAV must outrun.
  SafetyFilter::Obstacle still = threat;
  still.velocity = Vec2::Zero();
  CHECK(f.constraint(Vec2(10, 0), Vec2(0, 0), still).c == Approx(y_star / kDt).epsilon(1e-12));
}

namespace {

/// A threat disc, or a flying neighbour (shared), at p moving at v.
SafetyFilter::Obstacle obstacleAt(const Vec2& p, const Vec2& v, double radius, bool threat) {
  SafetyFilter::Obstacle o;
  o.position = p;
  o.velocity = v;
  o.radius = radius;
  o.threat = threat;
  o.shared = !threat;
  return o;
}

} // namespace

TEST_CASE("safety filter: boxed in, the neighbours relaxed by their least common slack, the threats kept", "[safety]") {
  const SafetyFilter f = filterOf();
  // Two neighbours closing from both sides along x: their half-planes n1.u >= c1 (n1 = -x) and
  // n2.u >= c2 (n2 = +x) cannot both hold when c1 + c2 > 0. The least common slack is (c1 + c2) / 2,
  // met only at u.x = (c2 - c1) / 2; u.y stays the desired one (within the polygon).
  const auto east = obstacleAt(Vec2(2.2, 0), Vec2(-3, 0), 1.0, false);
  const auto west = obstacleAt(Vec2(-2.0, 0), Vec2(3, 0), 1.0, false);
  const Vec2 p(0, 0), v(0, 0), desired(0.5, 0.25);
  const HalfPlane he = f.constraint(p, v, east), hw = f.constraint(p, v, west);
  CHECK(he.g.x() == Approx(-1.0));
  CHECK(hw.g.x() == Approx(1.0));
  REQUIRE(he.c + hw.c > 0.0); // they conflict
  const auto ans = f.filter(desired, p, v, {east, west});
  CHECK(ans.relaxed_neighbours);
  CHECK_FALSE(ans.relaxed_threats);
  CHECK(ans.changed);
  CHECK(ans.slack == Approx(0.5 * (he.c + hw.c)).epsilon(1e-6));
  CHECK(ans.acceleration.x() == Approx(0.5 * (hw.c - he.c)).margin(1e-6));
  CHECK(ans.acceleration.y() == Approx(0.25).margin(1e-6));
  // A threat to the north on top of that is kept as it is: u.y >= its c, exactly.
  SafetyFilter::Obstacle north;
  north.position = Vec2(0, 7.2);
  north.velocity = Vec2(0, -4);
  north.radius = 5.0;
  north.threat = true;
  const HalfPlane hn = f.constraint(p, v, north);
  REQUIRE(hn.g.y() == Approx(-1.0));
  REQUIRE(hn.g.dot(desired) < hn.c); // the desired command breaks it
  const auto kept = f.filter(desired, p, v, {east, west, north});
  CHECK(kept.relaxed_neighbours);
  CHECK_FALSE(kept.relaxed_threats);
  CHECK(hn.g.dot(kept.acceleration) >= hn.c - 1e-9);
  CHECK(kept.acceleration.norm() <= kAmax + 1e-12); // the polygon is never relaxed
}

TEST_CASE("safety filter: threats that do not fit in the polygon, relaxed by their least common slack", "[safety]") {
  const SafetyFilter f = filterOf();
  // Squeezed between two discs, closing on both at 4 m/s (each as seen from the UAV): each asks for
  // more than the braking the polygon allows in opposite directions.
  const auto east = obstacleAt(Vec2(6.1, 0), Vec2(-4, 0), 5.0, true);
  const auto west = obstacleAt(Vec2(-6.1, 0), Vec2(4, 0), 5.0, true);
  const Vec2 p(0, 0), v(0, 0), desired(1.0, -2.0);
  const HalfPlane he = f.constraint(p, v, east), hw = f.constraint(p, v, west);
  REQUIRE(he.c + hw.c > 0.0);
  const auto ans = f.filter(desired, p, v, {east, west});
  CHECK(ans.relaxed_threats);
  // Symmetric: the least slack is (c_e + c_w) / 2 and u.x = 0; u.y the desired one.
  CHECK(ans.slack == Approx(0.5 * (he.c + hw.c)).epsilon(1e-6));
  CHECK(ans.acceleration.x() == Approx(0.0).margin(1e-6));
  CHECK(ans.acceleration.y() == Approx(-2.0).margin(1e-6));
}

namespace {

Scenario steeringMission(bool safety) {
  Scenario s;
  s.world.dt = kDt;
  s.world.collision_radius = 1.0;
  s.behavior.max_accel = kAmax;
  s.behavior.max_speed = kVmax;
  s.behavior.safety = safety ? 1.0 : 0.0;
  s.behavior.w_separation = 0.0; // the behaviours steer at the target alone: the filter has work
  s.behavior.w_neighbour = 0.0;
  s.behavior.w_threat = 0.0;
  s.behavior.safety_margin = 0.0; // l: the pulls do not yield to a threat 5 m beyond its edge
  s.target = Vec2(100, 0);
  s.uavs = {Vec2(0, 0), Vec2(10, 0)};
  return s;
}

} // namespace

TEST_CASE("steering: the filter after the behaviours, a stale neighbour widened by what its acceleration allows", "[safety]") {
  Steering on, off;
  on.start(steeringMission(true));
  off.start(steeringMission(false));
  CHECK(on.filtering());
  CHECK_FALSE(off.filtering());
  // 1 s (20 ticks) old: a_max age (age / 2 + 3 dt / 2) = 4 x 1 x (0.5 + 0.075) = 2.3 m.
  CHECK(on.staleWidening(1.0) == Approx(2.3).epsilon(1e-12));
  CHECK(on.staleWidening(0.0) == 0.0);
  // UAV 1 flies east at 3 m/s at a neighbour 5 m ahead, heard 1 s ago (dead-reckoned as the
  // HeardTable does: moving west at 2 m/s). Stale: D = 1 + 0.5 + 2.3 = 3.8, s = 1.2, B = 1.2 - 25 / (4 a)
  // < 0: the half-plane that keeps B from getting worse binds on the desired a_max east.
  // Fresh: s = 3.5, nothing binds.
  const Kinematics self{Vec2(0, 0), Vec2(3, 0)};
  Neighbour stale{2, Vec2(5.0, 0), Vec2(-2, 0)};
  stale.age = 1.0;
  const auto a = on.command(1, self, {stale});
  const auto b = off.command(1, self, {stale});
  CHECK(b.acceleration == b.desired); // off: the behaviours' command, bit for bit
  CHECK(b.safety.change == 0.0);
  CHECK(a.desired == b.desired);      // the same behaviours underneath
  // On: the filter's answer for the neighbour at its dead-reckoned place, its collision radius widened.
  SafetyFilter f;
  f.configure(steeringMission(true).behavior, steeringMission(true).world);
  SafetyFilter::Obstacle o;
  o.position = Vec2(5.0, 0);
  o.velocity = Vec2(-2, 0);
  o.radius = 1.0 + 2.3;
  o.shared = true;
  const auto want = f.filter(a.desired, self.position, self.velocity, {o});
  REQUIRE(want.changed);
  CHECK(a.acceleration.x() == Approx(want.acceleration.x()).margin(1e-9));
  CHECK(a.acceleration.y() == Approx(want.acceleration.y()).margin(1e-9));
  CHECK(a.safety.change == Approx((want.acceleration - a.desired).norm()).margin(1e-9));
  // The same neighbour fresh (age 0, at the same dead-reckoned place) leaves more room.
  Neighbour fresh{2, Vec2(5.0, 0), Vec2(-2, 0)};
  const auto c = on.command(1, self, {fresh});
  CHECK(c.acceleration.x() > a.acceleration.x() + 1.0);
}

TEST_CASE("steering: a stale state's widening bounds where the world's integrator can have taken it", "[safety]") {
  // Random commands within a_max, from random starts within v_max, flown by the world's own step:
  // after L ticks and one more, the airframe is never farther from the dead-reckoned line
  // p_0 + (L + 1) v_0 dt than the widening plus the next tick's own a_max dt^2 (what the filter's
  // pair split covers for a fresh neighbour too).
  Steering s;
  s.start(steeringMission(true));
  const world::Limits limits{kVmax, kAmax};
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0; // the largest share of the bound used
  for (int trial = 0; trial < 2000; ++trial) {
    world::Body b;
    b.position = Vec2(10 * unit(rng), 10 * unit(rng));
    b.velocity = Vec2(unit(rng), unit(rng)).normalized() * (kVmax * std::abs(unit(rng)));
    const Vec2 p0 = b.position, v0 = b.velocity;
    const int ticks = 1 + static_cast<int>(std::abs(unit(rng)) * 12);
    const bool extreme = trial % 2 == 0; // full a_max the same way, or random
    const Vec2 push = Vec2(unit(rng), unit(rng)).normalized() * kAmax;
    for (int k = 0; k <= ticks; ++k) { // L = ticks, then the next tick
      b = world::step(b, extreme ? push : Vec2(unit(rng), unit(rng)) * kAmax, kDt, limits);
    }
    const double off = (b.position - (p0 + v0 * ((ticks + 1) * kDt))).norm();
    const double bound = s.staleWidening(ticks * kDt) + kAmax * kDt * kDt;
    INFO("trial " << trial << ", " << ticks << " ticks");
    REQUIRE(off <= bound + 1e-9);
    worst = std::max(worst, off / bound);
  }
  CHECK(worst > 0.9); // the bound is nearly reached: it is not slack
}

TEST_CASE("steering: a moving threat of the picture is filtered with its track's velocity", "[safety]") {
  Steering s;
  s.start(steeringMission(true));
  SwarmPicture p;
  p.run_id = 1;
  p.version = 2;
  ThreatTrack k;
  k.id = 1;
  k.base = Vec2(20, 0);
  k.radius = 5.0;
  k.velocity = Vec2(-6, 0); // at the UAV
  p.threats = {k};
  s.behavior().setPicture(p, 1.0); // centre at (14, 0) at t = 1
  REQUIRE(s.behavior().threatVelocities().size() == 1);
  CHECK(s.behavior().threatVelocities()[0] == Vec2(-6, 0));
  const Kinematics self{Vec2(0, 0), Vec2(1.8, 0)};
  const auto cmd = s.command(1, self, {});
  SafetyFilter f;
  f.configure(steeringMission(true).behavior, steeringMission(true).world);
  SafetyFilter::Obstacle o;
  o.position = Vec2(14, 0);
  o.velocity = Vec2(-6, 0);
  o.radius = 5.0;
  o.threat = true;
  const auto want = f.filter(cmd.desired, self.position, self.velocity, {o});
  INFO("desired " << cmd.desired.transpose() << " got " << cmd.acceleration.transpose());
  REQUIRE(want.changed); // closing at 7.8 m/s with s = 14 - 6 = 8 m: B = 8 - 7.8^2 / (2 a) ~ 0.25, u.x <= -1.4
  CHECK_FALSE(want.relaxed_threats);
  CHECK(cmd.acceleration == want.acceleration);
  CHECK(cmd.acceleration.x() < 0.0);
}

TEST_CASE("safety reach: beyond it no pair's half-plane binds, so hearing that far is enough", "[safety][property]") {
  Scenario s = steeringMission(true);
  s.behavior.safety_gain = 0.4;
  const double reach = interest::safetyReach(s);
  const double r0 = s.behavior.sense_radius;
  CHECK(interest::neighbourRange(s) == std::max(r0, reach));
  s.behavior.safety = 0.0;
  CHECK(interest::safetyReach(s) == 0.0);
  CHECK(interest::neighbourRange(s) == r0);
  s.behavior.safety = 1.0;
  SafetyFilter f;
  f.configure(s.behavior, s.world);
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int near_binding = 0;
  for (int k = 0; k < 20000; ++k) {
    // Any two states within the speed limit, the neighbour just beyond the reach (or just inside).
    Vec2 v1, v2;
    do {
      v1 = Vec2(u(rng), u(rng)) * kVmax;
      v2 = Vec2(u(rng), u(rng)) * kVmax;
    } while (v1.norm() > kVmax || v2.norm() > kVmax);
    const double phi = M_PI * u(rng);
    SafetyFilter::Obstacle o;
    o.position = Vec2(std::cos(phi), std::sin(phi)) * (reach * (1.0 + 1e-9));
    o.velocity = v2;
    o.radius = 1.0;
    o.shared = true;
    const HalfPlane h = f.constraint(Vec2(0, 0), v1, o);
    REQUIRE(h.c <= -kAmax * h.g.norm() + 1e-9); // every |u| <= a_max meets it
    o.position *= 0.9;
    near_binding += f.constraint(Vec2(0, 0), v1, o).c > -kAmax ? 1 : 0;
  }
  CHECK(near_binding > 0); // 10 % closer it can bind: the reach is not loose by that much
}

TEST_CASE("safety reach for a closing bound: beyond safetyReach(s, C) no pair with |v1 - v2| <= C binds", "[safety][property]") {
  // The world's radio searches each tick only out to safetyReach(s, C), C the diagonal of the
  // velocity box (world::Run): the law it stands on, for gamma 1 and 0.4.
  for (const double gain : {1.0, 0.4}) {
    Scenario s = steeringMission(true);
    s.behavior.safety_gain = gain;
    SafetyFilter f;
    f.configure(s.behavior, s.world);
    CHECK(interest::safetyReach(s, 2.0 * kVmax) == interest::safetyReach(s));
    CHECK(interest::safetyReach(s, 1e9) == interest::safetyReach(s)); // clamped: nothing closes faster
    std::mt19937_64 rng(2413);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    double last = 0.0;
    for (double c = 0.0; c <= 2.0 * kVmax; c += 0.5) {
      const double r = interest::safetyReach(s, c);
      CHECK(r >= last); // grows with C
      last = r;
    }
    int near_binding = 0;
    for (int k = 0; k < 20000; ++k) {
      const double c = 2.0 * kVmax * unit(rng);
      Vec2 v1, dv;
      do {
        v1 = Vec2(u(rng), u(rng)) * kVmax;
        dv = Vec2(u(rng), u(rng)) * c;
      } while (v1.norm() > kVmax || (v1 + dv).norm() > kVmax || dv.norm() > c);
      const double reach = interest::safetyReach(s, c);
      const double phi = M_PI * u(rng);
      SafetyFilter::Obstacle o;
      o.position = Vec2(std::cos(phi), std::sin(phi)) * (reach * (1.0 + 1e-9));
      o.velocity = v1 + dv;
      o.radius = s.world.collision_radius;
      o.shared = true;
      INFO("C " << c << " reach " << reach << " v1 " << v1.transpose() << " v2 " << o.velocity.transpose());
      REQUIRE_FALSE(f.binds(f.constraint(Vec2(0, 0), v1, o)));
      o.position *= 0.8;
      near_binding += f.binds(f.constraint(Vec2(0, 0), v1, o)) ? 1 : 0;
    }
    CHECK(near_binding > 0); // 20 % closer some bind: the bound is not loose by that much
  }
}

TEST_CASE("safety filter: leaving out the neighbours whose half-plane does not bind gives the same command, bit for bit",
          "[safety][property]") {
  // What the perfect radio does beyond the sense radius (world::Run, Radio::setRelevance): a
  // neighbour is sent only when SafetyFilter::binds() its half-plane. Law: the filter's answer with
  // every neighbour within the safety reach equals the one with only those, whatever the desired
  // command. Random crowds: 30 neighbours each within the reach, random velocities within v_max.
  Scenario s = steeringMission(true);
  SafetyFilter f;
  f.configure(s.behavior, s.world);
  const double reach = interest::safetyReach(s);
  std::mt19937_64 rng(2412);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto speed = [&] {
    Vec2 v;
    do {
      v = Vec2(u(rng), u(rng)) * kVmax;
    } while (v.norm() > kVmax);
    return v;
  };
  int pruned = 0, changed = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 v = speed();
    std::vector<SafetyFilter::Obstacle> all, kept;
    for (int j = 0; j < 30; ++j) {
      SafetyFilter::Obstacle o;
      do {
        o.position = Vec2(u(rng), u(rng)) * reach;
      } while (o.position.norm() > reach || o.position.norm() < 2.0);
      o.velocity = speed();
      o.radius = s.world.collision_radius;
      o.shared = true;
      all.push_back(o);
      if (f.binds(f.constraint(Vec2::Zero(), v, o))) {
        kept.push_back(o);
      }
    }
    pruned += static_cast<int>(all.size() - kept.size());
    const Vec2 desired = Vec2(u(rng), u(rng)) * (1.5 * kAmax);
    const SafetyFilter::Answer a = f.filter(desired, Vec2::Zero(), v, all);
    const SafetyFilter::Answer b = f.filter(desired, Vec2::Zero(), v, kept);
    REQUIRE(a.acceleration.x() == b.acceleration.x());
    REQUIRE(a.acceleration.y() == b.acceleration.y());
    REQUIRE(a.changed == b.changed);
    REQUIRE(a.relaxed_neighbours == b.relaxed_neighbours);
    REQUIRE(a.slack == b.slack);
    changed += a.changed ? 1 : 0;
  }
  CHECK(pruned > 3000 * 10); // most far neighbours do not bind: the radio leaves them out
  CHECK(changed > 300);      // and the filter acts on many of these crowds: the law is tested
}
