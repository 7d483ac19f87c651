#include "swarmnet/tools/offline.hpp"

#include "swarmnet/agent/heard_table.hpp"
#include "swarmnet/agent/steering.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/world/radio.hpp"
#include "swarmnet/world/run.hpp"
#include "swarmnet/world/sim_world.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace swarmnet::tools {

OfflineRun flyOffline(const Scenario& scenario, const OfflineOptions& options) {
  for (const auto& loss : options.losses) {
    if (loss.id < 1 || loss.id > scenario.uavs.size() || !(loss.t >= 0.0) || !std::isfinite(loss.t)) {
      throw std::invalid_argument("a loss must name a UAV 1.." + std::to_string(scenario.uavs.size()) +
                                  " and a time >= 0, got UAV " + std::to_string(loss.id) + " at " + std::to_string(loss.t));
    }
  }
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  Scenario s = scenario;
  s.clock = ClockMode::Lockstep;

  world::Run run(s); // the run core swarm-world drives too: its end rule, routes, replans, report
  world::SimWorld& sim = run.sim();
  const std::uint32_t n = static_cast<std::uint32_t>(s.uavs.size());
  for (std::uint32_t id = 1; id <= n; ++id) {
    sim.activate(id);
  }

  // Top level, as swarm-planner: the mission's route from the swarm's start (the centroid of the
  // start positions), then, when the mission replans, one on each threat picture the world tells
  // (its threats where they are then, from its replan point) - in lock-step the world holds the
  // tick until that route is in, so the agents fly it from the picture's tick on.
  planner::RoutePlanner planner;
  planner.setMission(s);
  auto plan = [&](const SwarmPicture* on) {
    if (on != nullptr) {
      planner.setPicture(*on);
    }
    planner.update();
    if (!planner.route().found) {
      throw std::runtime_error(s.source + ": the planner found no route" +
                               (on != nullptr ? " on threat picture " + std::to_string(on->version) : std::string()));
    }
    // As swarm-world gets it from swarm-planner.
    run.onRoute(planner.routeData(on));
  };
  SwarmPicture picture = *sim.takePicture(); // version 1: the threats at the start
  plan(s.planner.replan ? &picture : nullptr);

  // Bottom level, as swarm-agent: one behaviour per UAV, the route known before tick 0; each
  // tick's command on the newest picture (threats where they are at the tick) and the route the
  // world names (a replanned route from the tick it comes, progress projected from where the UAV is).
  std::vector<agent::Steering> steering(n); // the behaviours, then the safety filter, as in agent::Pilot
  std::vector<std::uint32_t> flown_route(n, planner.version());
  for (auto& b : steering) {
    b.start(s);
    b.behavior().setRoute(planner.route().waypoints);
  }

  // The radio, as swarm-world models it (comms radio): each UAV's behaviour steers by what its
  // radio heard, through its own HeardTable, as its agent does. The perfect radio hears every
  // flying UAV within the sense radius, which gives the behaviours the same neighbours as hearing everyone.
  std::vector<agent::HeardTable> heard(n);
  for (std::uint32_t id = 1; id <= n; ++id) {
    heard[id - 1].start(id, s.radio.hold_ticks, s.world.dt);
  }
  std::vector<agent::HeardTable::Heard> frame;
  std::vector<agent::Steering::Command> commands(n);
  std::uint64_t applied = 0;
  std::string end_reason;
  while (end_reason.empty()) {
    // An agent gone (options.losses): its UAV is lost as the world takes it when the agent's lease
    // lapses, before the tick is offered; its airframe hovers on, sensed as an obstacle.
    for (const auto& loss : options.losses) {
      if (loss.t <= sim.time() + 1e-9 && sim.flying(loss.id)) {
        std::ostringstream why;
        why << std::fixed << std::setprecision(2) << "agent gone at t = " << loss.t << " s (swarm-sim --lose)";
        run.markLost(loss.id, why.str());
      }
    }
    if (auto p = sim.takePicture()) {
      const auto t0 = Clock::now();
      picture = std::move(*p);
      run.addReplan(picture);
      if (s.planner.replan) {
        plan(&picture); // the replan gets the route's version (Run::onRoute)
      }
      world::ReplanRecord& r = run.replans().back();
      r.tick_flown = static_cast<std::int64_t>(sim.tick()); // every UAV flies it this tick
      r.t_flown = sim.time();
      r.latency_ticks = 0;
      r.latency_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    const std::vector<std::uint32_t> ids = sim.flyingIds();
    run.hearTick();
    for (std::uint32_t id : ids) {
      frame.clear();
      for (const world::Radio::Heard& h : run.radio().heard(id)) {
        frame.push_back(agent::HeardTable::Heard{h.id, h.tick, h.position, h.velocity, h.obstacle});
      }
      heard[id - 1].onFrame(sim.tick(), frame);
    }
    for (std::uint32_t id : ids) {
      const auto& b = sim.body(id);
      agent::SwarmBehavior& beh = steering[id - 1].behavior();
      beh.setPicture(picture, sim.time());
      if (flown_route[id - 1] != planner.version()) {
        beh.switchRoute(planner.route().waypoints, b.position);
        flown_route[id - 1] = planner.version();
      }
      commands[id - 1] = steering[id - 1].command(id, agent::Kinematics{b.position, b.velocity}, heard[id - 1].neighbours());
    }
    for (std::uint32_t id : ids) {
      sim.setCommand(id, commands[id - 1].acceleration, commands[id - 1].safety);
    }
    applied += ids.size();
    sim.step();
    end_reason = run.endReason();
  }

  OfflineRun out;
  out.report = run.report(end_reason, std::chrono::duration<double>(Clock::now() - wall_start).count());
  out.report.comms.mode = "radio";
  run.radio().record(out.report.comms);
  out.report.comms.applied = applied; // lock-step in one process: every command fresh, of age 0
  out.samples = sim.samples();
  out.scene = run.scene(out.report.mission_time_s);
  return out;
}

} // namespace swarmnet::tools
