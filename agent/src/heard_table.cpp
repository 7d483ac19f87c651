#include "swarmnet/agent/heard_table.hpp"

#include <algorithm>

namespace swarmnet::agent {

void HeardTable::start(std::uint32_t self, std::uint32_t hold_ticks, double dt) {
  self_ = self;
  hold_ = hold_ticks;
  dt_ = dt;
  any_ = false;
  tick_ = 0;
  entries_.clear();
  held_used_ = 0;
}

bool HeardTable::onFrame(std::uint64_t tick, const std::vector<Heard>& heard) {
  if (any_ && tick <= tick_) {
    return false;
  }
  any_ = true;
  tick_ = tick;
  std::vector<Entry> next;
  next.reserve(heard.size() + entries_.size());
  for (const Heard& h : heard) {
    if (h.id != self_ && h.tick <= tick) {
      next.push_back(Entry{h, tick});
    }
  }
  std::sort(next.begin(), next.end(), [](const Entry& a, const Entry& b) { return a.state.id < b.state.id; });
  next.erase(std::unique(next.begin(), next.end(), [](const Entry& a, const Entry& b) { return a.state.id == b.state.id; }),
             next.end());
  // The older entries still held, for the ids this frame did not bring (obstacles are not held:
  // they are sensed every tick while they are there).
  const std::size_t fresh = next.size();
  for (const Entry& e : entries_) {
    if (e.state.obstacle || tick - e.heard_at > hold_) {
      continue;
    }
    const auto it = std::lower_bound(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(fresh), e.state.id,
                                     [](const Entry& a, std::uint32_t id) { return a.state.id < id; });
    if (it == next.begin() + static_cast<std::ptrdiff_t>(fresh) || it->state.id != e.state.id) {
      next.push_back(e);
    }
  }
  std::inplace_merge(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(fresh), next.end(),
                     [](const Entry& a, const Entry& b) { return a.state.id < b.state.id; });
  entries_ = std::move(next);
  return true;
}

std::vector<Neighbour> HeardTable::neighbours() const {
  std::vector<Neighbour> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) {
    Neighbour n{e.state.id, e.state.position, e.state.velocity, e.state.obstacle};
    if (e.state.tick < tick_) {
      // Dead reckoning to this tick (only then: a state of this very tick is used bit for bit).
      n.age = static_cast<double>(tick_ - e.state.tick) * dt_;
      n.position += e.state.velocity * n.age;
    }
    if (e.heard_at < tick_) {
      ++held_used_;
    }
    out.push_back(n);
  }
  return out;
}

} // namespace swarmnet::agent
