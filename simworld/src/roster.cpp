#include "swarmnet/world/roster.hpp"

#include "swarmnet/world/command_book.hpp"
#include "swarmnet/world/run.hpp"
#include "swarmnet/world/slot_authority.hpp"

namespace swarmnet::world {

Roster::Roster(SlotAuthority& slots, Run& run, FaultBook& faults, CommandBook& commands)
    : slots_(slots), run_(run), faults_(faults), commands_(commands), holders_(run.sim().uavCount()) {}

bool Roster::heard(std::uint32_t id, std::uint64_t nonce, std::uint32_t route_version, std::uint64_t process) {
  Holder& h = holders_.at(id - 1);
  const bool is_new = h.nonce != nonce;
  h.nonce = nonce;
  h.route_version = route_version;
  h.process = process;
  return is_new;
}

bool Roster::up(std::uint32_t id) const {
  const std::uint64_t holder = slots_.holder(id);
  return holder != 0 && holders_.at(id - 1).nonce == holder;
}

Roster::Start Roster::start(double now, double deadline) const {
  Start s;
  const bool current = run_.routeCurrent();
  for (std::uint32_t id = 1; id <= holders_.size(); ++id) {
    const bool holds = up(id);
    s.up += holds ? 1 : 0;
    s.ready += (holds && current && holders_[id - 1].route_version == run_.route()->version) ? 1 : 0;
  }
  if (s.ready == holders_.size()) {
    s.verdict = Start::Verdict::Go;
  } else if (now >= deadline) {
    s.verdict = Start::Verdict::Timeout;
  }
  return s;
}

std::vector<std::uint32_t> Roster::startFlight() {
  std::vector<std::uint32_t> absent;
  for (std::uint32_t id = 1; id <= holders_.size(); ++id) {
    if (up(id)) {
      run_.sim().activate(id);
    } else {
      run_.markAbsent(id, faults_.absentReason(id));
      absent.push_back(id);
    }
  }
  return absent;
}

std::optional<Roster::Gone> Roster::gone(std::uint64_t nonce, const std::string& how, double now,
                                         std::int64_t wall_now_ns) {
  const auto loss = slots_.holderLost(nonce, now);
  if (!loss) {
    return std::nullopt;
  }
  Gone g;
  g.id = loss->id;
  g.was_flying = loss->was_flying;
  if (g.was_flying) {
    run_.markLost(g.id, "agent " + how);
    g.fault = faults_.onLost(g.id, run_, wall_now_ns);
  }
  return g;
}

std::vector<Roster::Join> Roster::joins(std::int64_t wall_now_ns) {
  std::vector<Join> out;
  SimWorld& sim = run_.sim();
  for (const std::uint32_t id : slots_.takeJoins()) {
    Join j;
    j.id = id;
    commands_.rejoin(id);
    if (sim.reclaim(id)) {
      j.reclaimed = true;
      faults_.onReclaimed(id, run_, wall_now_ns);
    } else if (sim.status(id) == UavStatus::Waiting || sim.status(id) == UavStatus::Absent) {
      sim.activate(id);
      j.late = true;
    }
    out.push_back(j);
  }
  return out;
}

} // namespace swarmnet::world
