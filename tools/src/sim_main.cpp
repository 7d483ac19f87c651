// swarm-sim: flies a scenario's lock-step mission in one process with the planner, behaviour and
// world cores and no DDS (the same trajectories as the processes in lock-step), and writes the
// same report and pictures as swarm-world. For tuning and for campaigns that want many runs fast.
#include "swarmnet/cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/tools/offline.hpp"

#include <iostream>

int main(int argc, char** argv) {
  return swarmnet::cli::guarded("swarm-sim", [&] {
    namespace po = boost::program_options;
    std::string log_level;
    const char* synopsis = "--scenario FILE [--out DIR] [--no-replan]";
    std::string scenario_path;
    std::string out_dir;
    bool no_replan = false;
    po::options_description desc("swarm-sim options");
    desc.add_options()
        ("scenario", po::value<std::string>(&scenario_path)->required(), "scenario YAML file")
        ("out", po::value<std::string>(&out_dir), "folder for report.json, trajectories.csv and the SVG pictures")
        ("no-replan", po::bool_switch(&no_replan),
         "never replan: keep the route of the start's threats (the agents still see the live threats)");
    swarmnet::cli::addLogOption(desc, log_level);
    if (const int rc = swarmnet::cli::parse("swarm-sim", synopsis, desc, argc, argv, log_level); rc >= 0) {
      return rc;
    }
    auto log = swarmnet::makeLogger("sim", log_level);
    auto scenario = swarmnet::loadScenarioFile(scenario_path);
    if (no_replan) {
      scenario.planner.replan = false;
    }
    const auto run = swarmnet::tools::flyOffline(scenario);
    const auto& r = run.report;
    log->info("mission {} ({}): {}/{} arrived, {} threat entries, {} collisions, min separation {:.2f} m, "
              "min clearance {:.2f} m, {:.2f} s simulated in {:.2f} s wall",
              r.success ? "SUCCEEDED" : "FAILED", r.end_reason, r.arrived_count, r.uav_count, r.threat_entries_total,
              r.collisions, r.min_separation, r.min_threat_clearance, r.mission_time_s, r.wall_time_s);
    if (!out_dir.empty()) {
      swarmnet::world::writeRunOutputs(out_dir, r, run.scene, run.samples,
                                       swarmnet::world::defaultSnapshotTimes(r.mission_time_s));
    }
    return r.success ? 0 : 1;
  });
}
