#pragma once
// SafetyFilter (issue 24): the closest acceleration to the behaviours' one that keeps every
// threat disc and every neighbour out of reach, on the world's own integrator. No DDS.
// docs/method.md ("The safety filter") has the equations and the references.
//
// The world holds a command u for one tick of dt: v' = clamp(v + clamp(u, a_max) dt, v_max),
// p' = p + v' dt. For one obstacle at distance d (slack s = d - D, D the disc's radius or the
// collision radius, each grown by its margin) and range rate w (> 0: opening), the barrier is
//   B = s - (w-)^2 / (2 a)         (w- = max(0, -w); a: the braking the pair can do along the line)
// the discrete form of Wang, Ames and Egerstedt's h = sqrt(2 a s) + w >= 0 (IEEE T-RO 2017).
// With n the line of sight now and y = n.(v + u dt) the range rate the step gives along it:
//   - the distance along the step is convex in time (the relative motion is a straight segment),
//     so the next distance is at least s + y dt and the next range rate at least y; every point of
//     the swept step is at least min(s, s + y dt) from D: the hazard check's continuous test;
//   - so B' >= s + y dt - (y-)^2 / (2 a), which is increasing in y: B' >= target, with
//     target = min(B, (1 - gamma) B) (inside the safe set: decay at most by gamma; outside it, B < 0,
//     no worse), holds when y >= y* = a dt - sqrt(a^2 dt^2 + 2 a (s - target)) (<= 0, as
//     s >= B >= target), one half-plane in u: n.u >= (y* - n.v) / dt;
//   - braking (u = a n) always meets it (B' >= B); the world's speed clamp only scales v' down,
//     which never lowers y below min(y, 0), and y* <= 0. So B >= 0 is invariant, and a UAV that
//     is inside a grown disc (it started there, or the disc appeared on it) never goes deeper.
// A pair of flying UAVs brakes together (a_rel = 2 a) and shares the half-plane, half each;
// a threat or a silent airframe (an obstacle) is all the UAV's (a_rel = a). The airframe's limit
// |u| <= a_max is an inscribed polygon, whose inradius is the braking a, so the world's
// acceleration clamp never acts on a filtered command. A half-plane that every |u| <= a_max meets
// is left out (far obstacles cost one distance each).
//
// The QP (2 variables): minimise |u - u_desired|^2 subject to the half-planes. Solved exactly: the
// optimum is u_desired, or the projection on one constraint's line, or the vertex of two; every
// candidate is tried and the closest feasible one kept. When none is feasible (boxed in), the
// constraints are relaxed by the smallest slack, in order: the airframe's polygon is never relaxed
// (the world clamps to it anyway); the threats' half-planes are kept first, so the neighbours'
// are relaxed first, all by one common slack sigma >= 0 (n.u >= c - sigma), the least that makes
// the set non-empty; only when the threats alone do not fit in the polygon are they relaxed too
// (their least common slack, then the neighbours' least given that). The speed limit is not a
// constraint: the world's speed clamp can only help (above), so there is nothing to relax there.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace swarmnet::agent {

struct SafetyParams {
  double threat_margin = 1.0; ///< [m] added to each threat's radius (behavior.safety_threat_margin)
  double uav_margin = 0.5;    ///< [m] added to the collision radius between two UAVs (behavior.safety_uav_margin)
  double gain = 1.0;          ///< gamma in (0, 1]: B' >= (1 - gamma) B (1: only B' >= 0) (behavior.safety_gain)
  int polygon_sides = 16;     ///< the acceleration limit's inscribed polygon
};

/// A half-plane g.u >= c on the acceleration u.
struct HalfPlane {
  Vec2 g = Vec2::Zero();
  double c = 0.0;
};

/// The exact 2-variable QP: the closest point to `desired` in the intersection of the half-planes
/// (within `tol`), or nothing when they do not meet.
std::optional<Vec2> closestFeasible(const Vec2& desired, const std::vector<HalfPlane>& planes, double tol = 1e-9);

class SafetyFilter {
 public:
  SafetyFilter() { updateBraking(); }
  struct Obstacle {
    Vec2 position = Vec2::Zero(); ///< [m] (a threat's centre, a neighbour's fix)
    Vec2 velocity = Vec2::Zero(); ///< [m/s]
    double radius = 0.0;          ///< [m] D before the margin: the threat's radius, or the collision radius
    bool shared = false;          ///< a flying UAV that filters its own command too (half each)
    bool threat = false;          ///< a threat disc (kept first when the constraints conflict)
  };
  struct Answer {
    Vec2 acceleration = Vec2::Zero();
    bool changed = false;            ///< differs from the desired command
    bool relaxed_neighbours = false; ///< boxed in: the neighbours' constraints were relaxed
    bool relaxed_threats = false;    ///< not even the threats' fitted in the polygon: relaxed too
    double slack = 0.0;              ///< [m/s^2] the largest common slack used (0: none)
  };

  void setParams(const SafetyParams& p);
  const SafetyParams& params() const { return params_; }
  /// The world's limits and tick.
  void setLimits(double max_accel, double max_speed, double dt);
  /// As a mission sets it: behavior.safety_threat_margin, safety_uav_margin, safety_gain; the
  /// airframe's behavior.max_accel and max_speed; the world's tick world.dt.
  void configure(const BehaviorParams& b, const WorldParams& w);

  /// The braking the filter counts on: the polygon's inradius.
  double braking() const { return braking_; }
  /// The barrier B of the UAV at (p, v) against `o` (>= 0: it can still brake clear).
  double barrier(const Vec2& p, const Vec2& v, const Obstacle& o) const;
  /// The half-plane that keeps B' >= (1 - gain) B for this obstacle.
  HalfPlane constraint(const Vec2& p, const Vec2& v, const Obstacle& o) const;

  /// Whether half-plane `h` can exclude any |u| <= a_max (filter() leaves out one that cannot, so
  /// an obstacle whose constraint does not bind changes nothing: the perfect radio leaves it out too).
  bool binds(const HalfPlane& h) const { return h.c > -h.g.norm() * max_accel_; }

  Answer filter(const Vec2& desired, const Vec2& p, const Vec2& v, const std::vector<Obstacle>& near) const;

 private:
  double relBraking(const Obstacle& o) const { return o.shared ? 2.0 * braking() : braking(); }
  double margin(const Obstacle& o) const { return o.threat ? params_.threat_margin : params_.uav_margin; }
  std::vector<HalfPlane> limitPolygon() const;
  /// The least sigma >= 0 with `hard` and `soft` shifted by sigma (c - sigma) meeting (hard must).
  double leastSlack(const Vec2& desired, const std::vector<HalfPlane>& hard, const std::vector<HalfPlane>& soft) const;

  SafetyParams params_;
  double max_accel_ = 1.0;
  double max_speed_ = 1.0;
  double dt_ = 0.05;
  double braking_ = 1.0; ///< braking(), kept: a cosine per constraint was 13 % of a 1000-UAV flight
  void updateBraking();
};

} // namespace swarmnet::agent
