#include "swarmnet/geometry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmnet {

Vec2 closestPointOnSegment(const Vec2& p, const Vec2& a, const Vec2& b, double* t) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double f = 0.0;
  if (len2 > 0.0) {
    f = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  }
  if (t != nullptr) {
    *t = f;
  }
  return a + f * ab;
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  return (p - closestPointOnSegment(p, a, b)).norm();
}

double segmentLengthInsideDisc(const Vec2& a, const Vec2& b, const Vec2& c, double radius) {
  // Solve |a + t (b - a) - c|^2 = r^2 for t in [0, 1].
  const Vec2 d = b - a;
  const Vec2 f = a - c;
  const double qa = d.squaredNorm();
  if (qa == 0.0 || radius <= 0.0) {
    return 0.0;
  }
  const double qb = 2.0 * f.dot(d);
  const double qc = f.squaredNorm() - radius * radius;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc <= 0.0) {
    return 0.0;
  }
  const double sq = std::sqrt(disc);
  const double t0 = std::max(0.0, (-qb - sq) / (2.0 * qa));
  const double t1 = std::min(1.0, (-qb + sq) / (2.0 * qa));
  return t1 > t0 ? (t1 - t0) * std::sqrt(qa) : 0.0;
}

Vec2 clampNorm(const Vec2& v, double max_norm) {
  const double n = v.norm();
  if (n > max_norm && n > 0.0) {
    return v * (max_norm / n);
  }
  return v;
}

Vec2 safeNormalized(const Vec2& v, const Vec2& fallback, double eps) {
  const double n = v.norm();
  if (!(n > eps) || !std::isfinite(n)) {
    return fallback;
  }
  return v / n;
}

Polyline::Polyline(std::vector<Vec2> points) : points_(std::move(points)) {
  cumulative_.reserve(points_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) {
      s += (points_[i] - points_[i - 1]).norm();
    }
    cumulative_.push_back(s);
  }
}

Polyline::Projection Polyline::project(const Vec2& p) const {
  Projection best;
  if (points_.empty()) {
    return best;
  }
  if (points_.size() == 1) {
    best.point = points_[0];
    best.distance = (p - points_[0]).norm();
    return best;
  }
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    double t = 0.0;
    const Vec2 q = closestPointOnSegment(p, points_[i], points_[i + 1], &t);
    const double dist = (p - q).norm();
    if (dist < best_d) {
      best_d = dist;
      best.segment = i;
      best.point = q;
      best.distance = dist;
      best.s = cumulative_[i] + t * (cumulative_[i + 1] - cumulative_[i]);
    }
  }
  return best;
}

Vec2 Polyline::pointAt(double s) const {
  if (points_.empty()) {
    return Vec2::Zero();
  }
  if (!(s > 0.0)) { // also NaN
    return points_.front();
  }
  if (s >= length()) {
    return points_.back();
  }
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - cumulative_.begin()); // cumulative_[i-1] <= s < cumulative_[i]
  const double seg = cumulative_[i] - cumulative_[i - 1];
  const double f = seg > 0.0 ? (s - cumulative_[i - 1]) / seg : 0.0;
  return points_[i - 1] + f * (points_[i] - points_[i - 1]);
}

} // namespace swarmnet
