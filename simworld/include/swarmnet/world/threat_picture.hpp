#pragma once
// The live threat picture (issue 10): the scenario's threats and its events (threats that appear,
// vanish, or move at a constant velocity), as they are at a simulated time. Pure: no DDS; the world
// and swarm-sim own one and judge hazards against it.
//
// Positions are in closed form, c(t) = c(t0) + v (t - t0) from the last move event t0 of the
// threat, so they do not depend on the step at which the picture is asked for.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"
#include "swarmnet/world/report.hpp"

#include <cstdint>
#include <vector>

namespace swarmnet::world {

/// [s] An event at t is in effect at every time >= t - kEventTimeTolerance (a tick time k * dt
/// that rounds a hair below the event's time still counts).
constexpr double kEventTimeTolerance = 1.0e-9;

struct LiveThreat {
  std::uint32_t id = 0;         ///< 1..M the scenario's threats, then the added ones
  Threat disc;                  ///< [m] where it is at the picture's time
  Vec2 velocity = Vec2::Zero(); ///< [m/s]
};

class ThreatPicture {
 public:
  /// Throws std::invalid_argument for events that validateScenario() would refuse (it is the
  /// caller's to have validated them; this is the last guard).
  ThreatPicture(const std::vector<Threat>& initial, const std::vector<ThreatEvent>& events);
  explicit ThreatPicture(const Scenario& s) : ThreatPicture(s.threats, s.events) {}

  /// Moves the picture to time t (non-decreasing; throws std::invalid_argument otherwise): applies
  /// every event due by then and moves the moving threats. Returns true when an event was applied
  /// (the version changed); motion alone does not change the version.
  bool update(double t);

  double time() const { return time_; }
  /// 1 at the start, +1 for each event applied.
  std::uint32_t version() const { return version_; }
  /// The threats that exist at time(), in id order.
  const std::vector<LiveThreat>& threats() const { return live_; }
  /// Their discs, in the same order.
  std::vector<Threat> discs() const;
  /// Events not yet applied.
  std::size_t pendingEvents() const { return events_.size() - next_event_; }
  /// True while at least one threat moves.
  bool moving() const;
  /// The live threats as tracks (where each was at its last event and its velocity since): the
  /// form the world publishes them in (swarm_picture.hpp). centerAt(time()) is disc.center, bit for bit.
  std::vector<ThreatTrack> tracks() const;
  /// What the events applied since the last call did, in order ("T11 added", "T3 removed",
  /// "T2 moving at (1.0, 0.0) m/s", "T2 stopped"), and forgets them.
  std::vector<std::string> takeChanges();

 private:
  struct Track {
    std::uint32_t id = 0;
    Vec2 base = Vec2::Zero();     ///< [m] centre at base_t
    double base_t = 0.0;          ///< [s]
    double radius = 0.0;          ///< [m]
    Vec2 velocity = Vec2::Zero(); ///< [m/s]
    bool alive = true;
  };
  void apply(const ThreatEvent& e);
  void refresh();

  std::vector<Track> tracks_; ///< index = id - 1
  std::vector<ThreatEvent> events_;
  std::size_t next_event_ = 0;
  double time_ = 0.0;
  std::uint32_t version_ = 1;
  std::vector<LiveThreat> live_;
  std::vector<std::string> changes_;
};

/// The threats of `initial` + `events` that are not simply there from 0 to t_end (added, removed
/// or moving before t_end), for the pictures: id order. (Implemented with ThreatPicture.)
/// Listed: a threat an event added or removed by t_end (as the picture at t_end has applied them),
/// or one with a velocity other than 0 for some time before t_end. A non-finite or negative t_end
/// gives an empty list.
std::vector<ThreatHistory> threatHistory(const std::vector<Threat>& initial, const std::vector<ThreatEvent>& events,
                                         double t_end);

} // namespace swarmnet::world
