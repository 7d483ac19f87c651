#include "swarmnet/world/slot_authority.hpp"

#include <spdlog/fmt/fmt.h>

#include <stdexcept>

namespace swarmnet::world {

SlotAuthority::SlotAuthority(const SimWorld& sim)
    : sim_(sim), holder_(sim.uavCount(), 0), join_pending_(sim.uavCount(), 0), open_tenure_(sim.uavCount(), 0) {}

std::optional<std::uint32_t> SlotAuthority::slotOf(std::uint64_t nonce) const {
  const auto it = slot_of_.find(nonce);
  if (it == slot_of_.end()) {
    return std::nullopt;
  }
  return it->second;
}

bool SlotAuthority::available(std::uint32_t id) const {
  if (holder_[id - 1] != 0) {
    return false;
  }
  if (!running_) {
    return true;
  }
  const auto st = sim_.status(id);
  return st == UavStatus::Waiting || st == UavStatus::Absent || sim_.reclaimable(id);
}

SlotAuthority::Decision SlotAuthority::refuse(std::uint64_t nonce, Refusal why, std::string reason) const {
  Decision d;
  d.nonce = nonce;
  d.refusal = why;
  d.reason = std::move(reason);
  return d;
}

SlotAuthority::Decision SlotAuthority::request(const Request& r, double now) {
  if (r.nonce == 0) {
    throw std::invalid_argument("slot request with agent nonce 0 (no agent)");
  }
  const std::uint32_t n = sim_.uavCount();
  Decision d;
  d.nonce = r.nonce;
  d.granted = true;
  d.automatic = r.requested_id == 0;
  if (const auto it = slot_of_.find(r.nonce); it != slot_of_.end()) {
    d.id = it->second; // already holds it: the same answer again
    d.repeat = true;
    return d;
  }
  std::uint32_t id = 0;
  if (r.requested_id != 0) {
    const std::uint32_t want = r.requested_id;
    if (want > n) {
      return refuse(r.nonce, Refusal::UnknownId, "UAV id " + std::to_string(want) + " is not in the mission (it has UAVs 1.." +
                                 std::to_string(n) + ")");
    }
    if (holder_[want - 1] != 0) {
      return refuse(r.nonce, Refusal::Held, "UAV id " + std::to_string(want) + " is held by a live agent");
    }
    if (!available(want)) {
      return refuse(r.nonce, Refusal::OutOfMission, "UAV id " + std::to_string(want) + " is out of the mission (lost at t = " +
                                 fmt::format("{:.2f}", sim_.lostTime(want)) + " s, grace period over)");
    }
    id = want;
  } else {
    for (std::uint32_t k = 1; k <= n && id == 0; ++k) {
      if (available(k) && (!running_ || !sim_.reclaimable(k))) {
        id = k; // never-flown slots first
      }
    }
    for (std::uint32_t k = 1; k <= n && id == 0; ++k) {
      if (available(k)) {
        id = k;
      }
    }
    if (id == 0) {
      return refuse(r.nonce, Refusal::NoneFree, "no free slot: all " + std::to_string(n) + " UAV slots are held or out of the mission");
    }
  }
  holder_[id - 1] = r.nonce;
  slot_of_[r.nonce] = id;
  open_tenure_[id - 1] = tenures_.size();
  tenures_.push_back(Tenure{id, r.nonce, now, -1.0});
  if (running_) {
    join_pending_[id - 1] = 1; // flies from the next tick on
  }
  d.id = id;
  return d;
}

std::optional<SlotAuthority::Loss> SlotAuthority::holderLost(std::uint64_t nonce, double now) {
  const auto it = slot_of_.find(nonce);
  if (it == slot_of_.end()) {
    return std::nullopt;
  }
  const std::uint32_t id = it->second;
  slot_of_.erase(it);
  if (holder_[id - 1] != nonce) {
    return std::nullopt;
  }
  holder_[id - 1] = 0;
  join_pending_[id - 1] = 0;
  tenures_[open_tenure_[id - 1]].released_s = now;
  Loss l;
  l.id = id;
  l.was_flying = running_ && sim_.flying(id);
  return l;
}

std::vector<std::uint32_t> SlotAuthority::takeJoins() {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t id = 1; id <= static_cast<std::uint32_t>(join_pending_.size()); ++id) {
    if (join_pending_[id - 1] != 0) {
      join_pending_[id - 1] = 0;
      ids.push_back(id);
    }
  }
  return ids;
}

} // namespace swarmnet::world
