#include "swarmnet/world/command_timing.hpp"

#include <cmath>

namespace swarmnet::world {

void TickHistogram::add(std::uint64_t value) {
  constexpr std::uint64_t kCap = 1000000; // a value beyond is counted as the cap
  if (value > kCap) {
    value = kCap;
  }
  if (counts_.size() <= value) {
    counts_.resize(value + 1, 0);
  }
  ++counts_[value];
  ++count_;
}

std::uint64_t TickHistogram::quantile(double q) const {
  if (count_ == 0) {
    return 0;
  }
  const double need = std::ceil(q * static_cast<double>(count_));
  std::uint64_t seen = 0;
  for (std::size_t v = 0; v < counts_.size(); ++v) {
    seen += counts_[v];
    if (static_cast<double>(seen) >= need) {
      return v;
    }
  }
  return max();
}

void CommandTiming::onApplied(std::uint64_t tick, std::uint32_t id, std::int64_t answered) {
  if (id < 1 || id > last_.size()) {
    return;
  }
  const std::size_t i = id - 1;
  if (answered >= 0) {
    age_.add(tick >= static_cast<std::uint64_t>(answered) ? tick - static_cast<std::uint64_t>(answered) : 0);
  }
  const bool fresh = answered >= 0 && answered != last_[i];
  stale_run_[i] = fresh ? 0 : stale_run_[i] + 1;
  stale_.add(stale_run_[i]);
  last_[i] = answered;
}

void CommandTiming::reset(std::uint32_t id) {
  if (id >= 1 && id <= last_.size()) {
    stale_run_[id - 1] = 0;
    last_[id - 1] = -1;
  }
}

} // namespace swarmnet::world
