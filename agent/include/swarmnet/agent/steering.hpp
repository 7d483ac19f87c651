#pragma once
// Steering: one UAV's command, the behaviours' acceleration and then the safety filter (issue 24).
// swarm-agent's Pilot and swarm-sim (tools/src/offline.cpp) both compute every command here, so
// both engines fly the same filtered command, bit for bit. No DDS.
//
// The filter's inputs: the desired acceleration (SwarmBehavior::update), the UAV's own state, the
// threats as the behaviour holds them (the picture's discs where they are at the tick, with their
// tracks' velocities) grown by behavior.safety_threat_margin, and every neighbour heard at the
// collision radius + behavior.safety_uav_margin, at its dead-reckoned position (HeardTable: p + v
// age, for its latency and held states), widened by how far its bounded acceleration can have taken
// it off that line: max_accel age (age / 2 + 3 dt / 2) (staleWidening). A flying neighbour shares
// each pair's constraint (half each); a silent airframe is all this UAV's. With behavior.safety false the command is the behaviours'.
#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/agent/safety_filter.hpp"
#include "swarmnet/safety_note.hpp"
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <vector>

namespace swarmnet::agent {

class Steering {
 public:
  struct Command {
    Vec2 acceleration = Vec2::Zero(); ///< [m/s^2] what goes to the world
    Vec2 desired = Vec2::Zero();      ///< [m/s^2] the behaviours' own
    SafetyNote safety;                ///< what the filter did
  };

  /// A new mission: the behaviour's parameters, the mission's threats, its target and arrival, and
  /// the filter's settings (route and picture come later: behavior().setRoute, setPicture).
  void start(const Scenario& mission);

  SwarmBehavior& behavior() { return behavior_; }
  const SwarmBehavior& behavior() const { return behavior_; }
  const SafetyFilter& filter() const { return filter_; }
  bool filtering() const { return on_; }

  /// The command of UAV `id` at `self`, from these neighbours (as SwarmBehavior::update takes them).
  Command command(std::uint32_t id, const Kinematics& self, const std::vector<Neighbour>& neighbours);
  /// [m] how far a neighbour whose state is `age` [s] old (a whole number of ticks) can be off its
  /// dead-reckoned track at the end of the next tick: max_accel age (age / 2 + 3 dt / 2).
  double staleWidening(double age) const;

 private:
  SwarmBehavior behavior_;
  SafetyFilter filter_;
  bool on_ = false;
  double collision_radius_ = 0.0; ///< [m]
  double max_accel_ = 0.0;        ///< [m/s^2]
  double dt_ = 0.0;               ///< [s] the world's tick
  std::vector<SafetyFilter::Obstacle> near_; ///< reused between commands
};

} // namespace swarmnet::agent
