// swarm-planner: the top level. Plans the swarm route from the mission (or, with --plan-only,
// from a scenario file with no DDS at all) and publishes it.
#include "swarmnet/cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/planner/planner_app.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/shutdown.hpp"

#include <iostream>

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown; // first: blocks SIGINT/SIGTERM before any thread starts
  return swarmnet::cli::guarded("swarm-planner", [&] {
    namespace po = boost::program_options;
    swarmnet::cli::CommonOptions common;
    swarmnet::planner::PlannerOptions opt;
    std::string scenario_path;
    std::string cost;
    double k = -1.0;
    bool plan_only = false;
    po::options_description desc("swarm-planner options");
    desc.add_options()
        ("plan-only", po::bool_switch(&plan_only), "plan from --scenario without DDS and print the route as JSON")
        ("scenario", po::value<std::string>(&scenario_path), "scenario YAML file (with --plan-only)")
        ("cost", po::value<std::string>(&cost), "cost mode: paper (eq. 3-6 verbatim) or safe (default: the mission's)")
        ("k", po::value<double>(&k), "weight of the threat cost, 0..1 (default: the mission's)")
        ("persist", po::bool_switch(&opt.persist), "stay up after the run finishes and plan the next mission");
    swarmnet::cli::addCommonOptions(desc, common);
    const char* synopsis = "[--plan-only --scenario FILE] [--cost paper|safe] [--k K] [--domain N]";
    if (const int rc = swarmnet::cli::parse("swarm-planner", synopsis, desc, argc, argv, common); rc >= 0) {
      return rc;
    }
    if (!cost.empty()) {
      if (cost == "paper") {
        opt.cost = swarmnet::CostMode::Paper;
      } else if (cost == "safe") {
        opt.cost = swarmnet::CostMode::Safe;
      } else {
        return swarmnet::cli::usageError("swarm-planner", synopsis, std::string("option '--cost' must be paper or safe, got '") + cost + "'");
      }
    }
    if (k != -1.0) {
      if (!(k >= 0.0 && k <= 1.0)) {
        return swarmnet::cli::usageError("swarm-planner", synopsis, "option '--k' must lie in [0, 1]");
      }
      opt.k = k;
    }
    if (plan_only) {
      if (scenario_path.empty()) {
        return swarmnet::cli::usageError("swarm-planner", synopsis, "--plan-only needs --scenario FILE");
      }
      auto s = swarmnet::loadScenarioFile(scenario_path);
      if (opt.cost) {
        s.planner.mode = *opt.cost;
      }
      if (opt.k) {
        s.planner.k = *opt.k;
      }
      const auto route = swarmnet::planner::plan(s.threats, swarmnet::swarmStart(s), s.target,
                                                 swarmnet::planner::PlannerConfig::from(s.planner));
      if (!route.found) {
        std::cerr << "swarm-planner: error: " << scenario_path << ": no route from the start to the target\n";
        return 1;
      }
      std::cout << swarmnet::planner::toJson(route) << std::endl;
      return 0;
    }
    if (!scenario_path.empty()) {
      return swarmnet::cli::usageError("swarm-planner", synopsis,
                                       "--scenario goes with --plan-only; over DDS the planner reads the mission topic");
    }
    opt.dds = common.dds;
    auto log = swarmnet::makeLogger("planner", common.log_level);
    swarmnet::planner::PlannerApp app(opt, log);
    return app.run(shutdown);
  });
}
