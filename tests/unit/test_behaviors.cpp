// Unit tests of the bottom-level behaviours (agent/src/behaviors.cpp), plus an offline swarm check.
#include "swarmnet/agent/behaviors.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::agent;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Neighbour nb(std::uint32_t id, double x, double y, double vx = 0.0, double vy = 0.0) {
  Neighbour n;
  n.id = id;
  n.position = Vec2(x, y);
  n.velocity = Vec2(vx, vy);
  return n;
}

Kinematics kin(double x, double y, double vx = 0.0, double vy = 0.0) {
  Kinematics k;
  k.position = Vec2(x, y);
  k.velocity = Vec2(vx, vy);
  return k;
}

bool finite(const BehaviorTerms& t) {
  return isFinite(t.separation) && isFinite(t.neighbour) && isFinite(t.threat) && isFinite(t.migration) &&
         isFinite(t.path) && isFinite(t.settle) && isFinite(t.desired_velocity) && isFinite(t.acceleration);
}

bool bitEqual(const Vec2& a, const Vec2& b) { return a.x() == b.x() && a.y() == b.y(); }

bool bitEqual(const BehaviorTerms& a, const BehaviorTerms& b) {
  return bitEqual(a.separation, b.separation) && bitEqual(a.neighbour, b.neighbour) && bitEqual(a.threat, b.threat) &&
         bitEqual(a.migration, b.migration) && bitEqual(a.path, b.path) && bitEqual(a.settle, b.settle) &&
         bitEqual(a.desired_velocity, b.desired_velocity) && bitEqual(a.acceleration, b.acceleration);
}

} // namespace

// =============================================================================================
/// The hand-computed expectations below use these values, not the shipped defaults (which may be
/// tuned): d = 8, r = 20, path_radius = 4, w_neighbour = w_path = 1, everything else default.
BehaviorParams handParams() {
  BehaviorParams p;
  p.desired_distance = 8.0;
  p.sense_radius = 20.0;
  p.path_radius = 4.0;
  p.w_neighbour = 1.0;
  p.w_path = 1.0;
  return p;
}

/// handParams() without the predictive avoidance of separationTerm() (avoid_horizon = 0): the
/// hand-computed repulsion and braking values below are for those two parts alone.
BehaviorParams noAvoidance(BehaviorParams p = handParams()) {
  p.avoid_horizon = 0.0;
  return p;
}

TEST_CASE("neighbour term: spacing error along the line of sight", "[behaviors]") {
  const BehaviorParams p = handParams(); // d = 8, r = 20
  const double d = p.desired_distance;
  const Vec2 self(1.0, 2.0);

  SECTION("no neighbours: zero") { CHECK(neighbourTerm(1, self, {}, p).norm() == 0.0); }

  SECTION("neighbour exactly at d: zero") {
    const Vec2 t = neighbourTerm(1, self, {nb(2, 1.0 + d, 2.0)}, p);
    CHECK(t.norm() == Approx(0.0).margin(1e-12));
  }

  SECTION("one neighbour at 2d along +x: +x with magnitude d") {
    const Vec2 t = neighbourTerm(1, self, {nb(2, 1.0 + 2.0 * d, 2.0)}, p);
    CHECK(t.x() == Approx(d));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
  }

  SECTION("one neighbour at d/2 along +y: pushed to -y with magnitude d/2") {
    const Vec2 t = neighbourTerm(1, self, {nb(2, 1.0, 2.0 + 0.5 * d)}, p);
    CHECK(t.x() == Approx(0.0).margin(1e-12));
    CHECK(t.y() == Approx(-0.5 * d));
  }

  SECTION("two neighbours: the mean of the two contributions") {
    // (+12, 0): dist 12 -> +x * 4 ; (0, -4): dist 4 -> -y * (4 - 8) = +y * 4 ; mean (2, 2).
    const Vec2 t = neighbourTerm(1, self, {nb(2, 13.0, 2.0), nb(3, 1.0, -2.0)}, p);
    CHECK(t.x() == Approx(2.0));
    CHECK(t.y() == Approx(2.0));
  }

  SECTION("outside r (and exactly at r): ignored, also not counted in the mean") {
    const Vec2 t = neighbourTerm(1, self, {nb(2, 1.0 + 2.0 * d, 2.0), nb(3, 1.0 + p.sense_radius, 2.0),
                                           nb(4, 1.0, 2.0 + p.sense_radius + 5.0)},
                                 p);
    CHECK(t.x() == Approx(d));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
  }

  SECTION("own id ignored") {
    const Vec2 t = neighbourTerm(7, self, {nb(7, 1.0 + 3.0, 2.0), nb(2, 1.0 + 2.0 * d, 2.0)}, p);
    CHECK(t.x() == Approx(d));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
  }

  SECTION("non-finite neighbours dropped") {
    const Vec2 t = neighbourTerm(1, self, {nb(2, kNaN, 2.0), nb(3, kInf, 0.0), nb(4, 1.0 + 2.0 * d, 2.0)}, p);
    CHECK(t.x() == Approx(d));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
  }

  SECTION("neighbour exactly on top: finite, magnitude d, opposite for the pair") {
    const Vec2 a = neighbourTerm(3, self, {nb(8, 1.0, 2.0)}, p);
    const Vec2 b = neighbourTerm(8, self, {nb(3, 1.0, 2.0)}, p);
    REQUIRE(isFinite(a));
    REQUIRE(isFinite(b));
    CHECK(a.norm() == Approx(d));
    CHECK(b.norm() == Approx(d));
    CHECK(a.x() == -b.x());
    CHECK(a.y() == -b.y());
    // Deterministic, and different pairs get (in general) different directions.
    CHECK(bitEqual(a, neighbourTerm(3, self, {nb(8, 1.0, 2.0)}, p)));
    const Vec2 c = neighbourTerm(3, self, {nb(9, 1.0, 2.0)}, p);
    CHECK((a - c).norm() > 1e-6);
    CHECK(bitEqual(onTopDirection(3, 8), Vec2(-onTopDirection(8, 3))));
    CHECK(onTopDirection(3, 8).norm() == Approx(1.0));
  }

  SECTION("bit-identical whatever the order of the neighbours") {
    std::vector<Neighbour> o = {nb(5, 3.3, -1.7), nb(2, 10.1, 7.9), nb(9, -4.2, 3.3), nb(4, 1.0, 2.0),
                                nb(6, 0.123, 9.87), nb(3, -7.7, -7.1)};
    const Vec2 ref = neighbourTerm(1, self, o, p);
    std::mt19937 rng(42);
    for (int k = 0; k < 20; ++k) {
      std::shuffle(o.begin(), o.end(), rng);
      CHECK(bitEqual(neighbourTerm(1, self, o, p), ref));
    }
  }
}

// =============================================================================================
TEST_CASE("threat term: push out of radius + margin, saturated", "[behaviors]") {
  const BehaviorParams p = handParams(); // l = 10, gain 3 1/s, push_max 20 m/s
  const Threat t1{Vec2(0.0, 0.0), 15.0};
  const double margin = t1.radius + p.safety_margin; // 25 m

  SECTION("outside the margin (and exactly on it): zero") {
    CHECK(threatTerm(Vec2(margin + 0.01, 0.0), Vec2::Zero(), {t1}, p).norm() == 0.0);
    CHECK(threatTerm(Vec2(0.0, -margin), Vec2::Zero(), {t1}, p).norm() == Approx(0.0).margin(1e-12));
    CHECK(threatTerm(Vec2(100.0, 100.0), Vec2::Zero(), {t1}, p).norm() == 0.0);
  }

  SECTION("inside the margin: threat_gain * (R + l - dist), away from the centre") {
    // dist 20: 3 * (25 - 20) = 15 m/s along +y.
    const Vec2 a = threatTerm(Vec2(0.0, 20.0), Vec2::Zero(), {t1}, p);
    CHECK(a.x() == Approx(0.0).margin(1e-12));
    CHECK(a.y() == Approx(15.0));
    // dist 24 along the diagonal (-1,-1): 3 m/s.
    const Vec2 q = Vec2(-1.0, -1.0).normalized() * 24.0;
    const Vec2 b = threatTerm(q, Vec2::Zero(), {t1}, p);
    CHECK(b.norm() == Approx(3.0));
    CHECK(b.normalized().dot(Vec2(-1.0, -1.0).normalized()) == Approx(1.0));
  }

  SECTION("saturation at threat_push_max") {
    // dist 10: 3 * 15 = 45 -> 20 m/s.
    const Vec2 a = threatTerm(Vec2(10.0, 0.0), Vec2::Zero(), {t1}, p);
    CHECK(a.x() == Approx(p.threat_push_max));
    CHECK(a.y() == Approx(0.0).margin(1e-12));
    BehaviorParams q = p;
    q.threat_push_max = 5.0;
    CHECK(threatTerm(Vec2(0.0, 23.0), Vec2::Zero(), {t1}, q).norm() == Approx(5.0)); // 6 -> 5
  }

  SECTION("two threats: the sum") {
    const Threat t2{Vec2(40.0, 0.0), 12.0}; // margin 22
    // At (22, 0): t1 dist 22 -> +x * 9 ; t2 dist 18 -> -x * 12 ; sum -x * 3.
    const Vec2 a = threatTerm(Vec2(22.0, 0.0), Vec2::Zero(), {t1, t2}, p);
    CHECK(a.x() == Approx(-3.0));
    CHECK(a.y() == Approx(0.0).margin(1e-12));
    // At (20, 5): t1 dist sqrt(425), t2 dist sqrt(425) -> equal magnitudes, x cancels, y adds.
    const Vec2 b = threatTerm(Vec2(20.0, 5.0), Vec2::Zero(), {t1, t2}, p);
    const double dist = std::sqrt(425.0);
    const double m1 = std::min(3.0 * (25.0 - dist), 20.0);
    const double m2 = std::min(3.0 * (22.0 - dist), 20.0);
    REQUIRE(m2 > 0.0);
    CHECK(b.x() == Approx(m1 * 20.0 / dist - m2 * 20.0 / dist));
    CHECK(b.y() == Approx((m1 + m2) * 5.0 / dist));
  }

  SECTION("exactly at a centre: finite, |push| = threat_push_max, opposite the velocity, else +x") {
    const Vec2 still = threatTerm(Vec2::Zero(), Vec2::Zero(), {t1}, p);
    REQUIRE(isFinite(still));
    CHECK(still.x() == Approx(p.threat_push_max));
    CHECK(still.y() == 0.0);
    const Vec2 moving = threatTerm(Vec2::Zero(), Vec2(0.0, 4.0), {t1}, p);
    REQUIRE(isFinite(moving));
    CHECK(moving.norm() == Approx(p.threat_push_max));
    CHECK(moving.y() == Approx(-p.threat_push_max));
    const Vec2 nan_vel = threatTerm(Vec2::Zero(), Vec2(kNaN, 1.0), {t1}, p);
    CHECK(isFinite(nan_vel));
    CHECK(nan_vel.norm() == Approx(p.threat_push_max));
  }

  SECTION("invalid threats ignored") {
    const Vec2 a = threatTerm(Vec2(0.0, 20.0), Vec2::Zero(),
                              {t1, Threat{Vec2(kNaN, 0.0), 5.0}, Threat{Vec2(0.0, 20.0), kInf},
                               Threat{Vec2(0.0, 20.0), -3.0}},
                              p);
    CHECK(a.y() == Approx(15.0));
  }
}

// =============================================================================================
TEST_CASE("migration term: v toward the goal at any distance, zero at the goal", "[behaviors]") {
  const BehaviorParams p = handParams(); // v = 15
  const Vec2 target(90.0, 10.0);

  SECTION("magnitude v toward the goal") {
    const Vec2 a = migrationTerm(Vec2(0.0, 10.0), target, p);
    CHECK(a.x() == Approx(p.migration_speed));
    CHECK(a.y() == Approx(0.0).margin(1e-12));
    const Vec2 b = migrationTerm(Vec2(0.0, 0.0), Vec2(3.0, 4.0), p);
    CHECK(b.x() == Approx(0.6 * p.migration_speed));
    CHECK(b.y() == Approx(0.8 * p.migration_speed));
  }

  SECTION("no slow-down near the goal (arrival is SwarmBehavior's business now)") {
    for (double dist : {1000.0, 25.0, 20.0, 10.0, 2.5, 0.1, 1e-6}) {
      const Vec2 a = migrationTerm(target - Vec2(0.0, dist), target, p);
      CHECK(a.norm() == Approx(p.migration_speed));
      CHECK(a.x() == Approx(0.0).margin(1e-12));
      CHECK(a.y() > 0.0);
    }
  }

  SECTION("zero at the goal, finite always") {
    CHECK(migrationTerm(target, target, p).norm() == 0.0);
    CHECK(migrationTerm(Vec2(1.0, 1.0), Vec2(1.0, 1.0), p).norm() == 0.0);
    CHECK(isFinite(migrationTerm(Vec2(kNaN, 0.0), target, p)));
    CHECK(isFinite(migrationTerm(Vec2(1e308, -1e308), Vec2(-1e308, 1e308), p)));
  }
}

// =============================================================================================
TEST_CASE("path following (Reynolds 1999)", "[behaviors]") {
  const BehaviorParams p = handParams(); // path_radius 4, predict 0.5 s, lookahead 10, v 15
  const Polyline route({Vec2(0.0, 0.0), Vec2(100.0, 0.0), Vec2(100.0, 100.0)});

  SECTION("predicted position within path_radius: zero") {
    CHECK(pathFollowTerm(kin(30.0, 2.0, 10.0, 0.0), route, p).norm() == 0.0);
    CHECK(pathFollowTerm(kin(30.0, -3.9, 0.0, 0.0), route, p).norm() == 0.0);
    // On the route but the prediction leaves it (moving off at 20 m/s, 10 m in 0.5 s): active.
    CHECK(pathFollowTerm(kin(30.0, 0.0, 0.0, 20.0), route, p).norm() == Approx(p.migration_speed));
  }

  SECTION("off the path: back toward the route and ahead along it") {
    // At (30, 20), still: projection s = 30, seek (40, 0): direction (10, -20)/|.|.
    const Vec2 a = pathFollowTerm(kin(30.0, 20.0), route, p);
    CHECK(a.norm() == Approx(p.migration_speed));
    const Vec2 expect = Vec2(10.0, -20.0).normalized() * p.migration_speed;
    CHECK(a.x() == Approx(expect.x()));
    CHECK(a.y() == Approx(expect.y()));
    CHECK(a.x() > 0.0); // ahead
    CHECK(a.y() < 0.0); // back toward
    // Moving away from the path: the prediction (30+5, 20+5) projects at s = 35, seek (45, 0).
    const Vec2 b = pathFollowTerm(kin(30.0, 20.0, 10.0, 10.0), route, p);
    const Vec2 expect_b = Vec2(15.0, -20.0).normalized() * p.migration_speed;
    CHECK(b.x() == Approx(expect_b.x()));
    CHECK(b.y() == Approx(expect_b.y()));
    // Near the corner: the seek point turns the corner.
    const Vec2 c = pathFollowTerm(kin(95.0, -10.0), route, p); // proj s = 95, seek s = 105 = (100, 5)
    const Vec2 expect_c = Vec2(5.0, 15.0).normalized() * p.migration_speed;
    CHECK(c.x() == Approx(expect_c.x()));
    CHECK(c.y() == Approx(expect_c.y()));
  }

  SECTION("windowed projection does not jump to another part of the route") {
    // Hairpin: out along y=0, back along y=10. At (50, 6) the closest point globally is on the
    // way back (s = 10 + 50 + 50... ), but with the window [40, 70] it is on the way out.
    const Polyline hairpin({Vec2(0.0, 0.0), Vec2(100.0, 0.0), Vec2(100.0, 10.0), Vec2(0.0, 10.0)});
    const auto global = projectOnWindow(hairpin, Vec2(50.0, 6.0), 0.0, hairpin.length());
    CHECK(global.s == Approx(160.0));
    const auto local = projectOnWindow(hairpin, Vec2(50.0, 6.0), 40.0, 70.0);
    CHECK(local.s == Approx(50.0));
    CHECK(local.distance == Approx(6.0));
    // Window entirely ahead of the point: its start.
    const auto ahead = projectOnWindow(hairpin, Vec2(10.0, 0.0), 30.0, 60.0);
    CHECK(ahead.s == Approx(30.0));
    CHECK(ahead.point.x() == Approx(30.0));
  }

  SECTION("empty route: zero; one-point route: toward the point; never NaN") {
    CHECK(pathFollowTerm(kin(3.0, 4.0), Polyline(), p).norm() == 0.0);
    const Polyline one({Vec2(10.0, 0.0)});
    const Vec2 a = pathFollowTerm(kin(0.0, 0.0), one, p);
    CHECK(a.x() == Approx(p.migration_speed));
    CHECK(pathFollowTerm(kin(10.0, 0.0), one, p).norm() == 0.0);
    const Polyline dup({Vec2(0.0, 0.0), Vec2(0.0, 0.0), Vec2(0.0, 0.0)});
    CHECK(isFinite(pathFollowTerm(kin(5.0, 5.0, 1.0, 1.0), dup, p)));
    CHECK(isFinite(pathFollowTerm(kin(5.0, 5.0, kNaN, kInf), route, p)));
    CHECK(isFinite(pathFollowTerm(kin(1e308, -1e308, 1e308, 1e308), route, p)));
  }
}

// =============================================================================================
namespace {

SwarmBehavior makeBehavior(const BehaviorParams& p, std::vector<Vec2> route) {
  SwarmBehavior b;
  b.setParams(p);
  b.setThreats({Threat{Vec2(0.0, 30.0), 10.0}});
  b.setTarget(Vec2(200.0, 0.0));
  b.setRoute(std::move(route));
  return b;
}

} // namespace

TEST_CASE("SwarmBehavior: limits, order independence, progress, no route", "[behaviors]") {
  const BehaviorParams p = handParams();

  SECTION("acceleration limited to max_accel") {
    SwarmBehavior b = makeBehavior(p, {});
    const BehaviorTerms t = b.update(1, kin(0.0, 0.0, -20.0, 0.0), {}); // wants +15 along x, flying -20
    CHECK(t.acceleration.norm() == Approx(p.max_accel));
    CHECK(t.acceleration.x() > 0.0);
    // Small correction: the unclamped first-order law (desired - v) / response_time.
    const BehaviorTerms u = b.update(1, kin(0.0, 0.0, 14.0, 0.0), {});
    CHECK(u.desired_velocity.x() == Approx(p.migration_speed));
    CHECK(u.acceleration.x() == Approx((p.migration_speed - 14.0) / p.response_time));
  }

  SECTION("desired velocity limited to max_speed") {
    SwarmBehavior b = makeBehavior(p, {Vec2(0.0, 0.0), Vec2(200.0, 0.0)});
    // Off the route (path term 15 m/s) and migrating (15 m/s), roughly the same way: sum > 20.
    const BehaviorTerms t = b.update(1, kin(0.0, -30.0), {});
    CHECK((p.w_migration * t.migration + p.w_path * t.path).norm() > p.max_speed);
    CHECK(t.desired_velocity.norm() == Approx(p.max_speed));
    // Weighted sum: direction kept.
    const Vec2 sum = t.neighbour + t.threat + t.migration + t.path;
    CHECK(t.desired_velocity.normalized().dot(sum.normalized()) == Approx(1.0));
  }

  SECTION("terms are the unweighted behaviours, weights act on the sum only") {
    BehaviorParams q = p;
    q.w_migration = 0.5;
    q.w_neighbour = 2.0;
    SwarmBehavior b = makeBehavior(q, {});
    const BehaviorTerms t = b.update(1, kin(0.0, 0.0), {nb(2, 12.0, 0.0)});
    CHECK(t.migration.x() == Approx(q.migration_speed));
    CHECK(t.neighbour.x() == Approx(4.0));
    CHECK(t.desired_velocity.x() == Approx(0.5 * 15.0 + 2.0 * 4.0));
  }

  SECTION("bit-identical whatever the order of `others`") {
    SwarmBehavior b = makeBehavior(p, {Vec2(-10.0, 0.0), Vec2(50.0, 10.0), Vec2(200.0, 0.0)});
    std::vector<Neighbour> o = {nb(4, 3.1, 2.9, 1.0, 2.0),   nb(1, 0.0, 0.0),     nb(9, -5.5, 7.25, 3.0, 0.0),
                                nb(2, 0.0, 0.0, 1.0, 1.0),   nb(3, 11.0, -6.0),   nb(7, kNaN, 1.0),
                                nb(12, 2.0, -2.0, kInf, 0.0), nb(5, 300.0, 300.0), nb(6, 1.0, -4.0, -2.0, 1.0)};
    const Kinematics self = kin(0.0, 0.0, 3.0, -1.0);
    SwarmBehavior ref_b = b;
    const BehaviorTerms ref = ref_b.update(1, self, o);
    REQUIRE(finite(ref));
    std::mt19937 rng(7);
    for (int k = 0; k < 50; ++k) {
      std::shuffle(o.begin(), o.end(), rng);
      SwarmBehavior c = b;
      CHECK(bitEqual(c.update(1, self, o), ref));
    }
  }

  SECTION("no route: migrates straight to the target") {
    SwarmBehavior b = makeBehavior(p, {});
    CHECK_FALSE(b.hasRoute());
    const BehaviorTerms t = b.update(1, kin(0.0, -50.0), {});
    const Vec2 expect = (Vec2(200.0, 0.0) - Vec2(0.0, -50.0)).normalized() * p.migration_speed;
    CHECK(t.migration.x() == Approx(expect.x()));
    CHECK(t.migration.y() == Approx(expect.y()));
    CHECK(t.path.norm() == 0.0);
    CHECK(b.migrationGoal() == Vec2(200.0, 0.0));
    CHECK(b.progress() == 0.0);
  }

  SECTION("route: migration goal migration_lookahead beyond the progress") {
    SwarmBehavior b = makeBehavior(p, {Vec2(0.0, 0.0), Vec2(100.0, 0.0), Vec2(100.0, 100.0)});
    REQUIRE(b.hasRoute());
    b.update(1, kin(5.0, 3.0), {});
    CHECK(b.progress() == Approx(5.0));
    CHECK(b.migrationGoal().x() == Approx(5.0 + p.migration_lookahead));
    CHECK(b.migrationGoal().y() == Approx(0.0));
    // Route of one point: the goal is that point, progress stays 0.
    SwarmBehavior one = makeBehavior(p, {Vec2(10.0, 10.0)});
    const BehaviorTerms t = one.update(1, kin(0.0, 10.0), {});
    CHECK(one.migrationGoal() == Vec2(10.0, 10.0));
    CHECK(one.progress() == 0.0);
    CHECK(finite(t));
  }

  SECTION("progress is monotonic along a sample route, and does not jump across a hairpin") {
    // Hairpin: out along y = 0 to x = 100, back along y = 12.
    const std::vector<Vec2> wp = {Vec2(0.0, 0.0), Vec2(100.0, 0.0), Vec2(100.0, 12.0), Vec2(0.0, 12.0)};
    SwarmBehavior b = makeBehavior(p, wp);
    const Polyline route(wp);
    double last = 0.0;
    // Fly the route at 1 m per update with a wobble toward the other leg (up to 5 m off the path),
    // then a few steps backwards at the end: progress never decreases and stays on the right leg.
    for (int k = 0; k <= 2 * 112; ++k) {
      const double s = std::min(static_cast<double>(k), route.length());
      const Vec2 on = route.pointAt(s);
      const Vec2 q = on + Vec2(0.0, s < 90.0 ? 5.0 * std::abs(std::sin(0.2 * k)) : 0.0);
      b.update(1, kin(q.x(), q.y(), 1.0, 0.0), {});
      CHECK(b.progress() >= last);
      CHECK(b.progress() <= s + 5.0 + 1e-9);
      CHECK(b.progress() >= s - 5.0 - 1e-9);
      last = b.progress();
    }
    const double end = b.progress();
    b.update(1, kin(50.0, 12.0), {}); // jumped back along the return leg: no regression
    CHECK(b.progress() == end);
    b.update(1, kin(100.0, 0.0), {});
    CHECK(b.progress() == end);
    // The same route again (a re-delivered sample) keeps the progress; a different one resets it.
    b.setRoute(wp);
    CHECK(b.progress() == end);
    std::vector<Vec2> other = wp;
    other.back().x() = 1.0;
    b.setRoute(other);
    CHECK(b.progress() == 0.0);
    b.setProgress(1e9); // clamped to the length
    CHECK(b.progress() == Approx(Polyline(other).length()));
    b.setProgress(kNaN); // ignored
    CHECK(b.progress() == Approx(Polyline(other).length()));
    // A new route mid-flight: progress restarts at 0. A UAV far from the window [0, 30] (the
    // route point ahead at 2 m is nearer than the window's, 120 m, by more than path_radius = 4)
    // takes the nearest point ahead at once.
    SwarmBehavior c = makeBehavior(p, {Vec2(0.0, 0.0), Vec2(300.0, 0.0)});
    c.update(1, kin(150.0, 2.0), {});
    CHECK(c.progress() == Approx(150.0));
    // Near the window's end (window: 4.24 m at s = 30; ahead: 3 m at s = 33; 3 + 4 > 4.24) it
    // still moves at most the window per update.
    SwarmBehavior e = makeBehavior(p, {Vec2(0.0, 0.0), Vec2(300.0, 0.0)});
    e.update(1, kin(33.0, 3.0), {});
    CHECK(e.progress() == Approx(SwarmBehavior::kDefaultProgressWindow));
    e.update(1, kin(33.0, 3.0), {});
    CHECK(e.progress() == Approx(33.0));
    // A hairpin whose legs are closer than path_radius (3 m < 4 m): a UAV on the way out, 2.9 m
    // off it and 0.1 m from the way back, is not nearer the other leg by more than path_radius,
    // so it does not jump there (progress 50 on the way out, not 153 on the way back).
    SwarmBehavior h = makeBehavior(p, {Vec2(0.0, 0.0), Vec2(100.0, 0.0), Vec2(100.0, 3.0), Vec2(0.0, 3.0)});
    h.setProgress(40.0);
    h.update(1, kin(50.0, 2.9), {});
    CHECK(h.progress() == Approx(50.0));
  }

  SECTION("non-finite own state: all zero; invalid setters ignored") {
    SwarmBehavior b = makeBehavior(p, {Vec2(0.0, 0.0), Vec2(kNaN, 3.0), Vec2(100.0, 0.0)});
    CHECK(b.route().points().size() == 2);
    b.setTarget(Vec2(kNaN, 0.0));
    CHECK(b.target() == Vec2(200.0, 0.0));
    const BehaviorTerms t = b.update(1, kin(kNaN, 0.0, 1.0, 1.0), {nb(2, 1.0, 1.0)});
    CHECK(finite(t));
    CHECK(t.acceleration.norm() == 0.0);
    const BehaviorTerms u = b.update(1, kin(0.0, 0.0, kInf, 1.0), {nb(2, 1.0, 1.0)});
    CHECK(finite(u));
  }
}

// =============================================================================================
// Separation (not in the paper). How each test was checked to FAIL without the behaviour is said
// in a comment; those checks were run once by hand (parameter or code changed, test run, change
// reverted), they are not automated here.

TEST_CASE("separation term: repulsion, a sum over the neighbours inside separation_radius", "[behaviors][separation]") {
  // r = 20; separation_radius 8, gain 4 (the defaults). The UAVs are still except in the last two
  // sections, so the braking and the avoidance (both on relative velocity) do not act.
  const BehaviorParams p = handParams();
  REQUIRE(p.separation_radius == 8.0);
  REQUIRE(p.separation_gain == 4.0);
  const Kinematics self = kin(1.0, 2.0);
  // Checked to fail: separation_gain = 0 (every non-zero expectation fails; the mirrored and
  // coincident sections' "norm > 0" too); the sum replaced by the mean in behaviors.cpp (the
  // two-neighbour section fails: (-8, 4)).

  SECTION("no neighbours, or only self: zero") {
    CHECK(separationTerm(1, self, {}, p).norm() == 0.0);
    CHECK(separationTerm(1, self, {nb(1, 2.0, 2.0)}, p).norm() == 0.0);
  }

  SECTION("one neighbour at 4 m: gain * (8 - 4) = 16 m/s away from it") {
    const Vec2 t = separationTerm(1, self, {nb(2, 5.0, 2.0)}, p); // on +x
    CHECK(t.x() == Approx(-16.0));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
    // 5 m along (0.6, 0.8): 4 * (8 - 5) = 12 m/s along (-0.6, -0.8).
    const Vec2 u = separationTerm(1, self, {nb(2, 4.0, 6.0)}, p);
    CHECK(u.x() == Approx(-7.2));
    CHECK(u.y() == Approx(-9.6));
  }

  SECTION("two neighbours: the sum, not the mean") {
    // (+4, 0): 16 along -x ; (0, -6): 4 * (8 - 6) = 8 along +y. Sum (-16, 8); a mean would be (-8, 4).
    const Vec2 t = separationTerm(1, self, {nb(2, 5.0, 2.0), nb(3, 1.0, -4.0)}, p);
    CHECK(t.x() == Approx(-16.0));
    CHECK(t.y() == Approx(8.0));
    // A third neighbour outside separation_radius adds nothing (and is not counted in any mean).
    const Vec2 u = separationTerm(1, self, {nb(2, 5.0, 2.0), nb(3, 1.0, -4.0), nb(4, -11.0, 2.0)}, p);
    CHECK(u.x() == Approx(-16.0));
    CHECK(u.y() == Approx(8.0));
  }

  SECTION("at or beyond separation_radius: no repulsion") {
    CHECK(separationTerm(1, self, {nb(2, 1.0 + 9.0, 2.0)}, p).norm() == 0.0);
    CHECK(separationTerm(1, self, {nb(2, 1.0 + 8.0, 2.0)}, p).norm() == 0.0); // exactly on it
    CHECK(separationTerm(1, self, {nb(2, 1.0, 2.0 + 19.0)}, p).norm() == 0.0); // inside r, outside 8
    // Just inside: 4 * (8 - 7.9) = 0.4.
    CHECK(separationTerm(1, self, {nb(2, 1.0 + 7.9, 2.0)}, p).x() == Approx(-0.4));
  }

  SECTION("separation_radius beyond r: capped at r; neighbours beyond r ignored") {
    BehaviorParams q = p;
    q.separation_radius = 30.0;
    const Vec2 t = separationTerm(1, self, {nb(2, 11.0, 2.0)}, q); // 10 m: 4 * (min(30, 20) - 10) = 40
    CHECK(t.x() == Approx(-40.0));
    CHECK(separationTerm(1, self, {nb(2, 26.0, 2.0)}, q).norm() == 0.0); // 25 m > r
  }

  SECTION("non-finite neighbours dropped") {
    const Vec2 t = separationTerm(1, self, {nb(2, kNaN, 2.0), nb(3, kInf, 2.0), nb(4, 5.0, 2.0)}, p);
    CHECK(t.x() == Approx(-16.0));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
  }

  SECTION("mirrored pair: exactly opposite terms (repulsion, braking, avoidance)") {
    // a closes on b: (va - vb) . unit(qb - qa) = (7, 0.5) . (3.5, 3) / dist = 26 / dist > 0.
    const Kinematics a = kin(1.0, 2.0, 4.0, 1.0);
    const Kinematics b = kin(4.5, 5.0, -3.0, 0.5);
    for (const BehaviorParams& q : {p, noAvoidance()}) {
      const Vec2 sa = separationTerm(3, a, {Neighbour{8, b.position, b.velocity}}, q);
      const Vec2 sb = separationTerm(8, b, {Neighbour{3, a.position, a.velocity}}, q);
      CHECK(sa.norm() > 15.0);
      CHECK(sa.x() == -sb.x());
      CHECK(sa.y() == -sb.y());
    }
    // Hand-computed, without the avoidance part: dist = hypot(3.5, 3) = 4.61; repulsion 4 (8 - dist) = 13.56; braking
    // a = c^2 / (2 (dist - 3)) = 9.9 > 5 -> 0.5 * 9.9 = 4.95; both along -unit(qb - qa).
    const double dist = std::hypot(3.5, 3.0);
    const double c = 26.0 / dist;
    const double accel = c * c / (2.0 * (dist - 3.0));
    REQUIRE(accel > p.separation_brake_accel);
    const Vec2 expect = -Vec2(3.5, 3.0) / dist * (4.0 * (8.0 - dist) + p.response_time * accel);
    const Vec2 sa = separationTerm(3, a, {Neighbour{8, b.position, b.velocity}}, noAvoidance());
    CHECK(sa.x() == Approx(expect.x()));
    CHECK(sa.y() == Approx(expect.y()));
  }

  SECTION("coincident neighbour: onTopDirection, gain * separation_radius, opposite for the pair") {
    const Vec2 a = separationTerm(3, self, {nb(8, 1.0, 2.0)}, p);
    const Vec2 b = separationTerm(8, self, {nb(3, 1.0, 2.0)}, p);
    REQUIRE(isFinite(a));
    const Vec2 expect = -onTopDirection(3, 8) * (4.0 * 8.0);
    CHECK(a.x() == Approx(expect.x()));
    CHECK(a.y() == Approx(expect.y()));
    CHECK(a.norm() == Approx(32.0));
    CHECK(a.x() == -b.x());
    CHECK(a.y() == -b.y());
  }

  SECTION("bit-identical whatever the order of the neighbours") {
    std::vector<Neighbour> o = {nb(5, 3.3, -1.7, 2.0, 0.0), nb(2, 6.1, 4.9),          nb(9, -4.2, 3.3, -1.0, 9.0),
                                nb(4, 1.0, 2.0),            nb(6, 0.123, 7.87, 0.0, -8.0), nb(3, -3.7, -1.1),
                                nb(4, 2.0, 2.5, -5.0, 1.0), nb(7, 30.0, 2.0)};
    const Kinematics me = kin(1.0, 2.0, 3.0, -2.0);
    const Vec2 ref = separationTerm(1, me, o, p);
    REQUIRE(ref.norm() > 1.0);
    std::mt19937 rng(11);
    for (int k = 0; k < 30; ++k) {
      std::shuffle(o.begin(), o.end(), rng);
      CHECK(bitEqual(separationTerm(1, me, o, p), ref));
    }
  }
}

TEST_CASE("separation term: braking on the closing speed", "[behaviors][separation]") {
  // brake 5 m/s^2, stop 3 m, response_time 0.5 s (the defaults). Avoidance off: its predicted
  // close approach would add to the braking of these head-on approaches.
  BehaviorParams p = noAvoidance();
  REQUIRE(p.separation_brake_accel == 5.0);
  REQUIRE(p.separation_stop == 3.0);
  REQUIRE(p.response_time == 0.5);
  p.separation_radius = 5.0; // repulsion off for the neighbours at >= 8 m: only the braking acts
  // Checked to fail: separation_brake_accel = 1e9 (no braking): the first two sections fail.

  SECTION("closing at 10 m/s at 8 m: a = 100 / (2 (8 - 3)) = 10 > 5 -> 0.5 * 10 = 5 m/s away") {
    const Vec2 t = separationTerm(1, kin(0.0, 0.0, 10.0, 0.0), {nb(2, 8.0, 0.0)}, p);
    CHECK(t.x() == Approx(-5.0));
    CHECK(t.y() == Approx(0.0).margin(1e-12));
    // The same closing speed shared between the two (6 and -4 m/s): the same braking, for both.
    const Vec2 a = separationTerm(1, kin(0.0, 0.0, 6.0, 0.0), {nb(2, 8.0, 0.0, -4.0, 0.0)}, p);
    const Vec2 b = separationTerm(2, kin(8.0, 0.0, -4.0, 0.0), {nb(1, 0.0, 0.0, 6.0, 0.0)}, p);
    CHECK(a.x() == Approx(-5.0));
    CHECK(b.x() == Approx(5.0));
    // Only the closing component counts: a sideways 7 m/s changes nothing.
    const Vec2 c = separationTerm(1, kin(0.0, 0.0, 10.0, 7.0), {nb(2, 8.0, 0.0)}, p);
    CHECK(c.x() == Approx(-5.0));
    CHECK(c.y() == Approx(0.0).margin(1e-12));
  }

  SECTION("inside the stop distance: the room floors at 1 mm, the push is large, finite, away") {
    const Vec2 t = separationTerm(1, kin(0.0, 0.0, 10.0, 0.0), {nb(2, 2.0, 0.0)}, p); // 2 m < stop
    REQUIRE(isFinite(t));
    // Repulsion 4 * (5 - 2) = 12 plus braking 0.5 * 100 / (2 * 1e-3) = 25000.
    CHECK(t.x() == Approx(-12.0 - p.response_time * 100.0 / (2.0 * 1e-3)));
    CHECK(t.y() == Approx(0.0).margin(1e-9));
  }

  SECTION("below the braking curve: c = 2 m/s at 10 m: a = 4 / 14 = 0.29 < 5 -> nothing") {
    CHECK(separationTerm(1, kin(0.0, 0.0, 2.0, 0.0), {nb(2, 10.0, 0.0)}, p).norm() == 0.0);
    // Just below the curve at 8 m: c = 7 m/s, a = 49 / 10 = 4.9.
    CHECK(separationTerm(1, kin(0.0, 0.0, 7.0, 0.0), {nb(2, 8.0, 0.0)}, p).norm() == 0.0);
  }

  SECTION("moving apart, or sideways: nothing") {
    CHECK(separationTerm(1, kin(0.0, 0.0, -10.0, 0.0), {nb(2, 8.0, 0.0)}, p).norm() == 0.0);
    CHECK(separationTerm(1, kin(0.0, 0.0, 0.0, 0.0), {nb(2, 8.0, 0.0, 10.0, 0.0)}, p).norm() == 0.0);
    CHECK(separationTerm(1, kin(0.0, 0.0, 0.0, 15.0), {nb(2, 8.0, 0.0)}, p).norm() == 0.0);
  }

  SECTION("separation_brake_accel = 0: never brakes") {
    BehaviorParams q = p;
    q.separation_brake_accel = 0.0;
    CHECK(separationTerm(1, kin(0.0, 0.0, 10.0, 0.0), {nb(2, 8.0, 0.0)}, q).norm() == 0.0);
  }
}

TEST_CASE("a single close neighbour among many is pushed away", "[behaviors][separation]") {
  // The paper's setting (defaults: d = 12, r = 15, w_neighbour = 4, v = 15). The UAV at the origin
  // has 12 neighbours on a ring at 14 m (inside r: each pulls with 14 - 12 = 2 m/s, the ring's pulls
  // cancel) and one at 2.5 m on +x; it migrates toward +x, i.e. toward the close neighbour.
  // Mean term: (2.5 - 12) / 13 = -0.731 m/s, x 4 = -2.92 m/s: outweighed by the 15 m/s migration.
  // Separation: 4 * (8 - 2.5) = 22 m/s along -x, takes the whole 20 m/s budget first.
  // Checked to fail: w_separation = 0 in `with` (desired x = +12.08, the first CHECK fails).
  const double pi = std::acos(-1.0);
  std::vector<Neighbour> others;
  for (int k = 0; k < 12; ++k) {
    const double a = (15.0 + 30.0 * k) * pi / 180.0;
    others.push_back(nb(static_cast<std::uint32_t>(k + 2), 14.0 * std::cos(a), 14.0 * std::sin(a)));
  }
  others.push_back(nb(20, 2.5, 0.0));

  auto desired = [&](double w_separation) {
    BehaviorParams p;
    p.w_separation = w_separation;
    SwarmBehavior b;
    b.setParams(p);
    b.setTarget(Vec2(200.0, 0.0));
    const BehaviorTerms t = b.update(1, kin(0.0, 0.0), others);
    CAPTURE(t.neighbour.x(), t.separation.x(), t.migration.x(), t.desired_velocity.x(), t.desired_velocity.y());
    REQUIRE(t.neighbour.x() == Approx(-9.5 / 13.0));
    REQUIRE(t.neighbour.y() == Approx(0.0).margin(1e-9));
    return t.desired_velocity;
  };
  const BehaviorParams defaults;
  const Vec2 with = desired(defaults.w_separation);
  CHECK(with.x() < -0.5 * defaults.max_speed); // away from the close neighbour, at least 10 m/s
  CHECK(with.x() == Approx(-defaults.max_speed));
  CHECK(with.y() == Approx(0.0).margin(1e-9));
  // Without separation the mean term alone is outweighed: toward the close neighbour.
  const Vec2 without = desired(0.0);
  CHECK(without.x() == Approx(15.0 - 4.0 * 9.5 / 13.0));
  CHECK(without.x() > 0.0);
}

TEST_CASE("combineTerms: separation is allocated first and survives in full", "[behaviors][separation]") {
  const BehaviorParams p; // max_speed 20, w_separation 1, w_migration 1, w_path 0.5
  // Checked to fail: combineTerms changed to the plain clamped weighted sum (behaviors.cpp, copy
  // built outside the tree): the first section gives (20, 0); w_separation = 0: (20, 0) too.
  SECTION("migration at max_speed toward the neighbour, path along: the push is not clamped away") {
    BehaviorTerms t;
    t.separation = Vec2(-6.0, 0.0); // away from a neighbour on +x
    t.migration = Vec2(20.0, 0.0);  // toward it, at max_speed
    t.path = Vec2(15.0, 0.0);       // x 0.5
    combineTerms(t, Vec2::Zero(), p);
    // first = (-6, 0); rest = 20 + 7.5 = 27.5 clamped to 20 - 6 = 14 -> (8, 0). A plain clamped sum
    // (21.5 -> 20) would be the same as without separation.
    const Vec2 away(-1.0, 0.0);
    const double first = 6.0;
    const double rest = p.max_speed - first;
    CHECK(t.desired_velocity.dot(away) >= first - rest - 1e-9);
    CHECK(t.desired_velocity.x() == Approx(8.0));
    CHECK(t.desired_velocity.y() == Approx(0.0).margin(1e-12));
    CHECK(t.acceleration.x() == Approx(std::min(8.0 / p.response_time, p.max_accel)));
  }

  SECTION("sideways push: kept in full, the others share the rest") {
    BehaviorTerms t;
    t.separation = Vec2(0.0, 6.0);
    t.migration = Vec2(20.0, 0.0);
    combineTerms(t, Vec2::Zero(), p);
    CHECK(t.desired_velocity.x() == Approx(14.0));
    CHECK(t.desired_velocity.y() == Approx(6.0)); // a plain clamped sum: 20 * 6 / |(20, 6)| = 5.75
  }

  SECTION("weighted push above max_speed: all of the budget, nothing left for the others") {
    BehaviorTerms t;
    t.separation = Vec2(-30.0, 0.0);
    t.migration = Vec2(20.0, 0.0);
    t.neighbour = Vec2(0.0, 5.0);
    combineTerms(t, Vec2::Zero(), p);
    CHECK(t.desired_velocity.x() == Approx(-p.max_speed));
    CHECK(t.desired_velocity.y() == Approx(0.0).margin(1e-12));
    // w_separation 2: (-6, 0) weighs (-12, 0); the rest 27.5 -> 8: (-4, 0).
    BehaviorParams q = p;
    q.w_separation = 2.0;
    BehaviorTerms u;
    u.separation = Vec2(-6.0, 0.0);
    u.migration = Vec2(20.0, 0.0);
    u.path = Vec2(15.0, 0.0);
    combineTerms(u, Vec2::Zero(), q);
    CHECK(u.desired_velocity.x() == Approx(-4.0));
  }

  SECTION("no separation: the old weighted sum, clamped to max_speed") {
    BehaviorTerms t;
    t.migration = Vec2(15.0, 0.0);
    t.neighbour = Vec2(0.0, 1.0);
    t.settle = Vec2(0.0, 2.0);
    combineTerms(t, Vec2::Zero(), p); // 15 + (0, 4) + (0, 2)
    CHECK(t.desired_velocity.x() == Approx(15.0));
    CHECK(t.desired_velocity.y() == Approx(6.0));
  }
}

// =============================================================================================
TEST_CASE("settle term: out of the inner disc, back into the outer one, zero between", "[behaviors][settle]") {
  BehaviorParams p = handParams();
  p.settle_gain = 2.0;
  const Vec2 target(10.0, -5.0);
  const double inner = 20.0;
  const double outer = 35.0;
  // Checked to fail: settle_gain = 0 (the first two sections fail).

  SECTION("inside inner: gain * (inner - dist) away from the target") {
    const Vec2 t = settleTerm(target + Vec2(3.0, 4.0), target, inner, outer, p); // dist 5: 2 * 15 = 30
    CHECK(t.x() == Approx(18.0));
    CHECK(t.y() == Approx(24.0));
    const Vec2 at = settleTerm(target, target, inner, outer, p); // on the target: +x, 2 * 20
    REQUIRE(isFinite(at));
    CHECK(at.x() == Approx(40.0));
    CHECK(at.y() == 0.0);
  }

  SECTION("beyond outer: gain * (dist - outer) toward the target") {
    const Vec2 t = settleTerm(target + Vec2(0.0, -50.0), target, inner, outer, p); // 2 * 15 = 30
    CHECK(t.x() == Approx(0.0).margin(1e-12));
    CHECK(t.y() == Approx(30.0));
  }

  SECTION("between (edges included): zero") {
    for (double dist : {20.0, 27.0, 35.0}) {
      CHECK(settleTerm(target + Vec2(0.0, dist), target, inner, outer, p).norm() == 0.0);
    }
  }
}

TEST_CASE("SwarmBehavior: arrival latches, then no migration or path, settling instead", "[behaviors][settle]") {
  const BehaviorParams p = handParams(); // d = 8, v = 15, path_radius 4, settle_margin 6, settle_gain 1
  const Vec2 target(200.0, 0.0);
  SwarmBehavior b = makeBehavior(p, {Vec2(0.0, 0.0), target});
  b.setArrival(15.0, 10);
  // Checked to fail: the latch removed in behaviors.cpp (arrived recomputed every update, copy
  // built outside the tree): the "back out" part fails; settle_gain = 0: the settle values fail.
  const double pi = std::acos(-1.0);
  CHECK(b.settleInner() == Approx(21.0));
  CHECK(b.settleOuter() == Approx(std::sqrt(21.0 * 21.0 + 10.0 * std::sqrt(3.0) * 64.0 / pi))); // 28.2 m

  const BehaviorTerms far = b.update(1, kin(100.0, 30.0), {});
  CHECK_FALSE(b.arrived());
  CHECK(far.migration.norm() == Approx(p.migration_speed));
  CHECK(far.path.norm() == Approx(p.migration_speed)); // 30 m off the route
  CHECK(far.settle.norm() == 0.0);

  const BehaviorTerms in = b.update(1, kin(190.0, 3.0), {}); // 10.44 m from the target
  CHECK(b.arrived());
  CHECK(in.migration.norm() == 0.0);
  CHECK(in.path.norm() == 0.0);
  const double dist = std::hypot(10.0, 3.0);
  const Vec2 expect = Vec2(-10.0, 3.0) / dist * (21.0 - dist); // out of the inner disc
  CHECK(in.settle.x() == Approx(expect.x()));
  CHECK(in.settle.y() == Approx(expect.y()));
  CHECK(b.migrationGoal() == target);

  // Back out (pushed away by the crowd): still arrived; pulled back into the ring.
  const BehaviorTerms out = b.update(1, kin(100.0, 30.0), {});
  CHECK(b.arrived());
  CHECK(out.migration.norm() == 0.0);
  CHECK(out.path.norm() == 0.0);
  const double d_out = std::hypot(100.0, 30.0);
  CHECK(out.settle.norm() == Approx(d_out - b.settleOuter()));
  CHECK(out.settle.normalized().dot(Vec2(100.0, -30.0).normalized()) == Approx(1.0));

  // Without setArrival: never arrives short of the target itself.
  SwarmBehavior never = makeBehavior(p, {Vec2(0.0, 0.0), target});
  never.update(1, kin(199.0, 0.0), {});
  CHECK_FALSE(never.arrived());
  CHECK(never.settleInner() == Approx(p.settle_margin));
}

// =============================================================================================
TEST_CASE("property: random and degenerate inputs always give finite, limited commands", "[behaviors]") {
  std::mt19937_64 rng(20120101);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const double specials[] = {0.0, -0.0, 1e-300, -1e-300, 1e-12, 1e300, -1e300, 1.7e308, -1.7e308, kNaN, kInf, -kInf};

  // A coordinate: usually moderate, sometimes huge, tiny, special, or on a shared grid point.
  auto coord = [&](double scale) {
    const int k = pick(rng);
    if (k < 70) return scale * uni(rng);
    if (k < 80) return std::round(uni(rng) * 2.0) * 5.0; // grid: frequent exact coincidences
    if (k < 90) return specials[static_cast<std::size_t>(pick(rng)) % 9]; // finite specials
    return specials[static_cast<std::size_t>(pick(rng)) % 12];
  };
  auto vec = [&](double scale) { return Vec2(coord(scale), coord(scale)); };
  // A parameter: usually in [0, scale], sometimes exactly 0, huge, or (outside the validated
  // range, which the core must survive too) NaN / inf / negative.
  const double huge[] = {1e6, 1e150, 1e300, 1.7e308};
  auto wild = [&](double scale) {
    const int k = pick(rng);
    if (k < 10) return 0.0;
    if (k < 20) return huge[static_cast<std::size_t>(pick(rng)) % 4];
    if (k < 23) return specials[9 + static_cast<std::size_t>(pick(rng)) % 3]; // NaN, +-inf
    if (k < 25) return -scale * std::abs(uni(rng));
    return scale * std::abs(uni(rng));
  };

  int checked = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    BehaviorParams p = handParams();
    if (iter % 3 == 1) { // random valid parameters
      p.desired_distance = 1.0 + 10.0 * std::abs(uni(rng));
      p.sense_radius = p.desired_distance + 20.0 * std::abs(uni(rng)) + 0.1;
      p.safety_margin = 20.0 * std::abs(uni(rng));
      p.migration_speed = 0.1 + 30.0 * std::abs(uni(rng));
      p.max_speed = 0.1 + 30.0 * std::abs(uni(rng));
      p.max_accel = 0.1 + 30.0 * std::abs(uni(rng));
      p.threat_push_max = 30.0 * std::abs(uni(rng));
      p.threat_gain = 10.0 * std::abs(uni(rng));
      p.path_radius = 10.0 * std::abs(uni(rng));
      p.path_predict_time = 2.0 * std::abs(uni(rng));
      p.path_lookahead = 30.0 * std::abs(uni(rng));
      p.migration_lookahead = 50.0 * std::abs(uni(rng));
      p.response_time = 0.01 + 2.0 * std::abs(uni(rng));
      p.w_neighbour = 3.0 * std::abs(uni(rng));
      p.w_threat = 3.0 * std::abs(uni(rng));
      p.w_migration = 3.0 * std::abs(uni(rng));
      p.w_path = 3.0 * std::abs(uni(rng));
      // The terms that are not in the paper: 0, huge and (rarely) non-finite values included.
      p.separation_radius = wild(20.0);
      p.separation_gain = wild(10.0);
      p.separation_brake_accel = wild(20.0);
      p.separation_stop = wild(10.0);
      p.settle_margin = wild(20.0);
      p.settle_gain = wild(5.0);
      p.w_separation = wild(3.0);
      p.w_settle = wild(3.0);
      p.avoid_horizon = wild(5.0);
      p.avoid_distance = wild(10.0);
    }
    SwarmBehavior b;
    b.setParams(p);
    // Arrival: often none (the default), else a radius from 0 to huge (the settle region then
    // sized for 0 .. SIZE_MAX UAVs); the UAV may be inside it, so the settle term is exercised.
    if (pick(rng) >= 30) {
      const std::size_t sizes[] = {0, 1, 10, 40, 100000, std::numeric_limits<std::size_t>::max()};
      b.setArrival(wild(100.0), sizes[static_cast<std::size_t>(pick(rng)) % 6]);
    }
    std::vector<Threat> threats;
    for (int k = pick(rng) % 5; k > 0; --k) {
      threats.push_back(Threat{vec(100.0), pick(rng) < 90 ? 20.0 * std::abs(uni(rng)) : coord(10.0)});
    }
    b.setThreats(threats);
    b.setTarget(vec(200.0));
    std::vector<Vec2> route;
    for (int k = pick(rng) % 6; k > 0; --k) { // 0..5 points: empty and one-point routes included
      route.push_back(pick(rng) < 20 && !route.empty() ? route.back() : vec(150.0));
    }
    b.setRoute(route);

    std::vector<Neighbour> others;
    const std::uint32_t self_id = static_cast<std::uint32_t>(pick(rng) % 8);
    for (int k = pick(rng) % 10; k > 0; --k) {
      Neighbour n;
      n.id = static_cast<std::uint32_t>(pick(rng) % 8);
      n.position = vec(30.0);
      n.velocity = vec(20.0);
      others.push_back(n);
    }
    // Several consecutive steps of the same UAV (progress state carried over).
    for (int step = 0; step < 4; ++step) {
      Kinematics self;
      self.position = pick(rng) < 15 && !others.empty() ? others[0].position : vec(100.0);
      if (pick(rng) < 15 && !threats.empty()) self.position = threats[0].center; // on a centre
      self.velocity = pick(rng) < 20 ? Vec2::Zero() : vec(20.0);
      const double before = b.progress();
      const BehaviorTerms t = b.update(self_id, self, others);
      INFO("iter " << iter << " step " << step);
      REQUIRE(finite(t));
      REQUIRE(t.acceleration.norm() <= p.max_accel + 1e-12);
      REQUIRE(t.desired_velocity.norm() <= p.max_speed + 1e-12);
      REQUIRE(std::isfinite(b.progress()));
      REQUIRE(b.progress() >= before);
      REQUIRE(isFinite(b.migrationGoal()));
      ++checked;
    }
    // The free functions on their own, with raw (unfiltered) data.
    const Vec2 q = vec(50.0);
    REQUIRE(isFinite(neighbourTerm(self_id, q, others, p)));
    REQUIRE(isFinite(threatTerm(q, vec(10.0), threats, p)));
    REQUIRE(isFinite(migrationTerm(q, vec(50.0), p)));
    REQUIRE(isFinite(pathFollowTerm(Kinematics{q, vec(10.0)}, Polyline(route), p)));
    REQUIRE(isFinite(separationTerm(self_id, Kinematics{q, vec(20.0)}, others, p)));
    REQUIRE(isFinite(settleTerm(q, vec(50.0), wild(50.0), wild(100.0), p)));
    BehaviorTerms raw; // combineTerms on its own, with arbitrary (finite or not) terms
    raw.separation = vec(1e3);
    raw.neighbour = vec(1e3);
    raw.threat = vec(1e3);
    raw.migration = vec(1e3);
    raw.path = vec(1e3);
    raw.settle = vec(1e3);
    combineTerms(raw, vec(50.0), p);
    REQUIRE(isFinite(raw.desired_velocity));
    REQUIRE(isFinite(raw.acceleration));
    REQUIRE(raw.desired_velocity.norm() <= p.max_speed + 1e-12);
    REQUIRE(raw.acceleration.norm() <= p.max_accel + 1e-12);
  }
  CHECK(checked == 12000);
}

// =============================================================================================
// Offline swarm check: 10 UAVs of the paper's section IV (scenarios/paper2012.yaml) along a
// hand-made route, flown with a plain integrator. No DDS, no world process. Each UAV's behaviour is
// set up as swarm-agent sets it up, arrival included (the world's target radius, the swarm size).
namespace {

struct SwarmRun {
  double all_arrived_time = -1.0;  ///< [s] when the last UAV first came within 15 m of the target
  int arrived = 0;
  int inside_at_end = 0;           ///< UAVs within 15 m of the target (the target disc) at the end
  int settled_at_end = 0;          ///< UAVs in the settling ring (+- d / 4) at the end
  double settle_inner = 0.0;       ///< [m] the ring, as SwarmBehavior sizes it
  double settle_outer = 0.0;       ///< [m]
  double min_separation = 1e9;     ///< [m] over all pairs and steps
  double min_clearance = 1e9;      ///< [m] min(dist - radius) over threats and steps, for each UAV once it has
                                   ///< been 5 m clear of every disc (UAV 1 starts on T1's centre; the others
                                   ///< start more than 5 m clear, so for them this covers the whole flight)
  double uav1_exit_time = -1.0;    ///< [s] UAV 1 (starts on T1's centre) out of every disc
  bool reentered = false;          ///< a UAV entered a disc after being outside every disc
};

const std::vector<Threat>& paperThreats() {
  static const std::vector<Threat> t = {
      {Vec2(-50, -80), 15}, {Vec2(-75, -10), 10}, {Vec2(-60, 50), 15}, {Vec2(-25, -40), 10}, {Vec2(-30, 20), 10},
      {Vec2(-5, 60), 15},   {Vec2(25, -70), 10},  {Vec2(25, 0), 10},   {Vec2(60, -40), 15},  {Vec2(50, 50), 15}};
  return t;
}

const std::vector<Vec2>& paperUavs() {
  static const std::vector<Vec2> u = {Vec2(-50, -80), Vec2(-93, -80), Vec2(-70, -75), Vec2(-95, -95),
                                      Vec2(-82, -90), Vec2(-84, -75), Vec2(-90, -65), Vec2(-78, -70),
                                      Vec2(-90, -90), Vec2(-77, -80)};
  return u;
}

const Vec2 kPaperTarget(90.0, 10.0);

/// Hand-made route from the start centroid (-80.9, -80) to the target, north of T1 and T4, then
/// east through the gap between T8 and T9. Checked below: >= 10 m from every threat disc.
const std::vector<Vec2>& handRoute() {
  static const std::vector<Vec2> r = {Vec2(-80.9, -80), Vec2(-62, -45), Vec2(-45, -15), Vec2(0, -25),
                                      Vec2(30, -25),    Vec2(41, -18),  Vec2(90, 10)};
  return r;
}

constexpr double kPaperTargetRadius = 15.0; ///< [m] world.target_radius of scenarios/paper2012.yaml

/// The parameters of scenarios/paper2012.yaml's `behavior:` block; the rest (separation and
/// settling, which the file does not set) are the defaults. (Before separation, the defaults had
/// d = 8, r = 20 and let the swarm contract to ~2 m spacing; this check then used these values as
/// "recommended" ones. They are the defaults now, set here explicitly so that a later tuning of
/// the defaults does not silently change what this check flies.)
BehaviorParams paperParams() {
  BehaviorParams p;
  p.desired_distance = 12.0; // [m] d
  p.sense_radius = 15.0;     // [m] r = 1.25 d: only the first ring of neighbours enters the mean
  p.safety_margin = 10.0;    // [m] l
  p.migration_speed = 15.0;  // [m/s] v
  p.max_speed = 20.0;        // [m/s]
  p.max_accel = 10.0;        // [m/s^2]
  p.path_radius = 12.0;      // [m] about the half-width of a 10-UAV swarm at d = 12
  p.w_neighbour = 4.0;       // [-]
  p.w_threat = 1.0;          // [-]
  p.w_migration = 1.0;       // [-]
  p.w_path = 0.5;            // [-]
  return p;
}

/// jitter_seed != 0: UAVs 2..10 start up to 1.5 m (per axis) off their paper positions.
SwarmRun flySwarm(const BehaviorParams& p, double duration, double dt = 0.05, unsigned jitter_seed = 0) {
  const auto& threats = paperThreats();
  std::vector<Vec2> starts = paperUavs();
  if (jitter_seed != 0) {
    std::mt19937 rng(jitter_seed);
    std::uniform_real_distribution<double> jitter(-1.5, 1.5);
    for (std::size_t i = 1; i < starts.size(); ++i) starts[i] += Vec2(jitter(rng), jitter(rng));
  }
  const std::size_t n = starts.size();

  std::vector<SwarmBehavior> core(n);
  std::vector<Kinematics> state(n);
  std::vector<bool> left(n, false);    // has been outside every disc
  std::vector<bool> clear5(n, false);  // has been 5 m clear of every disc
  std::vector<bool> arrived(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    core[i].setParams(p);
    core[i].setThreats(threats);
    core[i].setTarget(kPaperTarget);
    core[i].setRoute(handRoute());
    core[i].setArrival(kPaperTargetRadius, n); // as swarm-agent: the world's target radius
    state[i].position = starts[i];
  }

  SwarmRun run;
  auto observe = [&](double time) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        run.min_separation = std::min(run.min_separation, (state[i].position - state[j].position).norm());
      }
      double clearance = 1e9;
      for (const Threat& t : threats) {
        clearance = std::min(clearance, (state[i].position - t.center).norm() - t.radius);
      }
      const bool inside = clearance < 0.0;
      if (!inside && !left[i]) {
        left[i] = true;
        if (i == 0) run.uav1_exit_time = time;
      }
      if (left[i] && inside) run.reentered = true;
      if (clearance >= 5.0) clear5[i] = true;
      if (clear5[i]) run.min_clearance = std::min(run.min_clearance, clearance);
      if (!arrived[i] && (state[i].position - kPaperTarget).norm() <= kPaperTargetRadius) {
        arrived[i] = true;
        if (++run.arrived == static_cast<int>(n)) run.all_arrived_time = time;
      }
    }
  };

  observe(0.0);
  const int steps = static_cast<int>(std::lround(duration / dt));
  std::vector<Neighbour> all(n);
  std::vector<Vec2> accel(n);
  for (int k = 1; k <= steps; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      all[i] = Neighbour{static_cast<std::uint32_t>(i + 1), state[i].position, state[i].velocity};
    }
    for (std::size_t i = 0; i < n; ++i) { // synchronous: everyone sees the same snapshot
      accel[i] = core[i].update(static_cast<std::uint32_t>(i + 1), state[i], all).acceleration;
    }
    for (std::size_t i = 0; i < n; ++i) {
      state[i].velocity = clampNorm(state[i].velocity + accel[i] * dt, p.max_speed);
      state[i].position += state[i].velocity * dt;
    }
    observe(k * dt);
  }
  run.settle_inner = core[0].settleInner();
  run.settle_outer = core[0].settleOuter();
  for (std::size_t i = 0; i < n; ++i) {
    const double dist = (state[i].position - kPaperTarget).norm();
    if (dist <= kPaperTargetRadius) ++run.inside_at_end;
    const double slack = 0.25 * p.desired_distance; // [m] some are still moving at 60 s
    if (dist >= run.settle_inner - slack && dist <= run.settle_outer + slack) ++run.settled_at_end;
  }
  return run;
}

} // namespace

TEST_CASE("offline swarm check: paper section IV along a hand-made route", "[behaviors][swarm]") {
  // The route is clear of every threat disc by at least 5 m (in fact 10 m).
  const auto& route = handRoute();
  REQUIRE(route.front().isApprox(Vec2(-80.9, -80.0)));
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& u : paperUavs()) centroid += u;
  centroid /= static_cast<double>(paperUavs().size());
  CHECK(centroid.x() == Approx(-80.9));
  CHECK(centroid.y() == Approx(-80.0));
  REQUIRE(route.back() == kPaperTarget);
  double route_clearance = 1e9;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    for (const Threat& t : paperThreats()) {
      route_clearance = std::min(route_clearance, pointSegmentDistance(t.center, route[i], route[i + 1]) - t.radius);
    }
  }
  CHECK(route_clearance >= 5.0);

  auto report = [&](const char* label, const SwarmRun& run) {
    std::printf("[swarm] %s: arrived %d/10, all by %.2f s; at 60 s: %d/10 in the settling ring [%.1f, %.1f] m, "
                "%d/10 within 15 m; min separation %.3f m; UAV1 out of T1 at %.2f s; re-entry %s; "
                "min threat clearance (once 5 m clear) %.3f m\n",
                label, run.arrived, run.all_arrived_time, run.settled_at_end, run.settle_inner, run.settle_outer,
                run.inside_at_end, run.min_separation, run.uav1_exit_time, run.reentered ? "YES" : "no",
                run.min_clearance);
  };
  std::printf("[swarm] route %.1f m, clearance to every threat disc >= %.2f m\n", Polyline(route).length(),
              route_clearance);

  const BehaviorParams p = paperParams();
  const SwarmRun run = flySwarm(p, 60.0);
  report("paper2012", run);
  CHECK(run.arrived == 10);
  CHECK(run.all_arrived_time >= 0.0);
  CHECK(run.all_arrived_time <= 60.0);
  // Arrived UAVs settle in the ring around the target (sized for 10 at d = 12) and leave the
  // target disc free.
  CHECK(run.settled_at_end == 10);
  CHECK(run.inside_at_end == 0);
  CHECK(run.min_separation >= 1.0); // the scenario's collision radius: the world's collision
  CHECK(run.uav1_exit_time >= 0.0);
  CHECK_FALSE(run.reentered);
  CHECK(run.min_clearance >= 0.0);

  // Not tuned to one trajectory: jittered starts and other time steps.
  for (unsigned seed = 1; seed <= 4; ++seed) {
    for (double dt : {0.02, 0.1}) {
      const SwarmRun r = flySwarm(p, 60.0, dt, seed);
      INFO("seed " << seed << " dt " << dt);
      CHECK(r.arrived == 10);
      CHECK(r.settled_at_end == 10);
      CHECK(r.inside_at_end == 0);
      CHECK(r.min_separation >= 1.0);
      CHECK_FALSE(r.reentered);
    }
  }
}

// =============================================================================================
// The arrival does not compress: 40 UAVs reach a target of radius 15 m one after another. Without
// settling, the arrived UAVs stop at the disc's edge or drift into it while the others push in;
// without separation, pairs come within centimetres while the block funnels toward the target.
namespace {

struct BlockRun {
  bool all_arrived = false;
  double all_arrived_time = -1.0; ///< [s] every SwarmBehavior latched arrived()
  double min_pair = 1e9;          ///< [m] over all pairs and ticks
  double mean_nearest = 0.0;      ///< [m] end state: mean over UAVs of the nearest neighbour's distance
  int in_disc = 0;                ///< end state: UAVs within the target radius
  double farthest = 0.0;          ///< [m] end state: largest distance from the target
  double settle_outer = 0.0;      ///< [m]
};

/// A cols x rows block at spacing d, centred 150 m before the target (rows along the route), no
/// threats, straight route from the block's centre to the target; semi-implicit Euler point masses.
BlockRun flyBlock(const BehaviorParams& p, int cols, int rows, double d, double target_radius, double dt) {
  const Vec2 centre(0.0, 0.0);
  const Vec2 target(150.0, 0.0);
  std::vector<Kinematics> state;
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) {
      state.push_back(kin((r - 0.5 * (rows - 1)) * d, (c - 0.5 * (cols - 1)) * d));
    }
  }
  const std::size_t n = state.size();
  std::vector<SwarmBehavior> core(n);
  for (SwarmBehavior& b : core) {
    b.setParams(p);
    b.setTarget(target);
    b.setRoute({centre, target});
    b.setArrival(target_radius, n);
  }
  BlockRun run;
  run.settle_outer = core[0].settleOuter();
  std::vector<Neighbour> all(n);
  std::vector<Vec2> accel(n);
  const double time_limit = 200.0; // [s] ample: 150 m at 15 m/s is 10 s
  for (int k = 0;; ++k) {
    const double t = k * dt;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        run.min_pair = std::min(run.min_pair, (state[i].position - state[j].position).norm());
      }
    }
    if (!run.all_arrived &&
        std::all_of(core.begin(), core.end(), [](const SwarmBehavior& b) { return b.arrived(); })) {
      run.all_arrived = true;
      run.all_arrived_time = t;
    }
    if ((run.all_arrived && t >= run.all_arrived_time + 20.0) || t >= time_limit) {
      break;
    }
    for (std::size_t i = 0; i < n; ++i) {
      all[i] = Neighbour{static_cast<std::uint32_t>(i + 1), state[i].position, state[i].velocity};
    }
    for (std::size_t i = 0; i < n; ++i) {
      accel[i] = core[i].update(static_cast<std::uint32_t>(i + 1), state[i], all).acceleration;
    }
    for (std::size_t i = 0; i < n; ++i) {
      state[i].velocity = clampNorm(state[i].velocity + clampNorm(accel[i], p.max_accel) * dt, p.max_speed);
      state[i].position += state[i].velocity * dt;
    }
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double nearest = 1e9;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) nearest = std::min(nearest, (state[i].position - state[j].position).norm());
    }
    sum += nearest;
    const double dist = (state[i].position - target).norm();
    if (dist <= target_radius) ++run.in_disc;
    run.farthest = std::max(run.farthest, dist);
  }
  run.mean_nearest = sum / static_cast<double>(n);
  return run;
}

} // namespace

TEST_CASE("the arrival does not compress: 40 UAVs settle around the target", "[behaviors][settle][swarm]") {
  // Defaults (d = 12, r = 15, separation and settling on); collision radius 1 m, target radius 15 m.
  // With the behaviour: min pair 3.1 m, mean nearest 9.8 m, 0 in the disc, farthest 48 m (ring
  // [21, 60.1] m). Checked to fail (each run once by hand, then restored): w_settle = 0 and
  // w_separation = 0: min pair 0.34 m, mean nearest 7.3 m, 8 UAVs in the disc (three CHECKs fail;
  // 0.6 d = 7.2 m would not catch the spread, hence 0.7 d); w_settle = 0 alone: 10 in the disc;
  // w_separation = 0 alone: min pair 0.14 m, mean nearest 8.3 m.
  const BehaviorParams p;
  const double d = 12.0;
  REQUIRE(p.desired_distance == d);
  const double collision_radius = 1.0;
  const BlockRun run = flyBlock(p, 8, 5, d, 15.0, 0.05);
  CAPTURE(run.all_arrived_time, run.min_pair, run.mean_nearest, run.in_disc, run.farthest, run.settle_outer);
  REQUIRE(run.all_arrived);
  CHECK(run.min_pair > 2.0 * collision_radius);
  CHECK(run.mean_nearest >= 0.7 * d); // spread out, not compressed
  CHECK(run.in_disc == 0);            // the target disc is left free
  CHECK(run.farthest <= run.settle_outer + 0.5 * d); // and the swarm stays together around it
}

// =============================================================================================
TEST_CASE("separation's avoidance: a predicted close pass is widened, reciprocally", "[behaviors][separation]") {
  BehaviorParams p; // r = 15, separation_radius 8 (no repulsion at 12 m), avoid_horizon 2 s, avoid_distance 3 m
  p.separation_brake_accel = 0.0; // braking off: the avoidance alone
  SECTION("offset head-on pass, hand-computed") {
    // i at the origin at (10, 0) m/s, j at (12, 1) at (-10, 0): w = (-20, 0), t* = 240 / 400 = 0.6 s,
    // miss = (12, 1) + 0.6 (-20, 0) = (0, 1), 1 m < 3 m: i moves by -(0, 1) * 0.5 (3 - 1) / 0.6.
    const Vec2 si = separationTerm(1, kin(0, 0, 10, 0), {nb(2, 12, 1, -10, 0)}, p);
    CHECK(si.x() == Approx(0.0).margin(1e-12));
    CHECK(si.y() == Approx(-5.0 / 3.0).epsilon(1e-12));
    const Vec2 sj = separationTerm(2, kin(12, 1, -10, 0), {nb(1, 0, 0, 10, 0)}, p);
    CHECK(sj.x() == Approx(0.0).margin(1e-12));
    CHECK(sj.y() == Approx(5.0 / 3.0).epsilon(1e-12)); // j moves the other way
  }
  SECTION("exactly head-on: each steps to its right") {
    const Vec2 si = separationTerm(1, kin(0, 0, 10, 0), {nb(2, 12, 0, -10, 0)}, p);
    const Vec2 sj = separationTerm(2, kin(12, 0, -10, 0), {nb(1, 0, 0, 10, 0)}, p);
    CHECK(si.y() == Approx(-2.5).epsilon(1e-12)); // heading +x, its right is -y: 0.5 * 3 / 0.6
    CHECK(sj.y() == Approx(2.5).epsilon(1e-12));  // heading -x, its right is +y
  }
  SECTION("a pass that misses by more than avoid_distance, one beyond the horizon, or moving apart: nothing") {
    CHECK(separationTerm(1, kin(0, 0, 10, 0), {nb(2, 12, 4, -10, 0)}, p).norm() == 0.0);  // misses by 4 m
    CHECK(separationTerm(1, kin(0, 0, 1, 0), {nb(2, 14, 1, -1, 0)}, p).norm() == 0.0);    // t* = 7 s > 2 s
    CHECK(separationTerm(1, kin(0, 0, -10, 0), {nb(2, 12, 1, 10, 0)}, p).norm() == 0.0);  // apart
  }
  SECTION("avoid_horizon 0 switches it off") {
    p.avoid_horizon = 0.0;
    CHECK(separationTerm(1, kin(0, 0, 10, 0), {nb(2, 12, 1, -10, 0)}, p).norm() == 0.0);
  }
}

TEST_CASE("separation yields to threats: no push toward a threat whose margin holds the UAV", "[behaviors][separation]") {
  BehaviorParams p; // l = 10
  const std::vector<Threat> threats{{Vec2(10, 0), 5.0}}; // the UAV at the origin is 10 m from it, inside 5 + 10
  // (3, 4): 3 m/s toward the threat is dropped, the sideways 4 m/s stays.
  const Vec2 y = yieldToThreats(Vec2(3, 4), Vec2(0, 0), threats, p);
  CHECK(y.x() == Approx(0.0).margin(1e-12));
  CHECK(y.y() == Approx(4.0).epsilon(1e-12));
  // Away from the threat: unchanged.
  CHECK(yieldToThreats(Vec2(-3, 4), Vec2(0, 0), threats, p) == Vec2(-3, 4));
  // Outside the margin: unchanged.
  CHECK(yieldToThreats(Vec2(3, 4), Vec2(0, 0), {{Vec2(30, 0), 5.0}}, p) == Vec2(3, 4));
  // With l = 0 the UAV at 10 m is outside the 5 m disc's margin too.
  p.safety_margin = 0.0;
  CHECK(yieldToThreats(Vec2(3, 4), Vec2(0, 0), threats, p) == Vec2(3, 4));
}

TEST_CASE("setPicture: the picture's threats where they are at t, again each call only while one moves",
          "[behaviors][picture]") {
  swarmnet::SwarmPicture p;
  p.run_id = 7;
  p.version = 2;
  p.threats = {{1, Vec2(10, 0), 0.0, 3.0, Vec2::Zero()}, {4, Vec2(0, 0), 1.0, 2.0, Vec2(2, 0)}};
  SwarmBehavior b;
  CHECK(b.pictureVersion() == 0);
  CHECK(b.setPicture(p, 3.0)); // new
  CHECK(b.pictureVersion() == 2);
  REQUIRE(b.threats().size() == 2);
  CHECK(b.threats()[1].center == Vec2(4, 0)); // (0, 0) + (2, 0) (3 - 1)
  CHECK_FALSE(b.setPicture(p, 4.0));           // the same picture: not new, but T4 moves
  CHECK(b.threats()[1].center == Vec2(6, 0));
  // Without a moving threat the same picture changes nothing.
  p.version = 3;
  p.threats.pop_back();
  CHECK(b.setPicture(p, 5.0));
  b.setThreats({}); // as if set otherwise: the picture of version 3 is not applied again
  CHECK_FALSE(b.setPicture(p, 6.0));
  CHECK(b.threats().empty());
  // Another run with the same version number is new.
  p.run_id = 8;
  CHECK(b.setPicture(p, 6.0));
  CHECK(b.threats().size() == 1);
}

TEST_CASE("switchRoute: a replanned route, progress from the UAV's nearest point on it", "[behaviors][picture]") {
  SwarmBehavior b;
  b.setRoute({Vec2(0, 0), Vec2(100, 0)});
  b.setProgress(50.0);
  b.switchRoute({Vec2(0, 10), Vec2(0, 30), Vec2(40, 30)}, Vec2(12, 33));
  CHECK(b.route().points().size() == 3);
  CHECK(b.progress() == Approx(20.0 + 12.0)); // nearest point (12, 30): 20 m up, then 12 m along
  b.setRoute({Vec2(0, 10), Vec2(0, 30), Vec2(40, 30)}); // the same again: progress kept
  CHECK(b.progress() == Approx(32.0));
}

TEST_CASE("neighbour term leaves a silent airframe out, separation keeps clear of it", "[behaviors][radio]") {
  swarmnet::BehaviorParams p;
  const swarmnet::Vec2 self(0.0, 0.0);
  // A flock mate 20 m east would pull; an obstacle 5 m north must not enter the mean.
  const std::vector<swarmnet::agent::Neighbour> mates = {{2, {14.0, 0.0}, {0.0, 0.0}, false}};
  std::vector<swarmnet::agent::Neighbour> with_obstacle = mates;
  with_obstacle.push_back({3, {0.0, 5.0}, {0.0, 0.0}, true});
  const swarmnet::Vec2 n0 = swarmnet::agent::neighbourTerm(1, self, mates, p);
  const swarmnet::Vec2 n1 = swarmnet::agent::neighbourTerm(1, self, with_obstacle, p);
  CHECK(n0.x() == n1.x());
  CHECK(n0.y() == n1.y());
  CHECK(n0.x() == Approx(14.0 - p.desired_distance)); // one mate: unit(east) * (14 - d)
  // Separation: the obstacle at 5 m (inside separation_radius 8) pushes south by gain * (8 - 5).
  const swarmnet::agent::Kinematics k{self, swarmnet::Vec2::Zero()};
  const swarmnet::Vec2 s = swarmnet::agent::separationTerm(1, k, {with_obstacle.back()}, p);
  CHECK(s.x() == Approx(0.0).margin(1e-12));
  CHECK(s.y() == Approx(-p.separation_gain * (p.separation_radius - 5.0)));
}
