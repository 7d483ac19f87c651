#pragma once
// CommandBook: the agents' steering commands as the world holds them, and the rules built on them
// (swarm-world; no DDS, no clock). Per UAV it keeps the tick, picture and route of its newest
// command; on them stand
//  - which commands are taken: none for a tick not yet offered (no agent can answer a frame not
//    yet sent), none older than the newest (overtaken), and in lock-step none for a tick before
//    the current one (a repeat answering a re-offered frame): the last two count as late;
//  - the lock-step tick rule: a tick is flown once the command for it of every flying UAV is in
//    (a lost UAV is not awaited; complete());
//  - the replan rule: a new threat picture is flown once every flying UAV's command was computed
//    on it (or a newer one) and, when routes are replanned, on a route planned on it (noteFlown);
//  - how fresh the applied commands were (CommandTiming, report.json `commands`).
#include "swarmnet/world/command_timing.hpp"
#include "swarmnet/world/report.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmnet::world {

class Run;
class SimWorld;

class CommandBook {
 public:
  /// A well-formed command of UAV id from the agent holding its slot (the glue checked the rest).
  struct Command {
    std::uint32_t id = 0;
    std::uint64_t tick = 0;            ///< the tick whose state it answers
    std::uint32_t picture_version = 0; ///< the threat picture it was computed on
    std::uint32_t route_version = 0;   ///< the route it was computed on
  };
  enum class Verdict {
    Taken, ///< the UAV flies on it from now
    Early, ///< for a tick not yet offered: a bad sample
    Late,  ///< well-formed and too late (counted: report.json commands.late)
  };

  /// `sim` is read (flying, tick), never changed; it must outlive this.
  explicit CommandBook(const SimWorld& sim);

  /// A command of a flying UAV, at the world's current tick. Taken: the caller sets it in the world.
  Verdict offer(const Command& c, bool lockstep);
  /// UAV id (re)joins at a tick boundary: it has no command yet, and its stale count starts again.
  void rejoin(std::uint32_t id);
  /// The tick UAV id's newest command answers (-1: none since it joined).
  std::int64_t tickOf(std::uint32_t id) const { return tick_.at(id - 1); }

  /// Lock-step: UAV id flies and its command for the current tick is not in.
  bool awaited(std::uint32_t id) const;
  /// Lock-step: the awaited UAVs, in id order.
  std::vector<std::uint32_t> awaitedIds() const;
  /// Lock-step: counts the awaited UAVs again (a UAV lost or joined since is counted as it is
  /// now); the commands taken for the current tick count down from there.
  void recount();
  /// Lock-step: every flying UAV's command for the current tick is in (after recount()).
  bool complete() const { return missing_ == 0; }

  /// Before the world steps: every flying UAV's applied command is timed (CommandTiming).
  void onStep();
  /// After a tick's commands: the replans of `run` flown now (see above) get the tick and time
  /// they were flown and their latency in ticks; their indices (the caller times the wall latency).
  std::vector<std::size_t> noteFlown(Run& run) const;

  const CommandTiming& timing() const { return timing_; }
  std::uint64_t late() const { return late_; }
  /// report.json `commands`: the timing's distributions and the late count.
  void record(CommsRecord& c) const;
  /// The commands were staler than CommandTiming's bounds (a record() with them: the world warns).
  static bool tooLate(const CommsRecord& c);

 private:
  const SimWorld& sim_;
  std::vector<std::int64_t> tick_;     ///< [id - 1] the tick of the UAV's newest command (-1: none)
  std::vector<std::uint32_t> picture_; ///< [id - 1] the picture of the UAV's newest command
  std::vector<std::uint32_t> route_;   ///< [id - 1] the route of the UAV's newest command
  std::size_t missing_ = SIZE_MAX;     ///< lock-step: awaited UAVs (recount() counts, offer() counts down)
  std::uint64_t late_ = 0;
  CommandTiming timing_;
};

} // namespace swarmnet::world
