#pragma once
// What the safety filter (agent::SafetyFilter, issue 24) did to one UAV's command: the agent says it
// with the command (idl/SteeringCommand.idl: safety_change, safety_relaxed), the world counts it
// for the report and the view. Plain data, no DDS.
#include <cstdint>

namespace swarmnet {

struct SafetyNote {
  /// The relaxations of a boxed-in UAV (SafetyFilter::Answer), as the command sample carries them.
  enum Relaxed : std::uint8_t {
    kNone = 0,       ///< every constraint held
    kNeighbours = 1, ///< the neighbours' half-planes were relaxed by their least common slack
    kThreats = 2,    ///< the threats' too (they did not fit in the airframe's limit alone)
  };
  double change = 0.0;          ///< [m/s^2] |filtered - desired| (0: the command as the behaviours made it)
  std::uint8_t relaxed = kNone; ///< Relaxed
  bool changed() const { return change > 0.0 || relaxed != kNone; }
};

} // namespace swarmnet
