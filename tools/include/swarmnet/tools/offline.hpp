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

#include <string>
#include <vector>

namespace swarmnet::tools {

struct OfflineRun {
  world::RunReport report;                       ///< as swarm-world writes it (mode "lockstep")
  std::vector<world::TrajectorySample> samples;  ///< every tick, as trajectories.csv
  world::SceneGeometry scene;                    ///< threats, starts, target, Voronoi edges, route
};

/// Flies `scenario` in lock-step until every UAV has arrived or the time limit. Throws
/// std::runtime_error when the planner finds no route.
OfflineRun flyOffline(const Scenario& scenario);

} // namespace swarmnet::tools
