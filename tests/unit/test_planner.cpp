// Unit tests of the top-level planner core (cost, graph, search, sweep, route I/O).
// Reference computations here are written out independently of the library on purpose: the cost
// formulas, a brute-force Voronoi diagram (empty circumcircles), Bellman-Ford, Floyd-Warshall and
// exhaustive search.
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/planner/sweep.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

using swarmnet::CostMode;
using swarmnet::Threat;
using swarmnet::Vec2;
using namespace swarmnet::planner;

namespace {

constexpr double kTol = 1e-6; // [m] geometric tolerance of the Voronoi checks
constexpr double kInf = std::numeric_limits<double>::infinity();

const char* kPaperFile = SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml";

bool relEq(double a, double b, double rel = 1e-9) {
  return std::fabs(a - b) <= rel * std::max({1.0, std::fabs(a), std::fabs(b)});
}

// ---- independent reference formulas ----

double refDist(const Vec2& p, const Vec2& q) { return std::hypot(p.x() - q.x(), p.y() - q.y()); }

double refMeanRadius(const std::vector<Threat>& threats) {
  if (threats.empty()) {
    return 1.0;
  }
  double s = 0.0;
  for (const auto& t : threats) {
    s += t.radius;
  }
  return s > 0.0 ? s / static_cast<double>(threats.size()) : 1.0;
}

double refScale(const PlannerConfig& c, const std::vector<Threat>& threats) {
  return c.length_scale > 0.0 ? c.length_scale : refMeanRadius(threats);
}

/// eq. 4 in units of s, written out again: (L/s)/10 * sum_j sum_{f in 1/6, 1/2, 5/6} (s/max(d, 1e-3))^4.
double refThreat(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, double s) {
  const double L = refDist(a, b);
  double sum = 0.0;
  for (const auto& t : threats) {
    for (double f : {1.0 / 6.0, 0.5, 5.0 / 6.0}) {
      const double x = a.x() + f * (b.x() - a.x());
      const double y = a.y() + f * (b.y() - a.y());
      const double d = std::max(std::hypot(x - t.center.x(), y - t.center.y()), 1e-3);
      sum += std::pow(s / d, 4);
    }
  }
  return L / s / 10.0 * sum;
}

/// Chord of segment [a, b] inside the open disc (c, r), by projection (the library solves a quadratic).
double refChord(const Vec2& a, const Vec2& b, const Vec2& c, double r) {
  const double L = refDist(a, b);
  if (L == 0.0 || r <= 0.0) {
    return 0.0;
  }
  const double ux = (b.x() - a.x()) / L, uy = (b.y() - a.y()) / L;
  const double s0 = (c.x() - a.x()) * ux + (c.y() - a.y()) * uy; // arc length of the foot point
  const double h2 = std::pow((c.x() - a.x()) * uy - (c.y() - a.y()) * ux, 2); // squared distance to the line
  if (h2 >= r * r) {
    return 0.0;
  }
  const double half = std::sqrt(r * r - h2);
  return std::max(0.0, std::min(L, s0 + half) - std::max(0.0, s0 - half));
}

double refSegDist(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double L2 = std::pow(b.x() - a.x(), 2) + std::pow(b.y() - a.y(), 2);
  double t = L2 > 0 ? ((p.x() - a.x()) * (b.x() - a.x()) + (p.y() - a.y()) * (b.y() - a.y())) / L2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  return std::hypot(a.x() + t * (b.x() - a.x()) - p.x(), a.y() + t * (b.y() - a.y()) - p.y());
}

struct RefCost {
  double violation = 0, total = 0, length = 0, threat = 0, intrusion = 0;
};

/// eq. 6 (and Safe mode's constraint metres) written out again.
RefCost refEdge(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& c) {
  const double s = refScale(c, threats);
  RefCost r;
  r.length = refDist(a, b);
  r.threat = refThreat(a, b, threats, s);
  for (const auto& t : threats) {
    r.intrusion += refChord(a, b, t.center, t.radius);
    if (c.mode == CostMode::Safe) {
      r.violation += refChord(a, b, t.center, t.radius + c.clearance);
    }
  }
  r.total = c.k * r.threat + (1.0 - c.k) * r.length / s;
  return r;
}

RefCost refPolyline(const std::vector<Vec2>& w, const std::vector<Threat>& threats, const PlannerConfig& c) {
  RefCost s;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const RefCost e = refEdge(w[i], w[i + 1], threats, c);
    s.violation += e.violation;
    s.total += e.total;
    s.length += e.length;
    s.threat += e.threat;
    s.intrusion += e.intrusion;
  }
  return s;
}

RefCost plus(const RefCost& a, const RefCost& b) {
  return RefCost{a.violation + b.violation, a.total + b.total, a.length + b.length, a.threat + b.threat,
                 a.intrusion + b.intrusion};
}

/// Safe mode: violation first (with a rounding tolerance), then cost; Paper: cost only.
bool better(const RefCost& a, const RefCost& b, CostMode m) {
  if (m == CostMode::Safe && std::fabs(a.violation - b.violation) > 1e-9 * std::max(1.0, b.violation)) {
    return a.violation < b.violation;
  }
  return a.total < b.total;
}

/// An undirected weighted graph for the reference searches.
struct RefGraph {
  int n = 0, start = -1, target = -1;
  struct E {
    int a, b;
    RefCost w;
  };
  std::vector<E> edges;
};

RefGraph refGraphOf(const Graph& g, const std::vector<Threat>& threats, const PlannerConfig& c) {
  RefGraph r;
  r.n = static_cast<int>(g.nodes.size());
  r.start = g.start;
  r.target = g.target;
  for (const auto& e : g.edges) {
    r.edges.push_back({e.a, e.b, refEdge(g.nodes[e.a], g.nodes[e.b], threats, c)});
  }
  return r;
}

/// Best route key by Bellman-Ford (n - 1 rounds of relaxing every edge both ways).
bool bellmanFordBest(const RefGraph& g, CostMode m, RefCost* best) {
  std::vector<RefCost> d(g.n, RefCost{kInf, kInf, 0, 0, 0});
  d[g.start] = RefCost{};
  for (int round = 0; round + 1 < g.n; ++round) {
    bool changed = false;
    for (const auto& e : g.edges) {
      for (int dir = 0; dir < 2; ++dir) {
        const int u = dir == 0 ? e.a : e.b, v = dir == 0 ? e.b : e.a;
        if (!std::isfinite(d[u].total)) {
          continue;
        }
        const RefCost via = plus(d[u], e.w);
        if (!std::isfinite(d[v].total) || better(via, d[v], m)) {
          d[v] = via;
          changed = true;
        }
      }
    }
    if (!changed) {
      break;
    }
  }
  *best = d[g.target];
  return std::isfinite(best->total);
}

/// Best route key by Floyd-Warshall.
bool floydBest(const RefGraph& g, CostMode m, RefCost* best) {
  std::vector<std::vector<RefCost>> d(g.n, std::vector<RefCost>(g.n, RefCost{kInf, kInf, 0, 0, 0}));
  for (int i = 0; i < g.n; ++i) {
    d[i][i] = RefCost{};
  }
  for (const auto& e : g.edges) {
    if (!std::isfinite(d[e.a][e.b].total) || better(e.w, d[e.a][e.b], m)) {
      d[e.a][e.b] = d[e.b][e.a] = e.w;
    }
  }
  for (int k = 0; k < g.n; ++k) {
    for (int i = 0; i < g.n; ++i) {
      for (int j = 0; j < g.n; ++j) {
        if (std::isfinite(d[i][k].total) && std::isfinite(d[k][j].total)) {
          const RefCost via = plus(d[i][k], d[k][j]);
          if (!std::isfinite(d[i][j].total) || better(via, d[i][j], m)) {
            d[i][j] = via;
          }
        }
      }
    }
  }
  *best = d[g.start][g.target];
  return std::isfinite(best->total);
}

/// Best route key by exhaustive simple-path DFS.
bool exhaustiveBest(const RefGraph& g, CostMode m, RefCost* best) {
  std::vector<std::vector<std::pair<int, RefCost>>> adj(g.n);
  for (const auto& e : g.edges) {
    adj[e.a].push_back({e.b, e.w});
    adj[e.b].push_back({e.a, e.w});
  }
  std::vector<bool> used(g.n, false);
  bool found = false;
  std::function<void(int, RefCost)> dfs = [&](int u, RefCost acc) {
    if (u == g.target) {
      if (!found || better(acc, *best, m)) {
        *best = acc;
        found = true;
      }
      return;
    }
    used[u] = true;
    for (const auto& [v, w] : adj[u]) {
      if (!used[v]) {
        dfs(v, plus(acc, w));
      }
    }
    used[u] = false;
  };
  dfs(g.start, RefCost{});
  return found;
}

/// The paper's graph built independently: Voronoi vertices as the circumcentres of the site
/// triples whose circumcircle holds no other site (brute force, O(n^4)), finite edges between the
/// circumcentres of two such triangles that share two sites, start and target to their 3 nearest
/// vertices. Infinite edges are left out: in the paper's graph they end at clip points that nothing
/// else joins, so no route uses them.
struct RefVoronoi {
  std::vector<Vec2> vertices;
  std::vector<std::pair<int, int>> edges; ///< vertex indices
};

RefVoronoi refVoronoi(const std::vector<Threat>& threats) {
  std::vector<Vec2> sites;
  for (const auto& t : threats) {
    if (std::none_of(sites.begin(), sites.end(), [&](const Vec2& s) { return s == t.center; })) {
      sites.push_back(t.center);
    }
  }
  const int n = static_cast<int>(sites.size());
  struct Tri {
    int i, j, k;
    int vertex;
  };
  std::vector<Tri> tris;
  RefVoronoi out;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        const Vec2 a = sites[i], b = sites[j], c = sites[k];
        const double d = 2.0 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
        if (std::fabs(d) < 1e-9) {
          continue; // collinear
        }
        const double b2 = (b - a).squaredNorm(), c2 = (c - a).squaredNorm();
        const Vec2 u = a + Vec2(((c.y() - a.y()) * b2 - (b.y() - a.y()) * c2) / d, ((b.x() - a.x()) * c2 - (c.x() - a.x()) * b2) / d);
        const double R = refDist(u, a);
        bool empty = true;
        for (int m = 0; m < n && empty; ++m) {
          if (m != i && m != j && m != k && refDist(u, sites[m]) < R - 1e-7 * std::max(1.0, R)) {
            empty = false;
          }
        }
        if (!empty) {
          continue;
        }
        int v = -1;
        for (std::size_t q = 0; q < out.vertices.size(); ++q) {
          if (refDist(out.vertices[q], u) < 1e-6) {
            v = static_cast<int>(q);
          }
        }
        if (v < 0) {
          v = static_cast<int>(out.vertices.size());
          out.vertices.push_back(u);
        }
        tris.push_back({i, j, k, v});
      }
    }
  }
  auto shares = [](const Tri& s, const Tri& t) {
    int common = 0;
    for (int a : {s.i, s.j, s.k}) {
      for (int b : {t.i, t.j, t.k}) {
        common += a == b ? 1 : 0;
      }
    }
    return common == 2;
  };
  std::set<std::pair<int, int>> seen;
  for (std::size_t p = 0; p < tris.size(); ++p) {
    for (std::size_t q = p + 1; q < tris.size(); ++q) {
      const int a = tris[p].vertex, b = tris[q].vertex;
      if (a != b && shares(tris[p], tris[q]) && seen.insert({std::min(a, b), std::max(a, b)}).second) {
        out.edges.push_back({a, b});
      }
    }
  }
  return out;
}

/// The minimum route key of the independently built paper graph (Floyd-Warshall).
bool refPaperBest(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& c,
                  RefCost* best) {
  const RefVoronoi v = refVoronoi(threats);
  RefGraph g;
  const int nv = static_cast<int>(v.vertices.size());
  g.n = nv + 2;
  g.start = nv;
  g.target = nv + 1;
  std::vector<Vec2> pos = v.vertices;
  pos.push_back(start);
  pos.push_back(target);
  for (const auto& [a, b] : v.edges) {
    g.edges.push_back({a, b, refEdge(pos[a], pos[b], threats, c)});
  }
  for (const int end : {g.start, g.target}) {
    std::vector<int> order(nv);
    for (int i = 0; i < nv; ++i) {
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) { return refDist(pos[a], pos[end]) < refDist(pos[b], pos[end]); });
    for (int i = 0; i < std::min(3, nv); ++i) {
      g.edges.push_back({end, order[i], refEdge(pos[end], pos[order[i]], threats, c)});
    }
  }
  return floydBest(g, c.mode, best);
}

bool hasEdge(const Graph& g, int a, int b) {
  return std::any_of(g.edges.begin(), g.edges.end(),
                     [&](const Graph::Edge& e) { return (e.a == a && e.b == b) || (e.a == b && e.b == a); });
}

/// Everything in the route and graph is finite; the route is a path of the graph from start to target.
void checkWellFormed(const Graph& g, const Route& r) {
  for (const auto& p : g.nodes) {
    REQUIRE(swarmnet::isFinite(p));
  }
  REQUIRE(g.kinds.size() == g.nodes.size());
  REQUIRE(r.found);
  REQUIRE(r.nodes.size() == r.waypoints.size());
  REQUIRE(r.nodes.size() >= 2);
  REQUIRE(r.nodes.front() == g.start);
  REQUIRE(r.nodes.back() == g.target);
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    REQUIRE(r.waypoints[i] == g.nodes[r.nodes[i]]);
    if (i + 1 < r.nodes.size()) {
      REQUIRE(hasEdge(g, r.nodes[i], r.nodes[i + 1]));
    }
  }
  for (double v : {r.cost, r.length, r.fuel_cost, r.threat_cost, r.violation, r.intrusion, r.min_clearance, r.length_scale}) {
    REQUIRE(std::isfinite(v));
  }
}

/// Route totals equal the formulas re-evaluated on its waypoints.
void checkRouteCost(const Route& r, const std::vector<Threat>& threats, const PlannerConfig& c) {
  const RefCost s = refPolyline(r.waypoints, threats, c);
  CHECK(relEq(r.cost, s.total));
  CHECK(relEq(r.length, s.length));
  CHECK(relEq(r.threat_cost, s.threat));
  CHECK(relEq(r.violation, s.violation));
  CHECK(relEq(r.intrusion, s.intrusion));
  CHECK(relEq(r.length_scale, refScale(c, threats)));
  CHECK(relEq(r.fuel_cost, s.length / r.length_scale));
  CHECK(r.cost == Approx(c.k * r.threat_cost + (1.0 - c.k) * r.fuel_cost).epsilon(1e-12));
}

/// Voronoi property of every Voronoi edge, plus: nodes distinct, inside the box; and every Gabriel
/// pair of sites (midpoint closer to them than to any other site) has an edge through the midpoint.
void checkVoronoi(const Graph& g, const std::vector<Threat>& threats) {
  int n_voronoi = 0;
  for (const auto& e : g.edges) {
    if (!e.voronoi()) {
      CHECK(e.site_a == -1);
      CHECK(e.site_b == -1);
      continue;
    }
    ++n_voronoi;
    REQUIRE(e.site_a >= 0);
    REQUIRE(e.site_b >= 0);
    REQUIRE(e.site_a < static_cast<int>(threats.size()));
    REQUIRE(e.site_b < static_cast<int>(threats.size()));
    const Vec2 ca = threats[e.site_a].center;
    const Vec2 cb = threats[e.site_b].center;
    REQUIRE(ca != cb);
    const Vec2 pa = g.nodes[e.a];
    const Vec2 pb = g.nodes[e.b];
    const Vec2 mid = 0.5 * (pa + pb);
    for (const Vec2& p : {pa, pb, mid}) {
      INFO("edge sites " << e.site_a << "," << e.site_b << " point " << p.x() << "," << p.y());
      const double da = refDist(p, ca);
      const double db = refDist(p, cb);
      CHECK(std::fabs(da - db) <= kTol * std::max(1.0, da));
      for (const auto& t : threats) {
        CHECK(refDist(p, t.center) >= da - kTol * std::max(1.0, da));
      }
      CHECK(p.x() >= g.box_min.x() - 1e-9);
      CHECK(p.y() >= g.box_min.y() - 1e-9);
      CHECK(p.x() <= g.box_max.x() + 1e-9);
      CHECK(p.y() <= g.box_max.y() + 1e-9);
    }
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    for (std::size_t j = i + 1; j < g.nodes.size(); ++j) {
      if (static_cast<int>(i) != g.start && static_cast<int>(i) != g.target && static_cast<int>(j) != g.start &&
          static_cast<int>(j) != g.target) {
        CHECK(refDist(g.nodes[i], g.nodes[j]) >= 1e-9);
      }
    }
  }
  std::vector<int> rep(threats.size());
  for (std::size_t i = 0; i < threats.size(); ++i) {
    rep[i] = static_cast<int>(i);
    for (std::size_t j = 0; j < i; ++j) {
      if (threats[j].center == threats[i].center) {
        rep[i] = rep[j];
        break;
      }
    }
  }
  for (std::size_t i = 0; i < threats.size(); ++i) {
    for (std::size_t j = i + 1; j < threats.size(); ++j) {
      if (rep[i] != static_cast<int>(i) || rep[j] != static_cast<int>(j)) {
        continue;
      }
      const Vec2 m = 0.5 * (threats[i].center + threats[j].center);
      const double r = refDist(m, threats[i].center);
      bool gabriel = true;
      for (std::size_t k = 0; k < threats.size(); ++k) {
        if (rep[k] != static_cast<int>(i) && rep[k] != static_cast<int>(j) && refDist(m, threats[k].center) < r + 1e-3) {
          gabriel = false;
        }
      }
      if (!gabriel) {
        continue;
      }
      bool on_edge = false;
      for (const auto& e : g.edges) {
        const bool pair = (e.site_a == static_cast<int>(i) && e.site_b == static_cast<int>(j)) ||
                          (e.site_a == static_cast<int>(j) && e.site_b == static_cast<int>(i));
        if (e.voronoi() && pair && refSegDist(m, g.nodes[e.a], g.nodes[e.b]) <= kTol) {
          on_edge = true;
        }
      }
      INFO("Gabriel pair " << i << "," << j);
      CHECK(on_edge);
    }
  }
  if (g.sites >= 2) {
    CHECK(n_voronoi >= 1);
  } else {
    CHECK(n_voronoi == 0);
  }
}

std::vector<Threat> randomThreats(unsigned seed, int n, double extent = 100.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-extent, extent);
  std::uniform_real_distribution<double> rad(2.0, 15.0);
  std::vector<Threat> t;
  for (int i = 0; i < n; ++i) {
    t.push_back(Threat{Vec2(pos(rng), pos(rng)), rad(rng)});
  }
  return t;
}

/// A field like swarm-scenario's: a jittered lattice of spacing 60 m (radius 8-15 m) with holes.
std::vector<Threat> latticeField(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-15.0, 15.0), rad(8.0, 15.0), coin(0.0, 1.0);
  const int side = static_cast<int>(std::ceil(std::sqrt(n / 0.8)));
  std::vector<Threat> t;
  for (int i = 0; i < side && static_cast<int>(t.size()) < n; ++i) {
    for (int j = 0; j < side && static_cast<int>(t.size()) < n; ++j) {
      if (coin(rng) < 0.8) {
        t.push_back(Threat{Vec2(60.0 * i + jitter(rng), 60.0 * j + jitter(rng)), rad(rng)});
      }
    }
  }
  return t;
}

struct Paper {
  std::vector<Threat> threats;
  Vec2 start;
  Vec2 target;
  swarmnet::PlannerParams params;
};

Paper loadPaper() {
  const swarmnet::Scenario s = swarmnet::loadScenarioFile(kPaperFile);
  return Paper{s.threats, swarmnet::swarmStart(s), s.target, s.planner};
}

PlannerConfig config(CostMode mode, double k = 0.5) {
  PlannerConfig c;
  c.mode = mode;
  c.k = k;
  return c;
}

/// Clearance of a polyline from every disc, recomputed.
double refClearance(const std::vector<Vec2>& w, const std::vector<Threat>& threats) {
  double m = kInf;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    for (const auto& t : threats) {
      m = std::min(m, refSegDist(t.center, w[i], w[i + 1]) - t.radius);
    }
  }
  return m;
}

} // namespace

// ---- costs ----------------------------------------------------------------------------------------

TEST_CASE("threatCost: eq. 4 by hand, in units of the length scale", "[planner][cost]") {
  // s = 1 m: edge (0,0)-(6,0), L = 6; samples (1,0), (3,0), (5,0); threat at (3,4):
  // d^2 = 20, 16, 20 -> 1/d^4 = 1/400, 1/256, 1/400 -> sum = 0.00890625; * L/10 = 0.00534375.
  const std::vector<Threat> one{{Vec2(3, 4), 1.0}};
  CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), one, 1.0) == Approx(0.00534375).epsilon(1e-14));
  CHECK(threatCost(Vec2(6, 0), Vec2(0, 0), one, 1.0) == Approx(0.00534375).epsilon(1e-14)); // reversed
  // In units of s: L' = L/s, d' = d/s, so J_threat scales as s^3.
  for (double s : {0.5, 2.0, 12.5}) {
    CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), one, s) == Approx(0.00534375 * s * s * s).epsilon(1e-13));
  }
  // A mirror threat doubles it; the radius plays no part.
  const std::vector<Threat> two{{Vec2(3, 4), 1.0}, {Vec2(3, -4), 7.0}};
  CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), two, 1.0) == Approx(2 * 0.00534375).epsilon(1e-14));
  // Edge (-10,0)-(10,0), L = 20, threat (0,3), s = 2: samples at x = -20/3, 0, 20/3.
  const double side = 400.0 / 9.0 + 9.0; // d^2 at x = +-20/3
  CHECK(threatCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 2.0}}, 2.0) ==
        Approx(10.0 / 10.0 * 16.0 * (2.0 / (side * side) + 1.0 / 81.0)).epsilon(1e-14));
  CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), {}, 1.0) == 0.0);
  CHECK(threatCost(Vec2(1, 1), Vec2(1, 1), one, 1.0) == 0.0);
  // A sample on a centre: d floored at 1 mm (1/d^4 = 1e12 at s = 1), finite.
  const double v = threatCost(Vec2(0, 0), Vec2(6, 0), {{Vec2(3, 0), 1.0}}, 1.0);
  CHECK(std::isfinite(v));
  CHECK(v == Approx(0.6 * (1.0 / 16 + 1e12 + 1.0 / 16)).epsilon(1e-14));
  CHECK(kThreatDistanceFloor == 1e-3);
  CHECK_THROWS_AS(threatCost(Vec2(std::nan(""), 0), Vec2(6, 0), one, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(threatCost(Vec2(0, 0), Vec2(6, 0), one, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(threatCost(Vec2(0, 0), Vec2(6, 0), one, -1.0), std::invalid_argument);
}

TEST_CASE("edgeCost: eq. 6 in units of s, the default s, Safe mode's constraint metres", "[planner][cost]") {
  const std::vector<Threat> one{{Vec2(3, 4), 1.0}};
  const Vec2 a(0, 0), b(6, 0);
  for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
    PlannerConfig c = config(m);
    c.length_scale = 2.0;
    const double J = 0.00534375 * 8.0; // s^3
    for (double k : {0.0, 0.5, 1.0}) {
      c.k = k;
      const EdgeCost e = edgeCost(a, b, one, c);
      CHECK(e.length == Approx(6.0).epsilon(1e-15));
      CHECK(e.fuel == Approx(3.0).epsilon(1e-15));
      CHECK(e.threat == Approx(J).epsilon(1e-13));
      CHECK(e.total == Approx(k * J + (1 - k) * 3.0).epsilon(1e-13));
      CHECK(e.intrusion == 0.0);
      CHECK(e.violation == Approx(m == CostMode::Safe ? 6.0 : 0.0).margin(1e-12)); // whole edge within 1 + 10 m
    }
  }
  // length_scale 0: the mean threat radius (here (2 + 4) / 2 = 3 m); no threats: 1 m.
  const std::vector<Threat> t2{{Vec2(0, 3), 2.0}, {Vec2(50, 50), 4.0}};
  CHECK(meanThreatRadius(t2) == 3.0);
  CHECK(meanThreatRadius({}) == 1.0);
  CHECK(resolveLengthScale(PlannerConfig{}, t2) == 3.0);
  PlannerConfig c5;
  c5.length_scale = 5.0;
  CHECK(resolveLengthScale(c5, t2) == 5.0);
  CHECK(edgeCost(a, b, t2, PlannerConfig{}).fuel == Approx(2.0).epsilon(1e-15));
  CHECK(edgeCost(a, b, {}, PlannerConfig{}).fuel == Approx(6.0).epsilon(1e-15));
  // Constraint metres: edge (-10,0)-(10,0), threat (0,3) radius 2, clearance 3 -> grown radius 5,
  // chord 2 sqrt(25 - 9) = 8; outside the radius-2 disc itself: intrusion 0.
  PlannerConfig c = config(CostMode::Safe);
  c.clearance = 3.0;
  EdgeCost e = edgeCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 2.0}}, c);
  CHECK(e.violation == Approx(8.0).epsilon(1e-12));
  CHECK(e.intrusion == 0.0);
  // The constraint never enters the cost.
  CHECK(e.total == Approx(0.5 * e.threat + 0.5 * e.fuel).epsilon(1e-15));
  e = edgeCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 4.0}}, c);
  CHECK(e.intrusion == Approx(2 * std::sqrt(7.0)).epsilon(1e-12));
  CHECK(e.violation == Approx(2 * std::sqrt(40.0)).epsilon(1e-12));
  // Against the reference on random edges.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-60, 60);
  const auto threats = randomThreats(11, 6, 50);
  for (int i = 0; i < 200; ++i) {
    const Vec2 p(u(rng), u(rng)), q(u(rng), u(rng));
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      PlannerConfig cc = config(m, 0.3);
      cc.length_scale = i % 2 == 0 ? 0.0 : 7.0;
      const EdgeCost got = edgeCost(p, q, threats, cc);
      const RefCost ref = refEdge(p, q, threats, cc);
      CHECK(relEq(got.total, ref.total));
      CHECK(relEq(got.violation, ref.violation));
      CHECK(relEq(got.intrusion, ref.intrusion));
      CHECK(relEq(got.threat, ref.threat));
    }
  }
}

TEST_CASE("ThreatField: the bracket holds the exact sum, disc metres are bit-identical", "[planner][cost]") {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const int n = static_cast<int>(seed * seed * 7);
    const auto threats = seed % 2 == 0 ? latticeField(seed, n) : randomThreats(seed, n, 400.0);
    const double s = refMeanRadius(threats);
    const ThreatField field(threats, s);
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> u(-500, 900);
    std::uniform_real_distribution<double> step(-80, 80);
    for (int i = 0; i < 60; ++i) {
      const Vec2 a(u(rng), u(rng));
      const Vec2 b = i % 3 == 0 ? Vec2(u(rng), u(rng)) : a + Vec2(step(rng), step(rng));
      const auto samples = samplePoints(a, b);
      const double exact = threatSumExact(samples, threats, s);
      for (double tol : {1e-3, 0.1, 1.0}) {
        INFO("seed " << seed << " edge " << i << " tol " << tol);
        const auto br = field.threatSum(samples, tol);
        CHECK(br.lo <= exact * (1 + 1e-12));
        CHECK(exact <= br.hi * (1 + 1e-12));
        if (br.exact) {
          CHECK(relEq(br.lo, exact, 1e-12));
        } else {
          CHECK(br.hi - br.lo <= tol * br.lo * (1 + 1e-12));
        }
        CHECK(br.summed <= static_cast<int>(threats.size()));
      }
      for (double grow : {0.0, 10.0}) {
        CHECK(field.lengthInsideDiscs(a, b, grow) == lengthInsideDiscsExact(a, b, threats, grow)); // bit for bit
      }
      std::pair<double, int> loop{std::numeric_limits<double>::max(), -1};
      for (std::size_t j = 0; j < threats.size(); ++j) {
        const double cl = swarmnet::pointSegmentDistance(threats[j].center, a, b) - threats[j].radius;
        if (cl < loop.first) {
          loop = {cl, static_cast<int>(j)};
        }
      }
      CHECK(field.clearance(a, b) == loop);
    }
  }
  // No threats: 0, exact.
  const std::vector<Threat> none;
  const ThreatField empty(none, 1.0);
  const auto br = empty.threatSum(samplePoints(Vec2(0, 0), Vec2(1, 1)), 0.1);
  CHECK(br.exact);
  CHECK(br.hi == 0.0);
  CHECK(empty.lengthInsideDiscs(Vec2(0, 0), Vec2(1, 1), 5.0) == 0.0);
  CHECK(empty.clearance(Vec2(0, 0), Vec2(1, 1)).second == -1);
}

TEST_CASE("PlannerConfig: from() and validation", "[planner]") {
  swarmnet::PlannerParams p;
  p.k = 0.25;
  p.mode = CostMode::Paper;
  p.clearance = 4.0;
  p.length_scale = 7.5;
  const PlannerConfig c = PlannerConfig::from(p);
  CHECK(c.k == 0.25);
  CHECK(c.mode == CostMode::Paper);
  CHECK(c.clearance == 4.0);
  CHECK(c.length_scale == 7.5);
  CHECK(c.links == 3);
  CHECK_FALSE(c.exact);
  CHECK_NOTHROW(validate(c));
  const std::vector<Threat> t{{Vec2(0, 0), 5}};
  auto bad = [&](PlannerConfig b, const std::string& field) {
    try {
      plan(t, Vec2(-20, 0), Vec2(20, 0), b);
      FAIL("no exception for " << field);
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains(field));
    }
  };
  PlannerConfig b;
  b.k = 1.5;
  bad(b, "k = ");
  b = PlannerConfig{};
  b.k = std::nan("");
  bad(b, "k = ");
  b = PlannerConfig{};
  b.length_scale = -1;
  bad(b, "length_scale");
  b.length_scale = std::numeric_limits<double>::infinity();
  bad(b, "length_scale");
  b.length_scale = std::nan("");
  bad(b, "length_scale");
  b = PlannerConfig{};
  b.links = 0;
  bad(b, "links");
  b = PlannerConfig{};
  b.clearance = -1;
  bad(b, "clearance");
  b = PlannerConfig{};
  b.box_margin = -1;
  bad(b, "box_margin");
  b = PlannerConfig{};
  b.cutoff_tolerance = 0;
  bad(b, "cutoff_tolerance");
  b.cutoff_tolerance = 2;
  bad(b, "cutoff_tolerance");
}

// ---- the graph ------------------------------------------------------------------------------------

TEST_CASE("the paper's graph: Voronoi property, start and target on 3 Voronoi vertices, no extras", "[planner][graph]") {
  const Paper p = loadPaper();
  const Graph g = buildGraph(p.threats, p.start, p.target, paperGraph(config(CostMode::Paper)));
  CHECK(g.sites == 10);
  CHECK_FALSE(g.extras);
  checkVoronoi(g, p.threats);
  for (const int end : {g.start, g.target}) {
    int links = 0;
    for (const auto& e : g.edges) {
      if (e.a == end || e.b == end) {
        ++links;
        CHECK(e.kind == EdgeKind::Link);
        CHECK(g.kinds[e.a == end ? e.b : e.a] == NodeKind::Vertex);
      }
      CHECK(e.kind != EdgeKind::Box);
    }
    CHECK(links == 3);
  }
  CHECK(g.nodes[g.start] == p.start);
  CHECK(g.nodes[g.target] == p.target);
  // The extended graph has the box sides and more links.
  const Graph x = buildGraph(p.threats, p.start, p.target, extendedGraph(config(CostMode::Safe)));
  CHECK(x.extras);
  CHECK(std::any_of(x.edges.begin(), x.edges.end(), [](const Graph::Edge& e) { return e.kind == EdgeKind::Box; }));
  CHECK(x.edges.size() > g.edges.size());
}

TEST_CASE("the paper's graph equals a brute-force Voronoi diagram on random fields", "[planner][graph]") {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const int n = 3 + static_cast<int>(seed % 10);
    const auto threats = randomThreats(500 + seed, n);
    INFO("seed " << seed << " n " << n);
    const Vec2 start(-120, -110), target(115, 105);
    const Graph g = buildGraph(threats, start, target, paperGraph(PlannerConfig{}));
    checkVoronoi(g, threats);
    const RefVoronoi ref = refVoronoi(threats);
    REQUIRE(g.vertices == static_cast<int>(ref.vertices.size()));
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      if (g.kinds[i] != NodeKind::Vertex) {
        continue;
      }
      const double nearest = std::accumulate(ref.vertices.begin(), ref.vertices.end(), kInf,
                                             [&](double m, const Vec2& v) { return std::min(m, refDist(v, g.nodes[i])); });
      CHECK(nearest <= 1e-6 * std::max(1.0, g.nodes[i].norm()));
    }
    int finite = 0;
    for (const auto& e : g.edges) {
      finite += e.voronoi() && g.kinds[e.a] == NodeKind::Vertex && g.kinds[e.b] == NodeKind::Vertex ? 1 : 0;
    }
    CHECK(finite == static_cast<int>(ref.edges.size()));
  }
}

TEST_CASE("Voronoi property on random and degenerate threat sets", "[planner][graph]") {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int n = 2 + static_cast<int>(seed % 37);
    const auto threats = randomThreats(seed, n);
    INFO("seed " << seed << " n " << n);
    for (const GraphOptions& o : {paperGraph(PlannerConfig{}), extendedGraph(PlannerConfig{})}) {
      const Graph g = buildGraph(threats, Vec2(-120, -110), Vec2(115, 105), o);
      checkVoronoi(g, threats);
      for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
        const Route r = shortestRoute(g, threats, config(m));
        checkWellFormed(g, r);
        checkRouteCost(r, threats, config(m));
      }
    }
  }
  std::vector<Threat> lattice; // co-circular sites: vertices of degree 4
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      lattice.push_back(Threat{Vec2(20.0 * i, 20.0 * j), 3.0});
    }
  }
  checkVoronoi(buildGraph(lattice, Vec2(-30, -30), Vec2(90, 90), paperGraph(PlannerConfig{})), lattice);
  std::vector<Threat> line;
  for (int i = 0; i < 6; ++i) {
    line.push_back(Threat{Vec2(0.1 + 13.7 * i, -5.3 + 7.9 * i), 2.0});
  }
  checkVoronoi(buildGraph(line, Vec2(-30, 30), Vec2(90, -10), paperGraph(PlannerConfig{})), line);
  auto cluster = randomThreats(99, 12, 0.5);
  for (auto& t : cluster) {
    t.center += Vec2(123456.789, -98765.4321);
    t.radius = 0.01;
  }
  checkVoronoi(buildGraph(cluster, Vec2(123450, -98770), Vec2(123460, -98760), paperGraph(PlannerConfig{})), cluster);
}

// ---- the search -----------------------------------------------------------------------------------

TEST_CASE("shortestRoute equals Bellman-Ford and exhaustive search on small random graphs", "[planner][search]") {
  int unreachable = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(1000 + seed);
    std::uniform_real_distribution<double> u(-50, 50);
    std::uniform_real_distribution<double> coin(0, 1);
    Graph g;
    const int n = 5 + static_cast<int>(seed % 4);
    for (int i = 0; i < n; ++i) {
      g.nodes.emplace_back(u(rng), u(rng));
      g.kinds.push_back(NodeKind::Vertex);
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (coin(rng) < 0.4) {
          g.edges.push_back(Graph::Edge{i, j, -1, -1, EdgeKind::Link});
        }
      }
    }
    g.start = 0;
    g.target = n - 1;
    const auto threats = randomThreats(seed, static_cast<int>(seed % 5), 40);
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      for (bool exact : {true, false}) {
        PlannerConfig c = config(m, 0.5);
        c.exact = exact;
        INFO("seed " << seed << " mode " << swarmnet::toString(m) << " exact " << exact);
        const RefGraph rg = refGraphOf(g, threats, c);
        RefCost bf, ex;
        const bool reachable = bellmanFordBest(rg, m, &bf);
        REQUIRE(exhaustiveBest(rg, m, &ex) == reachable);
        const Route r = shortestRoute(g, threats, c);
        REQUIRE(r.found == reachable);
        if (!reachable) {
          CHECK(r.waypoints.empty());
          ++unreachable;
          continue;
        }
        checkWellFormed(g, r);
        CHECK(relEq(r.cost, bf.total));
        CHECK(relEq(r.cost, ex.total));
        CHECK(relEq(r.violation, bf.violation));
        checkRouteCost(r, threats, c);
      }
    }
  }
  CHECK(unreachable > 0); // the generator does make some disconnected graphs
}

TEST_CASE("Paper mode: the minimum-cost route of the paper's graph, built independently", "[planner][search]") {
  // The route's cost equals the optimum of the brute-force paper graph (refPaperBest), and
  // Bellman-Ford over the planner's own graph.
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const int n = 3 + static_cast<int>(seed % 10);
    const auto threats = randomThreats(700 + seed, n);
    for (double k : {0.0, 0.1, 0.5, 0.9, 1.0}) {
      const PlannerConfig c = config(CostMode::Paper, k);
      const Vec2 start(-130, -90), target(120, 115);
      INFO("seed " << seed << " n " << n << " k " << k);
      const Plan p = planRoute(threats, start, target, c);
      checkWellFormed(p.graph, p.route);
      checkRouteCost(p.route, threats, c);
      CHECK_FALSE(p.graph.extras);
      RefCost ref, bf;
      REQUIRE(refPaperBest(threats, start, target, c, &ref));
      CHECK(relEq(p.route.cost, ref.total));
      REQUIRE(bellmanFordBest(refGraphOf(p.graph, threats, c), c.mode, &bf));
      CHECK(relEq(p.route.cost, bf.total));
    }
  }
}

TEST_CASE("fast mode gives the exact mode's route on random fields", "[planner][search][fast]") {
  int routes = 0;
  for (unsigned seed = 1; seed <= 16; ++seed) {
    const int n = 40 + 30 * static_cast<int>(seed);
    const auto threats = seed % 2 == 0 ? latticeField(seed, n) : randomThreats(seed, n, 60.0 * std::sqrt(n) / 2);
    Vec2 lo = threats[0].center, hi = lo;
    for (const auto& t : threats) {
      lo = lo.cwiseMin(t.center);
      hi = hi.cwiseMax(t.center);
    }
    const Vec2 start = lo - Vec2(40, 30), target = hi + Vec2(35, 45);
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      for (double k : {0.0, 0.05, 0.5, 1.0}) {
        PlannerConfig exact = config(m, k);
        exact.exact = true;
        const Plan ref = planRoute(threats, start, target, exact);
        for (double tol : {0.1, 1.0}) {
          PlannerConfig fast = exact;
          fast.exact = false;
          fast.cutoff_tolerance = tol;
          INFO("seed " << seed << " n " << n << " mode " << swarmnet::toString(m) << " k " << k << " tol " << tol);
          const Plan got = planRoute(threats, start, target, fast);
          REQUIRE(got.route.found == ref.route.found);
          CHECK(got.route.nodes == ref.route.nodes);
          CHECK(got.route.cost == ref.route.cost); // the same edges, the same sums: bit for bit
          CHECK(got.route.exact == false);
          CHECK(got.route.search.exact_edges < got.route.search.edges);
          ++routes;
        }
      }
    }
  }
  CHECK(routes == 16 * 2 * 4 * 2);
}

// ---- Safe mode: the constraint ---------------------------------------------------------------------

TEST_CASE("Safe mode is the paper's cost under the clearance constraint", "[planner][safe]") {
  // On random fields: the Safe route meets the constraint when the graph allows it; among the routes
  // that meet it, it is the cheapest (Bellman-Ford over the same graph with only those edges).
  for (unsigned seed = 1; seed <= 25; ++seed) {
    const auto threats = randomThreats(300 + seed, 4 + static_cast<int>(seed % 9));
    const Vec2 start(-130, -90), target(120, 115);
    PlannerConfig c = config(CostMode::Safe, 0.3);
    c.clearance = 4.0;
    INFO("seed " << seed);
    const Plan p = planRoute(threats, start, target, c);
    checkWellFormed(p.graph, p.route);
    checkRouteCost(p.route, threats, c);
    CHECK(p.route.constrained);
    CHECK(p.route.clearance == 4.0);
    RefGraph rg = refGraphOf(p.graph, threats, c);
    RefCost best;
    REQUIRE(bellmanFordBest(rg, CostMode::Safe, &best));
    CHECK(relEq(p.route.violation, best.violation));
    CHECK(relEq(p.route.cost, best.total));
    if (p.route.violation == 0.0) {
      CHECK(refClearance(p.route.waypoints, threats) >= 4.0 - 1e-9);
      RefGraph feasible = rg;
      feasible.edges.erase(std::remove_if(feasible.edges.begin(), feasible.edges.end(),
                                          [](const RefGraph::E& e) { return e.w.violation > 0.0; }),
                           feasible.edges.end());
      RefCost f;
      REQUIRE(bellmanFordBest(feasible, CostMode::Paper, &f));
      CHECK(relEq(p.route.cost, f.total));
    }
    // Paper mode on the same field never costs more.
    const Route paper = plan(threats, start, target, config(CostMode::Paper, 0.3));
    if (!p.graph.extras) {
      CHECK(paper.cost <= p.route.cost * (1 + 1e-12));
    }
  }
}

TEST_CASE("Safe mode falls back to the extras only when the paper's graph cannot meet the constraint", "[planner][safe]") {
  // Two threats: no Voronoi vertex, the paper's graph is the bisector's clip points and the direct
  // link, which passes 5 m from both discs: inside the 10 m clearance.
  const std::vector<Threat> two{{Vec2(0, 10), 5}, {Vec2(0, -10), 5}};
  const Vec2 s(-50, 0), t(50, 0);
  const Plan paper = planRoute(two, s, t, config(CostMode::Paper));
  CHECK_FALSE(paper.graph.extras);
  CHECK(paper.route.min_clearance == Approx(5.0).epsilon(1e-12));
  const Plan safe = planRoute(two, s, t, config(CostMode::Safe));
  CHECK(safe.graph.extras);
  CHECK(safe.route.violation == 0.0);
  CHECK(safe.route.min_clearance >= 10.0);
  checkWellFormed(safe.graph, safe.route);
  // Without extras: the least violation on the paper's graph, reported as unmet.
  PlannerConfig no_extras = config(CostMode::Safe);
  no_extras.safe_extras = false;
  const Plan unmet = planRoute(two, s, t, no_extras);
  CHECK_FALSE(unmet.graph.extras);
  CHECK(unmet.route.found);
  CHECK(unmet.route.violation > 0.0);
  const auto j = nlohmann::json::parse(toJson(unmet.route));
  CHECK(j["constraint"]["satisfied"] == false);
  CHECK(j["constraint"]["graph"] == "paper");
  // On the paper's scenario the paper's graph suffices.
  const Paper p = loadPaper();
  CHECK_FALSE(planRoute(p.threats, p.start, p.target, config(CostMode::Safe)).graph.extras);
}

// ---- the paper's scenario -------------------------------------------------------------------------

TEST_CASE("paper scenario: k trades threat for length, at least three routes", "[planner][paper]") {
  const Paper p = loadPaper();
  CHECK(p.start.x() == Approx(-80.9).epsilon(1e-15));
  CHECK(p.start.y() == Approx(-80.0).epsilon(1e-15));
  std::vector<Route> routes;
  for (double k : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const PlannerConfig c = config(CostMode::Paper, k);
    const Plan pl = planRoute(p.threats, p.start, p.target, c);
    checkWellFormed(pl.graph, pl.route);
    checkRouteCost(pl.route, p.threats, c);
    CHECK(pl.route.length_scale == 12.5); // the mean radius of T1..T10
    RefCost best;
    REQUIRE(floydBest(refGraphOf(pl.graph, p.threats, c), c.mode, &best));
    CHECK(relEq(pl.route.cost, best.total));
    routes.push_back(pl.route);
  }
  std::set<std::vector<int>> distinct;
  for (std::size_t i = 0; i < routes.size(); ++i) {
    distinct.insert(routes[i].nodes);
    if (i > 0) {
      CHECK(routes[i].length >= routes[i - 1].length);
      CHECK(routes[i].threat_cost <= routes[i - 1].threat_cost);
    }
  }
  CHECK(distinct.size() >= 3);
  // k = 0 is the shortest route of the paper's graph, through T1 on its start link; 208.19 m, which
  // main's box-crowded links missed (210.13 m).
  CHECK(routes[0].length == Approx(208.19).margin(0.01));
  CHECK(routes[0].min_clearance < 0.0);
  CHECK(routes[0].closest_threat == 0);
  // From k = 0.25 on the paper's cost itself keeps out of every disc.
  for (std::size_t i = 1; i < routes.size(); ++i) {
    CHECK(routes[i].min_clearance > 0.0);
    CHECK(routes[i].intrusion == 0.0);
    CHECK(refClearance(routes[i].waypoints, p.threats) > 0.0);
  }
}

TEST_CASE("paper scenario: the default route stays out of every disc by its cost and by the constraint", "[planner][paper]") {
  const Paper p = loadPaper();
  PlannerConfig c = PlannerConfig::from(p.params);
  REQUIRE(c.mode == CostMode::Safe);
  const Plan safe = planRoute(p.threats, p.start, p.target, c);
  checkWellFormed(safe.graph, safe.route);
  checkRouteCost(safe.route, p.threats, c);
  CHECK(safe.route.violation == 0.0);
  CHECK(safe.route.min_clearance >= c.clearance);
  CHECK(refClearance(safe.route.waypoints, p.threats) >= c.clearance);
  CHECK(safe.route.closest_threat == 8); // T9 (60, -40)
  CHECK_FALSE(safe.graph.extras);
  // The paper's cost alone, same k and s: out of every disc too.
  c.mode = CostMode::Paper;
  const Route paper = plan(p.threats, p.start, p.target, c);
  CHECK(paper.min_clearance > 0.0);
  CHECK(refClearance(paper.waypoints, p.threats) > 0.0);
  CHECK(paper.cost <= safe.route.cost);
}

// ---- the k sweep ----------------------------------------------------------------------------------

TEST_CASE("sweepK: every optimal route once, contiguous k ranges, monotone front", "[planner][sweep]") {
  const Paper p = loadPaper();
  const Sweep sw = sweepK(p.threats, p.start, p.target, config(CostMode::Paper), 20);
  REQUIRE(sw.entries.size() >= 3);
  CHECK(sw.length_scale == 12.5);
  CHECK(sw.entries.front().k_min == 0.0);
  CHECK(sw.entries.back().k_max == 1.0);
  for (std::size_t i = 0; i < sw.entries.size(); ++i) {
    const auto& e = sw.entries[i];
    CHECK(e.k_min <= e.k_max);
    if (i > 0) {
      CHECK(e.k_min == sw.entries[i - 1].k_max);
      CHECK(e.route.length >= sw.entries[i - 1].route.length);
      CHECK(e.route.threat_cost <= sw.entries[i - 1].route.threat_cost);
      CHECK(e.route.nodes != sw.entries[i - 1].route.nodes);
    }
    // Optimal inside its range: the planner at the middle k returns it.
    const double mid = 0.5 * (e.k_min + e.k_max);
    CHECK(plan(p.threats, p.start, p.target, config(CostMode::Paper, mid)).nodes == e.route.nodes);
  }
  // A finer grid finds the same routes (the crossings fill in what the grid misses).
  const Sweep fine = sweepK(p.threats, p.start, p.target, config(CostMode::Paper), 400);
  REQUIRE(fine.entries.size() == sw.entries.size());
  for (std::size_t i = 0; i < sw.entries.size(); ++i) {
    CHECK(fine.entries[i].route.nodes == sw.entries[i].route.nodes);
    CHECK(fine.entries[i].k_max == Approx(sw.entries[i].k_max).margin(1e-12));
  }
  const auto j = nlohmann::json::parse(sweepJson(sw));
  CHECK(j["routes"].size() == sw.entries.size());
  CHECK(j["length_scale"] == 12.5);
  const std::string svg = sweepSvg(sw, p.threats, "paper2012");
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK_THROWS_AS(sweepK(p.threats, p.start, p.target, config(CostMode::Paper), 0), std::invalid_argument);
}

// ---- output ---------------------------------------------------------------------------------------

TEST_CASE("toJson: one line, parses, round-trips, names the constraint", "[planner]") {
  const Paper p = loadPaper();
  for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
    const Route r = plan(p.threats, p.start, p.target, config(m));
    const std::string s = toJson(r);
    CHECK(s.find('\n') == std::string::npos);
    const auto j = nlohmann::json::parse(s);
    for (const char* key : {"waypoints", "cost", "length", "threat_cost", "fuel_cost", "k", "length_scale", "mode",
                            "min_clearance", "constraint", "exact", "search"}) {
      INFO(key);
      CHECK(j.contains(key));
    }
    CHECK(j["mode"] == (m == CostMode::Paper ? "paper" : "safe"));
    REQUIRE(j["waypoints"].size() == r.waypoints.size());
    for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
      CHECK(j["waypoints"][i][0].get<double>() == r.waypoints[i].x()); // exact
      CHECK(j["waypoints"][i][1].get<double>() == r.waypoints[i].y());
    }
    CHECK(j["cost"].get<double>() == r.cost);
    CHECK(j["length"].get<double>() == r.length);
    CHECK(j["threat_cost"].get<double>() == r.threat_cost);
    CHECK(j["length_scale"].get<double>() == 12.5);
    CHECK(j["k"].get<double>() == r.k);
    CHECK(j["min_clearance"].get<double>() == r.min_clearance);
    if (m == CostMode::Paper) {
      CHECK(j["constraint"].is_null());
    } else {
      CHECK(j["constraint"]["kind"] == "clearance");
      CHECK(j["constraint"]["clearance"] == 10.0);
      CHECK(j["constraint"]["satisfied"] == true);
      CHECK(j["constraint"]["violation"] == 0.0);
    }
  }
  const Route free = plan({}, Vec2(0, 0), Vec2(10, 0), PlannerConfig{});
  const auto j = nlohmann::json::parse(toJson(free));
  CHECK(j["min_clearance"].get<double>() == std::numeric_limits<double>::max());
  CHECK(j["found"] == true);
}

TEST_CASE("Safe mode rounds a lone threat on the way by the box sides (no Voronoi edge to follow)", "[planner][graph]") {
  // One threat (a pop-up with no other threat near) across the straight line: the paper's graph is
  // start-target only and crosses it; the extended graph's box ring goes round it.
  const std::vector<Threat> one{{Vec2(50, 50), 8.0}};
  const PlannerConfig c; // safe, clearance 10 m
  const Route r = plan(one, Vec2(0, 0), Vec2(100, 100), c);
  REQUIRE(r.found);
  CHECK(r.extras);
  CHECK(r.violation == 0.0);
  CHECK(r.min_clearance >= c.clearance - 1e-9);
  CHECK(r.waypoints.size() > 2);
  // The box is the discs, start and target grown by box_margin (20 m): [-20, 120]^2. The route
  // leaves the start for a corner or a side point, never through the disc grown by the clearance.
  for (const Vec2& w : r.waypoints) {
    CHECK(w.x() >= -20.0 - 1e-9);
    CHECK(w.x() <= 120.0 + 1e-9);
  }
  // Paper mode (no constraint) still crosses it: the extras are Safe mode's.
  PlannerConfig paper = c;
  paper.mode = CostMode::Paper;
  const Route q = plan(one, Vec2(0, 0), Vec2(100, 100), paper);
  REQUIRE(q.found);
  CHECK(q.waypoints.size() == 2);
  // Without threats nothing changes: the straight line.
  CHECK(plan({}, Vec2(0, 0), Vec2(100, 100), c).waypoints.size() == 2);
}

TEST_CASE("routeVersion: stable, never 0, changes with every input that can change the route", "[planner]") {
  const Paper p = loadPaper();
  const PlannerConfig c;
  const std::uint32_t v = routeVersion(p.threats, p.start, p.target, c);
  CHECK(v != 0);
  CHECK(routeVersion(std::vector<Threat>(p.threats), Vec2(p.start), Vec2(p.target), PlannerConfig(c)) == v);
  std::vector<std::uint32_t> seen{v};
  auto differs = [&](std::uint32_t w) {
    CHECK(w != 0);
    CHECK(std::find(seen.begin(), seen.end(), w) == seen.end());
    seen.push_back(w);
  };
  for (std::size_t i = 0; i < p.threats.size(); ++i) {
    for (int field = 0; field < 3; ++field) {
      auto t = p.threats;
      if (field == 0) t[i].center.x() += 1e-9;
      if (field == 1) t[i].center.y() -= 1e-9;
      if (field == 2) t[i].radius += 0.5;
      differs(routeVersion(t, p.start, p.target, c));
    }
  }
  differs(routeVersion({}, p.start, p.target, c));
  differs(routeVersion(p.threats, p.start + Vec2(1e-6, 0), p.target, c));
  differs(routeVersion(p.threats, p.start, p.target + Vec2(0, 1e-6), c));
  PlannerConfig d = c;
  d.k = 0.51;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.length_scale = 12.5;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.mode = CostMode::Paper;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.clearance = 9.0;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.links = 4;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.box_margin = 21;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.safe_extras = false;
  differs(routeVersion(p.threats, p.start, p.target, d));
  // exact and the cut-off give the same route: the same version.
  d = c;
  d.exact = true;
  d.cutoff_tolerance = 0.5;
  CHECK(routeVersion(p.threats, p.start, p.target, d) == v);
  CHECK(routeVersion({}, Vec2(-0.0, 0), Vec2(1, 0), c) == routeVersion({}, Vec2(0.0, 0), Vec2(1, 0), c));
}

// ---- degenerate and invalid inputs ----------------------------------------------------------------

TEST_CASE("degenerate inputs: no NaN, a route is found", "[planner]") {
  const Vec2 s(-50, 0), t(50, 0);
  auto run = [&](const std::vector<Threat>& threats, const Vec2& a, const Vec2& b) {
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      for (bool exact : {false, true}) {
        PlannerConfig c = config(m);
        c.exact = exact;
        const Plan p = planRoute(threats, a, b, c);
        checkWellFormed(p.graph, p.route);
        checkRouteCost(p.route, threats, c);
        checkVoronoi(p.graph, threats);
        const auto j = nlohmann::json::parse(toJson(p.route));
        CHECK(j["waypoints"].size() == p.route.waypoints.size());
      }
    }
    return plan(threats, a, b, config(CostMode::Paper));
  };
  SECTION("no threats: start and target joined directly") {
    const Route r = run({}, s, t);
    REQUIRE(r.waypoints.size() == 2);
    CHECK(r.length == Approx(100.0).epsilon(1e-15));
    CHECK(r.cost == Approx(50.0).epsilon(1e-15)); // (1 - k) L / 1 m
    CHECK(r.min_clearance == std::numeric_limits<double>::max());
    CHECK(r.closest_threat == -1);
  }
  SECTION("one threat: the direct link") {
    const std::vector<Threat> one{{Vec2(0, 0), 10}};
    const Graph g = buildGraph(one, s, t, paperGraph(PlannerConfig{}));
    CHECK(g.sites == 1);
    CHECK(g.nodes.size() == 2);
    CHECK(g.edges.size() == 1);
    const Route r = run(one, s, t);
    CHECK(r.waypoints.size() == 2);
    CHECK(r.intrusion == Approx(20.0).epsilon(1e-12));
  }
  SECTION("two and three collinear threats: no vertex, clip points and the direct link") {
    run({{Vec2(0, 10), 5}, {Vec2(0, -10), 5}}, s, t);
    const std::vector<Threat> three{{Vec2(-30, 0), 5}, {Vec2(0, 0), 5}, {Vec2(30, 0), 5}};
    const Graph g = buildGraph(three, Vec2(-50, 20), Vec2(50, -20), paperGraph(PlannerConfig{}));
    CHECK(g.voronoiSegments().size() == 2);
    CHECK(g.vertices == 0);
    CHECK(hasEdge(g, g.start, g.target));
    run(three, Vec2(-50, 20), Vec2(50, -20));
  }
  SECTION("nearly collinear: the far vertex is a node, inside the box") {
    const std::vector<Threat> near_line{{Vec2(0, 0), 2}, {Vec2(50, 3), 2}, {Vec2(100, 0), 2}};
    const Graph g = buildGraph(near_line, Vec2(-10, 20), Vec2(110, 20), paperGraph(PlannerConfig{}));
    CHECK(g.vertices == 1);
    run(near_line, Vec2(-10, 20), Vec2(110, 20));
  }
  SECTION("duplicate centres: one site, both threats costed") {
    const std::vector<Threat> dup{{Vec2(0, 0), 5}, {Vec2(0, 0), 8}, {Vec2(20, 10), 5}, {Vec2(-5, 30), 3}};
    const Graph g = buildGraph(dup, s, t, paperGraph(PlannerConfig{}));
    CHECK(g.sites == 3);
    for (const auto& e : g.edges) {
      CHECK(e.site_a != 1);
      CHECK(e.site_b != 1);
    }
    run(dup, s, t);
    run({{Vec2(5, 5), 5}, {Vec2(5, 5), 5}}, s, t);
  }
  SECTION("start at, or very near, a Voronoi vertex; start equals target; start inside a disc") {
    const Paper p = loadPaper();
    const Graph g = buildGraph(p.threats, p.start, p.target, paperGraph(PlannerConfig{}));
    int vertex = -1;
    for (std::size_t i = 0; i < g.nodes.size() && vertex < 0; ++i) {
      vertex = g.kinds[i] == NodeKind::Vertex ? static_cast<int>(i) : -1;
    }
    REQUIRE(vertex >= 0);
    const Vec2 v = g.nodes[vertex];
    for (const Vec2& off : {Vec2(0, 0), Vec2(1e-12, 0), Vec2(3e-10, -4e-10), Vec2(1e-7, 1e-7)}) {
      run(p.threats, v + off, p.target);
      run(p.threats, p.start, v + off);
    }
    run(p.threats, p.target, p.target);
    run(p.threats, p.threats[0].center, p.target); // U1 = T1
    const Route r = run(p.threats, p.threats[3].center + Vec2(2, 0), p.target);
    CHECK(r.min_clearance < 0.0); // unavoidable
  }
  SECTION("all threats on one spot far away, zero radii, zero margin") {
    std::vector<Threat> z{{Vec2(1000, 1000), 0}, {Vec2(1000, 1000.001), 0}};
    PlannerConfig c;
    c.box_margin = 0;
    CHECK(plan(z, s, t, c).found);
    run(z, s, t);
  }
}

TEST_CASE("invalid inputs: clear exceptions", "[planner]") {
  const PlannerConfig c;
  const std::vector<Threat> far{{Vec2(3.0e6, 0), 5}, {Vec2(0, 0), 5}};
  try {
    plan(far, Vec2(0, 0), Vec2(1, 1), c);
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("threat 0") != std::string::npos);
    CHECK(std::string(e.what()).find("range") != std::string::npos);
  }
  CHECK_THROWS_AS(plan({{Vec2(0, 0), -1}}, Vec2(0, 0), Vec2(1, 1), c), std::invalid_argument);
  CHECK_THROWS_AS(plan({{Vec2(0, std::nan("")), 1}}, Vec2(0, 0), Vec2(1, 1), c), std::invalid_argument);
  CHECK_THROWS_AS(plan({}, Vec2(std::numeric_limits<double>::infinity(), 0), Vec2(1, 1), c), std::invalid_argument);
  CHECK_THROWS_AS(plan({}, Vec2(0, 0), Vec2(std::nan(""), 1), c), std::invalid_argument);
  Graph g;
  g.nodes = {Vec2(0, 0)};
  g.kinds = {NodeKind::Start};
  g.start = 0;
  g.target = 3;
  CHECK_THROWS_AS(shortestRoute(g, {}, c), std::invalid_argument);
}

// ---- RoutePlanner ---------------------------------------------------------------------------------

TEST_CASE("RoutePlanner::update replans only on change", "[planner]") {
  const Paper p = loadPaper();
  RoutePlanner rp;
  CHECK(rp.version() == 0);
  rp.setThreats(p.threats);
  rp.setStart(p.start);
  rp.setTarget(p.target);
  rp.setConfig(PlannerConfig{});
  CHECK(rp.update());
  CHECK(rp.route().found);
  CHECK(rp.version() == routeVersion(p.threats, p.start, p.target, PlannerConfig{}));
  const Route direct = plan(p.threats, p.start, p.target, PlannerConfig{});
  CHECK(rp.route().cost == direct.cost);
  CHECK(rp.route().waypoints == direct.waypoints);
  CHECK_FALSE(rp.update());
  rp.setThreats(p.threats);
  rp.setConfig(PlannerConfig{});
  CHECK_FALSE(rp.update());
  const std::uint32_t v0 = rp.version();
  rp.setStart(p.start + Vec2(1, 0));
  CHECK(rp.update());
  CHECK(rp.version() != v0);
  CHECK_FALSE(rp.update());
  PlannerConfig c;
  c.mode = CostMode::Paper;
  rp.setConfig(c);
  CHECK(rp.update());
  CHECK(rp.route().mode == CostMode::Paper);
  c.exact = true; // a change of input, the same route and version
  const std::uint32_t v1 = rp.version();
  const Route before = rp.route();
  rp.setConfig(c);
  CHECK(rp.update());
  CHECK(rp.version() == v1);
  CHECK(rp.route().nodes == before.nodes);
  const Route kept = rp.route();
  rp.setStart(Vec2(std::nan(""), 0));
  CHECK_THROWS_AS(rp.update(), std::invalid_argument);
  CHECK(rp.version() == v1);
  CHECK(rp.route().waypoints == kept.waypoints);
  rp.setStart(p.start);
  CHECK(rp.update());
  RoutePlanner empty;
  CHECK(empty.update());
  CHECK(empty.route().found);
  CHECK(empty.version() != 0);
  CHECK_FALSE(empty.update());
}
