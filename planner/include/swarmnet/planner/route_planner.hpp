#pragma once
// Top-level route planning of Dong, Zhu, Long (2012), section 1 of docs/method.md: a Voronoi graph
// of the threat points, edge costs of eq. 4-6, Dijkstra from the swarm's start to the target.
// No DDS here: swarm-planner wraps this core.
//
// Pipeline (plan()):
//  1. buildGraph(): Voronoi diagram of the distinct threat centres (Boost.Polygon, sites rounded to
//     kVoronoiResolution), clipped to an axis-aligned box; Voronoi vertices in the box and the clip
//     points are nodes, the clipped Voronoi edges are edges; optionally the box sides are edges too
//     (PlannerConfig::boundary_edges); start and target are extra nodes, each joined to its
//     PlannerConfig::links nearest Voronoi nodes.
//  2. shortestRoute(): boost::dijkstra_shortest_paths with edgeCost() as weight.
//
// All lengths are in metres. Functions throw std::invalid_argument for unusable input (non-finite
// numbers, negative radii, k outside [0, 1], coordinates too large for the Voronoi integer grid);
// they never return NaN or infinity.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet::planner {

/// [m] Voronoi sites are threat centres rounded to this grid (Boost.Polygon needs int32 input), so
/// coordinates must satisfy |x|, |y| <= INT32_MAX * kVoronoiResolution (about 2147 km). Centres
/// that round to the same grid point are one site. Vertex positions are recomputed from the exact
/// centres, so the diagram is exact for the real centres unless rounding changed its topology
/// (only possible for sites within about a millimetre of a degenerate configuration).
constexpr double kVoronoiResolution = 1.0e-3;
/// [m] Graph nodes closer than this are merged into one.
constexpr double kNodeMergeDistance = 1.0e-9;
/// [m] eq. 4 uses 1/d^4; d is clamped to at least this, so a sample point on a threat centre costs
/// 1/kThreatDistanceFloor^4 = 1e12 [1/m^4] instead of infinity.
constexpr double kThreatDistanceFloor = 1.0e-3;

struct PlannerConfig {
  double k = 0.5;                 ///< [-] weight of the threat cost (eq. 6), 0 <= k <= 1
  CostMode mode = CostMode::Safe; ///< Paper: eq. 6 verbatim; Safe: eq. 6 + penalty, see edgeCost()
  double clearance = 10.0;        ///< [m] Safe mode: extra distance added to each threat radius
  double safe_penalty = 1.0e4;    ///< [1/m] Safe mode: cost per metre of edge inside a disc (radius + clearance)
  int links = 3;                  ///< start and target are each joined to this many nearest nodes (>= 1)
  double box_margin = 20.0;       ///< [m] clipping box = bbox of threat discs, start, target, grown by this
  /// Also use the four sides of the clipping box as edges (through its corners and every clip point,
  /// voronoi = false). Clipping can split the Voronoi graph into pieces; with the box sides it is
  /// always connected, so a route always exists. The sides are at least box_margin from every disc.
  bool boundary_edges = true;

  /// k, mode and clearance from the scenario; the rest default.
  static PlannerConfig from(const PlannerParams&);
};

/// Throws std::invalid_argument naming the field when a value is unusable.
void validate(const PlannerConfig&);

/// The terms of eq. 6 for one straight edge.
struct EdgeCost {
  double length = 0;    ///< [m] L_i = J_fuel,i (eq. 5)
  double threat = 0;    ///< [1/m^3] J_threat,i (eq. 4)
  double penalty = 0;   ///< [-] Safe mode only: safe_penalty * metres inside the discs (radius + clearance)
  double total = 0;     ///< k * threat + (1 - k) * length + penalty
  double intrusion = 0; ///< [m] metres of the edge strictly inside the threat discs (radius only), any mode
};

/// eq. 4: L/10 * sum_j (1/d(1/6)^4 + 1/d(1/2)^4 + 1/d(5/6)^4), d(f) the distance from the point at
/// fraction f of [a, b] to threat j's centre, clamped to >= kThreatDistanceFloor. Radii are unused
/// (the paper's threats are points here). Zero for a zero-length edge or no threats.
double threatCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats);

/// total = k * threat + (1 - k) * length + penalty;
/// penalty = Safe ? safe_penalty * sum_j segmentLengthInsideDisc(a, b, c_j, r_j + clearance) : 0.
EdgeCost edgeCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& config);

struct Graph {
  std::vector<Vec2> nodes; ///< [m]
  struct Edge {
    int a = -1, b = -1;          ///< node indices
    int site_a = -1, site_b = -1; ///< indices of the two threats whose bisector the edge lies on (-1: not a Voronoi edge)
    bool voronoi = true;         ///< false for start/target links and box sides
    bool boundary = false;       ///< true for the box sides (PlannerConfig::boundary_edges)
  };
  std::vector<Edge> edges;
  int start = -1, target = -1; ///< node indices
  Vec2 box_min = Vec2::Zero(); ///< [m] clipping box, lower left
  Vec2 box_max = Vec2::Zero(); ///< [m] clipping box, upper right
  int sites = 0;               ///< number of distinct Voronoi sites

  /// The Voronoi edges (voronoi == true) as node position pairs, for drawing and tests.
  std::vector<std::pair<Vec2, Vec2>> voronoiSegments() const;
};

/// The clipped Voronoi graph plus start and target (see the file comment). Site indices refer to
/// `threats`; of several threats with one centre, the first is the site. With fewer than two
/// distinct sites there are no Voronoi edges and the graph is start and target joined directly.
/// Start and target are never joined to each other when there is any other node.
Graph buildGraph(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config);

struct Route {
  bool found = false;
  std::vector<Vec2> waypoints; ///< [m] start, graph nodes..., target (waypoints[i] == graph.nodes[nodes[i]])
  std::vector<int> nodes;      ///< node indices in the graph
  double cost = 0;             ///< sum of the edges' EdgeCost::total
  double length = 0;           ///< [m] sum of EdgeCost::length
  double threat_cost = 0;      ///< sum of EdgeCost::threat
  double penalty = 0;          ///< sum of EdgeCost::penalty (0 in Paper mode)
  double intrusion = 0;        ///< [m] sum of EdgeCost::intrusion: metres inside threat discs
  double k = 0;                ///< the config's k
  CostMode mode = CostMode::Safe;
  /// [m] min over the route polyline of (distance to threat centre - radius); < 0 means it enters a
  /// disc. Without threats: std::numeric_limits<double>::max(). 0 when no route was found.
  double min_clearance = 0;
  int closest_threat = -1;     ///< index of the threat that gives min_clearance (-1: none)
};

/// Minimum-cost route from graph.start to graph.target (boost::dijkstra_shortest_paths, weights
/// edgeCost().total). Safe mode ranks routes first by intrusion (metres inside the threat discs
/// proper), then by cost, so it never enters a disc when the graph has a route that does not; Paper
/// mode ranks by cost only. found == false when the target is unreachable (only possible with
/// boundary_edges == false).
Route shortestRoute(const Graph& graph, const std::vector<Threat>& threats, const PlannerConfig& config);

/// buildGraph() then shortestRoute().
Route plan(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config);

/// One line of JSON: {"waypoints":[[x,y],...],"cost":..,"length":..,"threat_cost":..,"k":..,
/// "mode":"paper"|"safe","found":..,"penalty":..,"intrusion":..,"min_clearance":..,
/// "closest_threat":..} (nlohmann writes the keys in alphabetical order). Doubles round-trip exactly.
std::string toJson(const Route& route);

/// 32-bit FNV-1a over the bit patterns of all inputs (threat count, centres, radii, start, target,
/// every PlannerConfig field; -0.0 is hashed as 0.0). Never 0; same inputs -> same version.
std::uint32_t routeVersion(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target,
                           const PlannerConfig& config);

/// PX4-style core: set the inputs, call update() periodically, read the route.
class RoutePlanner {
 public:
  void setThreats(std::vector<Threat> threats);
  void setStart(const Vec2& start);
  void setTarget(const Vec2& target);
  void setConfig(const PlannerConfig& config);
  /// All four from a scenario: its threats, the swarm's start (swarmStart: the centroid of the
  /// UAVs' start positions), its target and PlannerConfig::from(its planner parameters).
  void setMission(const Scenario& s);

  /// Replans when nothing has been planned yet or any input differs (bitwise) from the last plan's.
  /// Returns true when it replanned (check route().found), false when nothing changed.
  /// Throws std::invalid_argument for unusable inputs; the previous route is then kept, and the
  /// next update() tries again.
  bool update();

  const Route& route() const { return route_; }
  const Graph& graph() const { return graph_; }
  /// routeVersion() of the inputs of route(); 0 before the first successful update().
  std::uint32_t version() const { return version_; }

 private:
  // Inputs as set.
  std::vector<Threat> threats_;
  Vec2 start_ = Vec2::Zero();
  Vec2 target_ = Vec2::Zero();
  PlannerConfig config_;
  // Inputs of the current route.
  bool planned_ = false;
  std::vector<Threat> planned_threats_;
  Vec2 planned_start_ = Vec2::Zero();
  Vec2 planned_target_ = Vec2::Zero();
  PlannerConfig planned_config_;
  // Outputs.
  Graph graph_;
  Route route_;
  std::uint32_t version_ = 0;
};

} // namespace swarmnet::planner
