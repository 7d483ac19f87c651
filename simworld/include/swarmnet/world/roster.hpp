#pragma once
// Roster: the agents that fly the run's UAVs, as swarm-world keeps them (no DDS, no clock: `now`
// and the wall times are the caller's). What the slot requests say of each slot's holder, and the
// rules on them:
//  - a slot's agent is up once its holder (SlotAuthority) has sent a request since the grant;
//  - the flight starts when every agent is up with the current route (Run::routeCurrent), or at
//    the start timeout with those that are (start()); the others are absent, and say why (a crash
//    the launcher told of, or "its agent never came"; FaultBook::absentReason);
//  - an agent gone (its liveliness lost, or it left) frees its slot; a UAV it flew is lost, with
//    how in its loss reason, and answers its open fault (FaultBook::onLost);
//  - a grant made while the run is on takes effect at a tick boundary (joins()): the airframe is
//    taken back (within the grace period; a restart or resume answered), or a UAV never flown
//    joins late; either way it has no command yet (CommandBook::rejoin).
#include "swarmnet/world/fault_book.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::world {

class CommandBook;
class Run;
class SlotAuthority;

class Roster {
 public:
  /// What the newest slot request of a slot's holder said.
  struct Holder {
    std::uint64_t nonce = 0;         ///< the holder that sent it
    std::uint32_t route_version = 0; ///< route the holder has
    std::uint64_t process = 0;       ///< the holder's agent process: where its radio frames go
  };
  /// The start rule's verdict at one moment, with its counts.
  struct Start {
    enum class Verdict { Wait, Go, Timeout } verdict = Verdict::Wait;
    std::uint32_t up = 0;    ///< agents up
    std::uint32_t ready = 0; ///< agents up with the current route
  };
  /// An agent gone that held a slot.
  struct Gone {
    std::uint32_t id = 0;
    bool was_flying = false;                 ///< its UAV is lost now
    const FaultBook::Fault* fault = nullptr; ///< the fault the loss answers (none: nullptr)
  };
  /// A grant of the running run taking effect.
  struct Join {
    std::uint32_t id = 0;
    bool reclaimed = false; ///< the airframe was taken back
    bool late = false;      ///< a UAV never flown joins
  };

  /// Reads and changes the others (slots: holderLost, takeJoins; run: the UAVs' status; faults:
  /// their answers; commands: rejoin); they must outlive this.
  Roster(SlotAuthority& slots, Run& run, FaultBook& faults, CommandBook& commands);

  /// A request of the agent `nonce`, granted UAV id (its holder now): what it says is kept. True
  /// when this holder was not heard before (the agent is up).
  bool heard(std::uint32_t id, std::uint64_t nonce, std::uint32_t route_version, std::uint64_t process);
  /// UAV id's slot is held and its holder has sent a request since: the agent is up.
  bool up(std::uint32_t id) const;
  /// The agent process of UAV id's newest holder (0: never held).
  std::uint64_t process(std::uint32_t id) const { return holders_.at(id - 1).process; }

  /// The start rule at `now`, the start timeout at `deadline` (the same clock): Go when every
  /// agent is up with the run's current route, else Timeout from `deadline` on, else Wait.
  Start start(double now, double deadline) const;
  /// The flight starts: the UAVs whose agent is up fly, the others are absent. The absent ones.
  std::vector<std::uint32_t> startFlight();
  /// The agent `nonce` is gone (`how`: "lost its liveliness", ...), at `now` (the slots' clock)
  /// and `wall_now_ns`. None when it held no slot.
  std::optional<Gone> gone(std::uint64_t nonce, const std::string& how, double now, std::int64_t wall_now_ns);
  /// The grants made since the last call take effect (at a tick boundary), in grant order.
  std::vector<Join> joins(std::int64_t wall_now_ns);

 private:
  SlotAuthority& slots_;
  Run& run_;
  FaultBook& faults_;
  CommandBook& commands_;
  std::vector<Holder> holders_; ///< [id - 1]
};

} // namespace swarmnet::world
