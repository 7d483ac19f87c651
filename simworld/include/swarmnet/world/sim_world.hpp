#pragma once
// SimWorld: the world's core. It owns every UAV's body and status, integrates the commands one
// tick at a time, detects arrivals and hazards, and records what the report needs. No DDS: the
// glue (WorldApp) feeds it commands and decides when to step.
#include "swarmnet/scenario.hpp"
#include "swarmnet/world/dynamics.hpp"
#include "swarmnet/world/metrics.hpp"
#include "swarmnet/world/report.hpp"
#include "swarmnet/world/safety_tally.hpp"
#include "swarmnet/world/threat_picture.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace swarmnet::world {

enum class UavStatus { Waiting, Active, Arrived, Lost, Absent };
const char* toString(UavStatus s);

class SimWorld {
 public:
  explicit SimWorld(const Scenario& scenario);

  std::uint32_t uavCount() const { return static_cast<std::uint32_t>(bodies_.size()); }
  std::uint64_t tick() const { return tick_; }
  double time() const { return static_cast<double>(tick_) * scenario_.world.dt; }
  const Scenario& scenario() const { return scenario_; }

  const Body& body(std::uint32_t id) const { return bodies_.at(id - 1); }
  UavStatus status(std::uint32_t id) const { return status_.at(id - 1); }
  /// Under an agent's control: Active or Arrived.
  bool flying(std::uint32_t id) const;
  std::vector<std::uint32_t> flyingIds() const;
  std::uint32_t arrivedCount() const;
  std::uint32_t lostCount() const;

  /// The UAV's agent is there: Waiting (or, joining late, Absent) -> Active.
  void activate(std::uint32_t id);
  /// The UAV's agent is gone: the UAV is out of the mission (no hazards, metrics or waiting for
  /// it); its airframe brakes to a hover and is kept for the grace period, then removed.
  void markLost(std::uint32_t id);
  /// A Lost UAV whose airframe is still there (within the grace period).
  bool reclaimable(std::uint32_t id) const;
  /// [s] when the UAV was last lost (< 0: never).
  double lostTime(std::uint32_t id) const { return lost_time_.at(id - 1); }
  /// A new agent takes a reclaimable UAV back: Lost -> Active (or Arrived). False if too late.
  bool reclaim(std::uint32_t id);
  /// [s] how long a lost UAV's airframe is kept for a restarted agent (default 5 s).
  void setGracePeriod(double seconds) { grace_s_ = seconds; }
  double gracePeriod() const { return grace_s_; }
  /// The UAV's agent never came.
  void markAbsent(std::uint32_t id);
  /// The acceleration demand for the next step (held until replaced), with what the UAV's safety
  /// filter did to it (counted on every step it is applied: SafetyTally).
  void setCommand(std::uint32_t id, const Vec2& accel, const SafetyNote& safety = {});
  /// What the safety filter did to the command applied on the step that reached UAV id's state now
  /// (its note as setCommand had it; none at tick 0, for a UAV not flying, or one braking to a hover
  /// as lost). The world states carry it, and trajectories.csv (TrajectorySample::safety).
  const SafetyNote& appliedSafety(std::uint32_t id) const { return applied_safety_.at(id - 1); }

  /// Advances one tick: integrates every flying UAV, detects arrivals and hazards, records samples.
  /// Hazards, the minimum separation and the threat clearance are checked continuously over the
  /// step (each UAV on its straight segment from the previous to the new position), not only at
  /// the tick instants; a hit's time is the tick at which it is reported (the end of the step).
  /// With Measure::Later the tick's swarm metrics and threat clearances (the timeline sample) are
  /// left for measure(): the world app sends the tick's frames first and measures while the
  /// agents compute. Everything the measurement needs is taken at the step (the flying UAVs, their
  /// fixes, the threats over the step), so it is the same whenever it runs. A step with a
  /// measurement pending takes it first; report() refuses one.
  enum class Measure { Now, Later };
  std::vector<Hazard> step(Measure when = Measure::Now);
  /// Takes the pending measurement of the last step, if any (a no-op otherwise).
  void measure();
  bool measurePending() const { return pending_.has_value(); }

  /// Every UAV still flying has arrived (and at least one flies), or none flies any more.
  bool finished() const;
  bool timeUp() const { return time() >= scenario_.world.duration - 1e-9; }

  /// The threats as they are at time(): the scenario's, changed by its events (ThreatPicture).
  /// Hazards and the clearance of a step are judged against the threats that exist at its start,
  /// moving as they do then; a threat that appears (or is removed) at a tick counts from (until)
  /// the step that starts there; a UAV inside a threat as it appears is not entering it.
  const ThreatPicture& threatPicture() const { return picture_; }

  /// The threat picture to tell the swarm now, if one is due (idl/ThreatPicture.idl): version 1 on
  /// the first call (replan_from: swarmStart(), as the mission's route), then a new version when an
  /// event has taken effect since the last one, or when a moving threat's centre has moved at least
  /// planner.replan_motion of its radius from where the last version had it (replan_from: the
  /// centroid of the flying UAVs). run_id is the caller's to set. Call it once a tick, before
  /// the tick's commands are computed.
  std::optional<SwarmPicture> takePicture();
  /// [m] the mean position of the flying UAVs (swarmStart() when none flies).
  Vec2 flyingCentroid() const;

  std::uint32_t threatEntries() const { return threat_entries_; }
  std::uint32_t collisions() const { return collisions_; }
  const std::vector<TrajectorySample>& samples() const { return samples_; }
  /// The swarm at every recorded tick so far (a tick with a flying UAV), in time order.
  const std::vector<TimelineSample>& timeline() const { return timeline_; }
  /// The newest timeline sample (what the live status tells); nullptr before the first tick.
  const TimelineSample* latestSample() const { return timeline_.empty() ? nullptr : &timeline_.back(); }

  /// The report of the run so far (route, wall time, mode and faults are the caller's to fill).
  /// min_separation and min_threat_clearance are true minima over the run (see the members).
  /// Throws std::logic_error with a measurement pending (measure() first).
  RunReport report() const;

 private:
  /// What a tick's measurement needs, taken at the tick: the flying UAVs and their segments of the
  /// step, the threats over it.
  struct Snapshot {
    double t = 0.0;
    std::uint64_t tick = 0;
    std::uint32_t intervening = 0;
    std::uint32_t arrived = 0;
    std::vector<std::uint32_t> ids;
    std::vector<Vec2> pos, vel, from; ///< [m], [m/s], [m] per flying UAV (from: before the step)
    std::vector<ThreatSpan> threats;
  };
  /// The trajectory samples of this tick, and the snapshot of its measurement (nothing when no
  /// UAV flies). prev: [m] every UAV's position at the previous tick (at tick 0 the current ones:
  /// a zero-length step).
  std::optional<Snapshot> record(const std::vector<Vec2>& prev, const std::vector<ThreatSpan>& threats);
  /// Metrics at the snapshot's tick; threat clearance over its step: the timeline sample.
  void measure(const Snapshot& s);
  /// The live threats over a step of dt from time(): each on its span from where it is now.
  std::vector<ThreatSpan> threatSpans(double dt) const;
  /// The picture moved to time(); threats that appeared are announced to the hazard monitor.
  void advancePicture();

  Scenario scenario_;
  Limits limits_;
  std::vector<Body> bodies_;
  std::vector<Vec2> commands_;
  SafetyTally safety_tally_;
  std::uint32_t intervening_ = 0; ///< UAVs whose applied command of the last step the filter changed
  std::vector<SafetyNote> applied_safety_; ///< per UAV: appliedSafety()
  std::vector<UavStatus> status_;
  std::vector<double> arrival_time_;
  std::vector<double> lost_time_;
  double grace_s_ = 5.0;
  std::vector<double> path_length_;
  std::vector<std::uint32_t> entries_per_uav_;
  /// [uav * threats + threat] (the scenario's threats): the UAV started inside this threat and is not yet out by the
  /// safety margin (its clearance to that threat is not counted until then).
  std::vector<char> leaving_start_threat_;
  HazardMonitor hazards_;
  ThreatPicture picture_;
  std::uint32_t told_version_ = 0; ///< the last picture takePicture() gave (0: none yet)
  std::vector<std::pair<std::uint32_t, Vec2>> told_centres_; ///< [m] its threats' centres, by id
  std::vector<HitRecord> hits_;
  std::uint32_t threat_entries_ = 0;
  std::uint32_t collisions_ = 0;
  std::uint64_t tick_ = 0;
  /// [m] true minimum over the run of the distance between two flying UAVs: at tick 0 over the
  /// starts, then per step the closest approach within the step (UAVs move on straight segments
  /// between ticks), found by the hazard monitor's grid sweep (exact: see HazardMonitor::update).
  double min_separation_;
  /// [m] true minimum over the run of (distance from a threat's centre to a flying UAV's segment
  /// of the step - the threat's radius), with the leaving_start_threat_ exception (record()).
  double min_clearance_;
  MetricSeries order_, safety_, union_, connectivity_;
  std::vector<TimelineSample> timeline_;
  std::vector<TrajectorySample> samples_;
  std::optional<Snapshot> pending_; ///< the last step's measurement, with Measure::Later
};

} // namespace swarmnet::world
