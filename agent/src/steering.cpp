#include "swarmnet/agent/steering.hpp"

namespace swarmnet::agent {

void Steering::start(const Scenario& mission) {
  behavior_ = SwarmBehavior();
  behavior_.setParams(mission.behavior);
  behavior_.setThreats(mission.threats);
  behavior_.setTarget(mission.target);
  behavior_.setArrival(mission.world.target_radius, mission.uavs.size());
  on_ = mission.behavior.safety != 0.0;
  filter_ = SafetyFilter();
  filter_.configure(mission.behavior, mission.world);
  collision_radius_ = mission.world.collision_radius;
  max_accel_ = mission.behavior.max_accel;
  dt_ = mission.world.dt;
}

double Steering::staleWidening(double age) const {
  // The world integrates v_i = clamp(v_{i-1} + clamp(u, a_max) dt, v_max), p_i = p_{i-1} + v_i dt;
  // the clamp onto the speed disc never moves v farther from v_0, so |v_i - v_0| <= i a_max dt.
  // After L = age / dt ticks the position is off p_0 + L v_0 dt by at most a_max dt^2 L (L + 1) / 2
  // = a_max age (age + dt) / 2, and over the next tick, which the filter predicts with v_0, by
  // a_max age dt more.
  return max_accel_ * age * (0.5 * age + 1.5 * dt_);
}

Steering::Command Steering::command(std::uint32_t id, const Kinematics& self, const std::vector<Neighbour>& neighbours) {
  Command out;
  out.desired = behavior_.update(id, self, neighbours).acceleration;
  out.acceleration = out.desired;
  if (!on_ || !isFinite(self.position) || !isFinite(self.velocity)) {
    return out; // no filter, or no own state to filter on (update() commands nothing then)
  }
  near_.clear();
  const auto& threats = behavior_.threats();
  const auto& velocities = behavior_.threatVelocities();
  for (std::size_t i = 0; i < threats.size(); ++i) {
    SafetyFilter::Obstacle o;
    o.position = threats[i].center;
    o.velocity = velocities[i];
    o.radius = threats[i].radius;
    o.threat = true;
    near_.push_back(o);
  }
  for (const Neighbour& n : neighbours) {
    if (n.id == id || !isFinite(n.position) || !isFinite(n.velocity) || !(n.age >= 0.0)) {
      continue;
    }
    SafetyFilter::Obstacle o;
    o.position = n.position; // dead-reckoned to the tick by the HeardTable: p + v age
    o.velocity = n.velocity;
    o.radius = collision_radius_ + staleWidening(n.age);
    o.shared = !n.obstacle;
    near_.push_back(o);
  }
  const SafetyFilter::Answer a = filter_.filter(out.desired, self.position, self.velocity, near_);
  out.acceleration = a.acceleration;
  out.safety.change = (a.acceleration - out.desired).norm();
  out.safety.relaxed = a.relaxed_threats ? SafetyNote::kThreats : a.relaxed_neighbours ? SafetyNote::kNeighbours : SafetyNote::kNone;
  return out;
}

} // namespace swarmnet::agent
