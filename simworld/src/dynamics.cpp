#include "swarmnet/world/dynamics.hpp"

namespace swarmnet::world {

Body step(const Body& body, const Vec2& accel_demand, double dt, const Limits& limits) {
  const Vec2 a = isFinite(accel_demand) ? clampNorm(accel_demand, limits.max_accel) : Vec2(Vec2::Zero());
  Body next;
  next.velocity = clampNorm(body.velocity + a * dt, limits.max_speed);
  next.position = body.position + next.velocity * dt;
  return next;
}

HazardMonitor::HazardMonitor(std::vector<Threat> threats, double collision_radius, const std::vector<Vec2>& starts)
    : threats_(std::move(threats)), collision_radius_(collision_radius), n_(starts.size()),
      inside_(starts.size() * threats_.size(), 0), colliding_(starts.size() * starts.size(), 0) {
  // Starting inside a disc (or too close to another UAV) is the initial condition, not an event.
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t k = 0; k < threats_.size(); ++k) {
      inside_[i * threats_.size() + k] = (starts[i] - threats_[k].center).norm() < threats_[k].radius;
    }
    for (std::size_t j = i + 1; j < n_; ++j) {
      colliding_[i * n_ + j] = (starts[i] - starts[j]).norm() < collision_radius_;
    }
  }
}

std::vector<Hazard> HazardMonitor::update(const std::vector<Vec2>& positions, const std::vector<bool>& present) {
  std::vector<Hazard> out;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!present[i]) {
      continue;
    }
    for (std::size_t k = 0; k < threats_.size(); ++k) {
      const double dist = (positions[i] - threats_[k].center).norm();
      const bool in = dist < threats_[k].radius;
      char& was = inside_[i * threats_.size() + k];
      if (in && !was) {
        out.push_back(Hazard{Hazard::Kind::ThreatEntry, static_cast<std::uint32_t>(i + 1),
                             static_cast<std::uint32_t>(k + 1), positions[i], threats_[k].radius - dist});
      }
      was = in;
    }
  }
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t j = i + 1; j < n_; ++j) {
      char& was = colliding_[i * n_ + j];
      if (!present[i] || !present[j]) {
        was = 0;
        continue;
      }
      const double dist = (positions[i] - positions[j]).norm();
      const bool close = dist < collision_radius_;
      if (close && !was) {
        out.push_back(Hazard{Hazard::Kind::Collision, static_cast<std::uint32_t>(i + 1), static_cast<std::uint32_t>(j + 1),
                             positions[i], collision_radius_ - dist});
      }
      was = close;
    }
  }
  return out;
}

} // namespace swarmnet::world
