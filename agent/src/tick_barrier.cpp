#include "swarmnet/agent/tick_barrier.hpp"

#include <algorithm>

namespace swarmnet::agent {

namespace {
/// Ids are 1..N with N at most 100000 (the scenario's limit): the flat table never grows beyond.
constexpr std::uint32_t kMaxId = 100001;
} // namespace

void TickBarrier::start(std::uint64_t run_id, std::uint32_t self, ClockMode clock) {
  run_id_ = run_id;
  self_ = self;
  clock_ = clock;
  peers_.clear();
  own_.reset();
}

void TickBarrier::onStatus(std::uint64_t run_id, std::uint64_t tick, std::vector<std::uint32_t> active) {
  if (!std::is_sorted(active.begin(), active.end())) { // the world sends them ascending
    std::sort(active.begin(), active.end());
  }
  active.erase(std::unique(active.begin(), active.end()), active.end());
  status_ = Status{run_id, tick, std::move(active)};
}

std::optional<std::string> TickBarrier::onPeerState(std::uint32_t id, const State& s) {
  if (id == self_) {
    return std::nullopt;
  }
  if (id >= kMaxId) {
    return "UAV " + std::to_string(id) + ": no such id";
  }
  if (id < peers_.size() && peers_[id] && s.tick < peers_[id]->tick) {
    return "UAV " + std::to_string(id) + " for tick " + std::to_string(s.tick) + ", older than its newest (" +
           std::to_string(peers_[id]->tick) + ")";
  }
  if (id >= peers_.size()) {
    peers_.resize(id + 1);
  }
  peers_[id] = s;
  return std::nullopt;
}

void TickBarrier::onPeerGone(std::uint32_t id) {
  if (id < peers_.size()) {
    peers_[id].reset();
  }
}

void TickBarrier::onOwnState(const State& s, std::optional<std::vector<std::uint32_t>> reach) {
  own_ = s;
  if (reach) {
    std::sort(reach->begin(), reach->end());
    reach->erase(std::unique(reach->begin(), reach->end()), reach->end());
  }
  reach_ = std::move(reach);
}

std::optional<std::uint64_t> TickBarrier::pendingTick() const {
  if (!own_) {
    return std::nullopt;
  }
  return own_->tick;
}

const TickBarrier::State* TickBarrier::peer(std::uint32_t id) const {
  return id < peers_.size() && peers_[id] ? &*peers_[id] : nullptr;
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
  // The UAVs that matter: the active ones in reach (both lists ascending: the shorter one is walked).
  const std::vector<std::uint32_t>& walk = reach_ ? *reach_ : status_->active;
  for (const std::uint32_t other : walk) {
    if (other == self_) {
      continue;
    }
    if (reach_ && !std::binary_search(status_->active.begin(), status_->active.end(), other)) {
      continue; // in reach but not flying this tick (lost, or not started)
    }
    const State* p = peer(other);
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
