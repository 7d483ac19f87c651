#include "swarmnet/agent/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarmnet::agent {

namespace {

bool feasible(const Vec2& u, const std::vector<HalfPlane>& planes, double tol) {
  return std::all_of(planes.begin(), planes.end(), [&](const HalfPlane& h) { return h.g.dot(u) >= h.c - tol; });
}

} // namespace

std::optional<Vec2> closestFeasible(const Vec2& desired, const std::vector<HalfPlane>& planes, double tol) {
  if (feasible(desired, planes, tol)) {
    return desired;
  }
  std::optional<Vec2> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec2& x) {
    const double d2 = (x - desired).squaredNorm();
    if (d2 < best_d2 && feasible(x, planes, tol)) {
      best = x;
      best_d2 = d2;
    }
  };
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const HalfPlane& a = planes[i];
    const double gg = a.g.squaredNorm();
    if (gg == 0.0) {
      continue; // 0.u >= c: all or nothing, decided by the feasibility checks
    }
    consider(desired + (a.c - a.g.dot(desired)) / gg * a.g); // onto a's line
    for (std::size_t j = i + 1; j < planes.size(); ++j) {
      const HalfPlane& b = planes[j];
      const double det = a.g.x() * b.g.y() - a.g.y() * b.g.x();
      if (std::abs(det) < 1e-12 * std::sqrt(gg * b.g.squaredNorm())) {
        continue; // parallel lines meet nowhere (or everywhere: one projection covers it)
      }
      consider(Vec2((a.c * b.g.y() - a.g.y() * b.c) / det, (a.g.x() * b.c - a.c * b.g.x()) / det)); // their vertex
    }
  }
  return best;
}

void SafetyFilter::setLimits(double max_accel, double max_speed, double dt) {
  if (!(max_accel > 0.0) || !(max_speed > 0.0) || !(dt > 0.0)) {
    throw std::invalid_argument("SafetyFilter::setLimits: max_accel, max_speed and dt must be > 0");
  }
  max_accel_ = max_accel;
  max_speed_ = max_speed;
  dt_ = dt;
  updateBraking();
}

void SafetyFilter::configure(const BehaviorParams& b, const WorldParams& w) {
  SafetyParams p = params_;
  p.threat_margin = b.safety_threat_margin;
  p.uav_margin = b.safety_uav_margin;
  p.gain = b.safety_gain;
  setParams(p);
  setLimits(b.max_accel, b.max_speed, w.dt);
}

void SafetyFilter::updateBraking() {
  braking_ = max_accel_ * std::cos(M_PI / static_cast<double>(std::max(params_.polygon_sides, 3)));
}

void SafetyFilter::setParams(const SafetyParams& p) {
  params_ = p;
  updateBraking();
}

double SafetyFilter::barrier(const Vec2& p, const Vec2& v, const Obstacle& o) const {
  const Vec2 dp = p - o.position;
  const double d = dp.norm();
  const double s = d - (o.radius + margin(o));
  const double w = d > 0.0 ? dp.dot(v - o.velocity) / d : 0.0;
  const double closing = std::max(0.0, -w);
  return s - closing * closing / (2.0 * relBraking(o));
}

HalfPlane SafetyFilter::constraint(const Vec2& p, const Vec2& v, const Obstacle& o) const {
  const Vec2 dp = p - o.position;
  const double d = dp.norm();
  const Vec2 n = d > 0.0 ? Vec2(dp / d) : Vec2(1.0, 0.0);
  const double s = d - (o.radius + margin(o));
  const double w = n.dot(v - o.velocity);
  const double a = relBraking(o);
  const double b = barrier(p, v, o);
  const double target = std::min(b, (1.0 - params_.gain) * b); // decay by gamma; outside (B < 0): no worse
  const double room = std::max(0.0, s - target);                // s >= B >= target
  // The least range rate y along n after the step with s + y dt - (y-)^2 / (2 a) >= target.
  const double y_min = a * dt_ - std::sqrt(a * a * dt_ * dt_ + 2.0 * a * room);
  const double need = (y_min - w) / dt_; // n.(u - u_other) >= need
  return HalfPlane{n, o.shared ? 0.5 * need : need};
}

std::vector<HalfPlane> SafetyFilter::limitPolygon() const {
  const int m = std::max(params_.polygon_sides, 3);
  std::vector<HalfPlane> out;
  out.reserve(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    const double phi = 2.0 * M_PI * (k + 0.5) / m;
    out.push_back(HalfPlane{Vec2(-std::cos(phi), -std::sin(phi)), -braking()}); // e.u <= inradius
  }
  return out;
}

double SafetyFilter::leastSlack(const Vec2& desired, const std::vector<HalfPlane>& hard,
                                const std::vector<HalfPlane>& soft) const {
  // Feasibility grows with sigma; at hi every soft half-plane holds on the whole disc |u| <= a_max,
  // which holds the polygon, so the set is `hard`'s (not empty: the caller's condition).
  double hi = 0.0;
  for (const HalfPlane& h : soft) {
    hi = std::max(hi, h.c + h.g.norm() * max_accel_);
  }
  std::vector<HalfPlane> all = hard;
  all.insert(all.end(), soft.begin(), soft.end());
  auto fits = [&](double sigma) {
    for (std::size_t i = 0; i < soft.size(); ++i) {
      all[hard.size() + i].c = soft[i].c - sigma;
    }
    return closestFeasible(desired, all).has_value();
  };
  double lo = 0.0;
  for (int it = 0; it < 60 && hi - lo > 1e-9 * (1.0 + hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  return hi;
}

namespace {

std::vector<HalfPlane> shifted(std::vector<HalfPlane> planes, double sigma) {
  for (HalfPlane& h : planes) {
    h.c -= sigma;
  }
  return planes;
}

std::vector<HalfPlane> joined(std::vector<HalfPlane> a, const std::vector<HalfPlane>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

} // namespace

SafetyFilter::Answer SafetyFilter::filter(const Vec2& desired, const Vec2& p, const Vec2& v,
                                          const std::vector<Obstacle>& near) const {
  std::vector<HalfPlane> threats, neighbours;
  for (const Obstacle& o : near) {
    const HalfPlane h = constraint(p, v, o);
    if (binds(h)) { // else every |u| <= a_max meets it: left out
      (o.threat ? threats : neighbours).push_back(h);
    }
  }
  Answer out;
  // Far from every constraint the behaviours fly unchanged: the command as the world will apply it
  // (clamped to a_max) meets every half-plane.
  const double norm = desired.norm();
  const Vec2 applied = norm > max_accel_ ? Vec2(desired * (max_accel_ / norm)) : desired;
  if (feasible(applied, threats, 1e-12) && feasible(applied, neighbours, 1e-12)) {
    out.acceleration = desired;
    return out;
  }
  const std::vector<HalfPlane> polygon = limitPolygon();
  std::vector<HalfPlane> kept = joined(polygon, threats);
  std::optional<Vec2> u = closestFeasible(desired, joined(kept, neighbours));
  if (!u) {
    out.relaxed_neighbours = !neighbours.empty();
    if (!closestFeasible(desired, kept)) {
      // Not even the threats fit in the polygon: their least common slack first.
      out.relaxed_threats = true;
      out.slack = leastSlack(desired, polygon, threats);
      kept = joined(polygon, shifted(threats, out.slack));
    }
    const double sigma = neighbours.empty() ? 0.0 : leastSlack(desired, kept, neighbours);
    out.slack = std::max(out.slack, sigma);
    u = closestFeasible(desired, joined(kept, shifted(neighbours, sigma)));
    if (!u) {
      u = closestFeasible(desired, kept); // the bisection's tolerance; kept is not empty
    }
    if (!u) {
      u = Vec2::Zero(); // unreachable: the polygon alone holds 0
    }
  }
  out.acceleration = *u;
  out.changed = out.acceleration != desired;
  return out;
}

} // namespace swarmnet::agent
