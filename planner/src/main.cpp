// swarm-planner: the top level. Plans the swarm route from the mission (or, with --plan-only,
// from a scenario file with no DDS at all) and publishes it; --sweep-k lists the trade-off front.
#include "swarmnet/dds_cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/params.hpp"
#include "swarmnet/planner/planner_app.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/planner/sweep.hpp"
#include "swarmnet/shutdown.hpp"

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <chrono>
#include <ctime>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>

namespace {

using swarmnet::planner::PlannerOptions;

/// The scenario with the command line's overrides.
swarmnet::Scenario loadWithOverrides(const std::string& path, const PlannerOptions& opt) {
  auto s = swarmnet::loadScenarioFile(path);
  swarmnet::planner::applyOverrides(s.planner, opt);
  return s;
}

swarmnet::planner::PlannerConfig configOf(const swarmnet::Scenario& s, const PlannerOptions& opt) {
  auto c = swarmnet::planner::PlannerConfig::from(s.planner);
  c.exact = opt.exact;
  c.cutoff_tolerance = opt.cutoff_tolerance;
  return c;
}

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

int planOnly(const std::string& path, const PlannerOptions& opt, bool timing) {
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  const auto s = loadWithOverrides(path, opt);
  const auto t1 = Clock::now();
  const std::clock_t c1 = std::clock();
  const auto route = swarmnet::planner::plan(s.threats, swarmnet::swarmStart(s), s.target, configOf(s, opt));
  if (timing) {
    const double cpu_ms = 1000.0 / CLOCKS_PER_SEC;
    std::cerr << "swarm-planner: " << s.threats.size() << " threats: load " << std::chrono::duration<double, std::milli>(t1 - t0).count()
              << " ms (cpu " << static_cast<double>(c1 - c0) * cpu_ms << " ms), plan " << msSince(t1) << " ms (cpu "
              << static_cast<double>(std::clock() - c1) * cpu_ms << " ms)\n";
  }
  if (!route.found) {
    std::cerr << "swarm-planner: error: " << path << ": no route from the start to the target\n";
    return 1;
  }
  std::cout << swarmnet::planner::toJson(route) << std::endl;
  return 0;
}

int sweep(const std::string& path, const PlannerOptions& opt, int steps, const std::string& svg_path) {
  const auto s = loadWithOverrides(path, opt);
  const auto sw = swarmnet::planner::sweepK(s.threats, swarmnet::swarmStart(s), s.target, configOf(s, opt), steps);
  if (sw.entries.empty()) {
    std::cerr << "swarm-planner: error: " << path << ": no route from the start to the target\n";
    return 1;
  }
  std::ofstream out(svg_path);
  out << swarmnet::planner::sweepSvg(sw, s.threats, s.name + ": optimal routes for k from 0 to 1");
  out.close();
  if (!out) {
    std::cerr << "swarm-planner: error: cannot write '" << svg_path << "'\n";
    return 1;
  }
  std::cout << swarmnet::planner::sweepJson(sw) << std::endl;
  return 0;
}

} // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // The planner allocates and frees vectors of a few MB per step (graph, bounds, Dijkstra): kept
  // on the heap instead of a fresh mmap each time, their pages are touched (faulted in) once.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
#endif
  // Over DDS: a ShutdownSignal, made before any thread starts (DDS's). --plan-only and --sweep-k
  // start no thread and need none (its watcher would hold the exit up to 100 ms).
  std::optional<swarmnet::ShutdownSignal> shutdown;
  swarmnet::cli::BusCommand cmd(
      "swarm-planner",
      "[--plan-only --scenario FILE | --sweep-k --scenario FILE [--steps N] [--svg FILE]] [--cost paper|safe] [--k K] "
      "[--length-scale S] [--exact] [--domain N]");
  PlannerOptions opt;
  std::string scenario_path;
  std::string cost;
  std::string svg_path = "k-sweep.svg";
  // Given or not: the notifiers say (a sentinel value could be what the user typed).
  double k = 0.0;
  double length_scale = 0.0;
  bool k_given = false;
  bool length_scale_given = false;
  int steps = 100;
  bool plan_only = false;
  bool sweep_k = false;
  bool timing = false;
  namespace po = boost::program_options;
  cmd.options().add_options()
      ("plan-only", po::bool_switch(&plan_only), "plan from --scenario without DDS and print the route as JSON")
      ("scenario", po::value<std::string>(&scenario_path), "scenario YAML file (with --plan-only or --sweep-k)")
      ("cost", po::value<std::string>(&cost), "cost mode: paper (eq. 3-6 on the paper's graph) or safe (the same cost under the clearance constraint; default: the mission's)")
      ("k", po::value<double>(&k)->notifier([&](double) { k_given = true; }), "weight of the threat cost, 0..1 (default: the mission's)")
      ("length-scale", po::value<double>(&length_scale)->notifier([&](double) { length_scale_given = true; }), "[m] unit of length of the cost, > 0 (default: the mission's planner.length_scale, else the mean threat radius)")
      ("cutoff-tolerance", po::value<double>(&opt.cutoff_tolerance), "fast mode: relative bound on the part of each edge's threat sum left out before the exact refinement, in (0, 1] (default 0.1; the route does not depend on it)")
      ("exact", po::bool_switch(&opt.exact), "sum the threat cost over every threat for every edge (the reference; slow for large fields)")
      ("sweep-k", po::bool_switch(&sweep_k), "with --scenario, no DDS: print every distinct optimal route for k from 0 to 1 as JSON and draw the front (--svg)")
      ("steps", po::value<int>(&steps), "--sweep-k: solve at k = i/steps, i = 0..steps, then between neighbouring routes (default 100)")
      ("svg", po::value<std::string>(&svg_path), "--sweep-k: the SVG file to write (default k-sweep.svg)")
      ("timing", po::bool_switch(&timing), "--plan-only: print the time to load the scenario and to plan on stderr")
      ("persist", po::bool_switch(&opt.persist), "stay up after the run finishes and plan the next mission");
  return cmd.run(argc, argv, [&] {
    if (!cost.empty()) {
      if (cost == "paper") {
        opt.cost = swarmnet::CostMode::Paper;
      } else if (cost == "safe") {
        opt.cost = swarmnet::CostMode::Safe;
      } else {
        return cmd.usageError("option '--cost' must be paper or safe, got '" + cost + "'");
      }
    }
    // The ranges are the scenario's (planner_params.def): planner.k, planner.length_scale.
    const auto& k_row = swarmnet::settingRow(swarmnet::plannerParamTable(), "k");
    const auto& scale_row = swarmnet::settingRow(swarmnet::plannerParamTable(), "length_scale");
    if (k_given) {
      if (!k_row.range.contains(k)) {
        return cmd.usageError("option '--k' " + k_row.range.must(k_row.unit));
      }
      opt.k = k;
    }
    if (length_scale_given) {
      if (!scale_row.range.contains(length_scale)) {
        return cmd.usageError("option '--length-scale' " + scale_row.range.must(scale_row.unit) + " [" + scale_row.unit + "]");
      }
      opt.length_scale = length_scale;
    }
    if (!(opt.cutoff_tolerance > 0.0 && opt.cutoff_tolerance <= 1.0)) {
      return cmd.usageError("option '--cutoff-tolerance' must lie in (0, 1]");
    }
    if (steps < 1) {
      return cmd.usageError("option '--steps' must be >= 1, got " + std::to_string(steps));
    }
    if (plan_only && sweep_k) {
      return cmd.usageError("give one of --plan-only and --sweep-k");
    }
    if (plan_only || sweep_k) {
      if (scenario_path.empty()) {
        return cmd.usageError(std::string(plan_only ? "--plan-only" : "--sweep-k") + " needs --scenario FILE");
      }
      return plan_only ? planOnly(scenario_path, opt, timing) : sweep(scenario_path, opt, steps, svg_path);
    }
    if (!scenario_path.empty()) {
      return cmd.usageError("--scenario goes with --plan-only or --sweep-k; over DDS the planner reads the mission topic");
    }
    opt.dds = cmd.common.dds;
    shutdown.emplace();
    auto log = swarmnet::makeLogger("planner", cmd.common.log_level);
    swarmnet::planner::PlannerApp app(opt, log);
    return app.run(*shutdown);
  });
}
