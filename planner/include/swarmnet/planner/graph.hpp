#pragma once
// The graph of section 1 of docs/method.md: the Voronoi diagram of the threat centres (its vertices
// are nodes, its edges are edges; the infinite edges clipped to a box), the start and the target
// each joined to their `links` nearest Voronoi vertices. That is the paper's graph (paperGraph());
// Safe mode may add extras (extendedGraph()). No DDS here.
#include "swarmnet/planner/config.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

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

struct GraphOptions {
  int links = 3;            ///< start and target: joined to this many nearest Voronoi vertices (>= 1)
  double box_margin = 20.0; ///< [m] the clipping box: everything (discs, start, target, vertices) grown by this
  /// Extra: the four sides of the clipping box as edges (through its corners and every clip point).
  bool box_edges = false;
  /// Extra: start and target also joined to their `links` nearest nodes whose link stays out of
  /// every threat disc grown by `clearance`.
  bool clear_links = false;
  double clearance = 10.0;  ///< [m] for clear_links
};

/// The paper's graph: config.links and config.box_margin, no extras.
GraphOptions paperGraph(const PlannerConfig& config);
/// The paper's graph plus the box sides and the clear links (config.clearance).
GraphOptions extendedGraph(const PlannerConfig& config);

enum class NodeKind {
  Vertex, ///< a Voronoi vertex
  Clip,   ///< where an infinite Voronoi edge leaves the box
  Corner, ///< a box corner (box_edges only)
  Start,
  Target,
};

enum class EdgeKind {
  Voronoi, ///< a Voronoi edge (clipped when infinite)
  Link,    ///< start or target to a node (or, without Voronoi vertices, start to target)
  Box,     ///< a piece of a box side (box_edges only)
};

struct Graph {
  std::vector<Vec2> nodes;     ///< [m]
  std::vector<NodeKind> kinds; ///< one per node
  struct Edge {
    int a = -1, b = -1;           ///< node indices
    int site_a = -1, site_b = -1; ///< the two threats whose bisector a Voronoi edge lies on (-1 otherwise)
    EdgeKind kind = EdgeKind::Voronoi;
    bool voronoi() const { return kind == EdgeKind::Voronoi; }
  };
  std::vector<Edge> edges;
  int start = -1, target = -1; ///< node indices
  Vec2 box_min = Vec2::Zero(); ///< [m] clipping box, lower left
  Vec2 box_max = Vec2::Zero(); ///< [m] clipping box, upper right
  int sites = 0;               ///< number of distinct Voronoi sites
  int vertices = 0;            ///< number of Voronoi vertices (nodes of kind Vertex)
  bool extras = false;         ///< built with box_edges or clear_links

  /// The Voronoi edges as node position pairs, for drawing and tests.
  std::vector<std::pair<Vec2, Vec2>> voronoiSegments() const;
};

/// The graph (see the file comment). Every Voronoi vertex is a node and every finite Voronoi edge
/// an edge, wherever they are; the box (threat discs, start, target and all vertices, grown by
/// box_margin) only ends the infinite edges. Site indices refer to `threats`; of several threats
/// with one centre, the first is the site. Start and target link to Voronoi vertices only; with no
/// Voronoi vertex (fewer than three sites, or all collinear) they link to the clip points and to
/// each other. Throws std::invalid_argument for unusable input.
Graph buildGraph(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const GraphOptions& options);

} // namespace swarmnet::planner
