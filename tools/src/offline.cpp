#include "swarmnet/tools/offline.hpp"

#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/world/sim_world.hpp"

#include <chrono>
#include <stdexcept>

namespace swarmnet::tools {

OfflineRun flyOffline(const Scenario& scenario) {
  const auto wall_start = std::chrono::steady_clock::now();
  Scenario s = scenario;
  s.clock = ClockMode::Lockstep;

  // Top level, as swarm-planner: the swarm's start is the centroid of the start positions.
  planner::RoutePlanner planner;
  planner.setMission(s);
  planner.update();
  const planner::Route& route = planner.route();
  if (!route.found) {
    throw std::runtime_error(s.source + ": the planner found no route");
  }

  // Bottom level, as swarm-agent: one behaviour per UAV, the route known before tick 0.
  const std::uint32_t n = static_cast<std::uint32_t>(s.uavs.size());
  std::vector<agent::SwarmBehavior> behaviors(n);
  for (auto& b : behaviors) {
    b.setParams(s.behavior);
    b.setThreats(s.threats);
    b.setTarget(s.target);
    b.setArrival(s.world.target_radius, s.uavs.size());
    b.setRoute(route.waypoints);
  }

  world::SimWorld sim(s);
  for (std::uint32_t id = 1; id <= n; ++id) {
    sim.activate(id);
  }
  std::vector<agent::Neighbour> others;
  std::vector<Vec2> commands(n, Vec2::Zero());
  std::string end_reason;
  while (end_reason.empty()) {
    const std::vector<std::uint32_t> ids = sim.flyingIds();
    others.clear();
    for (std::uint32_t id : ids) {
      const auto& b = sim.body(id);
      others.push_back(agent::Neighbour{id, b.position, b.velocity});
    }
    for (std::uint32_t id : ids) {
      const auto& b = sim.body(id);
      commands[id - 1] = behaviors[id - 1].update(id, agent::Kinematics{b.position, b.velocity}, others).acceleration;
    }
    for (std::uint32_t id : ids) {
      sim.setCommand(id, commands[id - 1]);
    }
    sim.step();
    if (sim.flyingIds().empty()) {
      end_reason = "every agent is gone";
    } else if (sim.finished()) {
      end_reason = "all arrived";
    } else if (sim.timeUp()) {
      end_reason = "time limit";
    }
  }

  OfflineRun out;
  out.report = sim.report();
  out.report.end_reason = end_reason;
  out.report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  out.report.route.present = true;
  out.report.route.waypoints = route.waypoints;
  out.report.route.cost = route.cost;
  out.report.route.length = route.length;
  out.report.route.threat_cost = route.threat_cost;
  out.report.route.k = route.k;
  out.report.route.length_scale = route.length_scale;
  out.report.route.mode = toString(route.mode);
  out.report.route.version = planner.version();
  out.samples = sim.samples();
  out.scene.threats = s.threats;
  out.scene.target = s.target;
  out.scene.starts = s.uavs;
  out.scene.voronoi_edges = planner.graph().voronoiSegments();
  out.scene.route = route.waypoints;
  return out;
}

} // namespace swarmnet::tools
