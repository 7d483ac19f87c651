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
  CostMode mode = CostMode::Safe; ///< default: never through a threat disc when avoidable
  double clearance = 10.0;        ///< [m] Safe mode: extra distance added to each threat radius
};

/// Bottom-level parameters. The paper gives none of them; docs/method.md says why these values.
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
  double arrival_radius = 25.0;      ///< [m] migration slows down inside this distance of the target
  double response_time = 0.5;        ///< [s] desired velocity -> acceleration time constant
  double w_neighbour = 4.0;
  double w_threat = 1.0;
  double w_migration = 1.0;
  double w_path = 0.5;
};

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
