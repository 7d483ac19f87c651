// swarm-sim: flies a scenario's lock-step mission in one process with the planner, behaviour and
// world cores and no DDS (the same trajectories as the processes in lock-step), and writes the
// same report and pictures as swarm-world. For tuning and for campaigns that want many runs fast.
#include "swarmnet/cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/tools/offline.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  return swarmnet::cli::guarded("swarm-sim", [&] {
    namespace po = boost::program_options;
    std::string log_level;
    const char* synopsis = "--scenario FILE [--out DIR] [--no-replan] [--lose ID@T ...]";
    std::string scenario_path;
    std::string out_dir;
    bool no_replan = false;
    std::vector<std::string> lose;
    po::options_description desc("swarm-sim options");
    desc.add_options()
        ("scenario", po::value<std::string>(&scenario_path)->required(), "scenario YAML file")
        ("out", po::value<std::string>(&out_dir), "folder for report.json, trajectories.csv and the SVG pictures")
        ("no-replan", po::bool_switch(&no_replan),
         "never replan: keep the route of the start's threats (the agents still see the live threats)")
        ("lose", po::value<std::vector<std::string>>(&lose)->composing(),
         "ID@T: UAV ID's agent is gone at T s of mission time (repeatable), as when its process is killed: the "
         "UAV is lost, its airframe hovers on as an obstacle, and the run ends as swarm-world's would");
    swarmnet::cli::addLogOption(desc, log_level);
    if (const int rc = swarmnet::cli::parse("swarm-sim", synopsis, desc, argc, argv, log_level); rc >= 0) {
      return rc;
    }
    auto usage = [&](const std::string& message) { return swarmnet::cli::usageError("swarm-sim", synopsis, message); };
    swarmnet::tools::OfflineOptions options;
    for (const std::string& l : lose) {
      const auto at = l.find('@');
      swarmnet::tools::OfflineLoss loss;
      char* end = nullptr;
      errno = 0;
      const unsigned long id = at == std::string::npos ? 0 : std::strtoul(l.c_str(), &end, 10);
      const bool id_ok = at != std::string::npos && at > 0 && end == l.c_str() + at && errno == 0 && id >= 1 &&
                         id <= 0xffffffffUL && l[0] != '-' && l[0] != '+';
      const char* t_text = id_ok ? l.c_str() + at + 1 : "";
      const double t = id_ok ? std::strtod(t_text, &end) : 0.0;
      if (!id_ok || *t_text == '\0' || *end != '\0' || !std::isfinite(t) || t < 0.0) {
        return usage("option '--lose' must be ID@T (a UAV id >= 1, a time >= 0 in s), got '" + l + "'");
      }
      loss.id = static_cast<std::uint32_t>(id);
      loss.t = t;
      options.losses.push_back(loss);
    }
    auto log = swarmnet::makeLogger("sim", log_level);
    auto scenario = swarmnet::loadScenarioFile(scenario_path);
    if (no_replan) {
      scenario.planner.replan = false;
    }
    for (const auto& loss : options.losses) {
      if (loss.id > scenario.uavs.size()) {
        return usage("option '--lose': " + scenario_path + " has UAVs 1.." + std::to_string(scenario.uavs.size()) +
                     ", got UAV " + std::to_string(loss.id));
      }
    }
    const auto run = swarmnet::tools::flyOffline(scenario, options);
    const auto& r = run.report;
    std::size_t lost = 0;
    for (const auto& u : r.uavs) {
      lost += u.status == "lost" ? 1 : 0;
    }
    log->info("mission {} ({}): {}/{} arrived, {} lost, {} threat entries, {} collisions, min separation {:.2f} m, "
              "min clearance {:.2f} m, {:.2f} s simulated in {:.2f} s wall",
              r.success ? "SUCCEEDED" : "FAILED", r.end_reason, r.arrived_count, r.uav_count, lost,
              r.threat_entries_total,
              r.collisions, r.min_separation, r.min_threat_clearance, r.mission_time_s, r.wall_time_s);
    if (!out_dir.empty()) {
      swarmnet::world::writeRunOutputs(out_dir, r, run.scene, run.samples,
                                       swarmnet::world::defaultSnapshotTimes(r.mission_time_s));
    }
    return r.success ? 0 : 1;
  });
}
