#pragma once
// world::Radio: who hears whom, tick by tick, in a simulation. No DDS. The world is the physics,
// and the radio is part of the physics (as ARGoS's range-and-bearing medium and Gazebo's comms
// broker are): each tick the world hands it the fixes of the UAVs that transmit, and it says what
// each of them hears: which neighbours' states, of which tick, and which silent airframes are
// sensed as obstacles. docs/method.md "The radio" gives the models and their sources.
//
// Models (RadioParams, scenario key `radio:`):
//  - Perfect: every transmitter within `reach` (interest::hearingRange: the sense radius) is heard, at once,
//    never lost. With the safety filter on, `reach` is the filter's (about 3 r), and beyond r only
//    the neighbours whose constraint binds are heard (setRelevance, world::Run). The behaviours then see exactly what they saw when every agent heard every other
//    agent's own state: lock-step trajectories are byte-identical to `--comms direct`.
//  - Disc: heard within `range`; each link (sender, receiver) each tick is lost with probability
//    `loss`, independently; a state sent at tick k is heard at tick k + latency_ticks.
//  - LogDistance: log-distance path loss with log-normal shadowing (T. S. Rappaport, "Wireless
//    Communications: Principles and Practice", 2nd ed., 2002, sec. 4.9 and 4.10.1): the received
//    power falls 10 n log10(d / d0) dB over distance, plus a zero-mean Gaussian X_sigma in dB; a
//    packet arrives when it is above the receiver's sensitivity. With `range` the distance at which
//    the mean power equals the sensitivity, P(arrive | d) = Q(10 n log10(d / range) / sigma)
//    (Rappaport eq. 4.71). Links are tried out to the distance where that is 1e-3; then `loss` and
//    the latency as for Disc.
//
// Every draw is a hash of (seed, tick, sender, receiver): the same run gives the same decisions,
// whatever the order the fixes come in or how the UAVs are spread over processes.
//
// Latency: the link is judged at the tick the state is sent (positions then); it is heard
// latency_ticks later, by a receiver that still flies then. Obstacles (airframes that send no
// radio: a UAV whose agent is gone, hovering) are sensed, not heard: at their position of this
// tick, within `reach`, never lost, never late.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/world/report.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace swarmnet::world {

class Radio {
 public:
  /// One UAV's fix at a tick (the world's ground truth).
  struct Fix {
    std::uint32_t id = 0;          ///< 1..N
    Vec2 position = Vec2::Zero();  ///< [m]
    Vec2 velocity = Vec2::Zero();  ///< [m/s]
  };
  /// What a receiver hears (or senses) at a tick.
  struct Heard {
    std::uint32_t id = 0;          ///< the sender (or the silent airframe)
    std::uint64_t tick = 0;        ///< the tick of the state: now - latency_ticks (obstacles: now)
    Vec2 position = Vec2::Zero();  ///< [m] at `tick`
    Vec2 velocity = Vec2::Zero();  ///< [m/s] at `tick`
    bool obstacle = false;         ///< sensed, not heard: an airframe that sends no radio
  };
  /// Over the run so far.
  struct Stats {
    std::uint64_t offered = 0;   ///< link tries: (sender, receiver) pairs within the model's reach, per tick sent
    std::uint64_t lost = 0;      ///< tries not heard (path loss, shadowing, `loss`)
    std::uint64_t heard = 0;     ///< states heard (delivered to a receiver that still flew)
    std::uint64_t late_dropped = 0; ///< states whose receiver no longer flew when they were due
    std::uint64_t obstacles = 0; ///< obstacle sightings
    /// lost / offered (0 when nothing was offered).
    double lossRate() const { return offered == 0 ? 0.0 : static_cast<double>(lost) / static_cast<double>(offered); }
  };

  /// `params`: validated (validateScenario); `reach` [m] > 0: what the behaviours use
  /// (interest::hearingRange), the perfect radio's range and the obstacles' sensing range.
  Radio(const RadioParams& params, double reach);

  /// Whether `receiver` needs `sender`'s state of this tick (both flying, at distance d with
  /// within < d <= reach).
  using Relevance = std::function<bool(const Fix& receiver, const Fix& sender)>;
  /// [m] how far `Relevance` can say yes when no two transmitters' velocities differ by more than
  /// `spread` [m/s]: beyond it it says no (a bound, not an estimate).
  using RelevanceReach = std::function<double(double spread)>;
  /// The perfect radio only: every transmitter within `within` [m] is heard, and one farther out
  /// (to `reach`) only when `relevant` says so. The safety filter's reach is about three times the
  /// sense radius, but a neighbour there matters only when its constraint binds (world::Run).
  /// `relevant_reach` (optional) bounds that per tick: each update searches for pairs only out to
  /// max(within, relevant_reach(spread)) (and the obstacles' reach), spread the diagonal of the
  /// transmitters' velocity box, which bounds every |v_i - v_j|. What is heard is the same; a swarm
  /// that flies together is searched to the sense radius instead of three times it.
  void setRelevance(double within, Relevance relevant, RelevanceReach relevant_reach = {});

  /// Tick `tick` (increasing from call to call): the fixes of the UAVs that transmit and receive
  /// (flying), and of the silent airframes, each in any order with unique ids (an id in both lists
  /// is taken as a transmitter). Decides the links of this tick's states and delivers what is due.
  void update(std::uint64_t tick, const std::vector<Fix>& transmitters, const std::vector<Fix>& obstacles = {});

  /// What `receiver` hears at the last update's tick: ascending id, never itself; empty for an id
  /// that did not transmit at that tick.
  const std::vector<Heard>& heard(std::uint32_t receiver) const;

  const Stats& stats() const { return stats_; }
  const RadioParams& params() const { return params_; }
  /// [m] the distance beyond which no link is tried.
  double maxRange() const { return max_range_; }
  /// The probability that a packet over distance `d` [m] arrives, before `loss` (1 or 0 for
  /// Perfect and Disc: within range or not).
  double arrivalProbability(double d) const;

  /// The uniform draw in [0, 1) of (seed, tick, sender, receiver): splitmix64 of the four.
  static double draw(std::uint64_t seed, std::uint64_t tick, std::uint32_t sender, std::uint32_t receiver);

  /// The report's radio part (report.json `radio`): this radio's parameters and counts, measured.
  void record(CommsRecord& c) const;

 private:
  /// What an id is in the update being run (role_).
  enum Role : char { kNone, kTransmitter, kObstacle };

  /// Whether the link sender -> receiver over `d` [m] (within maxRange()) of tick `tick` arrives.
  bool arrives(std::uint64_t tick, std::uint32_t sender, std::uint32_t receiver, double d) const;
  /// [m] how far this update's pair search reaches: maxRange(), or less by setRelevance()'s bound
  /// on this tick's velocities; at least the obstacles' reach when there are any.
  double searchRange(const std::vector<Fix>& transmitters, bool any_obstacles) const;
  /// Empties in-flight slot `slot`: to the receivers that fly now when `due_now`, else late_dropped.
  void deliver(std::size_t slot, bool due_now);
  /// Sets role_ and fix_ of the ids in both lists back to kNone / nullptr.
  void resetRoles(const std::vector<Fix>& transmitters, const std::vector<Fix>& obstacles);

  RadioParams params_;
  double reach_;
  double within_ = 0.0;  ///< setRelevance()'s: heard without asking `relevant_`
  Relevance relevant_;   ///< empty: every pair within max_range_ is tried
  RelevanceReach relevant_reach_; ///< empty: relevant_ is asked out to max_range_
  double max_range_;
  Stats stats_;
  std::uint64_t tick_ = 0;
  std::vector<std::vector<Heard>> heard_;       ///< [id]: what id hears at tick_
  std::vector<char> flying_;                     ///< [id]: transmitted at tick_
  /// [slot (tick % (latency + 1))][receiver id]: states sent at that tick, due latency ticks later.
  std::vector<std::vector<std::vector<Heard>>> in_flight_;
  std::vector<std::uint64_t> in_flight_tick_;    ///< [slot]: the tick those states were sent (max: empty)
  std::uint32_t latency_ = 0;                    ///< [ticks] the effective latency (0 for Perfect)
  bool started_ = false;                         ///< update() has run (tick_ is valid)
  std::vector<std::uint32_t> flying_ids_;        ///< the ids with flying_ set
  // Scratch of one update() call, kept to reuse the memory.
  std::vector<Role> role_;                       ///< [id]
  std::vector<const Fix*> fix_;                  ///< [id]: into update()'s arguments
  std::vector<std::vector<Heard>> sensed_;       ///< [id]: obstacles sensed by id this tick
  std::vector<Vec2> positions_;                  ///< [id - 1]: for sweptPairsWithin()
  std::vector<bool> present_;                    ///< [id - 1]
};

} // namespace swarmnet::world
