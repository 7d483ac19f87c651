#include "swarmnet/planner/search.hpp"

#include "check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace swarmnet::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kUnitRoundoff = 1.1102230246251565e-16; // 2^-53

/// A route's or an edge's weight: metres inside the grown discs (Safe mode; else 0), then cost.
struct Key {
  double violation = 0.0;
  double cost = 0.0;
};
bool operator<(const Key& a, const Key& b) {
  return a.violation < b.violation || (a.violation == b.violation && a.cost < b.cost);
}
Key operator+(const Key& a, const Key& b) { return Key{a.violation + b.violation, a.cost + b.cost}; }

/// Adjacency in compressed rows: the edges at node u are adj[first[u] .. first[u + 1]).
struct Adjacency {
  std::vector<int> first;
  std::vector<std::pair<int, int>> adj; ///< (neighbour, edge index)
};

Adjacency adjacency(const Graph& g) {
  const int n = static_cast<int>(g.nodes.size());
  Adjacency a;
  a.first.assign(n + 1, 0);
  for (const auto& e : g.edges) {
    ++a.first[e.a + 1];
    ++a.first[e.b + 1];
  }
  for (int i = 0; i < n; ++i) {
    a.first[i + 1] += a.first[i];
  }
  a.adj.resize(a.first[n]);
  std::vector<int> fill(a.first.begin(), a.first.end() - 1);
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    a.adj[fill[e.a]++] = {e.b, static_cast<int>(i)};
    a.adj[fill[e.b]++] = {e.a, static_cast<int>(i)};
  }
  return a;
}

struct Tree {
  std::vector<Key> dist;
  std::vector<int> pred_edge; ///< edge by which each node was reached (-1: source or unreached)
};

/// Dijkstra from `source` with `weights` per edge (binary heap, lazy deletion; a node's
/// predecessor changes only on a strict improvement).
Tree dijkstra(const Graph& g, const Adjacency& a, const std::vector<Key>& weights, int source) {
  const std::size_t n = g.nodes.size();
  Tree t;
  t.dist.assign(n, Key{kInf, kInf});
  t.pred_edge.assign(n, -1);
  std::vector<char> done(n, 0);
  using Item = std::pair<Key, int>;
  auto later = [](const Item& x, const Item& y) { return y.first < x.first || (!(x.first < y.first) && x.second > y.second); };
  std::priority_queue<Item, std::vector<Item>, decltype(later)> heap(later);
  t.dist[source] = Key{};
  heap.push({Key{}, source});
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (done[u]) {
      continue;
    }
    done[u] = 1;
    for (int i = a.first[u]; i < a.first[u + 1]; ++i) {
      const auto [v, e] = a.adj[i];
      const Key nd = d + weights[e];
      if (nd < t.dist[v]) {
        t.dist[v] = nd;
        t.pred_edge[v] = e;
        heap.push({nd, v});
      }
    }
  }
  return t;
}

/// Nodes from source to `to` along the tree (empty when unreached).
std::vector<int> pathTo(const Graph& g, const Tree& t, int source, int to) {
  if (!(t.dist[to].cost < kInf)) {
    return {};
  }
  std::vector<int> nodes{to};
  for (int v = to; v != source;) {
    const auto& e = g.edges[t.pred_edge[v]];
    v = e.a == v ? e.b : e.a;
    nodes.push_back(v);
    if (nodes.size() > g.nodes.size()) {
      return {}; // cannot happen: broken predecessors
    }
  }
  std::reverse(nodes.begin(), nodes.end());
  return nodes;
}

/// Edges from source to `to` along the tree (empty when unreached), in route order.
std::vector<int> pathEdges(const Graph& g, const Tree& t, int source, int to) {
  std::vector<int> edges;
  if (!(t.dist[to].cost < kInf)) {
    return edges;
  }
  for (int v = to; v != source && edges.size() <= g.nodes.size();) {
    const int e = t.pred_edge[v];
    edges.push_back(e);
    v = g.edges[e].a == v ? g.edges[e].b : g.edges[e].a;
  }
  std::reverse(edges.begin(), edges.end());
  return edges;
}

double edgeThreat(double fuel, double sum) { return fuel / 10.0 * sum; }

void validateGraph(const Graph& g) {
  const int n = static_cast<int>(g.nodes.size());
  if (g.start < 0 || g.start >= n || g.target < 0 || g.target >= n) {
    throw std::invalid_argument("swarmnet planner: graph start/target node index out of range");
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    detail::requireFinite(g.nodes[i], "graph node " + std::to_string(i));
  }
  for (const auto& e : g.edges) {
    if (e.a < 0 || e.a >= n || e.b < 0 || e.b >= n) {
      throw std::invalid_argument("swarmnet planner: graph edge node index out of range");
    }
  }
}

} // namespace

// ---- EdgeTerms ------------------------------------------------------------------------------------

EdgeTerms::EdgeTerms(const Graph& graph, const std::vector<Threat>& threats, const PlannerConfig& config)
    : graph_(&graph), threats_(&threats) {
  validate(config);
  detail::validateThreats(threats);
  validateGraph(graph);
  s_ = resolveLengthScale(config, threats);
  const std::size_t m = graph.edges.size();
  length_.resize(m);
  fuel_.resize(m);
  violation_.assign(m, 0.0);
  threat_lo_.resize(m);
  threat_hi_.resize(m);
  exact_.assign(m, 0);
  const bool safe = config.mode == CostMode::Safe;
  if (config.exact) {
    for (std::size_t e = 0; e < m; ++e) {
      const Vec2& a = graph.nodes[graph.edges[e].a];
      const Vec2& b = graph.nodes[graph.edges[e].b];
      length_[e] = (b - a).norm();
      fuel_[e] = length_[e] / s_;
      violation_[e] = safe ? lengthInsideDiscsExact(a, b, threats, config.clearance) : 0.0;
      threatExact(e);
    }
    summed_per_edge_ = static_cast<double>(threats.size());
    return;
  }
  const ThreatField field(threats, s_);
  // Both the bracket's sum and the exact mode's sum of n = 3 N positive terms carry a relative
  // rounding error below n u / (1 - n u) (recursive summation) plus a few u per term: widen by twice that.
  const double n_terms = 3.0 * static_cast<double>(threats.size()) + 16.0;
  const double pad = 4.0 * n_terms * kUnitRoundoff;
  double summed = 0.0;
  for (std::size_t e = 0; e < m; ++e) {
    const Vec2& a = graph.nodes[graph.edges[e].a];
    const Vec2& b = graph.nodes[graph.edges[e].b];
    length_[e] = (b - a).norm();
    fuel_[e] = length_[e] / s_;
    violation_[e] = safe ? field.lengthInsideDiscs(a, b, config.clearance) : 0.0;
    if (!(length_[e] > 0.0) || threats.empty()) {
      threat_lo_[e] = threat_hi_[e] = 0.0;
      exact_[e] = 1;
      continue;
    }
    const ThreatField::Bracket br = field.threatSum(samplePoints(a, b), config.cutoff_tolerance);
    summed += br.summed;
    threat_lo_[e] = edgeThreat(fuel_[e], br.lo) * (1.0 - pad);
    threat_hi_[e] = edgeThreat(fuel_[e], br.hi) * (1.0 + pad);
  }
  summed_per_edge_ = m > 0 ? summed / static_cast<double>(m) : 0.0;
}

double EdgeTerms::threatExact(std::size_t e) {
  if (!exact_[e]) {
    const Vec2& a = graph_->nodes[graph_->edges[e].a];
    const Vec2& b = graph_->nodes[graph_->edges[e].b];
    const double t = length_[e] > 0.0 && !threats_->empty()
                         ? edgeThreat(fuel_[e], threatSumExact(samplePoints(a, b), *threats_, s_))
                         : 0.0;
    threat_lo_[e] = threat_hi_[e] = t;
    exact_[e] = 1;
  }
  return threat_lo_[e];
}

int EdgeTerms::exactCount() const { return static_cast<int>(std::count(exact_.begin(), exact_.end(), 1)); }

// ---- search ---------------------------------------------------------------------------------------

namespace {

/// describeRoute(); with `terms` and the route's edges, each edge's threat cost, length and
/// constraint metres are taken from the terms (the same values, bit for bit, as recomputing them).
Route describe(const Graph& graph, const std::vector<int>& nodes, const std::vector<int>* edges, EdgeTerms* terms,
               const std::vector<Threat>& threats, const PlannerConfig& config) {
  Route r;
  r.k = config.k;
  r.mode = config.mode;
  r.length_scale = resolveLengthScale(config, threats);
  r.constrained = config.mode == CostMode::Safe;
  r.clearance = r.constrained ? config.clearance : 0.0;
  r.extras = graph.extras;
  r.exact = config.exact;
  if (nodes.empty()) {
    return r;
  }
  r.found = true;
  r.nodes = nodes;
  r.min_clearance = std::numeric_limits<double>::max();
  for (const int v : nodes) {
    r.waypoints.push_back(graph.nodes.at(static_cast<std::size_t>(v)));
  }
  auto closer = [&](double cl, int j) {
    if (j >= 0 && (cl < r.min_clearance || (cl == r.min_clearance && j < r.closest_threat))) {
      r.min_clearance = cl;
      r.closest_threat = j;
    }
  };
  const ThreatField field(threats, r.length_scale); // disc metres and clearances, exactly, from the near threats
  if (r.waypoints.size() == 1) {
    for (std::size_t j = 0; j < threats.size(); ++j) {
      closer((r.waypoints[0] - threats[j].center).norm() - threats[j].radius, static_cast<int>(j));
    }
  }
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
    const Vec2& a = r.waypoints[i];
    const Vec2& b = r.waypoints[i + 1];
    EdgeCost c;
    if (terms != nullptr) {
      const auto e = static_cast<std::size_t>((*edges)[i]);
      c.length = terms->length(e);
      c.fuel = terms->fuel(e);
      c.threat = terms->threatExact(e);
      c.total = config.k * c.threat + (1.0 - config.k) * c.fuel;
      c.intrusion = field.lengthInsideDiscs(a, b, 0.0);
      c.violation = terms->violation(e);
    } else {
      c = detail::edgeCostUnchecked(a, b, threats, config, r.length_scale, &field);
    }
    r.cost += c.total;
    r.length += c.length;
    r.fuel_cost += c.fuel;
    r.threat_cost += c.threat;
    r.intrusion += c.intrusion;
    r.violation += c.violation;
    const auto [cl, j] = field.clearance(a, b);
    closer(cl, j);
  }
  return r;
}

} // namespace

Route describeRoute(const Graph& graph, const std::vector<int>& nodes, const std::vector<Threat>& threats,
                    const PlannerConfig& config) {
  validate(config);
  detail::validateThreats(threats);
  validateGraph(graph);
  return describe(graph, nodes, nullptr, nullptr, threats, config);
}

Route shortestRoute(const Graph& graph, const std::vector<Threat>& threats, const PlannerConfig& config) {
  EdgeTerms terms(graph, threats, config);
  return shortestRoute(graph, terms, threats, config);
}

Route shortestRoute(const Graph& graph, EdgeTerms& terms, const std::vector<Threat>& threats, const PlannerConfig& config) {
  validate(config);
  validateGraph(graph);
  if (terms.size() != graph.edges.size()) {
    throw std::invalid_argument("swarmnet planner: edge terms of another graph");
  }
  const double k = config.k;
  const std::size_t m = graph.edges.size();
  auto weight = [&](std::size_t e, double threat) { return Key{terms.violation(e), k * threat + (1.0 - k) * terms.fuel(e)}; };
  const Adjacency adj = adjacency(graph);
  SearchStats stats;
  stats.edges = static_cast<int>(m);
  stats.summed_per_edge = terms.summedPerEdge();

  std::vector<Key> w(m);
  for (std::size_t e = 0; e < m; ++e) {
    w[e] = weight(e, terms.threatLo(e)); // exact where the terms are exact
  }
  Tree best = dijkstra(graph, adj, w, graph.start);
  // With k = 0 the weights are the lengths alone, exact already (0 x any bound = 0).
  const bool all_exact = k == 0.0 || terms.exactCount() == static_cast<int>(m);
  if (!all_exact && best.dist[graph.target].cost < kInf) {
    // Steps 2-4 of the file comment.
    const Tree from_target = dijkstra(graph, adj, w, graph.target);
    Key upper;
    for (const int e : pathEdges(graph, best, graph.start, graph.target)) {
      upper = upper + weight(e, terms.threatExact(e));
    }
    // Slack for the rounding of sums of keys taken in different orders.
    const double slack_v = 1e-12 * upper.violation;
    const double slack_c = 1e-9 * std::fabs(upper.cost);
    for (std::size_t e = 0; e < m; ++e) {
      const int u = graph.edges[e].a, v = graph.edges[e].b;
      const Key via_uv = best.dist[u] + w[e] + from_target.dist[v];
      const Key via_vu = best.dist[v] + w[e] + from_target.dist[u];
      const Key via = via_vu < via_uv ? via_vu : via_uv;
      const bool candidate = via.violation < upper.violation - slack_v ||
                             (via.violation <= upper.violation + slack_v && via.cost <= upper.cost + slack_c);
      if (candidate) {
        ++stats.candidate_edges;
        w[e] = weight(e, terms.threatExact(e));
      }
    }
    best = dijkstra(graph, adj, w, graph.start);
  }
  const std::vector<int> nodes = pathTo(graph, best, graph.start, graph.target);
  const std::vector<int> edges = pathEdges(graph, best, graph.start, graph.target);
  Route r = describe(graph, nodes, &edges, &terms, threats, config);
  stats.exact_edges = terms.exactCount();
  r.search = stats;
  return r;
}

} // namespace swarmnet::planner
