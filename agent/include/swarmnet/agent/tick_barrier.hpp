#pragma once
// TickBarrier: when an agent may compute its command for a tick. No DDS: the glue (AgentApp)
// feeds it the swarm status, the neighbours' states and this UAV's own state, and asks it.
//
// Lock-step: the command for tick k is computed only once
//   - the status of tick k is in (it says which UAVs fly this tick), and
//   - the state of tick k of every active UAV within reach (the world's list with this UAV's own
//     state of tick k; every active UAV when the own state has no list) is in;
// then the neighbours are exactly those states. Realtime: nothing is waited for; the neighbours
// are the newest known states of those UAVs (the ones never heard of are left out).
//
// Interest management: the world lists the UAVs within r + 2 v_max dt (swarmnet/interest.hpp), so
// a UAV outside that list cannot be within the sense radius r and cannot enter the behaviours:
// the command is the same as with every active UAV waited for.
#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::agent {

class TickBarrier {
 public:
  /// A neighbour's newest state (or this UAV's own state of the tick to answer).
  struct State {
    std::uint64_t tick = 0;
    Vec2 position = Vec2::Zero(); ///< [m]
    Vec2 velocity = Vec2::Zero(); ///< [m/s]
  };

  /// What check() says.
  struct Answer {
    enum class Kind {
      Idle,    ///< nothing to answer: no own state pending, or no status of this run yet
      Waiting, ///< lock-step: an input of `tick` is not in yet (`waiting_for` says which)
      Ready,   ///< compute the command of `tick` now, with `neighbours`
    };
    Kind kind = Kind::Idle;
    std::uint64_t tick = 0;
    std::string waiting_for;           ///< "the status of this tick" or "the state of UAV N"
    std::vector<Neighbour> neighbours; ///< ascending id, this UAV never among them
  };

  /// A new run: this UAV is `self`, the clock is `clock`. Forgets the neighbours' states and the
  /// own state; keeps the newest status (it may be of this run, arrived before the start).
  void start(std::uint64_t run_id, std::uint32_t self, ClockMode clock);

  /// The swarm status (the world's, of any run: only one of this run is used). `active`: the
  /// UAVs flying in `tick`, in any order (duplicates count once).
  void onStatus(std::uint64_t run_id, std::uint64_t tick, std::vector<std::uint32_t> active);

  /// A neighbour's state, of this run and flying (the glue checks the sample). A state older
  /// than the newest one of that UAV is dropped: the text of why comes back (e.g. "UAV 3 for tick
  /// 7, older than its newest (8)"); nullopt when kept (or ignored: this UAV's own id).
  std::optional<std::string> onPeerState(std::uint32_t id, const State& s);

  /// The neighbour's agent is gone: its state is no longer used (whether it is still waited for
  /// is the status's to say).
  void onPeerGone(std::uint32_t id);

  /// This UAV's own state of tick `s.tick`, to be answered (replaces any one pending). `reach`:
  /// the UAVs within reach at that tick (any order; nullopt: every active UAV matters).
  void onOwnState(const State& s, std::optional<std::vector<std::uint32_t>> reach = std::nullopt);
  /// No own state to answer any more (answered, or the world is gone).
  void clearOwnState() { own_.reset(); }
  /// The tick of the own state waiting for its command, if any.
  std::optional<std::uint64_t> pendingTick() const;

  /// Ready for the pending tick? See Answer.
  Answer check() const;

  /// The newest state kept of a neighbour (nullptr: none).
  const State* peer(std::uint32_t id) const;
  std::uint32_t self() const { return self_; }

 private:
  struct Status {
    std::uint64_t run_id = 0;
    std::uint64_t tick = 0;
    std::vector<std::uint32_t> active; ///< ascending, unique
  };

  std::uint64_t run_id_ = 0;
  std::uint32_t self_ = 0;
  ClockMode clock_ = ClockMode::Lockstep;
  std::optional<Status> status_;
  std::vector<std::optional<State>> peers_; ///< [id]: flat, as ids are 1..N (looked up per neighbour per tick)
  std::optional<State> own_;
  std::optional<std::vector<std::uint32_t>> reach_; ///< of own_: ascending, unique
};

} // namespace swarmnet::agent
