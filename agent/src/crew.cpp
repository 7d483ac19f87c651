#include "swarmnet/agent/crew.hpp"

#include <algorithm>

namespace swarmnet::agent {

bool Crew::wants(std::uint64_t run_id) const {
  return std::any_of(pilots_.begin(), pilots_.end(), [&](const Pilot* p) { return p->runId() != run_id; });
}

std::vector<std::string> Crew::refusals() const {
  std::vector<std::string> out;
  for (const Pilot* p : pilots_) {
    if (!p->refusal().empty()) {
      out.push_back(p->refusal());
    }
  }
  return out;
}

Crew::Round Crew::round(Clock::time_point now, bool heartbeat) {
  Round r;
  for (Pilot* p : pilots_) {
    p->maybeStart();
    p->maybeCommand(now);
    p->resendIfStalled(now);
    if (heartbeat) {
      // A heartbeat, and how a world that (re)starts or a healed partition learns of this agent.
      r.any_refused_once = p->heartbeat() || r.any_refused_once;
    }
    r.all_finished = r.all_finished && p->finished();
    r.any_waiting_mission = r.any_waiting_mission || p->mission() == nullptr;
    r.any_without_slot = r.any_without_slot || p->id() == 0;
  }
  return r;
}

bool Crew::commandAll(Clock::time_point now) {
  std::uint64_t newest = 0;
  for (Pilot* p : pilots_) {
    p->maybeCommand(now);
    newest = std::max(newest, p->stateTick());
  }
  return std::none_of(pilots_.begin(), pilots_.end(), [&](const Pilot* p) {
    return p->flying() && !p->finished() && p->lastCommanded() < static_cast<std::int64_t>(newest);
  });
}

void Crew::endRun() {
  for (Pilot* p : pilots_) {
    p->endRun();
  }
}

std::uint64_t Crew::ticks() const {
  std::uint64_t n = 0;
  for (const Pilot* p : pilots_) {
    n = std::max(n, p->commands());
  }
  return n;
}

std::uint64_t Crew::missed() const {
  std::uint64_t n = 0;
  for (const Pilot* p : pilots_) {
    n += p->peerMissed();
  }
  return n;
}

std::uint64_t Crew::heard() const {
  std::uint64_t n = 0;
  for (const Pilot* p : pilots_) {
    n += p->peerHeard();
  }
  return n;
}

} // namespace swarmnet::agent
