#pragma once
// World core: kinematics of the UAVs and hazard detection. No DDS.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <vector>

namespace swarmnet::world {

struct Body {
  Vec2 position = Vec2::Zero(); ///< [m]
  Vec2 velocity = Vec2::Zero(); ///< [m/s]
};

struct Limits {
  double max_speed = 20.0; ///< [m/s]
  double max_accel = 10.0; ///< [m/s^2]
};

/// One step of a 2-D point mass, semi-implicit Euler: the demanded acceleration is clamped to
/// max_accel, v += a dt is clamped to max_speed, then x += v dt. A non-finite demand counts as zero.
Body step(const Body& body, const Vec2& accel_demand, double dt, const Limits& limits);

/// A hazard the world detected.
struct Hazard {
  enum class Kind { ThreatEntry, Collision };
  Kind kind = Kind::ThreatEntry;
  std::uint32_t uav_id = 0;   ///< UAV (collision: the smaller id)
  std::uint32_t other_id = 0; ///< threat index + 1 (entry) or the other UAV's id (collision)
  Vec2 position = Vec2::Zero(); ///< [m] the UAV's position
  double depth = 0.0;         ///< [m] how far inside the radius / below the collision radius
};

/// Detects threat entries (a UAV crossing from outside to inside a threat disc: a UAV that starts
/// inside is not entering) and collisions (a pair coming closer than the collision radius: counted
/// once per approach, again only after they separated).
class HazardMonitor {
 public:
  HazardMonitor(std::vector<Threat> threats, double collision_radius, const std::vector<Vec2>& starts);

  /// Checks the positions of one tick. Only UAVs with `present[i]` take part (index = id - 1).
  std::vector<Hazard> update(const std::vector<Vec2>& positions, const std::vector<bool>& present);

 private:
  std::vector<Threat> threats_;
  double collision_radius_;
  std::size_t n_;
  std::vector<char> inside_;    ///< [uav * threats + threat]
  std::vector<char> colliding_; ///< [i * n + j], i < j
};

} // namespace swarmnet::world
