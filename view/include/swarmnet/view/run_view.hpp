#pragma once
// What swarm-view shows, as plain data (no DDS, no HTTP): the scene of a run (mission, threats over
// time, route versions, Voronoi edges), the newest frame of UAV fixes, hits, faults and the status
// timeline. The glue feeds it from the bus (live) or a finished run's folder (replay); the page gets
// it as JSON: one whole document, then, live, one delta per client as fast as that client reads.
//
// The JSON document (also the page's model; view/web/view.js):
//   {mode: "live"|"replay", scenario, clock, run_id, dt, duration, target [x, y], target_radius,
//    collision_radius, sense_radius, uav_count, starts [[x, y]...],
//    threats [{id, r, t_on, t_off|null, added, track [[t, x, y, vx, vy]...]}],
//    routes [{version, picture_version, reason, t, cost, length, waypoints [[x, y]...]}],
//    voronoi [[ax, ay, bx, by]...], hits [{kind, uav, other, t, x, y, depth}],
//    faults [{kind, uav, t}], timeline {t, arrived, active, lost, entries, collisions, order, safety,
//    union, connectivity, min_separation, min_clearance: [...]}, phase, success,
//    frame {tick, t, uavs [[id, x, y, vx, vy, status, safety, relaxed]...]} | null,
//    frames [frame...] (replay only, in time order)}
// status: 0 active, 1 arrived, 2 lost, 3 waiting or absent. safety: how much the UAV's safety filter
// changed the command applied to reach the fix [m/s^2] (3 significant digits; 0: the behaviours'
// own command); relaxed: 0, or the filter relaxed (boxed in) 1 the neighbours' constraints, 2 the
// threats' too (SafetyNote). The page marks a UAV whose safety or relaxed is not 0. A replay that
// keeps every k-th tick gives each frame the largest change and relaxation since the frame before.
// A number that is not finite is null.
#include "swarmnet/event_kinds.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/safety_note.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace swarmnet::view {

enum class UavMark : int { Active = 0, Arrived = 1, Lost = 2, Waiting = 3 };

/// One UAV at one tick.
struct UavFix {
  std::uint32_t id = 0;
  double x = 0.0, y = 0.0;   ///< [m]
  double vx = 0.0, vy = 0.0; ///< [m/s]
  UavMark status = UavMark::Active;
  SafetyNote safety; ///< what the safety filter did to the command applied to reach this fix
};

struct Frame {
  std::uint64_t tick = 0;
  double t = 0.0; ///< [s]
  std::vector<UavFix> uavs; ///< ascending id
};

/// The swarm status of one tick (SwarmStatus.idl; a metric the world did not send is NaN).
struct StatusPoint {
  double t = 0.0;
  std::uint32_t arrived = 0, active = 0, lost = 0, entries = 0, collisions = 0;
  double order = std::numeric_limits<double>::quiet_NaN();
  double safety = std::numeric_limits<double>::quiet_NaN();
  double union_ = std::numeric_limits<double>::quiet_NaN();
  double connectivity = std::numeric_limits<double>::quiet_NaN();
  double min_separation = std::numeric_limits<double>::quiet_NaN();
  double min_clearance = std::numeric_limits<double>::quiet_NaN();
};

struct HitMark {
  HitKind kind = HitKind::ThreatEntry; ///< JSON: its name, "threat_entry" or "collision"
  std::uint32_t uav = 0, other = 0;
  double t = 0.0, x = 0.0, y = 0.0, depth = 0.0;
};

struct FaultMark {
  FaultKind kind = FaultKind::Kill; ///< JSON: its name ("kill", ...: event_kinds.hpp)
  std::uint32_t uav = 0;
  double t = 0.0;
};

/// One threat over the run: corners of its track, each with the velocity it moves on from there.
struct ThreatMark {
  std::uint32_t id = 0;
  double radius = 0.0;
  double t_on = 0.0;
  double t_off = -1.0; ///< < 0: still there
  bool added = false;
  struct Corner {
    double t;
    Vec2 at;
    Vec2 velocity;
  };
  std::vector<Corner> track;
};

struct RouteMark {
  std::uint32_t version = 0, picture_version = 0;
  std::string reason;
  double t = 0.0, cost = 0.0, length = 0.0;
  std::vector<Vec2> waypoints;
};

/// Where one client of the live stream is: what it has been sent.
struct Cursor {
  std::uint64_t run_id = 0;
  std::uint64_t scene_version = 0; ///< 0: nothing sent yet
  std::uint64_t frame_seq = 0;
  std::size_t hits = 0, faults = 0, timeline = 0;
  std::uint64_t timeline_epoch = 0;
  std::string phase;
};

class RunView {
 public:
  /// The timeline keeps at most this many points; past it, every other point is dropped (the
  /// whole run stays in view at half the resolution).
  static constexpr std::size_t kMaxTimeline = 4096;

  /// "live" or "replay".
  explicit RunView(std::string mode = "live") : mode_(std::move(mode)) {}

  /// A mission: a new run (another run id) clears everything else.
  void setMission(const Scenario& s, std::uint64_t run_id);
  std::uint64_t runId() const { return run_id_; }
  bool hasMission() const { return has_mission_; }
  std::uint32_t uavCount() const { return static_cast<std::uint32_t>(starts_.size()); }

  /// The live threats at a picture's time: new ids appear, missing ids are gone, a changed track
  /// gets a corner.
  void setPicture(const SwarmPicture& p);
  /// A route version (kept once per version), with the simulation time it came at.
  void setRoute(std::uint32_t version, std::uint32_t picture_version, const std::string& reason, double t, double cost,
                double length, const std::vector<Vec2>& waypoints,
                const std::vector<std::pair<Vec2, Vec2>>& voronoi_edges);

  /// A UAV's fix at a tick. Fixes come tick by tick (the world writes every state of tick k
  /// before any of k + 1, on one reliable writer): the first fix of a newer tick completes the
  /// frame being assembled, which then becomes the newest frame. An older tick's fix (a lost UAV's
  /// last word) only updates that UAV.
  void addFix(std::uint64_t tick, double t, const UavFix& fix);
  /// Makes the frame being assembled the newest when it holds every UAV the last frame had flying,
  /// or when `force` (its tick went quiet, or the run ended). True when it did.
  bool flushFrame(bool force);
  /// Frames made so far (moves on at each new newest frame).
  std::uint64_t frameSeq() const { return frame_seq_; }
  bool assembling() const { return assembling_; }
  /// The tick of the frame being assembled (meaningful while assembling()).
  std::uint64_t assemblingTick() const { return asm_tick_; }

  void addStatus(const StatusPoint& s, const std::string& phase, bool success);
  void addHit(const HitMark& h);
  void addFault(const FaultMark& f);

  /// Replay: every frame of the run, in time order (the newest frame is the last).
  void setFrames(std::vector<Frame> frames);
  /// Replay: the whole timeline and the scene's lists at once.
  void setThreats(std::vector<ThreatMark> threats);
  void setRoutes(std::vector<RouteMark> routes, std::vector<std::pair<Vec2, Vec2>> voronoi);
  void setPhase(const std::string& phase, bool success);

  /// The whole document.
  nlohmann::json document() const;
  /// What a client holding `c` lacks, as one message (advancing `c`), or null when it has it all.
  /// A message holds {reset: true} and the whole document for a client of another run or none yet;
  /// else the changed scene parts (threats, routes, voronoi) and the newest frame, and the hits,
  /// faults and timeline points it has not had.
  nlohmann::json delta(Cursor& c) const;

  const Frame* newestFrame() const { return frames_.empty() ? nullptr : &frames_.back(); }
  std::size_t timelineSize() const { return timeline_.size(); }
  const std::vector<HitMark>& hits() const { return hits_; }

 private:
  nlohmann::json scene() const;
  nlohmann::json timelineJson(std::size_t from) const;
  void touch() { ++scene_version_; }

  std::string mode_;
  std::uint64_t run_id_ = 0;
  bool has_mission_ = false;
  std::string scenario_, clock_;
  double dt_ = 0.0, duration_ = 0.0, target_radius_ = 0.0, collision_radius_ = 0.0, sense_radius_ = 0.0;
  Vec2 target_ = Vec2::Zero();
  std::vector<Vec2> starts_;
  std::vector<ThreatMark> threats_;
  std::uint32_t picture_version_ = 0;
  std::vector<RouteMark> routes_;
  std::vector<std::pair<Vec2, Vec2>> voronoi_;
  std::vector<HitMark> hits_;
  std::vector<FaultMark> faults_;
  std::vector<StatusPoint> timeline_;
  std::string phase_ = "waiting";
  bool success_ = false;
  std::vector<Frame> frames_; ///< live: the newest only; replay: all
  void commitAssembled();
  std::map<std::uint32_t, UavFix> assembly_;                          ///< the fixes of asm_tick_
  std::map<std::uint32_t, std::pair<std::uint64_t, UavFix>> last_;   ///< id -> (tick, newest fix)
  bool assembling_ = false;
  std::uint64_t asm_tick_ = 0;
  double asm_t_ = 0.0;
  std::size_t expected_ = 0; ///< UAVs flying in the newest frame
  std::uint64_t scene_version_ = 1;
  std::uint64_t frame_seq_ = 0;
  /// +1 at each thinning: a client's cursor counts points as appended, so after a thinning the
  /// timeline goes to it whole again.
  std::uint64_t timeline_epoch_ = 0;
};

/// nlohmann::json of a double: null when not finite, else rounded to `digits` significant digits
/// (what a page needs; keeps the stream small).
nlohmann::json rounded(double v, int digits = 6);

} // namespace swarmnet::view
