#pragma once
// Crew: the rules that span the UAVs of one agent process (swarm-agent --ids flies K of them, each
// its own Pilot with its own slot). No DDS: the glue owns the pilots' ports and routes each sample
// to its pilot; the crew says what the process as a whole does next.
#include "swarmnet/agent/pilot.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarmnet::agent {

class Crew {
 public:
  explicit Crew(std::vector<Pilot*> pilots) : pilots_(std::move(pilots)) {}

  /// Whether a mission of run `run_id` is news to any pilot (if not, it is not even decoded).
  bool wants(std::uint64_t run_id) const;

  /// The refusals that end the agent: a pilot the world refused a slot for good.
  std::vector<std::string> refusals() const;

  /// What one turn of the agent's loop found.
  struct Round {
    bool all_finished = true;         ///< every pilot's run finished (the agent ends, or joins the next)
    bool any_waiting_mission = false; ///< a pilot has no mission yet
    bool any_without_slot = false;    ///< a pilot has no slot yet
    bool any_refused_once = false;    ///< a pilot was refused (held slot): the heartbeat comes sooner
  };
  /// One turn at `now`: each pilot starts the mission it may, commands the tick it may, resends a
  /// stalled lock-step's command, and with `heartbeat` asks for its slot again.
  Round round(Clock::time_point now, bool heartbeat);

  /// Every pilot commands the tick it may (a frame came), at `now`. True when every flying pilot
  /// has answered the newest tick any of them holds: the process's batch of commands can go (K
  /// UAVs' commands in a few packets, not one a frame).
  bool commandAll(Clock::time_point now);

  /// After a run (persist): every pilot ready for the next mission.
  void endRun();

  std::uint64_t ticks() const;  ///< the most commands any pilot sent
  std::uint64_t missed() const; ///< neighbour states missed, over the pilots
  std::uint64_t heard() const;  ///< neighbour states heard, over the pilots

 private:
  std::vector<Pilot*> pilots_;
};

} // namespace swarmnet::agent
