#pragma once
// Plane geometry on Eigen, shared by the planner, the behaviours and the world.
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <vector>

namespace swarmnet {

using Vec2 = Eigen::Vector2d;

/// True when both coordinates are finite (no NaN, no infinity).
inline bool isFinite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

/// Closest point to p on segment [a, b]; `t` (optional) receives its fraction along the segment.
Vec2 closestPointOnSegment(const Vec2& p, const Vec2& a, const Vec2& b, double* t = nullptr);

/// Distance from p to segment [a, b].
double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);

/// Length of the part of segment [a, b] that lies strictly inside the disc (c, radius).
double segmentLengthInsideDisc(const Vec2& a, const Vec2& b, const Vec2& c, double radius);

/// Returns `v` scaled down to at most `max_norm` (unchanged when shorter). max_norm >= 0.
Vec2 clampNorm(const Vec2& v, double max_norm);

/// Unit vector of `v`, or `fallback` when |v| is below `eps` (never NaN for finite input).
Vec2 safeNormalized(const Vec2& v, const Vec2& fallback, double eps = 1e-9);

/// A polyline parametrised by arc length, for path following and drawing.
class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Vec2> points);

  struct Projection {
    std::size_t segment = 0; ///< index of the segment of the closest point
    double s = 0.0;          ///< [m] arc length of the closest point from the start
    Vec2 point = Vec2::Zero(); ///< closest point
    double distance = 0.0;   ///< [m] distance from the query to the closest point
  };

  bool empty() const { return points_.empty(); }
  const std::vector<Vec2>& points() const { return points_; }
  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

  /// Closest point of the polyline to p (ties: the one with the smallest arc length).
  Projection project(const Vec2& p) const;
  /// Point at arc length s, clamped to [0, length()].
  Vec2 pointAt(double s) const;

 private:
  std::vector<Vec2> points_;
  std::vector<double> cumulative_; ///< arc length at each point
};

} // namespace swarmnet
