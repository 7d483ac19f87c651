#pragma once
// HeardTable: what one UAV knows of its neighbours when the world is the radio (comms radio). No
// DDS: the glue hands it each tick's radio frame (idl/RadioFrame.idl), and it gives the neighbours
// the behaviours steer by for that tick's command.
//
// A neighbour heard in this tick's frame is used as heard: its state of tick k - latency, moved
// on to tick k along its velocity (dead reckoning: p + v (k - tick) dt; with no latency, the state
// as it is, bit for bit). A neighbour not heard in this frame (a lost packet) is still used,
// dead-reckoned from its newest state, while it was heard within the last `hold_ticks` frames:
// one lost packet does not make a neighbour vanish from the separation term. Obstacles (silent
// airframes, sensed each tick) are used only in the frame that senses them.
//
// With the perfect radio hold_ticks is 0 and nothing is late: the neighbours are exactly the
// frame's, which are exactly the states every agent would have heard from every other agent
// (comms direct), so the command is bit-identical.
#include "swarmnet/agent/behaviors.hpp"

#include <cstdint>
#include <vector>

namespace swarmnet::agent {

class HeardTable {
 public:
  /// One entry of a frame.
  struct Heard {
    std::uint32_t id = 0;
    std::uint64_t tick = 0;        ///< the tick of the state (<= the frame's)
    Vec2 position = Vec2::Zero();  ///< [m]
    Vec2 velocity = Vec2::Zero();  ///< [m/s]
    bool obstacle = false;
  };

  /// A new run: this UAV is `self`; a state not heard again is used for `hold_ticks` frames; `dt`
  /// [s] the tick. Forgets everything.
  void start(std::uint32_t self, std::uint32_t hold_ticks, double dt);

  /// The frame of tick `tick` (ticks increase; an older or repeated frame is ignored, false): what
  /// was heard, in any order (the glue checks the sample: ids in 1..N, finite, no tick after the frame's).
  bool onFrame(std::uint64_t tick, const std::vector<Heard>& heard);

  /// The neighbours for the command of the newest frame's tick, ascending id, this UAV never among them.
  std::vector<Neighbour> neighbours() const;

  /// The newest frame's tick (0 before any).
  std::uint64_t tick() const { return tick_; }
  /// Neighbours used this tick from an older frame (a packet lost), over the run.
  std::uint64_t heldUsed() const { return held_used_; }

 private:
  struct Entry {
    Heard state;
    std::uint64_t heard_at = 0; ///< the frame's tick it came in
  };
  std::uint32_t self_ = 0;
  std::uint32_t hold_ = 0;
  double dt_ = 0.0;
  bool any_ = false;
  std::uint64_t tick_ = 0;
  std::vector<Entry> entries_; ///< ascending id
  mutable std::uint64_t held_used_ = 0;
};

} // namespace swarmnet::agent
