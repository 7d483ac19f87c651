#pragma once
// The search of section 1 of docs/method.md: the minimum-cost route from graph.start to
// graph.target, edge weights eq. 6 (cost.hpp). No DDS here.
//
// Paper mode ranks routes by cost alone. Safe mode adds a hard constraint and says so: a route's
// key is (metres inside the discs grown by the clearance, cost), compared lexicographically, so an
// edge that enters a grown disc is ranked after every route that meets the constraint and is taken
// only when none does. The cost itself is the paper's in both modes.
//
// Exact mode (config.exact) sums eq. 4 over every threat for every edge. The fast mode returns the
// same route with far fewer sums (docs/method.md, "Speed"):
//  1. each edge's threat sum is bracketed, lo <= sum <= hi, by ThreatField::threatSum (the threats
//     near the edge summed, a proven bound on the rest, hi - lo <= cutoff_tolerance * lo), widened
//     by a bound on floating-point rounding so that it also holds the exact mode's computed value;
//  2. Dijkstra on the lower bounds from the start (ds) and from the target (dt); the lower-bound
//     route's edges are costed exactly, giving U, the exact key of one real route;
//  3. an edge (u, v) is a candidate when min(ds(u) + lo(u, v) + dt(v), ds(v) + lo(u, v) + dt(u)) <= U.
//     Every edge of an optimal route R* is one: its lower-bound key through the edge is at most
//     lo(R*) <= exact(R*) <= U. Candidates are costed exactly;
//  4. Dijkstra on exact weights for candidates and lower bounds for the rest: a route through a
//     non-candidate costs at least its lower bound, more than U, so the result is an optimum of the
//     exact weights, the same route as exact mode (up to exact ties between distinct routes).
#include "swarmnet/planner/config.hpp"
#include "swarmnet/planner/cost.hpp"
#include "swarmnet/planner/graph.hpp"

#include <vector>

namespace swarmnet::planner {

/// What the search did (for the bench and the tests; no effect on the route).
struct SearchStats {
  int edges = 0;              ///< edges of the graph
  int exact_edges = 0;        ///< edges whose threat sum was taken over every threat
  int candidate_edges = 0;    ///< fast mode: edges that can lie on an optimal route (step 3)
  double summed_per_edge = 0; ///< fast mode: threats summed per edge by the cut-off, on average
};

struct Route {
  bool found = false;
  std::vector<Vec2> waypoints; ///< [m] start, graph nodes..., target (waypoints[i] == graph.nodes[nodes[i]])
  std::vector<int> nodes;      ///< node indices in the graph
  double cost = 0;             ///< [-] J: the sum of edgeCost().total over consecutive waypoints
  double length = 0;           ///< [m] sum of EdgeCost::length
  double fuel_cost = 0;        ///< [-] J_fuel = length / length_scale
  double threat_cost = 0;      ///< [-] sum of EdgeCost::threat
  double intrusion = 0;        ///< [m] metres inside threat discs
  double k = 0;                ///< the config's k
  double length_scale = 0;     ///< [m] s, resolved (resolveLengthScale)
  CostMode mode = CostMode::Safe;
  /// [m] min over the route polyline of (distance to threat centre - radius); < 0 means it enters a
  /// disc. Without threats: std::numeric_limits<double>::max(). 0 when no route was found.
  double min_clearance = 0;
  int closest_threat = -1;     ///< index of the threat that gives min_clearance (-1: none)
  // Safe mode's constraint (constrained == false in Paper mode).
  bool constrained = false;
  double clearance = 0;        ///< [m] the constraint: no edge inside a disc grown by this
  double violation = 0;        ///< [m] metres of the route inside the grown discs (0: constraint met)
  bool extras = false;         ///< planned on the paper's graph plus extras (graph.hpp)
  bool exact = false;          ///< config.exact
  SearchStats search;
};

/// The edge terms of one graph, computed once for any k: lengths, the constraint's metres and the
/// threat sums (exact, or bracketed and made exact on demand).
class EdgeTerms {
 public:
  /// config.exact: every threat sum exact now; else bracketed with config.cutoff_tolerance.
  EdgeTerms(const Graph& graph, const std::vector<Threat>& threats, const PlannerConfig& config);

  std::size_t size() const { return length_.size(); }
  double length(std::size_t e) const { return length_[e]; }       ///< [m]
  double fuel(std::size_t e) const { return fuel_[e]; }           ///< [-] L / s
  double violation(std::size_t e) const { return violation_[e]; } ///< [m] Safe mode; else 0
  double threatLo(std::size_t e) const { return threat_lo_[e]; }  ///< [-] J_threat lower bound
  double threatHi(std::size_t e) const { return threat_hi_[e]; }  ///< [-] J_threat upper bound
  bool isExact(std::size_t e) const { return exact_[e]; }
  /// [-] J_threat of edge e, summed over every threat (computed once, then kept).
  double threatExact(std::size_t e);
  double lengthScale() const { return s_; }
  int exactCount() const;
  double summedPerEdge() const { return summed_per_edge_; }

 private:
  const Graph* graph_;
  const std::vector<Threat>* threats_;
  double s_ = 1.0;
  std::vector<double> length_, fuel_, violation_, threat_lo_, threat_hi_;
  std::vector<char> exact_;
  double summed_per_edge_ = 0;
};

/// Minimum-key route from graph.start to graph.target (see the file comment). found == false when
/// the target is unreachable. Throws std::invalid_argument for unusable input.
Route shortestRoute(const Graph& graph, const std::vector<Threat>& threats, const PlannerConfig& config);

/// The same on precomputed terms (`terms` of this graph and threats; config.k may vary).
Route shortestRoute(const Graph& graph, EdgeTerms& terms, const std::vector<Threat>& threats, const PlannerConfig& config);

/// The route along `nodes` of `graph` with every figure computed exactly from its waypoints.
Route describeRoute(const Graph& graph, const std::vector<int>& nodes, const std::vector<Threat>& threats,
                    const PlannerConfig& config);

} // namespace swarmnet::planner
