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
  max_speed_ = mission.behavior.max_speed;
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
    o.position = n.position - n.velocity * n.age; // where it was heard
    o.velocity = n.velocity;
    o.radius = collision_radius_ + max_speed_ * n.age;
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
