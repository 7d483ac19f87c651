#pragma once
// The world's unit tests' field: `n` UAVs 100 m apart on the y axis, far west of their target (no
// hazard, nobody arrives), 0.1 s ticks, 100 s.
#include "swarmnet/scenario.hpp"

#include <cstdint>

namespace swarmnet::testing {

inline Scenario farApart(std::uint32_t n) {
  Scenario s;
  s.world.dt = 0.1;
  s.world.duration = 100.0;
  s.target = Vec2(10000, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    s.uavs.push_back(Vec2(0, 100.0 * i));
  }
  return s;
}

} // namespace swarmnet::testing
