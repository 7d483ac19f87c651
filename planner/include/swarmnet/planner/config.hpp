#pragma once
// The planner's settings (PlannerConfig) and their validation. No DDS here.
#include "swarmnet/scenario.hpp"

namespace swarmnet::planner {

struct PlannerConfig {
  // The four the scenario sets (planner_params.def) default as the scenario's do.
  double k = PlannerParams{}.k; ///< [-] weight of the threat cost (eq. 6), 0 <= k <= 1
  /// [m] s, the unit of length of the cost (docs/method.md): L' = L / s, d' = d / s. 0 (the default):
  /// the mean radius of the threats planned around (1 m without threats), see resolveLengthScale().
  double length_scale = PlannerParams{}.length_scale;
  /// Paper: eq. 3-6 on the paper's graph, nothing else. Safe: the same cost, under the hard
  /// constraint that no edge enters a threat disc grown by `clearance` (see search.hpp).
  CostMode mode = PlannerParams{}.mode;
  double clearance = PlannerParams{}.clearance; ///< [m] Safe mode: the constraint's distance from each threat disc
  int links = 3;           ///< start and target are each joined to this many nearest Voronoi vertices (>= 1)
  double box_margin = 20.0; ///< [m] infinite Voronoi edges are clipped to the box around everything, grown by this
  /// Safe mode only: when the paper's graph has no route that meets the constraint, plan again on
  /// the paper's graph plus extras: the sides of the clipping box, and links from the start and the
  /// target to their `links` nearest nodes that can be reached without entering a grown disc.
  bool safe_extras = true;
  /// Sum eq. 4 over every threat for every edge (O(edges x threats)), the reference; otherwise the
  /// cut-off sums with bounds and the certified search of search.hpp, which returns the same route.
  bool exact = false;
  /// [-] fast mode: each edge's threat sum is computed over the threats near it until the bound on
  /// the neglected rest is at most this fraction of it (then certified and refined, search.hpp).
  double cutoff_tolerance = 0.1;

  /// k, mode, clearance and length_scale from the scenario; the rest default.
  static PlannerConfig from(const PlannerParams&);
};

/// Throws std::invalid_argument naming the field when a value is unusable.
void validate(const PlannerConfig&);

} // namespace swarmnet::planner
