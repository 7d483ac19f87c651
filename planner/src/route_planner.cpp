#include "swarmnet/planner/route_planner.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/polygon/voronoi.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace swarmnet::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGridLimit = 2147483647.0; // INT32_MAX: Boost.Polygon's input coordinate range

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void requireFinite(const Vec2& v, const std::string& what) {
  if (!isFinite(v)) {
    throw std::invalid_argument("swarmnet planner: " + what + " is not finite (" + num(v.x()) + ", " +
                                num(v.y()) + ")");
  }
}

void validateThreats(const std::vector<Threat>& threats) {
  for (std::size_t j = 0; j < threats.size(); ++j) {
    requireFinite(threats[j].center, "threat " + std::to_string(j) + " centre");
    if (!std::isfinite(threats[j].radius) || threats[j].radius < 0.0) {
      throw std::invalid_argument("swarmnet planner: threat " + std::to_string(j) + " radius " +
                                  num(threats[j].radius) + " must be finite and >= 0");
    }
  }
}

void validateInputs(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target,
                    const PlannerConfig& config) {
  validate(config);
  validateThreats(threats);
  requireFinite(start, "start");
  requireFinite(target, "target");
}

Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

/// eq. 4 without input checks.
double threatCostImpl(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats) {
  const Vec2 ab = b - a;
  const double length = ab.norm(); // [m]
  if (!(length > 0.0) || threats.empty()) {
    return 0.0;
  }
  const std::array<Vec2, 3> samples = {a + (1.0 / 6.0) * ab, a + 0.5 * ab, a + (5.0 / 6.0) * ab};
  double sum = 0.0; // [1/m^4]
  for (const auto& t : threats) {
    for (const auto& p : samples) {
      const double d = std::max((p - t.center).norm(), kThreatDistanceFloor); // [m]
      const double d2 = d * d;
      sum += 1.0 / (d2 * d2);
    }
  }
  return length / 10.0 * sum;
}

EdgeCost edgeCostImpl(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats,
                      const PlannerConfig& config) {
  EdgeCost c;
  c.length = (b - a).norm();
  c.threat = threatCostImpl(a, b, threats);
  double inside_inflated = 0.0; // [m]
  for (const auto& t : threats) {
    c.intrusion += segmentLengthInsideDisc(a, b, t.center, t.radius);
    if (config.mode == CostMode::Safe) {
      inside_inflated += segmentLengthInsideDisc(a, b, t.center, t.radius + config.clearance);
    }
  }
  c.penalty = config.mode == CostMode::Safe ? config.safe_penalty * inside_inflated : 0.0;
  c.total = config.k * c.threat + (1.0 - config.k) * c.length + c.penalty;
  return c;
}

// ---- Voronoi ----------------------------------------------------------------------------------

struct Site {
  Vec2 p;              ///< [m] exact centre of the representative threat
  int threat = -1;     ///< index of the representative threat
  std::int64_t ix = 0; ///< grid coordinates (units of kVoronoiResolution)
  std::int64_t iy = 0;
};

std::int64_t toGrid(double v, std::size_t threat, const char* axis) {
  const double g = std::round(v / kVoronoiResolution);
  if (!(std::fabs(g) <= kGridLimit)) {
    throw std::invalid_argument("swarmnet planner: threat " + std::to_string(threat) + " centre " + axis + " = " +
                                num(v) + " m is outside the Voronoi grid range +-" +
                                num(kGridLimit * kVoronoiResolution) + " m");
  }
  return static_cast<std::int64_t>(g);
}

/// One site per distinct grid point, in threat order.
std::vector<Site> makeSites(const std::vector<Threat>& threats) {
  std::vector<Site> sites;
  std::map<std::pair<std::int64_t, std::int64_t>, int> seen;
  for (std::size_t j = 0; j < threats.size(); ++j) {
    Site s;
    s.p = threats[j].center;
    s.threat = static_cast<int>(j);
    s.ix = toGrid(s.p.x(), j, "x");
    s.iy = toGrid(s.p.y(), j, "y");
    if (seen.emplace(std::make_pair(s.ix, s.iy), static_cast<int>(sites.size())).second) {
      sites.push_back(s);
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
  // Each test: p * t <= q.
  const double p[4] = {-d.y(), d.x(), d.y(), -d.x()};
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
  // The distance to each side picks the side the point is on (ties: the earlier side).
  const double dist[4] = {p.y() - lo.y(), hi.x() - p.x(), hi.y() - p.y(), p.x() - lo.x()};
  const int side = static_cast<int>(std::min_element(dist, dist + 4) - dist);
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
  bool on_boundary = false; ///< a clip point or a box corner
  bool linkable = true;     ///< start and target may be joined to it (box corners may not)
};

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
      nodes->back().on_boundary = false;
      nodes->back().linkable = false;
    }
    RawPoint& node = (*nodes)[node_of_root[r]];
    node.on_boundary = node.on_boundary || raw[i].on_boundary;
    node.linkable = node.linkable || raw[i].linkable;
    node_of[i] = node_of_root[r];
  }
  return node_of;
}

// ---- Dijkstra key -----------------------------------------------------------------------------

/// Lexicographic path weight: metres inside threat discs first (Safe mode only), then cost.
struct PathKey {
  double intrusion = 0.0;
  double cost = 0.0;
};
struct PathKeyLess {
  bool operator()(const PathKey& a, const PathKey& b) const {
    return a.intrusion < b.intrusion || (a.intrusion == b.intrusion && a.cost < b.cost);
  }
};
struct PathKeyPlus {
  PathKey operator()(const PathKey& a, const PathKey& b) const {
    return PathKey{a.intrusion + b.intrusion, a.cost + b.cost};
  }
};

// ---- hashing ----------------------------------------------------------------------------------

struct Fnv1a {
  std::uint32_t h = 2166136261u;
  void byte(std::uint8_t b) {
    h ^= b;
    h *= 16777619u;
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      byte(static_cast<std::uint8_t>(v >> (8 * i))); // little-endian, on every platform
    }
  }
  void f64(double v) {
    if (v == 0.0) {
      v = 0.0; // -0.0 plans like 0.0
    }
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void vec(const Vec2& v) {
    f64(v.x());
    f64(v.y());
  }
};

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec2& a, const Vec2& b) { return sameBits(a.x(), b.x()) && sameBits(a.y(), b.y()); }
bool sameThreats(const std::vector<Threat>& a, const std::vector<Threat>& b) {
  if (a.size() != b.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!sameBits(a[i].center, b[i].center) || !sameBits(a[i].radius, b[i].radius)) {
      return false;
    }
  }
  return true;
}
bool sameConfig(const PlannerConfig& a, const PlannerConfig& b) {
  return sameBits(a.k, b.k) && a.mode == b.mode && sameBits(a.clearance, b.clearance) &&
         sameBits(a.safe_penalty, b.safe_penalty) && a.links == b.links && sameBits(a.box_margin, b.box_margin) &&
         a.boundary_edges == b.boundary_edges;
}

} // namespace

// ---- config and costs ---------------------------------------------------------------------------

PlannerConfig PlannerConfig::from(const PlannerParams& p) {
  PlannerConfig c;
  c.k = p.k;
  c.mode = p.mode;
  c.clearance = p.clearance;
  return c;
}

void validate(const PlannerConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("swarmnet planner: " + what); };
  if (!(c.k >= 0.0 && c.k <= 1.0)) {
    fail("k = " + num(c.k) + " must be in [0, 1]");
  }
  if (c.mode != CostMode::Paper && c.mode != CostMode::Safe) {
    fail("mode must be paper or safe");
  }
  if (!std::isfinite(c.clearance) || c.clearance < 0.0) {
    fail("clearance = " + num(c.clearance) + " m must be finite and >= 0");
  }
  if (!std::isfinite(c.safe_penalty) || c.safe_penalty < 0.0) {
    fail("safe_penalty = " + num(c.safe_penalty) + " must be finite and >= 0");
  }
  if (c.links < 1) {
    fail("links = " + std::to_string(c.links) + " must be >= 1");
  }
  if (!std::isfinite(c.box_margin) || c.box_margin < 0.0) {
    fail("box_margin = " + num(c.box_margin) + " m must be finite and >= 0");
  }
}

double threatCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats) {
  requireFinite(a, "edge start");
  requireFinite(b, "edge end");
  validateThreats(threats);
  return threatCostImpl(a, b, threats);
}

EdgeCost edgeCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& config) {
  validate(config);
  requireFinite(a, "edge start");
  requireFinite(b, "edge end");
  validateThreats(threats);
  return edgeCostImpl(a, b, threats, config);
}

// ---- graph --------------------------------------------------------------------------------------

std::vector<std::pair<Vec2, Vec2>> Graph::voronoiSegments() const {
  std::vector<std::pair<Vec2, Vec2>> out;
  for (const auto& e : edges) {
    if (e.voronoi) {
      out.emplace_back(nodes.at(e.a), nodes.at(e.b));
    }
  }
  return out;
}

Graph buildGraph(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target,
                 const PlannerConfig& config) {
  validateInputs(threats, start, target, config);
  Graph g;

  // Clipping box [m].
  Vec2 lo = start.cwiseMin(target);
  Vec2 hi = start.cwiseMax(target);
  for (const auto& t : threats) {
    lo = lo.cwiseMin(t.center - Vec2::Constant(t.radius));
    hi = hi.cwiseMax(t.center + Vec2::Constant(t.radius));
  }
  lo -= Vec2::Constant(config.box_margin);
  hi += Vec2::Constant(config.box_margin);
  requireFinite(lo, "clipping box corner");
  requireFinite(hi, "clipping box corner");
  g.box_min = lo;
  g.box_max = hi;

  const std::vector<Site> sites = makeSites(threats);
  g.sites = static_cast<int>(sites.size());

  // Clipped Voronoi edges as raw end points (merged into nodes below).
  std::vector<RawPoint> raw;
  struct RawEdge {
    int a, b;           // raw point indices
    int site_a, site_b; // threat indices
  };
  std::vector<RawEdge> raw_edges;
  if (sites.size() >= 2) {
    namespace bp = boost::polygon;
    std::vector<bp::point_data<int>> points;
    points.reserve(sites.size());
    for (const auto& s : sites) {
      points.emplace_back(static_cast<int>(s.ix), static_cast<int>(s.iy));
    }
    bp::voronoi_diagram<double> vd;
    bp::construct_voronoi(points.begin(), points.end(), &vd);

    std::vector<Vec2> vpos(vd.num_vertices());
    for (std::size_t i = 0; i < vd.num_vertices(); ++i) {
      vpos[i] = vertexPosition(vd.vertices()[i], sites);
    }
    const auto* vbase = vd.vertices().empty() ? nullptr : &vd.vertices()[0];

    for (const auto& e : vd.edges()) {
      if (e.twin() < &e) {
        continue; // each edge once
      }
      const Site& sp = sites[e.cell()->source_index()];
      const Site& sq = sites[e.twin()->cell()->source_index()];
      // Every edge is a piece of the exact bisector of its two sites: o + t dir, t in [ta, tb].
      // The half-edge runs from vertex0 to vertex1 with its own site sp on the left, i.e. along
      // dir = perp(sq - sp); a missing vertex is at infinity.
      const Vec2 o = 0.5 * (sp.p + sq.p);
      const Vec2 dir = perp(sq.p - sp.p).normalized();
      const auto* v0 = e.vertex0();
      const auto* v1 = e.vertex1();
      const Vec2* p0 = v0 != nullptr ? &vpos[v0 - vbase] : nullptr;
      const Vec2* p1 = v1 != nullptr ? &vpos[v1 - vbase] : nullptr;
      double ta = p0 != nullptr ? (*p0 - o).dot(dir) : -kInf;
      double tb = p1 != nullptr ? (*p1 - o).dot(dir) : kInf;
      if (ta > tb) { // only a (numerically) tiny finite edge can come out reversed
        std::swap(ta, tb);
        std::swap(p0, p1);
      }
      Clipped c{};
      if (!clipToBox(o, dir, ta, tb, lo, hi, &c)) {
        continue; // wholly outside
      }
      // Unclipped ends are the vertices themselves (so the edges of a vertex share its node);
      // clipped ends lie exactly on the box side.
      const Vec2 pa = c.side0 == kNone ? *p0 : snapToSide(o + c.t0 * dir, c.side0, lo, hi);
      const Vec2 pb = c.side1 == kNone ? *p1 : snapToSide(o + c.t1 * dir, c.side1, lo, hi);
      if ((pb - pa).norm() < kNodeMergeDistance) {
        continue; // touches the box in a point
      }
      const int ia = static_cast<int>(raw.size());
      raw.push_back(RawPoint{pa, c.side0 != kNone, true});
      raw.push_back(RawPoint{pb, c.side1 != kNone, true});
      raw_edges.push_back(RawEdge{ia, ia + 1, sp.threat, sq.threat});
    }
  }

  const bool have_voronoi = !raw_edges.empty();
  if (have_voronoi && config.boundary_edges) {
    raw.push_back(RawPoint{lo, true, false});
    raw.push_back(RawPoint{Vec2(hi.x(), lo.y()), true, false});
    raw.push_back(RawPoint{hi, true, false});
    raw.push_back(RawPoint{Vec2(lo.x(), hi.y()), true, false});
  }

  std::vector<RawPoint> nodes;
  const std::vector<int> node_of = mergePoints(raw, &nodes);
  for (const auto& n : nodes) {
    g.nodes.push_back(n.p);
  }
  for (const auto& re : raw_edges) {
    const int a = node_of[re.a];
    const int b = node_of[re.b];
    if (a != b) {
      g.edges.push_back(Graph::Edge{a, b, re.site_a, re.site_b, true, false});
    }
  }

  if (have_voronoi && config.boundary_edges) {
    // Box sides: boundary nodes in counter-clockwise order, consecutive ones joined.
    std::vector<std::pair<double, int>> ring;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Vec2& q = nodes[i].p;
      const double to_side = std::min({q.x() - lo.x(), hi.x() - q.x(), q.y() - lo.y(), hi.y() - q.y()});
      if (nodes[i].on_boundary || to_side < kNodeMergeDistance) { // clip points, corners, vertices on a side
        ring.emplace_back(perimeterPosition(nodes[i].p, lo, hi), static_cast<int>(i));
      }
    }
    std::sort(ring.begin(), ring.end());
    for (std::size_t i = 0; ring.size() >= 2 && i < ring.size(); ++i) {
      const int a = ring[i].second;
      const int b = ring[(i + 1) % ring.size()].second;
      if (a != b && !(ring.size() == 2 && i == 1)) {
        g.edges.push_back(Graph::Edge{a, b, -1, -1, false, true});
      }
    }
  }

  // Start and target, joined to their `links` nearest linkable nodes.
  std::vector<int> candidates;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].linkable) {
      candidates.push_back(static_cast<int>(i));
    }
  }
  g.start = static_cast<int>(g.nodes.size());
  g.nodes.push_back(start);
  g.target = static_cast<int>(g.nodes.size());
  g.nodes.push_back(target);
  if (candidates.empty()) {
    g.edges.push_back(Graph::Edge{g.start, g.target, -1, -1, false, false});
    return g;
  }
  const std::size_t n_links = std::min(candidates.size(), static_cast<std::size_t>(config.links));
  for (const int end : {g.start, g.target}) {
    const Vec2 p = g.nodes[end];
    std::vector<int> nearest = candidates;
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(n_links), nearest.end(),
                      [&](int a, int b) {
                        const double da = (g.nodes[a] - p).squaredNorm();
                        const double db = (g.nodes[b] - p).squaredNorm();
                        return da < db || (da == db && a < b);
                      });
    for (std::size_t i = 0; i < n_links; ++i) {
      g.edges.push_back(Graph::Edge{end, nearest[i], -1, -1, false, false});
    }
  }
  return g;
}

// ---- route --------------------------------------------------------------------------------------

Route shortestRoute(const Graph& graph, const std::vector<Threat>& threats, const PlannerConfig& config) {
  validate(config);
  validateThreats(threats);
  const int n = static_cast<int>(graph.nodes.size());
  if (graph.start < 0 || graph.start >= n || graph.target < 0 || graph.target >= n) {
    throw std::invalid_argument("swarmnet planner: graph start/target node index out of range");
  }
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    requireFinite(graph.nodes[i], "graph node " + std::to_string(i));
  }

  using BGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                       boost::property<boost::edge_weight_t, PathKey>>;
  using Vertex = boost::graph_traits<BGraph>::vertex_descriptor;
  BGraph bg(static_cast<std::size_t>(n));
  for (const auto& e : graph.edges) {
    if (e.a < 0 || e.a >= n || e.b < 0 || e.b >= n) {
      throw std::invalid_argument("swarmnet planner: graph edge node index out of range");
    }
    const EdgeCost c = edgeCostImpl(graph.nodes[e.a], graph.nodes[e.b], threats, config);
    const PathKey w{config.mode == CostMode::Safe ? c.intrusion : 0.0, c.total};
    boost::add_edge(static_cast<Vertex>(e.a), static_cast<Vertex>(e.b), w, bg);
  }

  std::vector<Vertex> pred(static_cast<std::size_t>(n));
  std::vector<PathKey> dist(static_cast<std::size_t>(n));
  const auto index = boost::get(boost::vertex_index, bg);
  const PathKey inf{kInf, kInf};
  boost::dijkstra_shortest_paths(bg, static_cast<Vertex>(graph.start),
                                 boost::make_iterator_property_map(pred.begin(), index),
                                 boost::make_iterator_property_map(dist.begin(), index),
                                 boost::get(boost::edge_weight, bg), index, PathKeyLess{}, PathKeyPlus{}, inf,
                                 PathKey{}, boost::default_dijkstra_visitor());

  Route r;
  r.k = config.k;
  r.mode = config.mode;
  if (!(dist[graph.target].cost < kInf)) {
    return r; // unreachable
  }
  for (Vertex v = static_cast<Vertex>(graph.target);; v = pred[v]) {
    r.nodes.push_back(static_cast<int>(v));
    if (v == static_cast<Vertex>(graph.start) || static_cast<int>(r.nodes.size()) > n) {
      break;
    }
  }
  std::reverse(r.nodes.begin(), r.nodes.end());
  if (r.nodes.front() != graph.start) { // cannot happen: broken predecessors
    r.nodes.clear();
    return r;
  }

  r.found = true;
  r.min_clearance = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    r.waypoints.push_back(graph.nodes[r.nodes[i]]);
  }
  if (r.waypoints.size() == 1) {
    for (std::size_t j = 0; j < threats.size(); ++j) {
      const double cl = (r.waypoints[0] - threats[j].center).norm() - threats[j].radius;
      if (cl < r.min_clearance) {
        r.min_clearance = cl;
        r.closest_threat = static_cast<int>(j);
      }
    }
  }
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
    const Vec2& a = r.waypoints[i];
    const Vec2& b = r.waypoints[i + 1];
    const EdgeCost c = edgeCostImpl(a, b, threats, config);
    r.cost += c.total;
    r.length += c.length;
    r.threat_cost += c.threat;
    r.penalty += c.penalty;
    r.intrusion += c.intrusion;
    for (std::size_t j = 0; j < threats.size(); ++j) {
      const double cl = pointSegmentDistance(threats[j].center, a, b) - threats[j].radius;
      if (cl < r.min_clearance) {
        r.min_clearance = cl;
        r.closest_threat = static_cast<int>(j);
      }
    }
  }
  return r;
}

Route plan(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config) {
  return shortestRoute(buildGraph(threats, start, target, config), threats, config);
}

std::string toJson(const Route& route) {
  nlohmann::json j;
  nlohmann::json wps = nlohmann::json::array();
  for (const auto& w : route.waypoints) {
    wps.push_back({w.x(), w.y()});
  }
  j["waypoints"] = std::move(wps);
  j["cost"] = route.cost;
  j["length"] = route.length;
  j["threat_cost"] = route.threat_cost;
  j["k"] = route.k;
  j["mode"] = toString(route.mode);
  j["found"] = route.found;
  j["penalty"] = route.penalty;
  j["intrusion"] = route.intrusion;
  j["min_clearance"] = route.min_clearance;
  j["closest_threat"] = route.closest_threat;
  return j.dump(); // one line; nlohmann prints the shortest text that round-trips each double
}

std::uint32_t routeVersion(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target,
                           const PlannerConfig& config) {
  Fnv1a h;
  h.u64(threats.size());
  for (const auto& t : threats) {
    h.vec(t.center);
    h.f64(t.radius);
  }
  h.vec(start);
  h.vec(target);
  h.f64(config.k);
  h.u64(config.mode == CostMode::Paper ? 0u : 1u);
  h.f64(config.clearance);
  h.f64(config.safe_penalty);
  h.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(config.links)));
  h.f64(config.box_margin);
  h.u64(config.boundary_edges ? 1u : 0u);
  return h.h == 0 ? 1u : h.h;
}

// ---- RoutePlanner -------------------------------------------------------------------------------

void RoutePlanner::setThreats(std::vector<Threat> threats) { threats_ = std::move(threats); }
void RoutePlanner::setStart(const Vec2& start) { start_ = start; }
void RoutePlanner::setTarget(const Vec2& target) { target_ = target; }
void RoutePlanner::setConfig(const PlannerConfig& config) { config_ = config; }

void RoutePlanner::setMission(const Scenario& s) {
  setThreats(s.threats);
  setStart(swarmStart(s));
  setTarget(s.target);
  setConfig(PlannerConfig::from(s.planner));
}

bool RoutePlanner::update() {
  if (planned_ && sameThreats(threats_, planned_threats_) && sameBits(start_, planned_start_) &&
      sameBits(target_, planned_target_) && sameConfig(config_, planned_config_)) {
    return false;
  }
  Graph graph = buildGraph(threats_, start_, target_, config_); // throws: state unchanged
  Route route = shortestRoute(graph, threats_, config_);
  graph_ = std::move(graph);
  route_ = std::move(route);
  version_ = routeVersion(threats_, start_, target_, config_);
  planned_threats_ = threats_;
  planned_start_ = start_;
  planned_target_ = target_;
  planned_config_ = config_;
  planned_ = true;
  return true;
}

} // namespace swarmnet::planner
