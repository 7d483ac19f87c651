#pragma once
// SafetyTally: what the agents' safety filters (agent::SafetyFilter, issue 24) did to the commands
// the world applied, per UAV and in total, for report.json's `safety_filter` and the timeline's
// `intervening`. The world learns it from each command sample (SafetyNote: how much the filter
// changed it, whether it relaxed). A command held over several ticks (realtime) counts on each
// tick it is applied. No DDS.
#include "swarmnet/safety_note.hpp"
#include "swarmnet/world/report_data.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmnet::world {

class SafetyTally {
 public:
  explicit SafetyTally(std::size_t uavs) : held_(uavs), per_uav_(uavs) {}

  /// The note of UAV id's new command (held with it until the next).
  void hold(std::uint32_t id, const SafetyNote& note) { held_.at(id - 1) = note; }
  /// The note of UAV id's command now.
  const SafetyNote& held(std::uint32_t id) const { return held_.at(id - 1); }
  /// UAV id's command is applied on a step: counted; true when the filter had changed it.
  bool count(std::uint32_t id);

  /// Fills r.safety_filter and every r.uavs[i]'s safety fields (r.uavs in id order, as SimWorld makes them).
  void fill(RunReport& r, bool enabled) const;

 private:
  std::vector<SafetyNote> held_;
  std::vector<SafetyRecord> per_uav_;
};

} // namespace swarmnet::world
