#include "swarmnet/agent/behaviors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace swarmnet::agent {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586476925286766559; // [rad]

/// A parameter that must be a finite value >= 0; anything else reads as 0.
double nonNeg(double x) { return std::isfinite(x) && x > 0.0 ? x : 0.0; }

/// `v` when finite, else zero: the last line of defence of every term.
Vec2 finiteOr0(const Vec2& v) { return isFinite(v) ? v : Vec2::Zero(); }

/// |v| without intermediate overflow (finite v gives a finite result unless |v| > DBL_MAX).
double safeNorm(const Vec2& v) { return std::hypot(v.x(), v.y()); }

/// Unit vector of v, or `fallback` when v is shorter than eps or not finite. Scales by the
/// largest component first, so huge finite vectors still normalise.
Vec2 unitOr(const Vec2& v, const Vec2& fallback, double eps = kCoincidentEps) {
  if (!isFinite(v)) {
    return fallback;
  }
  const double m = std::max(std::abs(v.x()), std::abs(v.y()));
  if (!(m > 0.0)) {
    return fallback;
  }
  const Vec2 w = v / m;        // largest component is +-1
  const double n = w.norm();   // in [1, sqrt 2]
  if (!(m * n > eps)) {        // true norm, may be +inf for huge v: still > eps
    return fallback;
  }
  return w / n;
}

/// v shortened to at most max_norm (>= 0); non-finite v gives zero. Overflow-safe.
Vec2 clampNormSafe(const Vec2& v, double max_norm) {
  if (!isFinite(v)) {
    return Vec2::Zero();
  }
  const double n = safeNorm(v);
  if (n <= max_norm) {
    return v;
  }
  return unitOr(v, Vec2::Zero(), 0.0) * max_norm;
}

/// splitmix64 finaliser: a well-mixed 64-bit hash of x.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// A route the geometry code can handle: non-empty, every point finite, finite length.
/// (Polyline::pointAt reads out of bounds for a NaN arc length, which non-finite points produce.)
bool usableRoute(const Polyline& route) {
  if (route.empty() || !std::isfinite(route.length())) {
    return false;
  }
  return std::all_of(route.points().begin(), route.points().end(), [](const Vec2& w) { return isFinite(w); });
}

/// route.pointAt(s) for a usable route, with s forced finite (NaN reads as 0, +-inf clamps).
Vec2 pointAtSafe(const Polyline& route, double s) {
  if (std::isnan(s)) {
    s = 0.0;
  }
  return route.pointAt(std::clamp(s, 0.0, route.length()));
}

/// unitOr(diff, onTopDirection(self_id, other_id)), the fallback (a sincos) computed only for a
/// coincident pair: unitOr gives a unit vector, never zero, unless it gives its fallback.
Vec2 unitOrOnTop(const Vec2& diff, std::uint32_t self_id, std::uint32_t other_id) {
  const Vec2 u = unitOr(diff, Vec2::Zero());
  return u.x() == 0.0 && u.y() == 0.0 ? onTopDirection(self_id, other_id) : u;
}

bool neighbourLess(const Neighbour& a, const Neighbour& b) {
  if (a.id != b.id) {
    return a.id < b.id;
  }
  if (a.position.x() != b.position.x()) {
    return a.position.x() < b.position.x();
  }
  return a.position.y() < b.position.y();
}

/// The neighbours UAV self_id senses: id != self_id, finite position, closer than r (which also
/// rejects an overflowed +inf distance); sorted by (id, x, y), so every sum over them is
/// independent of the order of `others`.
std::vector<const Neighbour*> sensed(std::uint32_t self_id, const Vec2& self, const std::vector<Neighbour>& others,
                                     double r) {
  std::vector<const Neighbour*> nb;
  nb.reserve(others.size());
  for (const Neighbour& o : others) {
    if (o.id == self_id || !isFinite(o.position)) {
      continue;
    }
    if (safeNorm(o.position - self) < r) {
      nb.push_back(&o);
    }
  }
  std::sort(nb.begin(), nb.end(), [](const Neighbour* a, const Neighbour* b) { return neighbourLess(*a, *b); });
  return nb;
}

} // namespace

// ---------------------------------------------------------------------------------------------
Vec2 onTopDirection(std::uint32_t self_id, std::uint32_t other_id) {
  const std::uint32_t lo = std::min(self_id, other_id);
  const std::uint32_t hi = std::max(self_id, other_id);
  const std::uint64_t h = mix64((static_cast<std::uint64_t>(lo) << 32) | hi);
  // Top 53 bits -> [0, 1) -> angle [rad]. Sign from the ordering, so the pair gets u and -u.
  const double angle = static_cast<double>(h >> 11) * 0x1.0p-53 * kTwoPi;
  const Vec2 u(std::cos(angle), std::sin(angle));
  return self_id <= other_id ? u : Vec2(-u);
}

Vec2 neighbourTerm(std::uint32_t self_id, const Vec2& self, const std::vector<Neighbour>& others,
                   const BehaviorParams& p) {
  if (!isFinite(self)) {
    return Vec2::Zero();
  }
  const double r = nonNeg(p.sense_radius);
  const double d = nonNeg(p.desired_distance);

  std::vector<const Neighbour*> nb = sensed(self_id, self, others, r);
  // A silent airframe is no flock mate: separation keeps clear of it, the mean leaves it out.
  nb.erase(std::remove_if(nb.begin(), nb.end(), [](const Neighbour* o) { return o->obstacle; }), nb.end());
  if (nb.empty()) {
    return Vec2::Zero();
  }

  Vec2 sum = Vec2::Zero();
  for (const Neighbour* o : nb) {
    const Vec2 diff = o->position - self;
    const double dist = safeNorm(diff);
    const Vec2 dir = unitOrOnTop(diff, self_id, o->id);
    sum += dir * (dist - d); // [m/s]: farther than d -> toward, nearer -> away
  }
  return finiteOr0(sum / static_cast<double>(nb.size()));
}

// ---------------------------------------------------------------------------------------------
Vec2 separationTerm(std::uint32_t self_id, const Kinematics& self, const std::vector<Neighbour>& others,
                    const BehaviorParams& p) {
  if (!isFinite(self.position)) {
    return Vec2::Zero();
  }
  const Vec2 vi = isFinite(self.velocity) ? self.velocity : Vec2(Vec2::Zero());
  const double r = nonNeg(p.sense_radius);
  const double rs = std::min(nonNeg(p.separation_radius), r);
  const double gain = nonNeg(p.separation_gain);
  const double brake = nonNeg(p.separation_brake_accel);
  const double stop = nonNeg(p.separation_stop);
  const double tau = std::max(nonNeg(p.response_time), 1e-3); // [s]
  const double horizon = nonNeg(p.avoid_horizon);
  const double avoid = nonNeg(p.avoid_distance);

  Vec2 sum = Vec2::Zero();
  for (const Neighbour* o : sensed(self_id, self.position, others, r)) {
    const Vec2 vj = isFinite(o->velocity) ? o->velocity : Vec2(Vec2::Zero());
    const Vec2 diff = o->position - self.position;
    const double dist = safeNorm(diff);
    const Vec2 toward = unitOrOnTop(diff, self_id, o->id); // unit(qj - qi)
    if (dist < rs) {
      sum -= toward * (gain * (rs - dist)); // repulsion, in full for each neighbour
    }
    if (brake > 0.0) {
      const double closing = (vi - vj).dot(toward); // [m/s] > 0: coming closer
      if (closing > 0.0) {
        const double room = std::max(dist - stop, 1e-3); // [m]
        const double needed = closing * closing / (2.0 * room); // [m/s^2]
        if (needed > brake) {
          sum -= toward * (tau * needed);
        }
      }
    }
    if (horizon > 0.0 && avoid > 0.0) {
      // Avoidance of a predicted close approach (Reynolds 1999's unaligned collision avoidance,
      // reciprocal as in van den Berg et al.'s ORCA): j's position relative to i, diff + w t,
      // with w = vj - vi; closest approach at t* within the horizon.
      const Vec2 w = vj - vi;
      const double w2 = w.squaredNorm();
      if (w2 > kCoincidentEps) {
        const double t_star = std::clamp(-diff.dot(w) / w2, 0.0, horizon);
        if (t_star > 0.0) {
          const Vec2 miss = diff + w * t_star; // [m] j relative to i at the closest approach
          const double m = safeNorm(miss);
          if (m < avoid) {
            // Head-on (no miss direction): take j as passing on i's left, so i steps to its
            // right, as ships do; j, seeing -w, does the same. (w.y, -w.x) is the left of i's
            // motion relative to j, -w.
            const Vec2 left(w.y(), -w.x());
            const Vec2 dir = unitOr(miss, unitOr(left, Vec2::UnitX()));
            // Half the change of relative velocity that makes the miss `avoid` at t*.
            sum -= dir * (0.5 * (avoid - m) / t_star);
          }
        }
      }
    }
  }
  return finiteOr0(sum);
}

Vec2 yieldToThreats(const Vec2& separation, const Vec2& self, const std::vector<Threat>& threats,
                    const BehaviorParams& p) {
  if (!isFinite(self) || !isFinite(separation)) {
    return Vec2::Zero();
  }
  const double l = nonNeg(p.safety_margin);
  Vec2 out = separation;
  for (const Threat& t : threats) {
    if (!isFinite(t.center) || !std::isfinite(t.radius) || t.radius < 0.0) {
      continue;
    }
    const Vec2 diff = t.center - self;
    const double dist = safeNorm(diff);
    if (!(dist <= t.radius + l)) {
      continue;
    }
    const Vec2 inward = unitOr(diff, Vec2::Zero());
    const double into = out.dot(inward);
    if (into > 0.0) {
      out -= inward * into; // keep the sideways part, drop the part toward the threat
    }
  }
  return finiteOr0(out);
}

Vec2 settleTerm(const Vec2& self, const Vec2& target, double inner, double outer, const BehaviorParams& p) {
  if (!isFinite(self) || !isFinite(target)) {
    return Vec2::Zero();
  }
  const double gain = nonNeg(p.settle_gain);
  const Vec2 diff = self - target;
  const double dist = safeNorm(diff);
  if (dist < inner) {
    return finiteOr0(unitOr(diff, Vec2::UnitX()) * (gain * (inner - dist)));
  }
  if (dist > outer) {
    return finiteOr0(unitOr(diff, Vec2::Zero()) * (-gain * (dist - outer)));
  }
  return Vec2::Zero();
}

// ---------------------------------------------------------------------------------------------
Vec2 threatTerm(const Vec2& self, const Vec2& velocity, const std::vector<Threat>& threats,
                const BehaviorParams& p) {
  if (!isFinite(self)) {
    return Vec2::Zero();
  }
  const double l = nonNeg(p.safety_margin);
  const double gain = nonNeg(p.threat_gain);
  const double push_max = nonNeg(p.threat_push_max);
  // Exactly at a centre: back out the way the UAV came, or +x when it is not moving.
  const Vec2 at_centre = unitOr(-velocity, Vec2::UnitX());

  Vec2 sum = Vec2::Zero();
  for (const Threat& t : threats) {
    if (!isFinite(t.center) || !std::isfinite(t.radius) || t.radius < 0.0) {
      continue;
    }
    const Vec2 diff = self - t.center;
    const double dist = safeNorm(diff);
    const double margin = t.radius + l; // [m] outer edge of the threat's influence
    if (!(dist <= margin)) {
      continue;
    }
    const double push = std::min(gain * (margin - dist), push_max); // [m/s], >= 0
    sum += unitOr(diff, at_centre) * push;
  }
  return finiteOr0(sum);
}

// ---------------------------------------------------------------------------------------------
Vec2 migrationTerm(const Vec2& self, const Vec2& goal, const BehaviorParams& p) {
  const double v = nonNeg(p.migration_speed);
  const Vec2 dir = unitOr(goal - self, Vec2::Zero()); // zero at the goal
  return finiteOr0(dir * v);
}

// ---------------------------------------------------------------------------------------------
Polyline::Projection projectOnWindow(const Polyline& route, const Vec2& q, double s_min, double s_max) {
  Polyline::Projection best;
  best.distance = kInf;
  const auto& pts = route.points();
  if (!usableRoute(route)) {
    return best;
  }
  const double len = route.length();
  double lo = std::isfinite(s_min) ? std::clamp(s_min, 0.0, len) : 0.0;
  double hi = std::isfinite(s_max) ? std::clamp(s_max, 0.0, len) : len;
  if (hi < lo) {
    hi = lo;
  }
  best.s = lo;
  best.point = pointAtSafe(route, lo);
  if (!isFinite(q)) {
    return best;
  }
  if (pts.size() == 1) {
    best.distance = safeNorm(q - pts[0]);
    return best;
  }
  double seg_start = 0.0; // [m] arc length at pts[i]
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double seg_len = (pts[i + 1] - pts[i]).norm();
    const double seg_end = seg_start + seg_len;
    // Part of this segment inside the window, as arc lengths [a, b].
    const double a = std::max(lo, seg_start);
    const double b = std::min(hi, seg_end);
    if (a <= b) {
      Vec2 pa = pts[i];
      Vec2 pb = pts[i];
      if (seg_len > 0.0) {
        const Vec2 dir = (pts[i + 1] - pts[i]) / seg_len;
        pa = pts[i] + dir * (a - seg_start);
        pb = pts[i] + dir * (b - seg_start);
      }
      double t = 0.0;
      const Vec2 c = closestPointOnSegment(q, pa, pb, &t);
      if (!std::isfinite(t)) {
        t = 0.0;
      }
      const double dist = safeNorm(q - c);
      if (dist < best.distance) { // strict: ties keep the smallest arc length
        best.distance = dist;
        best.segment = i;
        best.point = isFinite(c) ? c : pa;
        best.s = a + t * (b - a);
      }
    }
    seg_start = seg_end;
  }
  return best;
}

Vec2 pathFollowTerm(const Kinematics& self, const Polyline& route, const BehaviorParams& p, double s_min,
                    double s_max) {
  if (!usableRoute(route) || !isFinite(self.position)) {
    return Vec2::Zero();
  }
  Vec2 predicted = self.position + self.velocity * nonNeg(p.path_predict_time);
  if (!isFinite(predicted)) {
    predicted = self.position; // non-finite or overflowing velocity: no prediction
  }
  const Polyline::Projection proj = projectOnWindow(route, predicted, s_min, s_max);
  if (proj.distance <= nonNeg(p.path_radius)) {
    return Vec2::Zero(); // on the path (within its radius): nothing to correct
  }
  const Vec2 seek = pointAtSafe(route, proj.s + nonNeg(p.path_lookahead));
  return finiteOr0(unitOr(seek - self.position, Vec2::Zero()) * nonNeg(p.migration_speed));
}

Vec2 pathFollowTerm(const Kinematics& self, const Polyline& route, const BehaviorParams& p) {
  return pathFollowTerm(self, route, p, 0.0, route.length());
}

// ---------------------------------------------------------------------------------------------
void combineTerms(BehaviorTerms& t, const Vec2& velocity, const BehaviorParams& p, const Vec2* self,
                  const std::vector<Threat>* threats) {
  // Prioritised allocation (Reynolds 1987): separation takes the speed budget first, the other
  // terms share what is left, so no sum of pulls can cancel a push away from a close neighbour.
  const double max_speed = nonNeg(p.max_speed);
  const Vec2 first = clampNormSafe(nonNeg(p.w_separation) * t.separation, max_speed);
  Vec2 pulls = nonNeg(p.w_neighbour) * t.neighbour + nonNeg(p.w_migration) * t.migration +
               nonNeg(p.w_path) * t.path + nonNeg(p.w_settle) * t.settle;
  if (self != nullptr && threats != nullptr) {
    // Within a threat's margin the pulls (neighbours, migration, path, settling) keep only their
    // sideways part: the threat's push is never cancelled by a pull toward its centre.
    pulls = yieldToThreats(pulls, *self, *threats, p);
  }
  const Vec2 rest = pulls + nonNeg(p.w_threat) * t.threat;
  t.desired_velocity = first + clampNormSafe(rest, std::max(0.0, max_speed - safeNorm(first)));
  // response_time is validated > 0; guard anyway so 0 cannot divide (1 ms floor).
  const double tau = std::max(nonNeg(p.response_time), 1e-3); // [s]
  const Vec2 v = isFinite(velocity) ? velocity : Vec2::Zero();
  // (desired - v) / tau, computed overflow-safely for huge finite v.
  Vec2 dv = t.desired_velocity - v;
  if (!isFinite(dv)) {
    dv = -v;
  }
  const double max_accel = nonNeg(p.max_accel);
  const double n = safeNorm(dv);
  Vec2 a = Vec2::Zero();
  if (std::isfinite(n / tau) && n / tau <= max_accel) {
    a = dv / tau;
  } else {
    a = unitOr(dv, Vec2::Zero(), 0.0) * max_accel;
  }
  t.acceleration = finiteOr0(a);
}

// ---------------------------------------------------------------------------------------------
void SwarmBehavior::setThreats(std::vector<Threat> threats) { assignThreats(std::move(threats), {}); }

void SwarmBehavior::assignThreats(std::vector<Threat> threats, const std::vector<Vec2>& velocities) {
  threats_.clear();
  threat_velocities_.clear();
  for (std::size_t i = 0; i < threats.size(); ++i) {
    const Threat& t = threats[i];
    const Vec2 v = i < velocities.size() ? velocities[i] : Vec2::Zero();
    if (isFinite(t.center) && std::isfinite(t.radius) && t.radius >= 0.0 && isFinite(v)) {
      threats_.push_back(t);
      threat_velocities_.push_back(v);
    }
  }
}

void SwarmBehavior::setTarget(const Vec2& target) {
  if (isFinite(target)) {
    target_ = target;
  }
}

void SwarmBehavior::setRoute(std::vector<Vec2> waypoints) {
  waypoints.erase(std::remove_if(waypoints.begin(), waypoints.end(), [](const Vec2& w) { return !isFinite(w); }),
                  waypoints.end());
  if (waypoints == route_.points()) {
    return; // the same route delivered again: keep the progress
  }
  route_ = Polyline(std::move(waypoints));
  if (!usableRoute(route_)) { // waypoints so far apart the length overflows: unusable
    route_ = Polyline();
  }
  progress_ = 0.0;
}

void SwarmBehavior::setArrival(double target_radius, std::size_t swarm_size) {
  if (std::isfinite(target_radius) && target_radius >= 0.0) {
    arrival_radius_ = target_radius;
  }
  swarm_size_ = swarm_size;
}

double SwarmBehavior::settleInner() const { return arrival_radius_ + nonNeg(params_.settle_margin); }

double SwarmBehavior::settleOuter() const {
  // The ring [inner, outer] holds the swarm at spacing d with room to spare: each UAV takes a
  // hexagonal cell of (sqrt 3 / 2) d^2, twice that for slack.
  const double inner = settleInner();
  const double d = nonNeg(params_.desired_distance);
  const double cell = std::sqrt(3.0) * d * d; // [m^2] 2 x (sqrt 3 / 2) d^2
  return std::sqrt(inner * inner + static_cast<double>(swarm_size_) * cell / kTwoPi * 2.0);
}

void SwarmBehavior::setProgressWindow(double window) {
  if (std::isfinite(window) && window >= 0.0) {
    window_ = window;
  }
}

void SwarmBehavior::setProgress(double s) {
  if (std::isfinite(s)) {
    progress_ = std::clamp(s, 0.0, route_.length());
  }
}

void SwarmBehavior::switchRoute(std::vector<Vec2> waypoints, const Vec2& position) {
  setRoute(std::move(waypoints));
  if (!route_.empty() && isFinite(position)) {
    setProgress(route_.project(position).s);
  }
}

bool SwarmBehavior::setPicture(const SwarmPicture& p, double t) {
  const bool fresh = p.version != picture_version_ || p.run_id != picture_run_;
  if (fresh) {
    picture_moves_ = p.moving(); // once per picture, not once a tick: a picture may hold many threats
  }
  if (fresh || picture_moves_) {
    std::vector<Vec2> velocities;
    velocities.reserve(p.threats.size());
    for (const ThreatTrack& k : p.threats) {
      velocities.push_back(k.velocity);
    }
    assignThreats(p.discsAt(t), velocities);
    picture_version_ = p.version;
    picture_run_ = p.run_id;
  }
  return fresh;
}

BehaviorTerms SwarmBehavior::update(std::uint32_t self_id, const Kinematics& self,
                                    const std::vector<Neighbour>& others) {
  BehaviorTerms t;
  if (!isFinite(self.position) || !isFinite(self.velocity)) {
    return t; // no trustworthy own state: command nothing
  }
  const Vec2& q = self.position;

  scratch_.clear();
  for (const Neighbour& o : others) {
    if (o.id != self_id && isFinite(o.position) && isFinite(o.velocity)) {
      scratch_.push_back(o);
    }
  }
  t.neighbour = neighbourTerm(self_id, q, scratch_, params_);
  t.separation = yieldToThreats(separationTerm(self_id, self, scratch_, params_), q, threats_, params_);
  t.threat = threatTerm(q, self.velocity, threats_, params_);

  if (!arrived_ && safeNorm(q - target_) <= arrival_radius_) {
    arrived_ = true; // latched, as the world counts it
  }
  if (arrived_) {
    // Arrived: no more migration or path following; settle in the region around the target.
    t.settle = settleTerm(q, target_, settleInner(), settleOuter(), params_);
    goal_ = target_;
    combineTerms(t, self.velocity, params_, &q, &threats_);
    return t;
  }

  if (hasRoute()) {
    // Progress: projection of the current position on [progress, progress + window]; never back.
    // A UAV far from that window (the flank of a wide swarm, or one held back by the crowd while
    // the route doubled back past it) takes the nearest point anywhere ahead instead, when that
    // is nearer by more than the path radius: a hairpin's other leg is never nearer than the leg
    // a UAV flies along, so it still cannot jump there.
    Polyline::Projection proj = projectOnWindow(route_, q, progress_, progress_ + window_);
    const Polyline::Projection ahead = projectOnWindow(route_, q, progress_, route_.length());
    if (ahead.distance + nonNeg(params_.path_radius) < proj.distance) {
      proj = ahead;
    }
    if (proj.s > progress_) {
      progress_ = proj.s;
    }
    goal_ = pointAtSafe(route_, progress_ + nonNeg(params_.migration_lookahead));
    // Reynolds projection in the same window.
    t.path = pathFollowTerm(self, route_, params_, progress_, progress_ + window_);
  } else {
    goal_ = target_;
  }
  t.migration = migrationTerm(q, goal_, params_);

  combineTerms(t, self.velocity, params_, &q, &threats_);
  return t;
}

} // namespace swarmnet::agent
