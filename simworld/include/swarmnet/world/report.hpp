#pragma once
// The run record and its writers: report.json, trajectories.csv, SVG pictures in the manner of
// the paper's figures 3 (route and trajectories) and 6 (snapshots), and report.html, the page a
// person reads first. Plain C++, no DDS. (Implemented in simworld/src/report/: json, csv, svg
// (the toolkit), figures, html, outputs.)
//
// Output never holds NaN or infinity: in JSON a value that does not exist (or is not finite) is
// null; in the CSV a non-finite number is an empty field; in the SVG non-finite points are skipped.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/world/metrics.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet::world {

/// One UAV's state at one instant.
struct TrajectorySample {
  double t = 0.0;                ///< [s] simulation time
  std::uint32_t id = 0;          ///< UAV id (1-based, U1 = 1)
  Vec2 position = Vec2::Zero();  ///< [m]
  Vec2 velocity = Vec2::Zero();  ///< [m/s]
};

/// A hazard event.
struct HitRecord {
  std::string kind;              ///< "threat_entry" or "collision"
  std::uint32_t uav_id = 0;      ///< the UAV concerned
  /// threat_entry: the threat's number (1-based, T1 = 1); collision: the other UAV's id.
  std::uint32_t other_id = 0;
  double t = 0.0;                ///< [s] time of the event
  Vec2 position = Vec2::Zero();  ///< [m] the UAV's position at the event
  /// [m] how deep: threat_entry: radius - distance to the centre; collision: the hazard
  /// detector's collision distance - separation.
  double depth = 0.0;
};

/// One UAV's outcome.
struct UavRecord {
  std::uint32_t id = 0;
  std::string status = "absent";     ///< "arrived", "active", "lost" or "absent"
  bool arrived = false;
  double arrival_time_s = -1.0;      ///< [s] < 0: never arrived (JSON null)
  double path_length = 0.0;          ///< [m] length flown
  std::uint32_t threat_entries = 0;
  double lost_time_s = -1.0;         ///< [s] < 0: never lost (JSON null)
  /// Why a lost or absent UAV is: "agent gone (left, or its lease ran out)", "agent crashed
  /// (SIGSEGV)", "its agent never came", ... (empty otherwise: JSON null).
  std::string loss_reason;
};

/// An injected fault (for later fault-injection runs; the list may be empty).
struct FaultRecord {
  std::string kind;
  std::uint32_t uav_id = 0;
  double t_injected = 0.0;           ///< [s]
  double t_detected = -1.0;          ///< [s] < 0: never detected (JSON null)
  double detection_delay_s = -1.0;   ///< [s] wall-clock time from injection to detection (< 0: JSON null)
  std::string outcome;
};

/// One agent's hold on one UAV slot, as the world granted it (SlotAuthority keeps them: its Tenure).
struct SlotRecord {
  std::uint32_t id = 0;              ///< the UAV
  std::uint64_t agent_nonce = 0;     ///< the agent (JSON: 16 hex digits, as the agents' logs write it)
  double granted_s = 0.0;            ///< [s] at the grant (the world: wall time since it came up)
  double released_s = -1.0;          ///< [s] when its holder was lost or left (< 0: held, JSON null)
};

/// The planned swarm route.
struct RouteRecord {
  std::vector<Vec2> waypoints;       ///< [m] start, Voronoi nodes..., target
  double cost = 0.0;                 ///< [-] eq. 6 total
  double length = 0.0;               ///< [m]
  double threat_cost = 0.0;          ///< [-] eq. 4 sum, lengths in units of length_scale
  double k = 0.0;                    ///< [-] threat weight of eq. 6
  double length_scale = 0.0;         ///< [m] s, the unit of length of cost and threat_cost
  std::string mode;                  ///< "paper" or "safe"
  std::uint32_t version = 0;
  bool present = false;              ///< false: no route was received (JSON null)
};

/// One version of the swarm route as the world received it (issue 10: the planner replans when the
/// threat picture changes).
struct RouteVersionRecord {
  std::uint32_t version = 0;         ///< the route's version (hash of the planner's inputs)
  std::uint32_t picture_version = 0; ///< the threat picture it was planned on (0: the mission's threats)
  std::string reason;                ///< why it was planned: "mission", or the picture's reason
  double t = 0.0;                    ///< [s] simulation time at which the world first had it
  std::uint64_t tick = 0;            ///< world tick at which the world first had it
  double length = 0.0;               ///< [m]
  double cost = 0.0;                 ///< [-] eq. 6 total
  std::vector<Vec2> waypoints;       ///< [m]
};

/// One change of the threat picture that asked for a replan, and how the swarm answered it.
struct ReplanRecord {
  std::uint32_t picture_version = 0; ///< the picture published for it (2, 3, ...)
  std::string reason;                ///< e.g. "T11 added", "T11 removed", "T2 moved 6.3 m"
  double t = 0.0;                    ///< [s] simulation time of the change (the tick it took effect)
  std::uint64_t tick = 0;
  std::uint32_t route_version = 0;   ///< the route planned on it (0: none came)
  /// [s] / tick at which every active agent's command was computed on that route (< 0: never;
  /// JSON null).
  double t_flown = -1.0;
  std::int64_t tick_flown = -1;
  std::int64_t latency_ticks = -1;   ///< tick_flown - tick (< 0: JSON null)
  double latency_wall_ms = -1.0;     ///< [ms] wall time from the picture's publication to that (< 0: JSON null)
};

/// The swarm at one recorded tick (one per tick with a flying UAV: the ticks of trajectories.csv),
/// over the UAVs flying then. Not measured: NaN (connectivity) or +infinity (the distances), which
/// report.json writes as null.
struct TimelineSample {
  double t = 0.0;                    ///< [s] the tick's simulation time
  double order = 0.0;                ///< [-] SwarmMetrics::order of the tick
  double safety = 1.0;               ///< [-] SwarmMetrics::safety
  double union_ = 1.0;               ///< [-] SwarmMetrics::union_
  /// [-] SwarmMetrics::connectivity; NaN when not sampled at this tick (a large swarm's is
  /// sampled every few ticks: SimWorld::record).
  double connectivity = std::numeric_limits<double>::quiet_NaN();
  /// [m] smallest distance between two flying UAVs at the tick (not over the step); +infinity when
  /// fewer than 2 fly.
  double min_separation = std::numeric_limits<double>::infinity();
  /// [m] smallest (distance to a live threat's centre - its radius) of a flying UAV at the tick,
  /// negative inside; a threat a UAV started inside is left out for it until it is out by the
  /// safety margin (as RunReport::min_threat_clearance). +infinity when no threat counts.
  double min_clearance = std::numeric_limits<double>::infinity();
  std::uint32_t arrived = 0;         ///< UAVs that have arrived by the tick
  std::uint32_t active = 0;          ///< UAVs flying (Active or Arrived) at the tick
};

/// Everything report.json holds.
/// How the agents heard each other, and how fresh the applied commands were (report.json `radio`
/// and `commands`).
struct CommsRecord {
  std::string mode = "radio";       ///< "radio" (world::Radio) or "direct" (the agents' own states on the bus)
  RadioParams radio;                ///< the scenario's radio (the perfect one under direct)
  bool radio_measured = false;      ///< the counts below are the world's radio's (false: direct)
  std::uint64_t offered = 0, heard = 0, lost = 0, late_dropped = 0, obstacles = 0;
  double loss_rate = 0.0;           ///< lost / offered
  /// Over every (step, flying UAV): the applied command's age [ticks] and the ticks without a
  /// fresh command (CommandTiming); quantiles of whole ticks.
  std::uint64_t applied = 0;
  std::uint64_t age_median = 0, age_p99 = 0, age_max = 0;
  std::uint64_t stale_median = 0, stale_p99 = 0, stale_max = 0;
  /// Well-formed commands that came after the world had moved past their tick (in lock-step, a
  /// repeat answering a frame the world offered again; in realtime, one overtaken by a newer):
  /// discarded, and no bad sample.
  std::uint64_t late = 0;
};

struct RunReport {
  std::string scenario;
  std::string scenario_source;
  std::string mode = "lockstep";     ///< "lockstep" or "realtime"
  std::uint32_t uav_count = 0;
  std::uint32_t arrived_count = 0;
  double mission_time_s = 0.0;       ///< [s] simulation time at the end
  double wall_time_s = 0.0;          ///< [s] wall-clock duration
  std::uint32_t threat_entries_total = 0;
  std::uint32_t collisions = 0;
  /// [m] over the run; +infinity (JSON null) when never measured (fewer than 2 UAVs).
  double min_separation = std::numeric_limits<double>::infinity();
  /// [m] over the run, negative inside a threat; +infinity (JSON null) when never measured.
  double min_threat_clearance = std::numeric_limits<double>::infinity();
  MetricSeries order, safety, union_, connectivity;
  std::vector<TimelineSample> timeline; ///< every recorded tick, in time order
  RouteRecord route;                 ///< the route flown last
  std::vector<RouteVersionRecord> routes; ///< every route version, in the order the world had them
  std::vector<ReplanRecord> replans;      ///< every picture change after the first, in time order
  std::vector<UavRecord> uavs;
  std::vector<HitRecord> hits;
  std::vector<FaultRecord> faults;
  std::vector<SlotRecord> slots;     ///< every slot tenure, in the order of the grants
  std::uint64_t dropped_samples = 0; ///< bad samples on the wire that the world dropped
  CommsRecord comms;
  bool success = false;
  std::string end_reason;
  std::vector<std::string> warnings;
};

/// A threat that is not simply there for the whole run (issue 10's events): added, removed or
/// moving. The pictures draw it where it was: an added one with its time, a moving one as its track.
struct ThreatHistory {
  std::uint32_t id = 0;       ///< T-number (1..M the scenario's, then the added ones)
  double radius = 0.0;        ///< [m]
  double t_appeared = 0.0;    ///< [s] 0 for a scenario threat
  double t_removed = -1.0;    ///< [s] < 0: still there at the run's end
  bool added = false;         ///< an add_threat event made it
  /// (t, centre) from its appearance to its removal or the run's end: one point for a threat that
  /// never moves, the corners of its track otherwise.
  std::vector<std::pair<double, Vec2>> track;
};

/// What the pictures draw besides the trajectories.
struct SceneGeometry {
  std::vector<Threat> threats;                        ///< T1..Tn in order
  Vec2 target = Vec2::Zero();                         ///< [m]
  double target_radius = 0.0;                         ///< [m] a UAV this close to `target` has arrived
  /// [m] the hazard detector's collision distance (world.collision_radius); 0: not known.
  double collision_radius = 0.0;
  std::vector<Vec2> starts;                           ///< [m] UAV start positions, id = index + 1
  std::vector<std::pair<Vec2, Vec2>> voronoi_edges;   ///< [m] finite edges (clipped to the view)
  std::vector<Vec2> route;                            ///< [m] planned route, may be empty
  /// [m] the route versions flown before `route` (replans), oldest first; may be empty.
  std::vector<std::vector<Vec2>> earlier_routes;
  /// The threats that events added, removed or moved (the ones of `threats` among them too).
  std::vector<ThreatHistory> threat_history;
};

/// The pretty JSON (indent 2, keys in the order below, ends with a newline) of a run:
///   scenario, scenario_source, mode, uav_count, arrived_count, mission_time_s, wall_time_s,
///   threat_entries_total, collisions, min_separation, min_threat_clearance,
///   metrics {order, safety, union, algebraic_connectivity: {min, mean, final}},
///   timeline {t, order, safety, union, algebraic_connectivity, min_separation, min_clearance,
///             arrived, active: [one value per TimelineSample]},
///   scene {target [x, y], target_radius, collision_radius, threats [{id, center [x, y], radius}],
///          starts [[x, y]...], voronoi_edges [[[ax, ay], [bx, by]]...],
///          threat_history [{id, radius, t_appeared, t_removed, added, track [[t, x, y]...]}]}
///          (the SceneGeometry; null from the one-argument reportJson),
///   route {waypoints [[x, y]...], cost, length, threat_cost, k, length_scale, mode, version} or null,
///   routes [{version, picture_version, reason, t, tick, length, cost, waypoints [[x, y]...]}],
///   replans [{picture_version, reason, t, tick, route_version, t_flown, tick_flown,
///             latency_ticks, latency_wall_ms}],
///   uavs [{id, status, arrived, arrival_time_s, path_length, threat_entries, lost_time_s, loss_reason}],
///   hits [{kind, uav_id, other_id, t, position [x, y], depth}],
///   faults [{kind, uav_id, t_injected, t_detected, detection_delay_s, outcome}],
///   slots [{uav, agent, granted_s, released_s}] (agent: the nonce as "0x" and 16 hex digits),
///   dropped_samples,
///   radio {comms, model, range, loss, latency_ticks, seed, hold_ticks, path_loss_exponent, shadowing_db,
///          offered, heard, lost, late_dropped, obstacles, loss_rate} (the counts null under comms direct),
///   commands {applied, late, age_ticks {median, p99, max}, ticks_without_fresh {median, p99, max}},
///   success, end_reason, warnings [string...].
/// Null: an empty metric series' min/mean/final, an infinite min_separation or
/// min_threat_clearance, a negative arrival_time_s / lost_time_s / t_detected /
/// detection_delay_s, a negative slot released_s, a replan's route_version 0 and negative t_flown / tick_flown /
/// latency_ticks / latency_wall_ms, and any other non-finite number.
/// The timeline's arrays have equal lengths: t rounded to the microsecond; the metrics and the
/// distances to 4 significant digits (kTimelineDigits), null where not measured (connectivity at a
/// tick it was not sampled, min_separation with fewer than 2 flying UAVs, min_clearance with no
/// threat counting); arrived and active are counts. The scene is what a viewer needs to draw the
/// map from report.json and trajectories.csv alone (the route versions are `routes`): threats are
/// the scenario's T1..Tn where they start (id = index + 1); threat_history lists the threats that
/// are not simply there for the whole run (added, removed or moving; t_removed null when never),
/// each with its track; collision_radius is null when not known (0).
std::string reportJson(const RunReport& report, const SceneGeometry& scene);
/// As above with `scene` null.
std::string reportJson(const RunReport& report);

/// Significant digits of the timeline's metrics and distances in report.json.
inline constexpr int kTimelineDigits = 4;

/// CSV with header `t,id,x,y,vx,vy`, one row per sample in the given order, numbers as %.17g
/// (locale independent, exact round trip), "\n" line ends: identical runs give identical bytes.
void writeTrajectoriesCsv(std::ostream& out, const std::vector<TrajectorySample>& samples);

/// Figure-3 style picture: threat discs with radii and labels, Voronoi edges, the route with
/// numbered waypoints, one coloured trajectory per UAV, starts, target, metre axes, legend, title.
/// Equal aspect ratio, north up. Samples of one UAV are drawn in time order.
std::string trajectorySvg(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                          const std::string& title);

/// [s] each panel's trail: the samples of the last kSnapshotTrail seconds before the panel time.
inline constexpr double kSnapshotTrail = 2.0;
/// [s] a UAV is drawn in a panel only when it has a sample this close to the panel time (a lost
/// UAV disappears instead of being frozen at its last position).
inline constexpr double kSnapshotTolerance = 1.0;

/// Figure-6 style picture: one panel per requested time (1x1..1x3, then 2x2, then rows of 3),
/// each with threats, route, target, the UAVs at the sample time nearest the requested time and
/// their trails, and that time written in the panel. All panels share one scale.
std::string snapshotsSvg(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                         const std::vector<double>& times, const std::string& title);

/// [s] the snapshot times for a run of T = mission_time_s: the paper's 5.4, 9.7 and 14.6 s that
/// are <= T, then T itself when it is more than 1 s after the last of those. When that gives fewer
/// than 3 times, the four times T/4, T/2, 3T/4, T instead. E.g. T = 20: {5.4, 9.7, 14.6, 20};
/// T = 15: {5.4, 9.7, 14.6}; T = 12: {5.4, 9.7, 12}; T = 8: {2, 4, 6, 8}. Empty for T <= 0 or
/// non-finite T.
std::vector<double> defaultSnapshotTimes(double mission_time_s);

/// report.html: one self-contained page of the run (inline CSS and SVG, no script, no link to the
/// network): a header with the scenario, mode, outcome and the key numbers; the two pictures
/// (trajectory_svg and snapshots_svg as trajectorySvg and snapshotsSvg drew them, embedded inline
/// with their ids prefixed so that they stay unique); line charts of the timeline (order, safety,
/// union, algebraic connectivity, min separation with the collision radius, min clearance with
/// its zero line, arrivals) decimated to at most kHtmlPlotPoints points per line; the route
/// versions, replans, UAVs, faults and hits as tables ("none" when empty). Marks for machines:
/// <span id="success">, <svg id="plot-order"> (plot-safety, plot-union, plot-connectivity,
/// plot-min-separation, plot-min-clearance, plot-arrivals), <table id="uavs"> with one
/// <tr data-uav="ID"> per UAV, tables routes, replans, faults and hits. All text is escaped.
std::string reportHtml(const RunReport& report, const SceneGeometry& scene,
                       const std::string& trajectory_svg, const std::string& snapshots_svg);

/// At most this many points per line of report.html's charts (min and max of each bucket of
/// consecutive samples, so that spikes survive).
inline constexpr std::size_t kHtmlPlotPoints = 800;

/// Creates `dir` (with parents) if needed and writes report.json, trajectories.csv,
/// trajectories.svg, snapshots.svg and report.html into it. Throws std::runtime_error naming the path that
/// could not be created or written.
void writeRunOutputs(const std::string& dir, const RunReport& report, const SceneGeometry& scene,
                     const std::vector<TrajectorySample>& samples,
                     const std::vector<double>& snapshot_times);

} // namespace swarmnet::world
