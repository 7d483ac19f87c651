// SafetyFilter (agent/include/swarmnet/agent/safety_filter.hpp), work in progress of issue 24: the
// QP against an independent solver, hand-computed barriers, and the invariance law on the world's
// own integrator (world::step) and its swept hazard check (world::closestApproach).
#include "swarmnet/agent/safety_filter.hpp"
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
