#include "swarmnet/planner/sweep.hpp"

#include "swarmnet/planner/cost.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnet::planner {

namespace {

constexpr int kMaxDepth = 64;

struct Sweeper {
  const Graph& graph;
  EdgeTerms& terms;
  const std::vector<Threat>& threats;
  PlannerConfig config;

  Route solve(double k) {
    config.k = k;
    return shortestRoute(graph, terms, threats, config);
  }

  static double line(const Route& r, double k) { return k * r.threat_cost + (1.0 - k) * r.fuel_cost; }

  /// Routes strictly between a and b (a found at smaller k), appended to `out` in order of k, with
  /// the border k of each pair in `borders` (borders.size() == out.size() + 1 on return).
  void between(const Route& a, const Route& b, int depth, std::vector<Route>* out, std::vector<double>* borders) {
    const double df = b.fuel_cost - a.fuel_cost;   // >= 0
    const double dt = a.threat_cost - b.threat_cost; // >= 0
    if (!(df + dt > 0.0) || a.violation != b.violation || depth >= kMaxDepth) {
      borders->push_back(0.5 * (a.k + b.k));
      return;
    }
    const double k_star = df / (df + dt);
    const Route c = solve(k_star);
    const double tie = line(a, k_star);
    if (c.nodes == a.nodes || c.nodes == b.nodes || !(line(c, k_star) < tie - 1e-12 * std::fabs(tie))) {
      borders->push_back(k_star);
      return;
    }
    between(a, c, depth + 1, out, borders);
    out->push_back(c);
    between(c, b, depth + 1, out, borders);
  }
};

} // namespace

Sweep sweepK(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config,
             int steps) {
  if (steps < 1) {
    throw std::invalid_argument("swarmnet planner: the sweep needs steps >= 1, got " + std::to_string(steps));
  }
  validate(config);
  Sweep s;
  s.steps = steps;
  s.mode = config.mode;
  s.graph = buildGraph(threats, start, target, paperGraph(config));
  EdgeTerms terms(s.graph, threats, config);
  s.length_scale = terms.lengthScale();
  Sweeper sw{s.graph, terms, threats, config};

  // The grid.
  std::vector<SweepEntry> grid;
  for (int i = 0; i <= steps; ++i) {
    const double k = static_cast<double>(i) / steps;
    Route r = sw.solve(k);
    if (!r.found) {
      continue;
    }
    if (!grid.empty() && grid.back().route.nodes == r.nodes) {
      grid.back().k_samples.push_back(k);
      continue;
    }
    SweepEntry e;
    e.route = std::move(r);
    e.k_samples.push_back(k);
    grid.push_back(std::move(e));
  }
  if (grid.empty()) {
    return s;
  }
  // Between neighbours: missed routes and the exact borders.
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (i == 0) {
      grid[0].k_min = 0.0;
      s.entries.push_back(grid[0]);
      continue;
    }
    std::vector<Route> mid;
    std::vector<double> borders;
    // The route of the later grid point, taken at its first sample.
    sw.between(s.entries.back().route, grid[i].route, 0, &mid, &borders);
    for (std::size_t j = 0; j < mid.size(); ++j) {
      s.entries.back().k_max = borders[j];
      SweepEntry e;
      e.route = mid[j];
      e.k_min = borders[j];
      s.entries.push_back(std::move(e));
    }
    s.entries.back().k_max = borders.back();
    grid[i].k_min = borders.back();
    s.entries.push_back(grid[i]);
  }
  s.entries.back().k_max = 1.0;
  return s;
}

} // namespace swarmnet::planner
