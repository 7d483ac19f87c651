#include "swarmnet/planner/route_planner.hpp"

#include <cstring>

namespace swarmnet::planner {

namespace {

/// True when route a ranks before route b: a route at all, then less violation, then less cost.
bool ranksBefore(const Route& a, const Route& b) {
  if (a.found != b.found) {
    return a.found;
  }
  return a.violation < b.violation || (a.violation == b.violation && a.cost < b.cost);
}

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
  return sameBits(a.k, b.k) && sameBits(a.length_scale, b.length_scale) && a.mode == b.mode &&
         sameBits(a.clearance, b.clearance) && a.links == b.links && sameBits(a.box_margin, b.box_margin) &&
         a.safe_extras == b.safe_extras && a.exact == b.exact && sameBits(a.cutoff_tolerance, b.cutoff_tolerance);
}

} // namespace

Plan planRoute(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config) {
  validate(config);
  Plan p;
  p.graph = buildGraph(threats, start, target, paperGraph(config));
  p.route = shortestRoute(p.graph, threats, config);
  const bool met = p.route.found && p.route.violation == 0.0;
  if (config.mode == CostMode::Safe && config.safe_extras && !met) {
    Plan q;
    q.graph = buildGraph(threats, start, target, extendedGraph(config));
    q.route = shortestRoute(q.graph, threats, config);
    if (ranksBefore(q.route, p.route)) {
      p = std::move(q);
    }
  }
  return p;
}

Route plan(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config) {
  return planRoute(threats, start, target, config).route;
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
  h.f64(config.length_scale);
  h.u64(config.mode == CostMode::Paper ? 0u : 1u);
  h.f64(config.clearance);
  h.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(config.links)));
  h.f64(config.box_margin);
  h.u64(config.safe_extras ? 1u : 0u);
  return h.h == 0 ? 1u : h.h;
}

// ---- RoutePlanner -------------------------------------------------------------------------------

RouteData RoutePlanner::routeData(const SwarmPicture* on) const {
  const Route& r = route();
  RouteData d;
  d.version = version();
  d.waypoints = r.waypoints;
  copyRouteFigures(d, r);
  d.mode = toString(r.mode);
  d.voronoi_edges = graph().voronoiSegments();
  d.picture_version = on != nullptr ? on->version : 0;
  d.reason = on != nullptr ? on->reason : "mission";
  return d;
}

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

void RoutePlanner::setPicture(const SwarmPicture& p) {
  setThreats(p.discsAt(p.t));
  setStart(p.replan_from);
}

bool RoutePlanner::update() {
  if (planned_ && sameThreats(threats_, planned_threats_) && sameBits(start_, planned_start_) &&
      sameBits(target_, planned_target_) && sameConfig(config_, planned_config_)) {
    return false;
  }
  Plan p = planRoute(threats_, start_, target_, config_); // throws: state unchanged
  plan_ = std::move(p);
  version_ = routeVersion(threats_, start_, target_, config_);
  planned_threats_ = threats_;
  planned_start_ = start_;
  planned_target_ = target_;
  planned_config_ = config_;
  planned_ = true;
  return true;
}

} // namespace swarmnet::planner
