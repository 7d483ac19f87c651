#pragma once
// The k sweep: every distinct optimal route of one graph for k from 0 to 1, the trade-off front
// between threat cost and length (docs/method.md). No DDS here.
//
// The optimal route is piecewise constant in k: route R is optimal where its line
// J_R(k) = k T_R + (1 - k) F_R (T threat cost, F fuel cost) is the lowest. The sweep solves at
// k = i / steps, i = 0..steps; between two neighbouring distinct routes A, B it solves again at the
// crossing k* of their lines, where any route better than both there is a route between them
// (then it recurses on both sides), else k* is the border of their ranges. So the sweep lists every
// route that is optimal for some k (up to 64 levels of recursion) with its exact k range, whatever
// the steps; steps only decides where it first looks.
#include "swarmnet/planner/config.hpp"
#include "swarmnet/planner/graph.hpp"
#include "swarmnet/planner/search.hpp"

#include <vector>

namespace swarmnet::planner {

struct SweepEntry {
  Route route;                   ///< found with config.k = the entry's first sample or crossing
  double k_min = 0, k_max = 1;   ///< the range of k over which it is optimal (its borders: ties)
  std::vector<double> k_samples; ///< the grid values of k at which it came out
};

struct Sweep {
  Graph graph;                     ///< the paper's graph of the scenario (every k uses it)
  std::vector<SweepEntry> entries; ///< by increasing k: length never decreases, threat cost never increases
  int steps = 0;
  double length_scale = 0;         ///< [m] resolved
  CostMode mode = CostMode::Paper;
};

/// The sweep on the paper's graph with config (its k ignored). steps >= 1, else std::invalid_argument.
Sweep sweepK(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config,
             int steps);

} // namespace swarmnet::planner
