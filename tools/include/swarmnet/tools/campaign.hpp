#pragma once
// swarm-campaign's core: collects the run folders of a campaign (scripts/campaign.sh) into
// campaign.json, campaign.md and campaign.svg. No DDS; plain files.
//
// A run folder holds what scripts/run_swarm.sh leaves (report.json, ...) and, when made by
// scripts/campaign.sh, campaign-run.json:
//   {"seed": S, "uavs": N, "threats": M, "popups": P, "scenario": "<file>", "generator_exit_code": G,
//    "exit_code": E}          (exit_code: run_swarm.sh's, null when it did not run; popups:
//                              swarm-scenario --popups, absent in campaigns made before it)
// Either may be missing: a run without report.json is a failure ("no report").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::tools {

/// What campaign.sh writes into each run folder.
inline constexpr const char* kRunMetaFile = "campaign-run.json";

/// One scenario of the campaign. std::nullopt: not known (JSON null, "-" in the table).
struct CampaignEntry {
  std::string run;                       ///< the run folder, as given
  std::string scenario;                  ///< report's scenario name ("" without a report)
  std::optional<std::uint64_t> seed;
  std::optional<int> uavs;               ///< campaign-run.json's, else the report's uav_count
  std::optional<int> threats;
  /// Pop-up threats (add_threat events): campaign-run.json's, else counted in the run's scenario file.
  std::optional<int> popups;
  std::optional<int> exit_code;          ///< run_swarm.sh's exit code
  std::optional<int> generator_exit_code;
  bool have_report = false;
  std::optional<std::uint32_t> uav_count; ///< the report's uav_count
  std::optional<std::uint32_t> arrived;  ///< arrived_count
  std::optional<std::uint32_t> entries;  ///< threat_entries_total
  std::optional<std::uint32_t> collisions;
  std::optional<double> min_separation;        ///< [m]
  std::optional<double> min_threat_clearance;  ///< [m]
  std::optional<double> mission_time_s;        ///< [s]
  std::optional<double> wall_time_s;           ///< [s]
  std::optional<double> collision_radius;      ///< [m] from the run's scenario file, when it loads
  /// The report says success and the exit code (when known) is 0.
  bool success = false;
  std::string reason;                    ///< why not a success ("" on success)
};

struct Campaign {
  std::vector<CampaignEntry> entries;    ///< in the order of the run folders given
  std::size_t successes = 0;
  double success_rate = 0.0;             ///< successes / entries (0 for no entries)
  double collision_radius = 1.0;         ///< [m] the line in the picture
};

/// Reads one run folder (never throws for a missing or broken report: that is a failure with
/// the reason recorded).
CampaignEntry readRun(const std::string& dir);

/// readRun() of every folder, then the totals. collision_radius: the given one, else the first
/// entry's that is known, else 1 m.
Campaign aggregate(const std::vector<std::string>& dirs, std::optional<double> collision_radius = std::nullopt);

/// {"runs": [{run, scenario, seed, uavs, threats, popups, uav_count, arrived, entries, collisions,
///  min_separation, min_threat_clearance, mission_time_s, wall_time_s, success, exit_code,
///  generator_exit_code, report, reason}],
///  "totals": {scenarios, successes, success_rate}, "collision_radius"}
/// (keys in this order; entries = the report's threat_entries_total, report = whether report.json
/// was read; reason null on success). Pretty (indent 2), ends with a newline; unknown values null.
std::string campaignJson(const Campaign& campaign);

/// Markdown: a title, one table row per entry (UAVs, seed, threats, pop-ups, arrived, entries, collisions,
/// min separation, mission time, wall time, result), then "Success rate: k/n (p %)".
std::string campaignMarkdown(const Campaign& campaign);

/// The closing line of the table, "Success rate: k/n (p %)".
std::string successLine(const Campaign& campaign);

/// Min separation [m] against swarm size [UAVs]: one marker (class "dot") per entry: green
/// circles for successes, red triangles for failures, hollow on the x axis when the run has no
/// min separation; a dashed line at the collision radius; axes with units; a legend.
std::string campaignSvg(const Campaign& campaign);

/// Writes campaign.json, campaign.md and campaign.svg into `dir` (created if needed). Throws
/// std::runtime_error naming the path that could not be written.
void writeCampaign(const std::string& dir, const Campaign& campaign);

/// 0 when every scenario succeeded, else 1.
int campaignExitCode(const Campaign& campaign);

} // namespace swarmnet::tools
