#pragma once
// PlannerApp: the glue of swarm-planner. Mission in, swarm route out.
#include "swarmnet/dds.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/shutdown.hpp"

#include <memory>
#include <optional>

namespace swarmnet::planner {

struct PlannerOptions {
  dds::DomainOptions dds;
  std::optional<CostMode> cost; ///< overrides the mission's cost mode
  std::optional<double> k;      ///< overrides the mission's k
  std::optional<double> length_scale; ///< [m] overrides the mission's planner.length_scale
  bool exact = false;           ///< PlannerConfig::exact
  double cutoff_tolerance = 0.1; ///< PlannerConfig::cutoff_tolerance
  bool persist = false;         ///< stay up after the run finishes and plan the next mission
};

/// The command line's overrides (cost, k, length_scale) applied to a scenario's planner values:
/// the one place both the DDS planner and --plan-only / --sweep-k take them.
void applyOverrides(PlannerParams& p, const PlannerOptions& options);

class PlannerApp {
 public:
  PlannerApp(PlannerOptions options, std::shared_ptr<spdlog::logger> log);
  ~PlannerApp();
  int run(ShutdownSignal& shutdown);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace swarmnet::planner
