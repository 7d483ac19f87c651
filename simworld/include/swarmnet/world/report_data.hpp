#pragma once
// The run record: the data report.json, trajectories.csv and the pictures are made of (their
// schema and the CSV are report_json.hpp; the pictures, report.html and the run folder are
// report.hpp). Plain structs, no DDS.
#include "swarmnet/event_kinds.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/safety_note.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/world/metrics.hpp"

#include <cstdint>
#include <limits>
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
  /// What the safety filter did to the command applied on the step to this state
  /// (SimWorld::appliedSafety; none at tick 0).
  SafetyNote safety;
};

/// A hazard event.
struct HitRecord {
  HitKind kind = HitKind::ThreatEntry; ///< report.json: "threat_entry" or "collision"
  std::uint32_t uav_id = 0;      ///< the UAV concerned
  /// threat_entry: the threat's number (1-based, T1 = 1); collision: the other UAV's id.
  std::uint32_t other_id = 0;
  double t = 0.0;                ///< [s] time of the event
  Vec2 position = Vec2::Zero();  ///< [m] the UAV's position at the event
  /// [m] how deep: threat_entry: radius - distance to the centre; collision: the hazard
  /// detector's collision distance - separation.
  double depth = 0.0;
};

/// What the safety filter (issue 24) did to the commands applied, for one UAV or the whole swarm
/// (report.json `safety_filter`, and each UAV's). Counts are over (tick, UAV): a tick on which a UAV's
/// applied command was changed by its filter.
struct SafetyRecord {
  bool enabled = false;               ///< behavior.safety
  std::uint64_t ticks_changed = 0;    ///< ticks on which the filter changed the command
  double change_sum = 0.0;            ///< [m/s^2] sum of |filtered - desired| over those ticks
  double change_max = 0.0;            ///< [m/s^2] the largest |filtered - desired|
  std::uint64_t ticks_relaxed = 0;    ///< of those, ticks boxed in (constraints relaxed)
  std::uint64_t ticks_relaxed_threats = 0; ///< of those, ticks on which even the threats' were relaxed
  std::uint32_t uavs_changed = 0;     ///< the swarm's: UAVs whose command it changed at least once (per UAV: 0)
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
  SafetyRecord safety_filter;        ///< what its safety filter did (uavs_changed unused)
};

/// An injected fault (for later fault-injection runs; the list may be empty).
struct FaultRecord {
  FaultKind kind = FaultKind::Kill;  ///< report.json: its name ("kill", "pause", ...: event_kinds.hpp)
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
  std::uint32_t intervening = 0;     ///< UAVs whose command of the step to this tick their safety filter changed
};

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

/// Everything report.json holds.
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
  SafetyRecord safety_filter;        ///< the safety filter's interventions over the swarm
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

} // namespace swarmnet::world
