#pragma once
// The scenario: what a YAML scenario file holds, as plain structs. Only swarm-world (and the
// planner's --plan-only mode) read files; every other process gets these values from the mission topic.
#include "swarmnet/geometry.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarmnet {

struct Threat {
  Vec2 center = Vec2::Zero(); ///< [m]
  double radius = 0.0;        ///< [m]
};

enum class ClockMode { Lockstep, Realtime };
enum class CostMode { Paper, Safe };

const char* toString(ClockMode m);
const char* toString(CostMode m);

struct WorldParams {
  double dt = 0.05;               ///< [s] integration step
  double duration = 60.0;         ///< [s] time limit
  double collision_radius = 1.0;  ///< [m]
  double target_radius = 15.0;    ///< [m]
};

struct PlannerParams {
  double k = 0.5;                 ///< [-] weight of the threat cost (eq. 6)
  CostMode mode = CostMode::Safe; ///< default: the paper's cost under the clearance constraint
  double clearance = 10.0;        ///< [m] Safe mode: the constraint keeps this far from each threat disc
  double length_scale = 0.0;      ///< [m] unit of length of the cost; 0 (key absent): the mean threat radius
  /// Replan when the threat picture changes (events: a threat added, removed, set moving, or a
  /// moving one that moved far enough). false: the route planned on the start's threats is kept
  /// (the agents still see the live threats).
  bool replan = true;
  /// [-] a moving threat asks for a new picture (and a replan) once its centre has moved this
  /// fraction of its radius since the last picture.
  double replan_motion = 0.5;
};

/// The radio between the UAVs in a simulation (scenario key `radio:`; world::Radio). The world is
/// the physics, and the radio is part of it: with each UAV's fix of tick k the world hands that
/// UAV's agent what it heard. docs/method.md "The radio" gives the models and their sources.
enum class RadioModel {
  Perfect,     ///< every flying UAV within the sense radius (interest::hearingRange) is heard, at once
  Disc,        ///< heard within `range`, each link each tick lost with probability `loss`, `latency_ticks` late
  LogDistance, ///< log-distance path loss with log-normal shadowing (Rappaport 2002, sec. 4.9-4.10), then `loss`
};
const char* toString(RadioModel m);

/// How the agents hear their neighbours: not a scenario key, the world's `--comms` (carried by the
/// mission). Radio: the world hands each UAV what it heard (world::Radio). Direct: the agents read
/// each other's own UavState on the bus, as a deployment without a world does.
enum class CommsMode { Radio, Direct };
const char* toString(CommsMode m);

struct RadioParams {
  RadioModel model = RadioModel::Perfect;
  /// [m] Disc: the hearing range. LogDistance: the distance at which the mean received power
  /// equals the receiver's sensitivity (half the packets arrive). Perfect: unused (0).
  double range = 0.0;
  double loss = 0.0;               ///< [-] in [0, 1): independent loss per link per tick (Disc, LogDistance)
  std::uint32_t latency_ticks = 0; ///< [ticks] a state of tick k is heard at tick k + latency_ticks
  std::uint64_t seed = 1;          ///< the draws are a hash of (seed, tick, sender, receiver)
  double path_loss_exponent = 2.7; ///< [-] LogDistance: n (2 free space, 2.7-3.5 urban; Rappaport table 4.2)
  double shadowing_db = 4.0;       ///< [dB] LogDistance: sigma of the log-normal shadowing
  /// [ticks] how long an agent keeps flying on a neighbour's newest heard state (dead-reckoned)
  /// while it hears nothing newer from it. Default: 0 with the perfect radio, 3 otherwise.
  std::uint32_t hold_ticks = 0;
};

/// Bottom-level parameters. The paper gives none of them; docs/method.md says why these values.
/// Each member (a double) also has its line in swarmnet/behavior_params.def (YAML key, bound, unit,
/// doc: parse, validation and the mission conversion walk that list) and a field of the same name
/// in idl/Mission.idl struct BehaviorParams, all in the same order.
struct BehaviorParams {
  double desired_distance = 12.0;     ///< [m] d
  double sense_radius = 15.0;        ///< [m] r
  double safety_margin = 10.0;       ///< [m] l, beyond each threat's radius
  double migration_speed = 15.0;     ///< [m/s] v
  double max_speed = 20.0;           ///< [m/s]
  double max_accel = 10.0;           ///< [m/s^2]
  double threat_push_max = 20.0;     ///< [m/s] saturation of the threat behaviour
  double threat_gain = 3.0;          ///< [1/s] push per metre inside the margin
  double path_radius = 12.0;         ///< [m] Reynolds path radius
  double path_predict_time = 0.5;    ///< [s] Reynolds prediction time
  double path_lookahead = 10.0;      ///< [m] seek distance ahead of the projection
  double migration_lookahead = 25.0; ///< [m] migration goal distance ahead along the route
  double response_time = 0.5;        ///< [s] desired velocity -> acceleration time constant
  double w_neighbour = 4.0;
  double w_threat = 1.0;
  double w_migration = 1.0;
  double w_path = 0.5;
  // Not in the paper (docs/method.md says why): separation, and settling once arrived.
  double separation_radius = 8.0;      ///< [m] repulsion acts on neighbours closer than this
  double separation_gain = 4.0;        ///< [1/s] repulsion per metre inside separation_radius
  double separation_brake_accel = 5.0; ///< [m/s^2] braking curve of the closing-speed limit
  double separation_stop = 3.0;        ///< [m] distance at which the allowed closing speed is 0
  double avoid_horizon = 2.0;          ///< [s] avoidance looks this far ahead for close approaches
  double avoid_distance = 3.0;         ///< [m] avoidance widens predicted misses to this distance
  double settle_margin = 6.0;          ///< [m] arrived UAVs keep out of target_radius + this
  double settle_gain = 1.0;            ///< [1/s] settling push per metre outside the region
  double w_separation = 1.0;
  double w_settle = 1.0;
  // Not in the paper (issue 24): the safety filter (agent::SafetyFilter) after the behaviours.
  double safety = 1.0;               ///< [-] a flag (Bound::Flag): 1 on, 0 off (the file: true / false)
  double safety_threat_margin = 1.0; ///< [m] the filter's growth of each threat disc
  double safety_uav_margin = 0.5;    ///< [m] the filter's growth of the collision radius
  double safety_gain = 1.0;          ///< [-] gamma in (0, 1]: B' >= (1 - gamma) B
};

/// A change of the threat picture during the flight (scenario `events:`, docs/running.md).
/// Threat ids: 1..M for the scenario's `threats` in order, then M+1, M+2, ... for the added
/// threats in the order of the events list.
struct ThreatEvent {
  enum class Kind { Add, Remove, Move };
  double t = 0.0;               ///< [s] simulated time: in effect for every tick at t or later
  Kind kind = Kind::Add;
  std::uint32_t id = 0;         ///< the threat: the one added (its new id), removed or set moving
  Threat threat;                ///< Add: the new disc
  Vec2 velocity = Vec2::Zero(); ///< [m/s] Move: the threat's velocity from t on (0: it stops)
};

const char* toString(ThreatEvent::Kind k);

struct Scenario {
  std::string name;            ///< from the file's `name`, else the file's stem
  std::string source;          ///< path the scenario was read from
  ClockMode clock = ClockMode::Lockstep;
  WorldParams world;
  std::vector<Threat> threats;
  Vec2 target = Vec2::Zero();
  std::vector<Vec2> uavs;      ///< start positions, UAV id = index + 1
  PlannerParams planner;
  BehaviorParams behavior;
  RadioParams radio;
  CommsMode comms = CommsMode::Radio; ///< the world's --comms (not a file key)
  std::vector<ThreatEvent> events;   ///< in time order (non-decreasing t), as the file lists them
  std::vector<std::string> warnings; ///< things worth telling the user that are not errors
};

/// A scenario that cannot be used. what() names the file, the key and the problem.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates a scenario file. Throws ScenarioError.
Scenario loadScenarioFile(const std::string& path);
/// Parses and validates scenario text; `source` names it in errors. Throws ScenarioError.
Scenario parseScenario(const std::string& text, const std::string& source);
/// Checks the values (also used for missions received over DDS). Throws ScenarioError.
void validateScenario(Scenario& s);

/// Centroid of the UAVs' start positions: the swarm's start for the planner.
Vec2 swarmStart(const Scenario& s);

} // namespace swarmnet
