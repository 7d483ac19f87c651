#pragma once
// The lock-step mission flown in one process, with the same cores the DDS processes run and no
// DDS: the planner core plans the route from the swarm's start (as swarm-planner does), one
// SwarmBehavior per UAV computes its command for tick k from the states of tick k of every UAV
// still flying (as swarm-agent does in lock-step), and SimWorld integrates and judges (as
// swarm-world does). Its trajectories are therefore byte-identical to a lock-step run of the
// processes (an integration test holds it to that), which makes it the tool for tuning behaviour
// on many scenarios fast and the reference an agent that hears only part of the swarm must match.
#include "swarmnet/scenario.hpp"
#include "swarmnet/world/report.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarmnet::tools {

struct OfflineRun {
  world::RunReport report;                       ///< as swarm-world writes it (mode "lockstep")
  std::vector<world::TrajectorySample> samples;  ///< every tick, as trajectories.csv
  world::SceneGeometry scene;                    ///< threats, starts, target, Voronoi edges, route
};

/// An agent gone during the flight, as when its process is killed: at the first tick at or after
/// `t` its UAV is lost (the world's SimWorld::markLost) and its airframe hovers on as an obstacle.
struct OfflineLoss {
  std::uint32_t id = 0; ///< the UAV, 1..N
  double t = 0.0;       ///< [s] simulation time
};

struct OfflineOptions {
  std::vector<OfflineLoss> losses;
};

/// Flies `scenario` in lock-step until the run's end rule (world::Run::endReason, as swarm-world's)
/// says so. Throws std::runtime_error when the planner finds no route, std::invalid_argument for a
/// loss that names no UAV of the scenario or no time >= 0.
OfflineRun flyOffline(const Scenario& scenario, const OfflineOptions& options = {});

} // namespace swarmnet::tools
