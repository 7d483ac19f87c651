#include "swarmnet/planner/graph.hpp"

#include "check.hpp"
#include "swarmnet/planner/cost.hpp"

#include <boost/polygon/voronoi.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace swarmnet::planner {

namespace {

using detail::num;
using detail::requireFinite;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGridLimit = 2147483647.0; // INT32_MAX: Boost.Polygon's input coordinate range

Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

struct Site {
  Vec2 p;              ///< [m] exact centre of the representative threat
  int threat = -1;     ///< index of the representative threat
  std::int64_t ix = 0; ///< grid coordinates (units of kVoronoiResolution)
  std::int64_t iy = 0;
};

std::int64_t toGrid(double v, std::size_t threat, const char* axis) {
  const double g = std::round(v / kVoronoiResolution);
  if (!(std::fabs(g) <= kGridLimit)) {
    throw std::invalid_argument("swarmnet planner: threat " + std::to_string(threat) + " centre " + axis + " = " + num(v) +
                                " m is outside the Voronoi grid range +-" + num(kGridLimit * kVoronoiResolution) + " m");
  }
  return static_cast<std::int64_t>(g);
}

/// One site per distinct grid point, in threat order (of several threats on one point, the first).
std::vector<Site> makeSites(const std::vector<Threat>& threats) {
  std::vector<Site> all(threats.size());
  for (std::size_t j = 0; j < threats.size(); ++j) {
    all[j].p = threats[j].center;
    all[j].threat = static_cast<int>(j);
    all[j].ix = toGrid(all[j].p.x(), j, "x");
    all[j].iy = toGrid(all[j].p.y(), j, "y");
  }
  std::vector<int> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return all[a].ix != all[b].ix ? all[a].ix < all[b].ix : (all[a].iy != all[b].iy ? all[a].iy < all[b].iy : a < b);
  });
  std::vector<char> keep(all.size(), 0);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Site& s = all[order[i]];
    keep[order[i]] = i == 0 || s.ix != all[order[i - 1]].ix || s.iy != all[order[i - 1]].iy;
  }
  std::vector<Site> sites;
  sites.reserve(all.size());
  for (std::size_t j = 0; j < all.size(); ++j) {
    if (keep[j]) {
      sites.push_back(all[j]);
    }
  }
  return sites;
}

/// Sign of the orientation of three grid points, exact.
int gridOrientation(const Site& a, const Site& b, const Site& c) {
  const __int128 bx = b.ix - a.ix, by = b.iy - a.iy, cx = c.ix - a.ix, cy = c.iy - a.iy;
  const __int128 cr = bx * cy - by * cx;
  return cr > 0 ? 1 : (cr < 0 ? -1 : 0);
}

/// Position of a Voronoi vertex [m]: the circumcentre of three of its sites' exact centres, or
/// Boost's (grid) position when the exact centres do not form the same triangle.
Vec2 vertexPosition(const boost::polygon::voronoi_vertex<double>& v, const std::vector<Site>& sites) {
  const Vec2 grid_pos(v.x() * kVoronoiResolution, v.y() * kVoronoiResolution);
  const auto* e0 = v.incident_edge();
  const auto* e1 = e0->rot_next();
  const auto* e2 = e1->rot_next();
  const Site& sa = sites[e0->cell()->source_index()];
  const Site& sb = sites[e1->cell()->source_index()];
  const Site& sc = sites[e2->cell()->source_index()];
  const int grid_orient = gridOrientation(sa, sb, sc);
  const Vec2 b = sb.p - sa.p;
  const Vec2 c = sc.p - sa.p;
  const double d = 2.0 * (b.x() * c.y() - b.y() * c.x());
  const int exact_orient = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
  if (grid_orient == 0 || exact_orient != grid_orient) {
    return grid_pos;
  }
  const double b2 = b.squaredNorm();
  const double c2 = c.squaredNorm();
  const Vec2 u = sa.p + Vec2((c.y() * b2 - b.y() * c2) / d, (b.x() * c2 - c.x() * b2) / d);
  return isFinite(u) ? u : grid_pos;
}

enum Side { kNone = -1, kBottom = 0, kRight = 1, kTop = 2, kLeft = 3 };

struct Clipped {
  double t0, t1;
  Side side0 = kNone, side1 = kNone; ///< box side that limits t0 / t1 (kNone: not clipped)
};

/// Liang-Barsky: the part of o + t d, t in [t0, t1] (may be infinite), inside the closed box.
bool clipToBox(const Vec2& o, const Vec2& d, double t0, double t1, const Vec2& lo, const Vec2& hi, Clipped* out) {
  Clipped c{t0, t1};
  const double p[4] = {-d.y(), d.x(), d.y(), -d.x()}; // each test: p * t <= q
  const double q[4] = {o.y() - lo.y(), hi.x() - o.x(), hi.y() - o.y(), o.x() - lo.x()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) {
        return false; // parallel to this side and outside
      }
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      if (r > c.t0) {
        c.t0 = r;
        c.side0 = static_cast<Side>(i);
      }
    } else if (r < c.t1) {
      c.t1 = r;
      c.side1 = static_cast<Side>(i);
    }
  }
  if (!(c.t0 <= c.t1) || !std::isfinite(c.t0) || !std::isfinite(c.t1)) {
    return false;
  }
  *out = c;
  return true;
}

/// Point on the box side `side`, exactly on it and inside the box.
Vec2 snapToSide(Vec2 p, Side side, const Vec2& lo, const Vec2& hi) {
  p = p.cwiseMax(lo).cwiseMin(hi);
  switch (side) {
    case kBottom: p.y() = lo.y(); break;
    case kRight: p.x() = hi.x(); break;
    case kTop: p.y() = hi.y(); break;
    case kLeft: p.x() = lo.x(); break;
    case kNone: break;
  }
  return p;
}

/// [m] Counter-clockwise arc length along the box boundary from lo, for a point on the boundary.
double perimeterPosition(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  const double w = hi.x() - lo.x();
  const double h = hi.y() - lo.y();
  const double dist[4] = {p.y() - lo.y(), hi.x() - p.x(), hi.y() - p.y(), p.x() - lo.x()};
  const int side = static_cast<int>(std::min_element(dist, dist + 4) - dist); // ties: the earlier side
  switch (side) {
    case kBottom: return p.x() - lo.x();
    case kRight: return w + (p.y() - lo.y());
    case kTop: return w + h + (hi.x() - p.x());
    default: return 2.0 * w + h + (hi.y() - p.y());
  }
}

/// A node candidate before merging.
struct RawPoint {
  Vec2 p;
  NodeKind kind = NodeKind::Vertex;
};

/// Of two kinds merged into one node, the one it keeps: Vertex, then Clip, then Corner.
NodeKind strongerKind(NodeKind a, NodeKind b) { return static_cast<int>(a) <= static_cast<int>(b) ? a : b; }

/// Union-find merge of points closer than kNodeMergeDistance; returns the node of each raw point.
std::vector<int> mergePoints(const std::vector<RawPoint>& raw, std::vector<RawPoint>* nodes) {
  const std::size_t n = raw.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return raw[a].p.x() < raw[b].p.x(); });
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n && raw[order[j]].p.x() - raw[order[i]].p.x() < kNodeMergeDistance; ++j) {
      if ((raw[order[j]].p - raw[order[i]].p).norm() < kNodeMergeDistance) {
        const int a = find(order[i]);
        const int b = find(order[j]);
        if (a != b) {
          parent[std::max(a, b)] = std::min(a, b); // the lowest raw index represents the group
        }
      }
    }
  }
  std::vector<int> node_of(n, -1);
  std::vector<int> node_of_root(n, -1);
  for (std::size_t i = 0; i < n; ++i) { // roots come before their members
    const int r = find(static_cast<int>(i));
    if (node_of_root[r] < 0) {
      node_of_root[r] = static_cast<int>(nodes->size());
      nodes->push_back(raw[r]);
    }
    RawPoint& node = (*nodes)[node_of_root[r]];
    node.kind = strongerKind(node.kind, raw[i].kind);
    node_of[i] = node_of_root[r];
  }
  return node_of;
}

void validateOptions(const GraphOptions& o) {
  if (o.links < 1) {
    throw std::invalid_argument("swarmnet planner: links = " + std::to_string(o.links) + " must be >= 1");
  }
  if (!std::isfinite(o.box_margin) || o.box_margin < 0.0) {
    throw std::invalid_argument("swarmnet planner: box_margin = " + num(o.box_margin) + " m must be finite and >= 0");
  }
  if (!std::isfinite(o.clearance) || o.clearance < 0.0) {
    throw std::invalid_argument("swarmnet planner: clearance = " + num(o.clearance) + " m must be finite and >= 0");
  }
}

/// The Voronoi part: every vertex as a raw point (raw index = vertex index), finite edges between
/// them, infinite edges from their vertex (or both ends) to the box. Fills g's box and counts.
struct VoronoiPart {
  std::vector<RawPoint> raw;
  struct RawEdge {
    int a, b;           // raw point indices
    int site_a, site_b; // threat indices
  };
  std::vector<RawEdge> edges;
};

VoronoiPart voronoiPart(const std::vector<Site>& sites, const Vec2& start, const Vec2& target,
                        const std::vector<Threat>& threats, double margin, Graph* g) {
  VoronoiPart out;
  namespace bp = boost::polygon;
  bp::voronoi_diagram<double> vd;
  if (sites.size() >= 2) {
    std::vector<bp::point_data<int>> points;
    points.reserve(sites.size());
    for (const auto& s : sites) {
      points.emplace_back(static_cast<int>(s.ix), static_cast<int>(s.iy));
    }
    bp::construct_voronoi(points.begin(), points.end(), &vd);
  }
  // Box: everything, vertices included, grown by the margin.
  Vec2 lo = start.cwiseMin(target);
  Vec2 hi = start.cwiseMax(target);
  for (const auto& t : threats) {
    lo = lo.cwiseMin(t.center - Vec2::Constant(t.radius));
    hi = hi.cwiseMax(t.center + Vec2::Constant(t.radius));
  }
  out.raw.reserve(vd.num_vertices() + 2 * sites.size() + 8);
  out.edges.reserve(vd.num_edges() / 2);
  for (std::size_t i = 0; i < vd.num_vertices(); ++i) {
    const Vec2 p = vertexPosition(vd.vertices()[i], sites);
    out.raw.push_back(RawPoint{p, NodeKind::Vertex});
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo -= Vec2::Constant(margin);
  hi += Vec2::Constant(margin);
  requireFinite(lo, "clipping box corner");
  requireFinite(hi, "clipping box corner");
  g->box_min = lo;
  g->box_max = hi;

  const auto* vbase = vd.vertices().empty() ? nullptr : &vd.vertices()[0];
  for (const auto& e : vd.edges()) {
    if (e.twin() < &e) {
      continue; // each edge once
    }
    const Site& sp = sites[e.cell()->source_index()];
    const Site& sq = sites[e.twin()->cell()->source_index()];
    const auto* v0 = e.vertex0();
    const auto* v1 = e.vertex1();
    if (v0 != nullptr && v1 != nullptr) {
      out.edges.push_back({static_cast<int>(v0 - vbase), static_cast<int>(v1 - vbase), sp.threat, sq.threat});
      continue;
    }
    // An infinite edge: a piece of the exact bisector o + t dir; the half-edge runs from vertex0 to
    // vertex1 with its own site sp on the left, i.e. along dir = perp(sq - sp); a missing vertex is
    // at infinity.
    const Vec2 o = 0.5 * (sp.p + sq.p);
    const Vec2 dir = perp(sq.p - sp.p).normalized();
    const double ta = v0 != nullptr ? (out.raw[v0 - vbase].p - o).dot(dir) : -kInf;
    const double tb = v1 != nullptr ? (out.raw[v1 - vbase].p - o).dot(dir) : kInf;
    Clipped c{};
    if (!clipToBox(o, dir, ta, tb, lo, hi, &c)) {
      continue; // cannot happen (the box holds every vertex); a line wholly outside
    }
    auto end = [&](const boost::polygon::voronoi_vertex<double>* v, double t, Side side) {
      if (v != nullptr && side == kNone) {
        return static_cast<int>(v - vbase);
      }
      out.raw.push_back(RawPoint{snapToSide(o + t * dir, side == kNone ? kLeft : side, lo, hi), NodeKind::Clip});
      return static_cast<int>(out.raw.size()) - 1;
    };
    const int a = end(v0, c.t0, c.side0);
    const int b = end(v1, c.t1, c.side1);
    out.edges.push_back({a, b, sp.threat, sq.threat});
  }
  return out;
}

/// Box sides: the nodes on the boundary in counter-clockwise order, consecutive ones joined.
void addBoxEdges(const std::vector<RawPoint>& nodes, Graph* g) {
  const Vec2 lo = g->box_min, hi = g->box_max;
  std::vector<std::pair<double, int>> ring;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Vec2& q = nodes[i].p;
    const double to_side = std::min({q.x() - lo.x(), hi.x() - q.x(), q.y() - lo.y(), hi.y() - q.y()});
    if (nodes[i].kind != NodeKind::Vertex || to_side < kNodeMergeDistance) { // clip points, corners, vertices on a side
      ring.emplace_back(perimeterPosition(q, lo, hi), static_cast<int>(i));
    }
  }
  std::sort(ring.begin(), ring.end());
  for (std::size_t i = 0; ring.size() >= 2 && i < ring.size(); ++i) {
    const int a = ring[i].second;
    const int b = ring[(i + 1) % ring.size()].second;
    if (a != b && !(ring.size() == 2 && i == 1)) {
      g->edges.push_back(Graph::Edge{a, b, -1, -1, EdgeKind::Box});
    }
  }
}

/// The `n` nodes of `candidates` nearest to node `end` (ties: lower index).
std::vector<int> nearest(const Graph& g, int end, std::vector<int> candidates, std::size_t n) {
  const Vec2 p = g.nodes[end];
  n = std::min(n, candidates.size());
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(n), candidates.end(),
                    [&](int a, int b) {
                      const double da = (g.nodes[a] - p).squaredNorm();
                      const double db = (g.nodes[b] - p).squaredNorm();
                      return da < db || (da == db && a < b);
                    });
  candidates.resize(n);
  return candidates;
}

bool linked(const Graph& g, int a, int b) {
  return std::any_of(g.edges.begin(), g.edges.end(),
                     [&](const Graph::Edge& e) { return (e.a == a && e.b == b) || (e.a == b && e.b == a); });
}

/// Extra: each end joined to its `links` nearest nodes (not yet linked) reached without entering a
/// disc grown by the clearance.
void addClearLinks(const std::vector<Threat>& threats, const GraphOptions& o, Graph* g) {
  const ThreatField field(threats, 1.0);
  for (const int end : {g->start, g->target}) {
    std::vector<int> order;
    for (int i = 0; i < static_cast<int>(g->nodes.size()); ++i) {
      if (i != g->start && i != g->target) {
        order.push_back(i);
      }
    }
    order = nearest(*g, end, order, order.size());
    int added = 0;
    for (std::size_t i = 0; i < order.size() && added < o.links; ++i) {
      if (field.lengthInsideDiscs(g->nodes[end], g->nodes[order[i]], o.clearance) == 0.0 && !linked(*g, end, order[i])) {
        g->edges.push_back(Graph::Edge{end, order[i], -1, -1, EdgeKind::Link});
        ++added;
      }
    }
  }
}

} // namespace

GraphOptions paperGraph(const PlannerConfig& config) {
  GraphOptions o;
  o.links = config.links;
  o.box_margin = config.box_margin;
  o.clearance = config.clearance;
  return o;
}

GraphOptions extendedGraph(const PlannerConfig& config) {
  GraphOptions o = paperGraph(config);
  o.box_edges = true;
  o.clear_links = true;
  return o;
}

std::vector<std::pair<Vec2, Vec2>> Graph::voronoiSegments() const {
  std::vector<std::pair<Vec2, Vec2>> out;
  for (const auto& e : edges) {
    if (e.voronoi()) {
      out.emplace_back(nodes.at(e.a), nodes.at(e.b));
    }
  }
  return out;
}

Graph buildGraph(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const GraphOptions& options) {
  validateOptions(options);
  detail::validateThreats(threats);
  requireFinite(start, "start");
  requireFinite(target, "target");
  Graph g;
  g.extras = options.box_edges || options.clear_links;
  const std::vector<Site> sites = makeSites(threats);
  g.sites = static_cast<int>(sites.size());

  VoronoiPart vp = voronoiPart(sites, start, target, threats, options.box_margin, &g);
  const bool have_voronoi = !vp.edges.empty();
  // The box sides also round a lone threat (one site: no Voronoi edge), which the paper's graph
  // can only cross (start to target).
  const bool box_ring = options.box_edges && (have_voronoi || !sites.empty());
  if (box_ring) {
    const Vec2 lo = g.box_min, hi = g.box_max;
    for (const Vec2& corner : {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}) {
      vp.raw.push_back(RawPoint{corner, NodeKind::Corner});
    }
  }
  std::vector<RawPoint> nodes;
  nodes.reserve(vp.raw.size());
  const std::vector<int> node_of = mergePoints(vp.raw, &nodes);
  g.nodes.reserve(nodes.size() + 2);
  g.kinds.reserve(nodes.size() + 2);
  g.edges.reserve(vp.edges.size() + 8 * static_cast<std::size_t>(options.links) + (options.box_edges ? nodes.size() : 0));
  for (const auto& n : nodes) {
    g.nodes.push_back(n.p);
    g.kinds.push_back(n.kind);
    g.vertices += n.kind == NodeKind::Vertex ? 1 : 0;
  }
  for (const auto& re : vp.edges) {
    const int a = node_of[re.a];
    const int b = node_of[re.b];
    if (a != b) {
      g.edges.push_back(Graph::Edge{a, b, re.site_a, re.site_b, EdgeKind::Voronoi});
    }
  }
  if (box_ring) {
    addBoxEdges(nodes, &g);
  }

  // Start and target, joined to their `links` nearest Voronoi vertices (the paper's rule).
  std::vector<int> vertices, clips;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    (nodes[i].kind == NodeKind::Vertex ? vertices : clips).push_back(static_cast<int>(i));
  }
  g.start = static_cast<int>(g.nodes.size());
  g.nodes.push_back(start);
  g.kinds.push_back(NodeKind::Start);
  g.target = static_cast<int>(g.nodes.size());
  g.nodes.push_back(target);
  g.kinds.push_back(NodeKind::Target);
  const std::vector<int>& candidates = vertices.empty() ? clips : vertices;
  for (const int end : {g.start, g.target}) {
    for (const int v : nearest(g, end, candidates, static_cast<std::size_t>(options.links))) {
      g.edges.push_back(Graph::Edge{end, v, -1, -1, EdgeKind::Link});
    }
  }
  if (vertices.empty()) {
    g.edges.push_back(Graph::Edge{g.start, g.target, -1, -1, EdgeKind::Link});
  }
  if (options.clear_links) {
    addClearLinks(threats, options, &g);
  }
  return g;
}

} // namespace swarmnet::planner
