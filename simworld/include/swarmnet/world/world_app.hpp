#pragma once
// WorldApp: the glue of swarm-world. Publishes the mission, runs the clock (lock-step or
// realtime), feeds the agents' commands to SimWorld, publishes states, hazards and status, and
// writes the run's outputs.
#include "swarmnet/dds.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/shutdown.hpp"

#include <memory>
#include <optional>
#include <string>

namespace swarmnet::world {

struct WorldOptions {
  std::string scenario_path;
  dds::DomainOptions dds;
  std::optional<ClockMode> clock;   ///< overrides the scenario's clock
  CommsMode comms = CommsMode::Radio; ///< how the agents hear their neighbours (--comms; the mission carries it)
  std::string out_dir;              ///< where report, CSV and SVGs go (empty: none)
  double start_timeout_s = 30.0;    ///< [s] wait this long for every agent (and the route)
  double lease_s = 1.0;             ///< [s] liveliness lease of the world's readers and writers
  double grace_s = 5.0;             ///< [s] simulated time a lost UAV's airframe is kept for a restarted agent
  double progress_interval_s = 1.0; ///< [s] of simulation time between progress lines
  double wall_limit_s = 0.0;        ///< [s] wall time from the world's start after which the run ends (0: none)
  bool no_replan = false;           ///< sets the scenario's planner.replan to false (the route is never replanned)
  /// [s] lock-step: after a new threat picture, wait this long (wall) for the planner's route on it
  /// before flying on with the old one (a planner that is down replans when it is back).
  double replan_timeout_s = 5.0;
};

/// Exit codes of swarm-world.
enum ExitCode : int { kMissionSucceeded = 0, kMissionFailed = 1, kError = 2, kInterrupted = 130 };

class WorldApp {
 public:
  WorldApp(WorldOptions options, Scenario scenario, std::shared_ptr<spdlog::logger> log);
  ~WorldApp();
  /// Runs one mission; returns an ExitCode.
  int run(ShutdownSignal& shutdown);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace swarmnet::world
