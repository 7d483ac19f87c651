#pragma once
// The cost of eq. 3-6 (docs/method.md), dimensionless in the length scale s:
//   L' = L / s, d' = d / s,
//   J_threat = L' / 10 * sum_j (1/d'(1/6)^4 + 1/d'(1/2)^4 + 1/d'(5/6)^4),   J_fuel = L',
//   J = k J_threat + (1 - k) J_fuel.
// d(f) is the distance from the point at fraction f of the edge to threat j's centre, floored at
// kThreatDistanceFloor. The exact functions sum over every threat; ThreatField sums over the
// threats near an edge and bounds the rest. No DDS here.
#include "swarmnet/planner/config.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace swarmnet::planner {

/// [m] d in eq. 4 is floored at this, so a sample point on a threat centre costs (s / 1 mm)^4
/// instead of infinity.
constexpr double kThreatDistanceFloor = 1.0e-3;

/// [m] mean radius of `threats`; 1 m when there are none.
double meanThreatRadius(const std::vector<Threat>& threats);

/// [m] config.length_scale, or meanThreatRadius(threats) when it is 0.
double resolveLengthScale(const PlannerConfig& config, const std::vector<Threat>& threats);

/// The three sample points of eq. 4: at 1/6, 1/2 and 5/6 of [a, b], measured from the
/// lexicographically smaller end (so [b, a] gives the same points, bit for bit, in the same order).
std::array<Vec2, 3> samplePoints(const Vec2& a, const Vec2& b);

/// sum_j sum_f 1/d'^4 over every threat (no L'/10 factor), in a fixed order (four partial sums by
/// threat index mod 4).
double threatSumExact(const std::array<Vec2, 3>& samples, const std::vector<Threat>& threats, double length_scale);

/// eq. 4, dimensionless: L'/10 * threatSumExact. 0 for a zero-length edge or no threats.
/// Throws std::invalid_argument for non-finite points, bad threats or a length scale that is not > 0.
double threatCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, double length_scale);

/// The terms of eq. 6 for one straight edge.
struct EdgeCost {
  double length = 0;    ///< [m] L
  double fuel = 0;      ///< [-] J_fuel = L / s (eq. 5)
  double threat = 0;    ///< [-] J_threat (eq. 4)
  double total = 0;     ///< [-] k J_threat + (1 - k) J_fuel (eq. 6)
  double intrusion = 0; ///< [m] metres of the edge strictly inside the threat discs
  double violation = 0; ///< [m] metres inside the discs grown by config.clearance (Safe mode's constraint; 0 in Paper mode)
};

/// Every term exact, summed over every threat (length scale resolved with resolveLengthScale).
EdgeCost edgeCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& config);

/// [m] sum over the threats of the length of [a, b] inside the disc of radius (radius + grow),
/// threats in index order (every threat: the reference).
double lengthInsideDiscsExact(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, double grow);

/// A uniform grid over the threat centres with per-cell lists and a summed-area table of counts:
/// eq. 4 sums over the threats near an edge with a proven bound on the rest, and the metres of an
/// edge inside the discs, exactly, from the threats that can reach it.
class ThreatField {
 public:
  /// `length_scale` [m] > 0. About two threats per cell; at most kMaxCellsPerSide cells a side.
  ThreatField(const std::vector<Threat>& threats, double length_scale);

  /// The threat sum of eq. 4 (no L'/10 factor) of three sample points, bracketed:
  /// lo <= threatSumExact(samples) <= hi in exact arithmetic (see the .cpp for the proof), and
  /// hi - lo <= tolerance * lo unless exact (then lo == hi, the sum over every threat, in cell order).
  struct Bracket {
    double lo = 0, hi = 0;
    bool exact = false; ///< every threat was summed
    int summed = 0;     ///< threats summed
  };
  Bracket threatSum(const std::array<Vec2, 3>& samples, double tolerance) const;

  /// [m] == lengthInsideDiscsExact(a, b, threats, grow), bit for bit (same terms, same order),
  /// from the threats whose grown disc can reach [a, b] only.
  double lengthInsideDiscs(const Vec2& a, const Vec2& b, double grow) const;

  /// [m] min over the threats of (distance from the centre to [a, b] - radius), and the threat
  /// (lowest index among equals; -1 without threats, then the value is DBL_MAX): the same value as
  /// the loop over every threat, from the cells near [a, b] only.
  std::pair<double, int> clearance(const Vec2& a, const Vec2& b) const;

  int cellsX() const { return nx_; }
  int cellsY() const { return ny_; }
  double cellSize() const { return h_; }

  static constexpr int kMaxCellsPerSide = 2048;

 private:
  /// Cell column/row of a coordinate, unclamped (may lie outside the grid).
  std::int64_t cellX(double x) const;
  std::int64_t cellY(double y) const;
  /// Threats in the cells [x0, x1] x [y0, y1] (clamped to the grid).
  std::int64_t count(std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1) const;
  /// sum_f 1/d'^4 of the threats order_[i0 .. i1) (in any order).
  double sumRange(int i0, int i1, const std::array<Vec2, 3>& samples) const;

  const std::vector<Threat>* threats_;
  double s_;              ///< [m] length scale
  Vec2 origin_;           ///< [m] lower-left corner of cell (0, 0)
  double h_ = 1.0;        ///< [m] cell side
  int nx_ = 1, ny_ = 1;   ///< cells a side
  double max_radius_ = 0; ///< [m] largest threat radius
  std::vector<int> cell_start_;     ///< CSR: threats of cell c are order_[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> order_;          ///< threat indices, by cell, ascending within a cell
  std::vector<double> xs_, ys_;     ///< [m] centres in order_ order
  std::vector<std::int64_t> sat_;   ///< summed-area table of counts, (nx+1) x (ny+1)
};

} // namespace swarmnet::planner
