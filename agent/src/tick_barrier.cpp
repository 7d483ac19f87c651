#include "swarmnet/agent/tick_barrier.hpp"

#include <algorithm>

namespace swarmnet::agent {

void TickBarrier::start(std::uint64_t run_id, std::uint32_t self, ClockMode clock) {
  run_id_ = run_id;
  self_ = self;
  clock_ = clock;
  peers_.clear();
  own_.reset();
}

void TickBarrier::onStatus(std::uint64_t run_id, std::uint64_t tick, std::vector<std::uint32_t> active) {
  std::sort(active.begin(), active.end());
  active.erase(std::unique(active.begin(), active.end()), active.end());
  status_ = Status{run_id, tick, std::move(active)};
}

std::optional<std::string> TickBarrier::onPeerState(std::uint32_t id, const State& s) {
  if (id == self_) {
    return std::nullopt;
  }
  if (const auto it = peers_.find(id); it != peers_.end() && s.tick < it->second.tick) {
    return "UAV " + std::to_string(id) + " for tick " + std::to_string(s.tick) + ", older than its newest (" +
           std::to_string(it->second.tick) + ")";
  }
  peers_[id] = s;
  return std::nullopt;
}

void TickBarrier::onPeerGone(std::uint32_t id) { peers_.erase(id); }

void TickBarrier::onOwnState(const State& s) { own_ = s; }

std::optional<std::uint64_t> TickBarrier::pendingTick() const {
  if (!own_) {
    return std::nullopt;
  }
  return own_->tick;
}

const TickBarrier::State* TickBarrier::peer(std::uint32_t id) const {
  const auto it = peers_.find(id);
  return it == peers_.end() ? nullptr : &it->second;
}

TickBarrier::Answer TickBarrier::check() const {
  Answer a;
  if (!own_ || !status_ || status_->run_id != run_id_) {
    return a; // Idle
  }
  const std::uint64_t k = own_->tick;
  const bool lockstep = clock_ == ClockMode::Lockstep;
  a.tick = k;
  if (lockstep && status_->tick != k) {
    a.kind = Answer::Kind::Waiting;
    a.waiting_for = "the status of this tick";
    return a;
  }
  for (const std::uint32_t other : status_->active) {
    if (other == self_) {
      continue;
    }
    const State* p = peer(other);
    if (relevant_ && !relevant_(*own_, other, p)) {
      continue; // does not matter to this UAV: neither waited for nor a neighbour
    }
    if (lockstep) {
      if (p == nullptr || p->tick != k) {
        a.kind = Answer::Kind::Waiting;
        a.waiting_for = "the state of UAV " + std::to_string(other);
        a.neighbours.clear();
        return a; // not every neighbour's state of tick k is in yet
      }
    } else if (p == nullptr) {
      continue;
    }
    a.neighbours.push_back(Neighbour{other, p->position, p->velocity});
  }
  a.kind = Answer::Kind::Ready;
  return a;
}

} // namespace swarmnet::agent
