#pragma once
// World core: kinematics of the UAVs and hazard detection. No DDS.
#include "swarmnet/event_kinds.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/world/hazards.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>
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

/// A hazard the world detected within one step.
struct Hazard {
  using Kind = HitKind; // the hit the world reports (HitRecord, HitEvent)
  Kind kind = Kind::ThreatEntry;
  std::uint32_t uav_id = 0;   ///< UAV (collision: the smaller id)
  std::uint32_t other_id = 0; ///< threat id (entry: index + 1 of the scenario's threats, then the added ones) or the other UAV's id (collision)
  /// [m] the UAV's position at the closest instant of the step (entry: its deepest point in the
  /// disc; collision: where it was when the pair came closest)
  Vec2 position = Vec2::Zero();
  double depth = 0.0;         ///< [m] how far inside the radius / below the collision radius (> 0)
};

/// A threat disc over one step: its centre moves on from -> to at constant velocity (a fixed
/// threat: from == to). id: the threat's id (1..), as in ThreatPicture.
struct ThreatSpan {
  std::uint32_t id = 0;
  Vec2 from = Vec2::Zero(); ///< [m] centre at the step's start
  Vec2 to = Vec2::Zero();   ///< [m] centre at its end
  double radius = 0.0;      ///< [m]
};

/// Detects threat entries and collisions continuously: within a step each UAV moves on the
/// straight segment from its previous to its new position (see hazards.hpp), and the checks use
/// the closest approach over that segment, not only the tick instants.
///
/// Threat entry: a UAV that was outside the disc at the start of the step (not flagged inside)
/// and whose segment comes strictly inside it (distance from the centre to the segment < radius);
/// depth = radius - that distance. After the step the UAV is flagged inside when its new position
/// is inside (a segment through the disc within one step is an entry and ends outside). A UAV
/// flagged inside that leaves and re-enters within one step is not a new entry. A UAV that starts
/// inside (at construction) is not entering; it can enter once it was outside.
///
/// Collision: a present pair whose closest approach over the step is < collision_radius; depth =
/// radius - that distance. Once per approach: a pair counts again only after a step whose whole
/// segment stayed >= the radius apart (or one of them was absent). Pairs closer than the radius
/// at construction are the initial condition, not an event.
///
/// Pairs are found with the uniform grid of sweptPairsWithin() (the same result as all pairs).
/// Events come out threat entries first, by (uav, threat), then collisions by (uav_id, other_id).
class HazardMonitor {
 public:
  /// threats: the discs (ids 1..M); collision_radius [m]; starts [m]: every UAV's start (index =
  /// id - 1); max_threat_id: the largest threat id update() may be given (threats that appear
  /// later; 0: M).
  HazardMonitor(std::vector<Threat> threats, double collision_radius, const std::vector<Vec2>& starts,
                std::uint32_t max_threat_id = 0);

  /// A threat appears (ThreatPicture): a UAV inside it at `positions` (index = id - 1) is there as
  /// an initial condition, like a UAV that starts inside, not entering; it can enter once out.
  void threatAppeared(std::uint32_t id, const Threat& disc, const std::vector<Vec2>& positions);

  /// Checks one step: UAV i moved on prev_positions[i] -> positions[i] [m]. Only UAVs with
  /// `present[i]` take part (index = id - 1); the three vectors have one entry per UAV of the
  /// constructor (std::invalid_argument otherwise).
  ///
  /// min_separation (optional, in/out) [m]: a running minimum of the pair distance. It is lowered
  /// to the smallest closest approach of the step's present pairs when that is smaller. Exact:
  /// the grid examines every pair whose closest approach is below max(collision_radius,
  /// *min_separation), so a pair it skips is at least *min_separation apart during the whole step
  /// and cannot lower it; the result equals the minimum over all pairs. Start it at +infinity (or
  /// at the tick-0 minimum); +infinity (or NaN, which counts as +infinity) examines all pairs for
  /// that step.
  ///
  /// threats (optional): the threats over this step, each on its own span (moving threats: the
  /// closest approach of the UAV's segment to the moving centre); ids <= max_threat_id
  /// (std::invalid_argument otherwise). Null: the constructor's discs, fixed.
  std::vector<Hazard> update(const std::vector<Vec2>& prev_positions, const std::vector<Vec2>& positions,
                             const std::vector<bool>& present, double* min_separation = nullptr,
                             const std::vector<ThreatSpan>* threats = nullptr);

 private:
  std::vector<ThreatSpan> fixed_; ///< the constructor's discs as spans (from == to)
  double collision_radius_;
  std::size_t n_;
  std::size_t ids_;          ///< max_threat_id
  std::vector<char> inside_; ///< [uav * ids_ + threat id - 1] inside the disc at the last tick
  /// Pairs (i, j), i < j, ascending, that came closer than the collision radius during the last
  /// step (at construction: that start closer). Every other pair is separated.
  std::vector<std::pair<std::size_t, std::size_t>> colliding_;
};

} // namespace swarmnet::world
