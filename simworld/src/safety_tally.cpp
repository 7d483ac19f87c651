#include "swarmnet/world/safety_tally.hpp"

#include <algorithm>

namespace swarmnet::world {

bool SafetyTally::count(std::uint32_t id) {
  const SafetyNote& n = held_.at(id - 1);
  if (!n.changed()) {
    return false;
  }
  SafetyRecord& s = per_uav_[id - 1];
  ++s.ticks_changed;
  s.change_sum += n.change;
  s.change_max = std::max(s.change_max, n.change);
  s.ticks_relaxed += n.relaxed != SafetyNote::kNone ? 1 : 0;
  s.ticks_relaxed_threats += n.relaxed == SafetyNote::kThreats ? 1 : 0;
  return true;
}

void SafetyTally::fill(RunReport& r, bool enabled) const {
  r.safety_filter = SafetyRecord{};
  r.safety_filter.enabled = enabled;
  for (std::size_t i = 0; i < per_uav_.size() && i < r.uavs.size(); ++i) {
    const SafetyRecord& s = per_uav_[i];
    r.uavs[i].safety_filter = s;
    r.uavs[i].safety_filter.enabled = enabled;
    r.safety_filter.ticks_changed += s.ticks_changed;
    r.safety_filter.change_sum += s.change_sum;
    r.safety_filter.change_max = std::max(r.safety_filter.change_max, s.change_max);
    r.safety_filter.ticks_relaxed += s.ticks_relaxed;
    r.safety_filter.ticks_relaxed_threats += s.ticks_relaxed_threats;
    r.safety_filter.uavs_changed += s.ticks_changed > 0 ? 1 : 0;
  }
}

} // namespace swarmnet::world
