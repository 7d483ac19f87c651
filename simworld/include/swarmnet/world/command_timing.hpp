#pragma once
// CommandTiming: how fresh the commands the world applies are (issue 14: realtime at size). No
// DDS. At each step the world tells it, for every flying UAV, the tick its applied command answered;
// it keeps two distributions over (step, UAV):
//  - the command's age: the step's tick minus the tick of the state the command answered (lock-step:
//    always 0; realtime: 0 when the agent answered within the tick it was sent);
//  - the ticks without a fresh command: 0 when the UAV's command is new at this step, else one
//    more than at the step before (a UAV flying on a stale command).
#include <cstdint>
#include <vector>

namespace swarmnet::world {

/// A distribution of whole numbers of ticks: counts by value.
class TickHistogram {
 public:
  void add(std::uint64_t value);
  std::uint64_t count() const { return count_; }
  /// The smallest value v with at least q of the samples <= v (q in (0, 1]); 0 when empty.
  std::uint64_t quantile(double q) const;
  std::uint64_t max() const { return count_ == 0 ? 0 : static_cast<std::uint64_t>(counts_.size() - 1); }

 private:
  std::vector<std::uint64_t> counts_; ///< [value]
  std::uint64_t count_ = 0;
};

class CommandTiming {
 public:
  /// Above these, the world warns (report.json `commands`, docs/performance.md): p99 of the age
  /// at most 2 ticks, and no UAV more than 10 ticks (0.5 s at 20 Hz) on a stale command.
  static constexpr std::uint64_t kAgeP99Bound = 2;
  static constexpr std::uint64_t kStaleBound = 10;

  explicit CommandTiming(std::uint32_t uav_count) : last_(uav_count, -1), stale_run_(uav_count, 0) {}
  /// The step of tick `tick` applies UAV `id`'s command that answered `answered` (< 0: it has none
  /// yet, which counts as stale from its first step on).
  void onApplied(std::uint64_t tick, std::uint32_t id, std::int64_t answered);
  /// A UAV (re)joins: its stale count starts again.
  void reset(std::uint32_t id);
  const TickHistogram& age() const { return age_; }
  const TickHistogram& stale() const { return stale_; }

 private:
  std::vector<std::int64_t> last_;       ///< [id - 1] the answered tick applied at the step before
  std::vector<std::uint64_t> stale_run_; ///< [id - 1]
  TickHistogram age_, stale_;
};

} // namespace swarmnet::world
