#include "swarmnet/world/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarmnet::world {

Body step(const Body& body, const Vec2& accel_demand, double dt, const Limits& limits) {
  const Vec2 a = isFinite(accel_demand) ? clampNorm(accel_demand, limits.max_accel) : Vec2(Vec2::Zero());
  Body next;
  next.velocity = clampNorm(body.velocity + a * dt, limits.max_speed);
  next.position = body.position + next.velocity * dt;
  return next;
}

namespace {

/// [m] the point at fraction t of the segment a -> b (exactly a at t = 0 and b at t = 1).
Vec2 pointAt(const Vec2& a, const Vec2& b, double t) {
  if (t <= 0.0) {
    return a;
  }
  if (t >= 1.0) {
    return b;
  }
  return a + t * (b - a);
}

} // namespace

HazardMonitor::HazardMonitor(std::vector<Threat> threats, double collision_radius, const std::vector<Vec2>& starts,
                             std::uint32_t max_threat_id)
    : collision_radius_(collision_radius), n_(starts.size()),
      ids_(std::max<std::size_t>(threats.size(), max_threat_id)), inside_(starts.size() * ids_, 0) {
  // Starting inside a disc (or too close to another UAV) is the initial condition, not an event.
  for (std::size_t k = 0; k < threats.size(); ++k) {
    fixed_.push_back(ThreatSpan{static_cast<std::uint32_t>(k + 1), threats[k].center, threats[k].center, threats[k].radius});
    threatAppeared(static_cast<std::uint32_t>(k + 1), threats[k], starts);
  }
  // The starts as a zero-length step: the pairs closer than the radius.
  for (const auto& p : sweptPairsWithin(starts, starts, std::vector<bool>(n_, true), collision_radius_)) {
    colliding_.emplace_back(p.i, p.j);
  }
}

void HazardMonitor::threatAppeared(std::uint32_t id, const Threat& disc, const std::vector<Vec2>& positions) {
  if (id < 1 || id > ids_ || positions.size() != n_) {
    throw std::invalid_argument("HazardMonitor::threatAppeared: threat " + std::to_string(id) + " of at most " +
                                std::to_string(ids_) + ", " + std::to_string(positions.size()) + " positions for " +
                                std::to_string(n_) + " UAVs");
  }
  for (std::size_t i = 0; i < n_; ++i) {
    inside_[i * ids_ + (id - 1)] = (positions[i] - disc.center).norm() < disc.radius;
  }
}

std::vector<Hazard> HazardMonitor::update(const std::vector<Vec2>& prev_positions, const std::vector<Vec2>& positions,
                                          const std::vector<bool>& present, double* min_separation,
                                          const std::vector<ThreatSpan>* threats) {
  if (prev_positions.size() != n_ || positions.size() != n_ || present.size() != n_) {
    throw std::invalid_argument("HazardMonitor::update: expected " + std::to_string(n_) + " UAVs, got " +
                                std::to_string(prev_positions.size()) + " previous positions, " +
                                std::to_string(positions.size()) + " positions and " +
                                std::to_string(present.size()) + " presence flags");
  }
  const std::vector<ThreatSpan>& spans = threats != nullptr ? *threats : fixed_;
  for (const ThreatSpan& th : spans) {
    if (th.id < 1 || th.id > ids_) {
      throw std::invalid_argument("HazardMonitor::update: threat id " + std::to_string(th.id) + " beyond " +
                                  std::to_string(ids_));
    }
  }
  std::vector<Hazard> out;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!present[i]) {
      continue;
    }
    for (const ThreatSpan& th : spans) {
      const Approach a = closestApproach(prev_positions[i], positions[i], th.from, th.to);
      char& inside = inside_[i * ids_ + (th.id - 1)];
      if (!inside && a.distance < th.radius) {
        out.push_back(Hazard{Hazard::Kind::ThreatEntry, static_cast<std::uint32_t>(i + 1), th.id,
                             pointAt(prev_positions[i], positions[i], a.t), th.radius - a.distance});
      }
      inside = (positions[i] - th.to).norm() < th.radius;
    }
  }

  // Collisions, and the running minimum separation: examine every pair that could come closer
  // than max(radius, current minimum); the others can neither collide nor lower the minimum.
  if (min_separation != nullptr && std::isnan(*min_separation)) {
    *min_separation = std::numeric_limits<double>::infinity();
  }
  const double bound =
      (min_separation != nullptr && *min_separation > collision_radius_) ? *min_separation : collision_radius_;
  std::vector<std::pair<std::size_t, std::size_t>> colliding;
  auto was = colliding_.cbegin(); // both lists ascend in (i, j): one merge walk
  for (const PairApproach& p : sweptPairsWithin(prev_positions, positions, present, bound)) {
    const double dist = p.approach.distance;
    if (min_separation != nullptr && dist < *min_separation) {
      *min_separation = dist;
    }
    if (!(dist < collision_radius_)) {
      continue;
    }
    const std::pair<std::size_t, std::size_t> key{p.i, p.j};
    while (was != colliding_.cend() && *was < key) {
      ++was;
    }
    if (was == colliding_.cend() || *was != key) {
      out.push_back(Hazard{Hazard::Kind::Collision, static_cast<std::uint32_t>(p.i + 1),
                           static_cast<std::uint32_t>(p.j + 1),
                           pointAt(prev_positions[p.i], positions[p.i], p.approach.t), collision_radius_ - dist});
    }
    colliding.push_back(key);
  }
  colliding_ = std::move(colliding);
  return out;
}

} // namespace swarmnet::world
