#pragma once
// The threat picture as the world tells it to the swarm (idl/ThreatPicture.idl, issue 10): the live
// threats at a tick, each as a track, so that a reader computes a moving threat's centre at any time
// in closed form, c(t) = base + v (t - base_t): the very expression the world's ThreatPicture
// evaluates, hence the same bits for the agents' threat behaviour as for the world's hazards.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet {

struct ThreatTrack {
  std::uint32_t id = 0;         ///< 1..M the scenario's threats, then the added ones
  Vec2 base = Vec2::Zero();     ///< [m] centre at base_t
  double base_t = 0.0;          ///< [s]
  double radius = 0.0;          ///< [m]
  Vec2 velocity = Vec2::Zero(); ///< [m/s] constant from base_t on
  Vec2 centerAt(double t) const { return base + velocity * (t - base_t); }
};

struct SwarmPicture {
  std::uint64_t run_id = 0;
  std::uint32_t version = 0;       ///< 1 at the start, +1 each picture the world publishes
  std::uint64_t tick = 0;          ///< world tick of the picture
  double t = 0.0;                  ///< [s]
  Vec2 replan_from = Vec2::Zero(); ///< [m] the planner's start: centroid of the flying UAVs (v1: of the starts)
  std::string reason;              ///< why it was published
  std::vector<ThreatTrack> threats; ///< ascending id

  /// The threat discs at time t, in id order.
  std::vector<Threat> discsAt(double t) const;
  /// True when a threat moves (its discs then change with t).
  bool moving() const;
};

/// The most threats a picture on the wire may hold (a bound on what a rogue sample can make a
/// reader do; pictureFromMsg).
constexpr std::size_t kMaxPictureThreats = 1000000;

/// Whether `p` replaces the picture held: none held, another run's, or an older version.
inline bool replaces(const SwarmPicture& p, const std::optional<SwarmPicture>& held) {
  return !held || p.run_id != held->run_id || p.version > held->version;
}

} // namespace swarmnet
