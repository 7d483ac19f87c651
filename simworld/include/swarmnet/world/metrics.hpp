#pragma once
// Swarm metrics of one instant, in the manner of SwarmLab (Soria et al. 2020): order, safety,
// union and algebraic connectivity, plus the distances the run report needs. Plain C++, no DDS.
//
// The "sense graph" below has one node per UAV and an edge between UAVs i != j when
// ||q_i - q_j|| < sense_radius (strict, like the neighbour set NB_i of docs/method.md, section 2).
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstddef>
#include <limits>
#include <vector>

namespace swarmnet::world {

/// The four metrics of one instant, and the closest pair. All are finite for finite input (never
/// NaN), but min_separation, which is +infinity for fewer than 2 UAVs.
struct SwarmMetrics {
  /// [-] in [-1, 1]. Mean over UAVs that have at least one neighbour of the mean cosine between
  /// the UAV's velocity and each neighbour's velocity. A pair where either speed is below
  /// kStillSpeed contributes cosine 0. UAVs without neighbours are left out; 0 when none has one.
  double order = 0.0;
  /// [-] in [0, 1]. 1 - (pairs closer than 2 x collision_radius) / (all pairs); 1 when N < 2.
  double safety = 1.0;
  /// [-] in [0, 1]. (N - connected components of the sense graph) / (N - 1); 1 when N = 1,
  /// 0 when N = 0. 1 exactly when the sense graph is connected.
  double union_ = 1.0;
  /// [-] in [0, 1]. Second-smallest eigenvalue of the sense graph's unweighted Laplacian, divided
  /// by N (K_N gives 1). 0 when N < 2. Exactly 0 when the graph is disconnected (the eigenvalue is
  /// not computed then), so connectivity > 0 if and only if union_ == 1 (for N >= 2).
  double connectivity = 0.0;
  /// [m] smallest distance between two UAVs, as minSeparation(); +infinity when N < 2.
  double min_separation = std::numeric_limits<double>::infinity();
};

/// [m/s] below this speed a velocity has no direction (its cosine with any other counts as 0).
inline constexpr double kStillSpeed = 1e-9;

/// Metrics of one instant. pos[i], vel[i]: [m], [m/s] of UAV i (same length; throws
/// std::invalid_argument otherwise). sense_radius, collision_radius: [m]. A UAV with a non-finite
/// position has no neighbours and no close pairs; a non-finite velocity counts as still.
/// Neighbour pairs come from a uniform grid (O(N) for a spread swarm); `with_connectivity` false
/// skips the O(N^3) eigenvalue (connectivity is then 0).
SwarmMetrics computeMetrics(const std::vector<Vec2>& pos, const std::vector<Vec2>& vel,
                            double sense_radius, double collision_radius, bool with_connectivity = true);

/// Connected components of the sense graph (edge when distance < sense_radius). 0 for no UAV.
std::size_t senseComponents(const std::vector<Vec2>& pos, double sense_radius);

/// [m] smallest distance between two UAVs; +infinity when N < 2 (the report writes null).
double minSeparation(const std::vector<Vec2>& pos);

/// [m] min over UAVs and threats of (distance to the threat's centre - its radius): negative
/// inside a threat disc. +infinity when there is no UAV or no threat (the report writes null).
double minThreatClearance(const std::vector<Vec2>& pos, const std::vector<Threat>& threats);

/// Running min / mean / last of one metric over a run. Non-finite values are ignored (not
/// counted). On an empty series min(), mean() and last() return quiet NaN, which the report writes
/// as null; test count() == 0 before using them elsewhere.
class MetricSeries {
 public:
  void add(double value);
  double min() const;
  double mean() const;
  double last() const;
  std::size_t count() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  std::size_t count_ = 0;
  double min_ = 0.0;
  double sum_ = 0.0;
  double last_ = 0.0;
};

} // namespace swarmnet::world
