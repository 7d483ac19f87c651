#pragma once
// report.json's schema and trajectories.csv, written and read in one place: the world writes them
// (reportJson, writeTrajectoriesCsv), swarm-view's replay and swarm-campaign read them back
// (from_json, readTrajectoriesCsv). Output never holds NaN or infinity: in JSON a value that does
// not exist (or is not finite) is null; in the CSV a non-finite number is an empty field.
//
// Reading is the writer's inverse and forgiving of age: a key that is missing (a report written
// before it existed) or null reads as what the writer writes null for (a time < 0 for "never",
// +infinity for an unmeasured distance, NaN for another number, 0 for an unknown collision
// radius), else the struct's default. A key of the wrong type throws std::runtime_error "key 'K'
// must be ..." (the caller adds the file's name). The metric series (`metrics`) are written only:
// a MetricSeries is not rebuilt from its min, mean and final.
#include "swarmnet/world/report_data.hpp"

#include <nlohmann/json.hpp>

#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace swarmnet::world {

/// The JSON of the schema: keys in the documented order.
using ReportJson = nlohmann::ordered_json;

/// The pretty JSON (indent 2, keys in the order below, ends with a newline) of a run:
///   scenario, scenario_source, mode, uav_count, arrived_count, mission_time_s, wall_time_s,
///   threat_entries_total, collisions, min_separation, min_threat_clearance,
///   metrics {order, safety, union, algebraic_connectivity: {min, mean, final}},
///   timeline {t, order, safety, union, algebraic_connectivity, min_separation, min_clearance,
///             arrived, active, intervening: [one value per TimelineSample]},
///   scene {target [x, y], target_radius, collision_radius, threats [{id, center [x, y], radius}],
///          starts [[x, y]...], voronoi_edges [[[ax, ay], [bx, by]]...],
///          threat_history [{id, radius, t_appeared, t_removed, added, track [[t, x, y]...]}]}
///          (the SceneGeometry; null from the one-argument reportJson),
///   route {waypoints [[x, y]...], cost, length, threat_cost, k, length_scale, mode, version} or null,
///   routes [{version, picture_version, reason, t, tick, length, cost, waypoints [[x, y]...]}],
///   replans [{picture_version, reason, t, tick, route_version, t_flown, tick_flown,
///             latency_ticks, latency_wall_ms}],
///   uavs [{id, status, arrived, arrival_time_s, path_length, threat_entries, lost_time_s, loss_reason,
///          safety_filter {ticks_changed, change_sum, change_max, ticks_relaxed, ticks_relaxed_threats}}],
///   hits [{kind, uav_id, other_id, t, position [x, y], depth}],
///   faults [{kind, uav_id, t_injected, t_detected, detection_delay_s, outcome}],
///   slots [{uav, agent, granted_s, released_s}] (agent: the nonce as "0x" and 16 hex digits),
///   dropped_samples,
///   radio {comms, model, range, loss, latency_ticks, seed, hold_ticks, path_loss_exponent, shadowing_db,
///          offered, heard, lost, late_dropped, obstacles, loss_rate} (the counts null under comms direct),
///   commands {applied, late, age_ticks {median, p99, max}, ticks_without_fresh {median, p99, max}},
///   safety_filter {enabled, ticks_changed, change_sum, change_max, ticks_relaxed, ticks_relaxed_threats,
///                  uavs_changed} (issue 24: SafetyRecord; change_* in m/s^2),
///   success, end_reason, warnings [string...].
/// Null: an empty metric series' min/mean/final, an infinite min_separation or
/// min_threat_clearance, a negative arrival_time_s / lost_time_s / t_detected /
/// detection_delay_s, a negative slot released_s, a replan's route_version 0 and negative t_flown / tick_flown /
/// latency_ticks / latency_wall_ms, and any other non-finite number.
/// The timeline's arrays have equal lengths: t rounded to the microsecond; the metrics and the
/// distances to 4 significant digits (kTimelineDigits), null where not measured (connectivity at a
/// tick it was not sampled, min_separation with fewer than 2 flying UAVs, min_clearance with no
/// threat counting); arrived, active and intervening (UAVs whose command the safety filter changed
/// on the step to the tick) are counts. The scene is what a viewer needs to draw the
/// map from report.json and trajectories.csv alone (the route versions are `routes`): threats are
/// the scenario's T1..Tn where they start (id = index + 1); threat_history lists the threats that
/// are not simply there for the whole run (added, removed or moving; t_removed null when never),
/// each with its track; collision_radius is null when not known (0).
std::string reportJson(const RunReport& report, const SceneGeometry& scene);
/// As above with `scene` null.
std::string reportJson(const RunReport& report);

/// Significant digits of the timeline's metrics and distances in report.json.
inline constexpr int kTimelineDigits = 4;

/// The report's JSON value with "scene": null (reportJson(report, scene) puts the scene there).
void to_json(ReportJson& j, const RunReport& r);
void to_json(ReportJson& j, const SceneGeometry& g);
/// Every key but `metrics` and `scene` (from_json of the SceneGeometry reads `scene`).
void from_json(const ReportJson& j, RunReport& r);
void from_json(const ReportJson& j, SceneGeometry& g);

/// CSV with header `t,id,x,y,vx,vy,safety_change,safety_relaxed`, one row per sample in the given
/// order, numbers as %.17g (locale independent, exact round trip), safety_relaxed 0, 1 or 2
/// (SafetyNote::Relaxed), "\n" line ends: identical runs give identical bytes.
void writeTrajectoriesCsv(std::ostream& out, const std::vector<TrajectorySample>& samples);

/// The samples of a trajectories.csv in file order (blank lines skipped); an empty field reads as
/// NaN. A file with the header `t,id,x,y,vx,vy` (written before the safety filter's columns) reads
/// with no safety note. Throws std::runtime_error "NAME: line N: ..." for a wrong header, a row
/// that is not 8 (6) numbers, a time that is not finite, an id that is not a UAV id (1..2^32 - 1),
/// or a safety note out of range (a change not finite or < 0, a code other than 0, 1, 2).
std::vector<TrajectorySample> readTrajectoriesCsv(std::istream& in, const std::string& name);

} // namespace swarmnet::world
