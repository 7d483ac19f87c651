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

} // namespace swarmnet
