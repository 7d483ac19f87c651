// swarm-world: loads the scenario, publishes the mission, integrates the UAVs, reports the run.
#include "swarmnet/dds_cli.hpp"

#include <cmath>
#include "swarmnet/logging.hpp"
#include "swarmnet/shutdown.hpp"
#include "swarmnet/world/world_app.hpp"

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown; // first: blocks SIGINT/SIGTERM before any thread starts
  swarmnet::cli::BusCommand cmd("swarm-world", "--scenario FILE [--mode lockstep|realtime] [--out DIR] [--domain N]");
  swarmnet::world::WorldOptions opt;
  std::string clock;
  std::string comms = "radio";
  bool check_only = false;
  namespace po = boost::program_options;
  cmd.options().add_options()
      ("scenario", po::value<std::string>(&opt.scenario_path)->required(), "scenario YAML file")
      ("check", po::bool_switch(&check_only), "only check the scenario: print its UAV count and exit")
      ("mode", po::value<std::string>(&clock), "clock: lockstep or realtime (default: the scenario's)")
      ("comms", po::value<std::string>(&comms)->default_value("radio"),
       "how the agents hear their neighbours: radio (the world hands each UAV what its radio heard: "
       "the scenario's radio model) or direct (each agent reads the others' own states on the bus)")
      ("out", po::value<std::string>(&opt.out_dir), "folder for report.json, trajectories.csv and the SVG pictures")
      ("start-timeout", po::value<double>(&opt.start_timeout_s)->default_value(30.0),
       "[s] wait this long for every agent before starting without the missing ones")
      ("lease", po::value<double>(&opt.lease_s)->default_value(1.0), "[s] liveliness lease of the world's writers")
      ("grace", po::value<double>(&opt.grace_s)->default_value(5.0),
       "[s] simulated time a lost UAV's airframe is kept (braked to a hover) for a restarted agent")
      ("wall-limit", po::value<double>(&opt.wall_limit_s)->default_value(0.0),
       "[s] end the run after this much wall time from the start of the world, with its report "
       "(end reason 'wall time limit'); 0: none")
      ("progress", po::value<double>(&opt.progress_interval_s)->default_value(1.0),
       "[s] simulated time between progress lines")
      ("no-replan", po::bool_switch(&opt.no_replan),
       "never replan: the planner keeps the route of the start's threats (the agents still see the live threats)")
      ("replan-timeout", po::value<double>(&opt.replan_timeout_s)->default_value(5.0),
       "[s] lock-step: wait this long (wall) for the planner's route on a new threat picture before flying on");
  return cmd.run(argc, argv, [&] {
    if (!clock.empty()) {
      if (clock == "lockstep") {
        opt.clock = swarmnet::ClockMode::Lockstep;
      } else if (clock == "realtime") {
        opt.clock = swarmnet::ClockMode::Realtime;
      } else {
        return cmd.usageError(std::string("option '--mode' must be lockstep or realtime, got '") + clock + "'");
      }
    }
    if (comms == "radio") {
      opt.comms = swarmnet::CommsMode::Radio;
    } else if (comms == "direct") {
      opt.comms = swarmnet::CommsMode::Direct;
    } else {
      return cmd.usageError("option '--comms' must be radio or direct, got '" + comms + "'");
    }
    if (!(opt.start_timeout_s > 0.0) || !(opt.lease_s > 0.0) || !(opt.progress_interval_s > 0.0) || !(opt.grace_s >= 0.0)) {
      return cmd.usageError("--start-timeout, --lease and --progress must be > 0, --grace >= 0");
    }
    if (!(opt.replan_timeout_s > 0.0) || !std::isfinite(opt.replan_timeout_s)) {
      return cmd.usageError("option '--replan-timeout' must be a number of seconds > 0");
    }
    if (!(opt.wall_limit_s >= 0.0) || !std::isfinite(opt.wall_limit_s)) {
      return cmd.usageError("option '--wall-limit' must be a number of seconds >= 0");
    }
    opt.dds = cmd.common.dds;
    auto log = swarmnet::makeLogger("world", cmd.common.log_level);
    auto scenario = swarmnet::loadScenarioFile(opt.scenario_path);
    if (opt.comms == swarmnet::CommsMode::Direct && scenario.radio.model != swarmnet::RadioModel::Perfect) {
      return cmd.usageError("option '--comms direct': the agents then hear each other on the bus, but " +
                            opt.scenario_path + " key radio.model is " + toString(scenario.radio.model) +
                            ", which only the world can model (--comms radio)");
    }
    if (check_only) {
      for (const auto& w : scenario.warnings) {
        std::cerr << "swarm-world: warning: " << opt.scenario_path << ": " << w << "\n";
      }
      std::cout << scenario.uavs.size() << "\n";
      return 0;
    }
    swarmnet::world::WorldApp app(opt, std::move(scenario), log);
    return app.run(shutdown);
  });
}
