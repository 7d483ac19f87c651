#pragma once
// Top-level route planning of Dong, Zhu, Long (2012), section 1 of docs/method.md. No DDS here:
// swarm-planner wraps this core. The parts:
//  - config.hpp: PlannerConfig, the settings;
//  - cost.hpp:   eq. 4-6 in the length scale s, exact and with the cut-off of ThreatField;
//  - graph.hpp:  the paper's Voronoi graph (and Safe mode's extras);
//  - search.hpp: Dijkstra, Safe mode's constraint, the certified fast search;
//  - route_io.hpp: the route and the k sweep as JSON and SVG;
//  - sweep.hpp:  every distinct optimal route for k from 0 to 1.
// This header: plan() (graph then search, with Safe mode's fallback to the extras), routeVersion()
// and RoutePlanner.
//
// Functions throw std::invalid_argument for unusable input (non-finite numbers, negative radii, k
// outside [0, 1], coordinates too large for the Voronoi integer grid); they never return NaN.
#include "swarmnet/planner/config.hpp"
#include "swarmnet/planner/cost.hpp"
#include "swarmnet/planner/graph.hpp"
#include "swarmnet/planner/route_io.hpp"
#include "swarmnet/planner/search.hpp"
#include "swarmnet/route_data.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"

#include <cstdint>
#include <vector>

namespace swarmnet::planner {

struct Plan {
  Graph graph; ///< the graph the route was found on
  Route route;
};

/// Paper mode: the minimum-cost route of the paper's graph. Safe mode: the same cost under the
/// constraint (search.hpp) on the paper's graph; when that graph has no route that meets it and
/// config.safe_extras, also on the graph with extras (graph.hpp), keeping the better key.
Plan planRoute(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config);

/// planRoute().route.
Route plan(const std::vector<Threat>& threats, const Vec2& start, const Vec2& target, const PlannerConfig& config);

/// 32-bit FNV-1a over the bit patterns of all inputs that can change the route (threat count,
/// centres, radii, start, target, k, length_scale, mode, clearance, links, box_margin, safe_extras;
/// not exact or cutoff_tolerance, which give the same route; -0.0 is hashed as 0.0). Never 0.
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
  /// Threats and start from a threat picture (issue 10): its threats where they are at its time,
  /// from its replan point. swarm-planner and swarm-sim both call this.
  void setPicture(const SwarmPicture& p);

  /// Replans when nothing has been planned yet or any input differs (bitwise) from the last plan's.
  /// Returns true when it replanned (check route().found), false when nothing changed.
  /// Throws std::invalid_argument for unusable inputs; the previous route is then kept, and the
  /// next update() tries again.
  bool update();

  const Route& route() const { return plan_.route; }
  const Graph& graph() const { return plan_.graph; }
  /// routeVersion() of the inputs of route(); 0 before the first successful update().
  std::uint32_t version() const { return version_; }
  /// The route as the Route topic carries it (swarm-planner publishes it, swarm-sim hands it to the
  /// run core): version, waypoints, costs, mode, the Voronoi edges, and what it was planned on
  /// (`on`: the threat picture, nullptr for the mission's threats). run_id is the caller's.
  RouteData routeData(const SwarmPicture* on) const;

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
  Plan plan_;
  std::uint32_t version_ = 0;
};

} // namespace swarmnet::planner
