// Unit tests of the top-level planner core (Voronoi graph, eq. 4-6 costs, Dijkstra).
// Reference computations here are written out independently of the library on purpose.
#include "swarmnet/planner/route_planner.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

using swarmnet::CostMode;
using swarmnet::Threat;
using swarmnet::Vec2;
using namespace swarmnet::planner;

namespace {

constexpr double kTol = 1e-6; // [m] geometric tolerance of the Voronoi checks

const char* kPaperFile = SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml";

bool relEq(double a, double b, double rel = 1e-9) {
  return std::fabs(a - b) <= rel * std::max({1.0, std::fabs(a), std::fabs(b)});
}

// ---- independent reference formulas ----

double refDist(const Vec2& p, const Vec2& q) { return std::hypot(p.x() - q.x(), p.y() - q.y()); }

/// eq. 4 written out again: L/10 * sum_j sum_{f in 1/6, 1/2, 5/6} 1/max(d, 1e-3)^4.
double refThreat(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats) {
  const double L = refDist(a, b);
  double s = 0.0;
  for (const auto& t : threats) {
    for (double f : {1.0 / 6.0, 0.5, 5.0 / 6.0}) {
      const double x = a.x() + f * (b.x() - a.x());
      const double y = a.y() + f * (b.y() - a.y());
      const double d = std::max(std::hypot(x - t.center.x(), y - t.center.y()), 1e-3);
      s += 1.0 / std::pow(d, 4);
    }
  }
  return L / 10.0 * s;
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
  double intrusion = 0, total = 0, length = 0, threat = 0, penalty = 0;
};

/// eq. 6 (+ Safe penalty) written out again.
RefCost refEdge(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& c) {
  RefCost r;
  r.length = refDist(a, b);
  r.threat = refThreat(a, b, threats);
  for (const auto& t : threats) {
    r.intrusion += refChord(a, b, t.center, t.radius);
    if (c.mode == CostMode::Safe) {
      r.penalty += c.safe_penalty * refChord(a, b, t.center, t.radius + c.clearance);
    }
  }
  r.total = c.k * r.threat + (1.0 - c.k) * r.length + r.penalty;
  return r;
}

RefCost refPolyline(const std::vector<Vec2>& w, const std::vector<Threat>& threats, const PlannerConfig& c) {
  RefCost s;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const RefCost e = refEdge(w[i], w[i + 1], threats, c);
    s.intrusion += e.intrusion;
    s.total += e.total;
    s.length += e.length;
    s.threat += e.threat;
    s.penalty += e.penalty;
  }
  return s;
}

/// Lexicographic order of Safe mode (intrusion, then cost); Paper: cost only.
bool better(const RefCost& a, const RefCost& b, CostMode m) {
  if (m == CostMode::Safe && a.intrusion != b.intrusion) {
    return a.intrusion < b.intrusion;
  }
  return a.total < b.total;
}

/// Best route cost by exhaustive simple-path DFS. Returns false when the target is unreachable.
bool exhaustiveBest(const Graph& g, const std::vector<Threat>& threats, const PlannerConfig& c, RefCost* best) {
  const int n = static_cast<int>(g.nodes.size());
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : g.edges) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  std::vector<bool> used(n, false);
  bool found = false;
  std::function<void(int, RefCost)> dfs = [&](int u, RefCost acc) {
    if (u == g.target) {
      if (!found || better(acc, *best, c.mode)) {
        *best = acc;
        found = true;
      }
      return;
    }
    used[u] = true;
    for (int v : adj[u]) {
      if (!used[v]) {
        const RefCost e = refEdge(g.nodes[u], g.nodes[v], threats, c);
        RefCost next = acc;
        next.intrusion += e.intrusion;
        next.total += e.total;
        dfs(v, next);
      }
    }
    used[u] = false;
  };
  dfs(g.start, RefCost{});
  return found;
}

/// Best route cost by Floyd-Warshall (lexicographic in Safe mode).
bool floydBest(const Graph& g, const std::vector<Threat>& threats, const PlannerConfig& c, RefCost* best) {
  const int n = static_cast<int>(g.nodes.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<RefCost>> d(n, std::vector<RefCost>(n, RefCost{inf, inf}));
  for (int i = 0; i < n; ++i) {
    d[i][i] = RefCost{};
  }
  for (const auto& e : g.edges) {
    const RefCost w = refEdge(g.nodes[e.a], g.nodes[e.b], threats, c);
    if (better(w, d[e.a][e.b], c.mode)) {
      d[e.a][e.b] = w;
      d[e.b][e.a] = w;
    }
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        RefCost via;
        via.intrusion = d[i][k].intrusion + d[k][j].intrusion;
        via.total = d[i][k].total + d[k][j].total;
        if (better(via, d[i][j], c.mode)) {
          d[i][j] = via;
        }
      }
    }
  }
  *best = d[g.start][g.target];
  return std::isfinite(best->total);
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
  REQUIRE(r.found);
  REQUIRE(r.nodes.size() == r.waypoints.size());
  REQUIRE(r.nodes.size() >= 2);
  REQUIRE(r.nodes.front() == g.start);
  REQUIRE(r.nodes.back() == g.target);
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    REQUIRE(r.waypoints[i] == g.nodes[r.nodes[i]]);
    REQUIRE(swarmnet::isFinite(r.waypoints[i]));
    if (i + 1 < r.nodes.size()) {
      REQUIRE(hasEdge(g, r.nodes[i], r.nodes[i + 1]));
    }
  }
  for (double v : {r.cost, r.length, r.threat_cost, r.penalty, r.intrusion, r.min_clearance}) {
    REQUIRE(std::isfinite(v));
  }
}

/// Route totals equal the formula re-evaluated on its waypoints.
void checkRouteCost(const Route& r, const std::vector<Threat>& threats, const PlannerConfig& c) {
  const RefCost s = refPolyline(r.waypoints, threats, c);
  CHECK(relEq(r.cost, s.total));
  CHECK(relEq(r.length, s.length));
  CHECK(relEq(r.threat_cost, s.threat));
  CHECK(relEq(r.penalty, s.penalty));
  CHECK(relEq(r.intrusion, s.intrusion));
}

/// Voronoi property of every Voronoi edge, plus: nodes distinct, inside the box; and every Gabriel
/// pair of sites (midpoint closer to them than to any other site) has an edge through the midpoint.
void checkVoronoi(const Graph& g, const std::vector<Threat>& threats) {
  int n_voronoi = 0;
  for (const auto& e : g.edges) {
    if (!e.voronoi) {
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
      CHECK(std::fabs(da - db) <= kTol);
      for (const auto& t : threats) {
        CHECK(refDist(p, t.center) >= da - kTol);
      }
      CHECK(p.x() >= g.box_min.x() - 1e-9);
      CHECK(p.y() >= g.box_min.y() - 1e-9);
      CHECK(p.x() <= g.box_max.x() + 1e-9);
      CHECK(p.y() <= g.box_max.y() + 1e-9);
    }
  }
  // Nodes other than start and target are distinct.
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    for (std::size_t j = i + 1; j < g.nodes.size(); ++j) {
      if (static_cast<int>(i) != g.start && static_cast<int>(i) != g.target && static_cast<int>(j) != g.start &&
          static_cast<int>(j) != g.target) {
        CHECK(refDist(g.nodes[i], g.nodes[j]) >= 1e-9);
      }
    }
  }
  // Gabriel pairs -> an edge between them passes through their midpoint.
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
        if (e.voronoi && pair && refSegDist(m, g.nodes[e.a], g.nodes[e.b]) <= kTol) {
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

struct Paper {
  std::vector<Threat> threats;
  Vec2 start;
  Vec2 target;
};

Paper loadPaper() {
  const swarmnet::Scenario s = swarmnet::loadScenarioFile(kPaperFile);
  return Paper{s.threats, swarmnet::swarmStart(s), s.target};
}

PlannerConfig config(CostMode mode, double k = 0.5) {
  PlannerConfig c;
  c.mode = mode;
  c.k = k;
  return c;
}

} // namespace

// ---- costs ----------------------------------------------------------------------------------------

TEST_CASE("threatCost: eq. 4 by hand", "[planner]") {
  // Edge (0,0)-(6,0), L = 6; sample points (1,0), (3,0), (5,0); threat at (3,4):
  // d^2 = 4+16 = 20, 16, 20 -> 1/d^4 = 1/400, 1/256, 1/400 -> sum = 0.00890625; * L/10 = 0.00534375.
  const std::vector<Threat> one{{Vec2(3, 4), 1.0}};
  CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), one) == Approx(0.00534375).epsilon(1e-14));
  CHECK(threatCost(Vec2(6, 0), Vec2(0, 0), one) == Approx(0.00534375).epsilon(1e-14)); // reversed
  // A mirror threat at (3,-4) doubles it; the radius plays no part.
  const std::vector<Threat> two{{Vec2(3, 4), 1.0}, {Vec2(3, -4), 7.0}};
  CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), two) == Approx(2 * 0.00534375).epsilon(1e-14));
  // Edge (-10,0)-(10,0), L = 20, threat (0,3): samples at x = -20/3, 0, 20/3.
  const std::vector<Threat> t3{{Vec2(0, 3), 2.0}};
  const double side = 400.0 / 9.0 + 9.0; // d^2 at x = +-20/3
  CHECK(threatCost(Vec2(-10, 0), Vec2(10, 0), t3) ==
        Approx(20.0 / 10.0 * (2.0 / (side * side) + 1.0 / 81.0)).epsilon(1e-14));
  // No threats, zero length: 0.
  CHECK(threatCost(Vec2(0, 0), Vec2(6, 0), {}) == 0.0);
  CHECK(threatCost(Vec2(1, 1), Vec2(1, 1), one) == 0.0);
  // A sample point on the centre: d clamped to kThreatDistanceFloor = 1e-3 m (1/d^4 = 1e12), finite.
  const std::vector<Threat> on{{Vec2(3, 0), 1.0}};
  const double v = threatCost(Vec2(0, 0), Vec2(6, 0), on); // d = 2, 0 -> 1e-3, 2
  CHECK(std::isfinite(v));
  CHECK(v == Approx(0.6 * (1.0 / 16 + 1e12 + 1.0 / 16)).epsilon(1e-14));
  CHECK(kThreatDistanceFloor == 1e-3);
  // Non-finite input: exception, not NaN.
  CHECK_THROWS_AS(threatCost(Vec2(std::nan(""), 0), Vec2(6, 0), one), std::invalid_argument);
}

TEST_CASE("edgeCost: k = 0, 1, 0.5 and the Safe penalty", "[planner]") {
  const std::vector<Threat> one{{Vec2(3, 4), 1.0}};
  const Vec2 a(0, 0), b(6, 0);
  const double J = 0.00534375;
  for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
    PlannerConfig c = config(m);
    c.k = 0.0;
    EdgeCost e = edgeCost(a, b, one, c);
    CHECK(e.length == Approx(6.0).epsilon(1e-15));
    CHECK(e.threat == Approx(J).epsilon(1e-14));
    CHECK(e.intrusion == 0.0);
    const double pen = m == CostMode::Safe ? 1e4 * 6.0 : 0.0; // whole edge within 1 + 10 m of (3,4)
    CHECK(e.penalty == Approx(pen).margin(1e-9));
    CHECK(e.total == Approx(6.0 + pen).epsilon(1e-14));
    c.k = 1.0;
    e = edgeCost(a, b, one, c);
    CHECK(e.total == Approx(J + pen).epsilon(1e-14));
    c.k = 0.5;
    e = edgeCost(a, b, one, c);
    CHECK(e.total == Approx(0.5 * J + 0.5 * 6.0 + pen).epsilon(1e-14));
  }
  // Penalty: edge (-10,0)-(10,0), threat (0,3) radius 2, clearance 3 -> disc radius 5, half chord
  // sqrt(25 - 9) = 4, chord 8 -> penalty 8e4. The edge stays out of the radius-2 disc: intrusion 0.
  PlannerConfig c = config(CostMode::Safe);
  c.clearance = 3.0;
  EdgeCost e = edgeCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 2.0}}, c);
  CHECK(e.penalty == Approx(8e4).epsilon(1e-12));
  CHECK(e.intrusion == 0.0);
  CHECK(e.total == Approx(0.5 * e.threat + 0.5 * 20.0 + 8e4).epsilon(1e-14));
  // Radius 4: intrusion = 2 sqrt(16 - 9); inflated disc radius 7: chord 2 sqrt(49 - 9).
  e = edgeCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 4.0}}, c);
  CHECK(e.intrusion == Approx(2 * std::sqrt(7.0)).epsilon(1e-12));
  CHECK(e.penalty == Approx(1e4 * 2 * std::sqrt(40.0)).epsilon(1e-12));
  c.safe_penalty = 10.0;
  CHECK(edgeCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 4.0}}, c).penalty ==
        Approx(10.0 * 2 * std::sqrt(40.0)).epsilon(1e-12));
  // Paper mode: no penalty, same intrusion.
  e = edgeCost(Vec2(-10, 0), Vec2(10, 0), {{Vec2(0, 3), 4.0}}, config(CostMode::Paper));
  CHECK(e.penalty == 0.0);
  CHECK(e.intrusion == Approx(2 * std::sqrt(7.0)).epsilon(1e-12));
  // Against the reference on random edges.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-60, 60);
  const auto threats = randomThreats(11, 6, 50);
  for (int i = 0; i < 200; ++i) {
    const Vec2 p(u(rng), u(rng)), q(u(rng), u(rng));
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      const PlannerConfig cc = config(m, 0.3);
      const EdgeCost got = edgeCost(p, q, threats, cc);
      const RefCost ref = refEdge(p, q, threats, cc);
      CHECK(relEq(got.total, ref.total));
      CHECK(relEq(got.penalty, ref.penalty));
      CHECK(relEq(got.intrusion, ref.intrusion));
      CHECK(relEq(got.threat, ref.threat));
    }
  }
}

TEST_CASE("PlannerConfig: from() and validation", "[planner]") {
  swarmnet::PlannerParams p;
  p.k = 0.25;
  p.mode = CostMode::Paper;
  p.clearance = 4.0;
  const PlannerConfig c = PlannerConfig::from(p);
  CHECK(c.k == 0.25);
  CHECK(c.mode == CostMode::Paper);
  CHECK(c.clearance == 4.0);
  CHECK(c.links == 3);
  CHECK_NOTHROW(validate(c));
  const std::vector<Threat> t{{Vec2(0, 0), 5}};
  auto bad = [&](PlannerConfig b) { CHECK_THROWS_AS(plan(t, Vec2(-20, 0), Vec2(20, 0), b), std::invalid_argument); };
  PlannerConfig b;
  b.k = 1.5;
  bad(b);
  b = PlannerConfig{};
  b.k = std::nan("");
  bad(b);
  b = PlannerConfig{};
  b.links = 0;
  bad(b);
  b = PlannerConfig{};
  b.clearance = -1;
  bad(b);
  b = PlannerConfig{};
  b.safe_penalty = std::numeric_limits<double>::infinity();
  bad(b);
  b = PlannerConfig{};
  b.box_margin = -1;
  bad(b);
}

// ---- Voronoi graph --------------------------------------------------------------------------------

TEST_CASE("Voronoi property on the paper threats", "[planner]") {
  const Paper p = loadPaper();
  for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
    const Graph g = buildGraph(p.threats, p.start, p.target, config(m));
    CHECK(g.sites == 10);
    checkVoronoi(g, p.threats);
    // Start and target: `links` edges each, never to each other.
    int ls = 0, lt = 0;
    for (const auto& e : g.edges) {
      CHECK(!((e.a == g.start && e.b == g.target) || (e.a == g.target && e.b == g.start)));
      ls += (e.a == g.start || e.b == g.start) ? 1 : 0;
      lt += (e.a == g.target || e.b == g.target) ? 1 : 0;
    }
    CHECK(ls == 3);
    CHECK(lt == 3);
    CHECK(g.nodes[g.start] == p.start);
    CHECK(g.nodes[g.target] == p.target);
    CHECK_FALSE(g.voronoiSegments().empty());
  }
}

TEST_CASE("Voronoi property on random threat sets", "[planner]") {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int n = 2 + static_cast<int>(seed % 37);
    const auto threats = randomThreats(seed, n);
    INFO("seed " << seed << " n " << n);
    const Graph g = buildGraph(threats, Vec2(-120, -110), Vec2(115, 105), PlannerConfig{});
    checkVoronoi(g, threats);
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      const Route r = shortestRoute(g, threats, config(m));
      checkWellFormed(g, r);
      checkRouteCost(r, threats, config(m));
    }
  }
  // Co-circular sites (a lattice: vertices of degree 4), collinear sets at an angle, a tight cluster
  // far from the origin.
  std::vector<Threat> lattice;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      lattice.push_back(Threat{Vec2(20.0 * i, 20.0 * j), 3.0});
    }
  }
  checkVoronoi(buildGraph(lattice, Vec2(-30, -30), Vec2(90, 90), PlannerConfig{}), lattice);
  std::vector<Threat> line;
  for (int i = 0; i < 6; ++i) {
    line.push_back(Threat{Vec2(0.1 + 13.7 * i, -5.3 + 7.9 * i), 2.0});
  }
  checkVoronoi(buildGraph(line, Vec2(-30, 30), Vec2(90, -10), PlannerConfig{}), line);
  auto cluster = randomThreats(99, 12, 0.5);
  for (auto& t : cluster) {
    t.center += Vec2(123456.789, -98765.4321);
    t.radius = 0.01;
  }
  checkVoronoi(buildGraph(cluster, Vec2(123450, -98770), Vec2(123460, -98760), PlannerConfig{}), cluster);
}

// ---- Dijkstra -------------------------------------------------------------------------------------

TEST_CASE("shortestRoute equals exhaustive search on small random graphs", "[planner]") {
  int unreachable = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(1000 + seed);
    std::uniform_real_distribution<double> u(-50, 50);
    std::uniform_real_distribution<double> coin(0, 1);
    Graph g;
    const int n = 5 + static_cast<int>(seed % 4);
    for (int i = 0; i < n; ++i) {
      g.nodes.emplace_back(u(rng), u(rng));
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (coin(rng) < 0.4) {
          g.edges.push_back(Graph::Edge{i, j, -1, -1, false, false});
        }
      }
    }
    g.start = 0;
    g.target = n - 1;
    const auto threats = randomThreats(seed, static_cast<int>(seed % 5), 40);
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      const PlannerConfig c = config(m, 0.5);
      INFO("seed " << seed << " mode " << swarmnet::toString(m));
      RefCost best;
      const bool reachable = exhaustiveBest(g, threats, c, &best);
      const Route r = shortestRoute(g, threats, c);
      REQUIRE(r.found == reachable);
      if (!reachable) {
        CHECK(r.waypoints.empty());
        ++unreachable;
        continue;
      }
      checkWellFormed(g, r);
      CHECK(relEq(r.cost, best.total));
      if (m == CostMode::Safe) {
        CHECK(relEq(r.intrusion, best.intrusion));
      }
      checkRouteCost(r, threats, c);
    }
  }
  CHECK(unreachable > 0); // the generator does make some disconnected graphs
}

TEST_CASE("shortestRoute equals Floyd-Warshall on the paper graph", "[planner]") {
  const Paper p = loadPaper();
  for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
    for (double k : {0.0, 0.5, 0.9, 1.0}) {
      const PlannerConfig c = config(m, k);
      INFO("mode " << swarmnet::toString(m) << " k " << k);
      const Graph g = buildGraph(p.threats, p.start, p.target, c);
      RefCost best;
      REQUIRE(floydBest(g, p.threats, c, &best));
      const Route r = shortestRoute(g, p.threats, c);
      checkWellFormed(g, r);
      CHECK(relEq(r.cost, best.total));
      checkRouteCost(r, p.threats, c);
    }
  }
}

// ---- the paper scenario ---------------------------------------------------------------------------

TEST_CASE("paper scenario: Safe route stays out of every threat disc", "[planner]") {
  const Paper p = loadPaper();
  CHECK(p.start.x() == Approx(-80.9).epsilon(1e-15));
  CHECK(p.start.y() == Approx(-80.0).epsilon(1e-15));
  const PlannerConfig c = config(CostMode::Safe, 0.5);
  const Graph g = buildGraph(p.threats, p.start, p.target, c);
  const Route r = shortestRoute(g, p.threats, c);
  checkWellFormed(g, r);
  checkRouteCost(r, p.threats, c);
  CHECK(r.waypoints.front() == p.start);
  CHECK(r.waypoints.back() == p.target);
  CHECK(r.min_clearance >= 0.0);
  CHECK(r.min_clearance >= c.clearance); // possible here: the route keeps the full clearance
  CHECK(r.penalty == 0.0);
  CHECK(r.intrusion == 0.0);
  // Independently against every disc.
  double min_cl = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
    for (const auto& t : p.threats) {
      const double cl = refSegDist(t.center, r.waypoints[i], r.waypoints[i + 1]) - t.radius;
      CHECK(cl >= 0.0);
      min_cl = std::min(min_cl, cl);
    }
  }
  CHECK(relEq(r.min_clearance, min_cl));
  CHECK(r.closest_threat == 8); // T9 (60, -40)
  RefCost best;
  REQUIRE(floydBest(g, p.threats, c, &best));
  CHECK(relEq(r.cost, best.total));
}

TEST_CASE("paper scenario: Paper mode is the min-cost route and cuts through T1", "[planner]") {
  const Paper p = loadPaper();
  const PlannerConfig c = config(CostMode::Paper, 0.5);
  const Graph g = buildGraph(p.threats, p.start, p.target, c);
  const Route r = shortestRoute(g, p.threats, c);
  checkWellFormed(g, r);
  checkRouteCost(r, p.threats, c);
  RefCost best;
  REQUIRE(floydBest(g, p.threats, c, &best));
  CHECK(relEq(r.cost, best.total));
  CHECK(r.penalty == 0.0);
  // The observation: about 13 m inside T1 (-50, -80, r 15), on the start link.
  CHECK(r.closest_threat == 0);
  CHECK(r.min_clearance == Approx(-13.0557).margin(1e-3));
  CHECK(refSegDist(p.threats[0].center, r.waypoints[0], r.waypoints[1]) == Approx(15.0 - 13.0557).margin(1e-3));
  // The threat term is negligible in metres: the cost is about (1 - k) * length.
  CHECK(r.threat_cost < 0.1);
  CHECK(r.cost == Approx(0.5 * r.length + 0.5 * r.threat_cost).epsilon(1e-12));
  // Safe mode costs more length, by construction not less.
  const Route safe = plan(p.threats, p.start, p.target, config(CostMode::Safe, 0.5));
  CHECK(safe.length >= r.length);
}

// ---- output ---------------------------------------------------------------------------------------

TEST_CASE("toJson: one line, parses, round-trips", "[planner]") {
  const Paper p = loadPaper();
  for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
    const Route r = plan(p.threats, p.start, p.target, config(m));
    const std::string s = toJson(r);
    CHECK(s.find('\n') == std::string::npos);
    const auto j = nlohmann::json::parse(s);
    for (const char* key : {"waypoints", "cost", "length", "threat_cost", "k", "mode", "penalty", "min_clearance"}) {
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
    CHECK(j["k"].get<double>() == r.k);
    CHECK(j["min_clearance"].get<double>() == r.min_clearance);
  }
  // No threats: min_clearance is the largest double, still valid JSON.
  const Route free = plan({}, Vec2(0, 0), Vec2(10, 0), PlannerConfig{});
  const auto j = nlohmann::json::parse(toJson(free));
  CHECK(j["min_clearance"].get<double>() == std::numeric_limits<double>::max());
  CHECK(j["found"] == true);
}

TEST_CASE("routeVersion: stable, never 0, changes with every input", "[planner]") {
  const Paper p = loadPaper();
  const PlannerConfig c;
  const std::uint32_t v = routeVersion(p.threats, p.start, p.target, c);
  CHECK(v != 0);
  CHECK(routeVersion(p.threats, p.start, p.target, c) == v);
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
  auto more = p.threats;
  more.push_back(Threat{Vec2(0, 0), 1});
  differs(routeVersion(more, p.start, p.target, c));
  differs(routeVersion({}, p.start, p.target, c));
  differs(routeVersion(p.threats, p.start + Vec2(1e-6, 0), p.target, c));
  differs(routeVersion(p.threats, p.start + Vec2(0, 1e-6), p.target, c));
  differs(routeVersion(p.threats, p.start, p.target + Vec2(1e-6, 0), c));
  differs(routeVersion(p.threats, p.start, p.target + Vec2(0, 1e-6), c));
  PlannerConfig d = c;
  d.k = 0.51;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.mode = CostMode::Paper;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.clearance = 9.0;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.safe_penalty = 1e5;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.links = 4;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.box_margin = 21;
  differs(routeVersion(p.threats, p.start, p.target, d));
  d = c;
  d.boundary_edges = false;
  differs(routeVersion(p.threats, p.start, p.target, d));
  // -0.0 plans like 0.0: same version.
  CHECK(routeVersion({}, Vec2(-0.0, 0), Vec2(1, 0), c) == routeVersion({}, Vec2(0.0, 0), Vec2(1, 0), c));
}

// ---- degenerate inputs ----------------------------------------------------------------------------

TEST_CASE("degenerate inputs: no NaN, a route is found", "[planner]") {
  const Vec2 s(-50, 0), t(50, 0);
  auto run = [&](const std::vector<Threat>& threats, const Vec2& a, const Vec2& b) {
    for (CostMode m : {CostMode::Paper, CostMode::Safe}) {
      const PlannerConfig c = config(m);
      const Graph g = buildGraph(threats, a, b, c);
      const Route r = shortestRoute(g, threats, c);
      checkWellFormed(g, r);
      checkRouteCost(r, threats, c);
      checkVoronoi(g, threats);
      const auto j = nlohmann::json::parse(toJson(r));
      CHECK(j["waypoints"].size() == r.waypoints.size());
    }
    return plan(threats, a, b, PlannerConfig{});
  };
  SECTION("no threats: start and target joined directly") {
    const Route r = run({}, s, t);
    REQUIRE(r.waypoints.size() == 2);
    CHECK(r.length == Approx(100.0).epsilon(1e-15));
    CHECK(r.cost == Approx(50.0).epsilon(1e-15));
    CHECK(r.min_clearance == std::numeric_limits<double>::max());
    CHECK(r.closest_threat == -1);
  }
  SECTION("one threat: one site, the direct link, which is all the graph has") {
    const std::vector<Threat> one{{Vec2(0, 0), 10}};
    const Graph g = buildGraph(one, s, t, PlannerConfig{});
    CHECK(g.sites == 1);
    CHECK(g.nodes.size() == 2);
    CHECK(g.edges.size() == 1);
    const Route r = run(one, s, t);
    CHECK(r.waypoints.size() == 2);
    CHECK(r.intrusion == Approx(20.0).epsilon(1e-12));
    CHECK(r.min_clearance == Approx(-10.0).epsilon(1e-12));
  }
  SECTION("two threats: the bisector") {
    const std::vector<Threat> two{{Vec2(0, 10), 5}, {Vec2(0, -10), 5}};
    const Graph g = buildGraph(two, s, t, PlannerConfig{});
    CHECK(g.voronoiSegments().size() == 1);
    const Route safe = run(two, s, t);
    CHECK(safe.min_clearance >= 10.0); // y = 0 is within radius + clearance: around by the box sides
    CHECK(safe.penalty == 0.0);
    const Route paper = plan(two, s, t, config(CostMode::Paper));
    CHECK(paper.min_clearance == Approx(5.0).epsilon(1e-12)); // along y = 0
    CHECK(paper.intrusion == 0.0);
  }
  SECTION("three collinear threats: two parallel bisectors") {
    const std::vector<Threat> three{{Vec2(-30, 0), 5}, {Vec2(0, 0), 5}, {Vec2(30, 0), 5}};
    const Graph g = buildGraph(three, Vec2(-50, 20), Vec2(50, -20), PlannerConfig{});
    CHECK(g.voronoiSegments().size() == 2);
    const Route r = run(three, Vec2(-50, 20), Vec2(50, -20));
    CHECK(r.intrusion == 0.0);
    CHECK(r.min_clearance >= 0.0);
  }
  SECTION("duplicate centres: one site, both threats costed") {
    const std::vector<Threat> dup{{Vec2(0, 0), 5}, {Vec2(0, 0), 8}, {Vec2(20, 10), 5}};
    const Graph g = buildGraph(dup, s, t, PlannerConfig{});
    CHECK(g.sites == 2);
    for (const auto& e : g.edges) {
      CHECK(e.site_a != 1);
      CHECK(e.site_b != 1);
    }
    run(dup, s, t);
    const std::vector<Threat> all_same{{Vec2(5, 5), 5}, {Vec2(5, 5), 5}};
    const Graph g2 = buildGraph(all_same, s, t, PlannerConfig{});
    CHECK(g2.sites == 1);
    run(all_same, s, t);
  }
  SECTION("start at, or very near, a Voronoi vertex") {
    const Paper p = loadPaper();
    const Graph g = buildGraph(p.threats, p.start, p.target, PlannerConfig{});
    // A vertex: a node with three Voronoi edges.
    int vertex = -1;
    for (std::size_t i = 0; i < g.nodes.size() && vertex < 0; ++i) {
      int deg = 0;
      for (const auto& e : g.edges) {
        deg += e.voronoi && (e.a == static_cast<int>(i) || e.b == static_cast<int>(i)) ? 1 : 0;
      }
      if (deg >= 3) {
        vertex = static_cast<int>(i);
      }
    }
    REQUIRE(vertex >= 0);
    const Vec2 v = g.nodes[vertex];
    for (const Vec2& off : {Vec2(0, 0), Vec2(1e-12, 0), Vec2(3e-10, -4e-10), Vec2(1e-7, 1e-7)}) {
      run(p.threats, v + off, p.target);
      run(p.threats, p.start, v + off);
    }
  }
  SECTION("start equals target, start on a threat centre, start inside a disc") {
    const Paper p = loadPaper();
    run(p.threats, p.target, p.target);
    run(p.threats, p.threats[0].center, p.target); // U1 = T1
    const Route r = run(p.threats, p.threats[3].center + Vec2(2, 0), p.target);
    CHECK(r.min_clearance < 0.0); // unavoidable
  }
  SECTION("all threats on one spot far away, zero radii, zero margin") {
    std::vector<Threat> z{{Vec2(1000, 1000), 0}, {Vec2(1000, 1000.001), 0}};
    PlannerConfig c;
    c.box_margin = 0;
    const Route r = plan(z, s, t, c);
    CHECK(r.found);
    run(z, s, t);
  }
}

TEST_CASE("invalid inputs: clear exceptions", "[planner]") {
  const PlannerConfig c;
  const std::vector<Threat> far{{Vec2(3.0e6, 0), 5}, {Vec2(0, 0), 5}};
  try {
    buildGraph(far, Vec2(0, 0), Vec2(1, 1), c);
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
  g.start = 0;
  g.target = 3;
  CHECK_THROWS_AS(shortestRoute(g, {}, c), std::invalid_argument);
}

TEST_CASE("box sides keep the clipped graph connected", "[planner]") {
  // Nearly collinear sites: the Voronoi vertex is far outside the box, so inside it the diagram is
  // two separate lines. With one link each, start and target land on different lines.
  const std::vector<Threat> t{{Vec2(0, 0), 2}, {Vec2(50, 3), 2}, {Vec2(100, 0), 2}};
  const Vec2 s(-10, 20), e(110, 20);
  PlannerConfig c;
  c.links = 1;
  c.boundary_edges = false;
  const Graph g0 = buildGraph(t, s, e, c);
  checkVoronoi(g0, t);
  const Route r0 = shortestRoute(g0, t, c);
  CHECK_FALSE(r0.found);
  CHECK(r0.waypoints.empty());
  CHECK(std::isfinite(r0.cost));
  c.boundary_edges = true;
  const Graph g1 = buildGraph(t, s, e, c);
  checkVoronoi(g1, t);
  const Route r1 = shortestRoute(g1, t, c);
  checkWellFormed(g1, r1);
  checkRouteCost(r1, t, c);
  CHECK(r1.intrusion == 0.0);
  bool used_side = false;
  for (std::size_t i = 0; i + 1 < r1.nodes.size(); ++i) {
    for (const auto& ed : g1.edges) {
      if (ed.boundary && ((ed.a == r1.nodes[i] && ed.b == r1.nodes[i + 1]) || (ed.b == r1.nodes[i] && ed.a == r1.nodes[i + 1]))) {
        used_side = true;
      }
    }
  }
  CHECK(used_side);
  // Box sides lie on the box.
  for (const auto& ed : g1.edges) {
    if (ed.boundary) {
      const Vec2 a = g1.nodes[ed.a], b = g1.nodes[ed.b];
      const bool vertical = a.x() == b.x() && (a.x() == g1.box_min.x() || a.x() == g1.box_max.x());
      const bool horizontal = a.y() == b.y() && (a.y() == g1.box_min.y() || a.y() == g1.box_max.y());
      CHECK((vertical || horizontal));
    }
  }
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
  CHECK(rp.graph().nodes.size() == buildGraph(p.threats, p.start, p.target, PlannerConfig{}).nodes.size());
  CHECK_FALSE(rp.update());
  CHECK_FALSE(rp.update());
  // Setting the same values again is not a change.
  rp.setThreats(p.threats);
  rp.setStart(p.start);
  rp.setTarget(p.target);
  rp.setConfig(PlannerConfig{});
  CHECK_FALSE(rp.update());
  // Each input change replans.
  const std::uint32_t v0 = rp.version();
  rp.setStart(p.start + Vec2(1, 0));
  CHECK(rp.update());
  CHECK(rp.version() != v0);
  CHECK_FALSE(rp.update());
  rp.setTarget(p.target + Vec2(0, 1));
  CHECK(rp.update());
  auto t = p.threats;
  t[2].radius += 1;
  rp.setThreats(t);
  CHECK(rp.update());
  PlannerConfig c;
  c.mode = CostMode::Paper;
  rp.setConfig(c);
  CHECK(rp.update());
  CHECK(rp.route().mode == CostMode::Paper);
  CHECK_FALSE(rp.update());
  // A bad input throws and keeps the last route; fixing it replans.
  const std::uint32_t v1 = rp.version();
  const Route kept = rp.route();
  rp.setStart(Vec2(std::nan(""), 0));
  CHECK_THROWS_AS(rp.update(), std::invalid_argument);
  CHECK(rp.version() == v1);
  CHECK(rp.route().waypoints == kept.waypoints);
  rp.setStart(p.start);
  CHECK(rp.update());
  // Default-constructed planner: one plan (start = target = origin, no threats), then no change.
  RoutePlanner empty;
  CHECK(empty.update());
  CHECK(empty.route().found);
  CHECK(empty.version() != 0);
  CHECK_FALSE(empty.update());
}
