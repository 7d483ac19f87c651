#pragma once
// A swarm route as the processes hold it (the Route topic's content, without DDS): the world's
// run core (world::Run) and the report take it as swarm-world gets it and as swarm-sim plans it.
#include "swarmnet/geometry.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet {

/// The route as the agents and the world use it.
struct RouteData {
  std::uint64_t run_id = 0;
  std::uint32_t version = 0;
  std::vector<Vec2> waypoints;
  double cost = 0.0, length = 0.0, threat_cost = 0.0, k = 0.0;
  double length_scale = 0.0; ///< [m] the unit of length of cost and threat_cost
  std::string mode;
  std::vector<std::pair<Vec2, Vec2>> voronoi_edges;
  std::uint32_t picture_version = 0; ///< the threat picture planned on (0: the mission's threats)
  std::string reason = "mission";    ///< why it was planned
};

/// Copies a route's figures (cost, length, threat_cost, k, length_scale), which the Route topic's
/// sample, the planner's Route and RouteData all name alike, from `from` to `to`: one list of
/// them for every conversion between the three.
template <typename To, typename From>
void copyRouteFigures(To& to, const From& from) {
  to.cost = from.cost;
  to.length = from.length;
  to.threat_cost = from.threat_cost;
  to.k = from.k;
  to.length_scale = from.length_scale;
}

} // namespace swarmnet
