#include "swarmnet/convert.hpp"

#include "swarmnet/params.hpp"
#include "swarmnet/safety_note.hpp"

#include <cmath>
#include <cstddef>
#include <iterator>
#include <type_traits>

namespace swarmnet {

namespace {
// The behaviour parameters cross by name: each line of behavior_params.def names both the C++
// member and the IDL field (idl/Mission.idl, struct BehaviorParams). A listed field the IDL lacks
// does not compile; these checks catch the rest: the IDL struct holds exactly the listed fields,
// all double, in the listed order (the wire order of the @final struct).
#define SWARMNET_BEHAVIOR_PARAM(member, ...)                                           \
  static_assert(std::is_same_v<decltype(swarmnet_msg_BehaviorParams::member), double>, \
                "idl/Mission.idl BehaviorParams." #member " must be a double");
#include "swarmnet/behavior_params.def"
constexpr std::size_t kIdlBehaviorOffsets[] = {
#define SWARMNET_BEHAVIOR_PARAM(member, ...) offsetof(swarmnet_msg_BehaviorParams, member),
#include "swarmnet/behavior_params.def"
};
constexpr bool idlBehaviorInListOrder() {
  for (std::size_t i = 0; i < std::size(kIdlBehaviorOffsets); ++i) {
    if (kIdlBehaviorOffsets[i] != i * sizeof(double)) {
      return false;
    }
  }
  return true;
}
static_assert(sizeof(swarmnet_msg_BehaviorParams) == std::size(kIdlBehaviorOffsets) * sizeof(double),
              "idl/Mission.idl BehaviorParams has a field that behavior_params.def does not list");
static_assert(idlBehaviorInListOrder(),
              "idl/Mission.idl BehaviorParams must hold its fields in the order of behavior_params.def");

// The planner's and the radio's parameters cross by name too (planner_params.def, radio_params.def):
// a struct built from the listed fields' IDL types must be the IDL struct, field for field, so a
// field the table does not list, or one out of order, stops the build.
struct IdlPlannerMirror {
#define SWARMNET_PLANNER_PARAM(member, ...) decltype(swarmnet_msg_PlannerParams::member) member;
#include "swarmnet/planner_params.def"
};
static_assert(sizeof(IdlPlannerMirror) == sizeof(swarmnet_msg_PlannerParams),
              "idl/Mission.idl PlannerParams has a field that planner_params.def does not list");
#define SWARMNET_PLANNER_PARAM(member, ...)                                                  \
  static_assert(offsetof(IdlPlannerMirror, member) == offsetof(swarmnet_msg_PlannerParams, member), \
                "idl/Mission.idl PlannerParams." #member " is not where planner_params.def lists it");
#include "swarmnet/planner_params.def"
struct IdlRadioMirror {
#define SWARMNET_RADIO_PARAM(member, ...) decltype(swarmnet_msg_RadioParams::member) member;
#include "swarmnet/radio_params.def"
};
static_assert(sizeof(IdlRadioMirror) == sizeof(swarmnet_msg_RadioParams),
              "idl/Mission.idl RadioParams has a field that radio_params.def does not list");
#define SWARMNET_RADIO_PARAM(member, ...)                                                \
  static_assert(offsetof(IdlRadioMirror, member) == offsetof(swarmnet_msg_RadioParams, member), \
                "idl/Mission.idl RadioParams." #member " is not where radio_params.def lists it");
#include "swarmnet/radio_params.def"

// One value to its IDL field and back. An enumeration's value the C++ side does not know is
// refused with the key that names it (a bad sample, dropped by the reader).
double toIdl(double v) { return v; }
bool toIdl(bool v) { return v; }
std::uint32_t toIdl(std::uint32_t v) { return v; }
std::uint64_t toIdl(std::uint64_t v) { return v; }
swarmnet_msg_CostMode toIdl(CostMode m) { return m == CostMode::Paper ? swarmnet_msg_COST_PAPER : swarmnet_msg_COST_SAFE; }
swarmnet_msg_RadioModel toIdl(RadioModel m) {
  return m == RadioModel::Disc          ? swarmnet_msg_RADIO_DISC
         : m == RadioModel::LogDistance ? swarmnet_msg_RADIO_LOG_DISTANCE
                                        : swarmnet_msg_RADIO_PERFECT;
}
template <class T>
void fromIdl(T v, T& out, const char*) {
  out = v;
}
void fromIdl(swarmnet_msg_CostMode v, CostMode& out, const char* key) {
  switch (v) {
    case swarmnet_msg_COST_PAPER: out = CostMode::Paper; return;
    case swarmnet_msg_COST_SAFE: out = CostMode::Safe; return;
  }
  throw ScenarioError(std::string("mission topic: key ") + key + ": unknown value " + std::to_string(v));
}
void fromIdl(swarmnet_msg_RadioModel v, RadioModel& out, const char* key) {
  switch (v) {
    case swarmnet_msg_RADIO_PERFECT: out = RadioModel::Perfect; return;
    case swarmnet_msg_RADIO_DISC: out = RadioModel::Disc; return;
    case swarmnet_msg_RADIO_LOG_DISTANCE: out = RadioModel::LogDistance; return;
  }
  throw ScenarioError(std::string("mission topic: key ") + key + ": unknown model " + std::to_string(v));
}
} // namespace

// The kinds' C++ and IDL enumerators have the same values (each at its place in both lists), so
// the conversion is a cast; a value from the wire past the end of the list is refused.
#define SWARMNET_SAME_KIND(cpp, idl) \
  static_assert(static_cast<int>(cpp) == static_cast<int>(idl), #cpp " and " #idl " must be at the same place")
SWARMNET_SAME_KIND(FaultKind::Kill, swarmnet_msg_FAULT_KILL);
SWARMNET_SAME_KIND(FaultKind::Restart, swarmnet_msg_FAULT_RESTART);
SWARMNET_SAME_KIND(FaultKind::KillPlanner, swarmnet_msg_FAULT_KILL_PLANNER);
SWARMNET_SAME_KIND(FaultKind::RestartPlanner, swarmnet_msg_FAULT_RESTART_PLANNER);
SWARMNET_SAME_KIND(FaultKind::KillWorld, swarmnet_msg_FAULT_KILL_WORLD);
SWARMNET_SAME_KIND(FaultKind::Pause, swarmnet_msg_FAULT_PAUSE);
SWARMNET_SAME_KIND(FaultKind::Resume, swarmnet_msg_FAULT_RESUME);
SWARMNET_SAME_KIND(FaultKind::Crash, swarmnet_msg_FAULT_CRASH);
SWARMNET_SAME_KIND(HitKind::ThreatEntry, swarmnet_msg_HIT_THREAT_ENTRY);
SWARMNET_SAME_KIND(HitKind::Collision, swarmnet_msg_HIT_COLLISION);
#undef SWARMNET_SAME_KIND
static_assert(swarmnet_msg_FAULT_CRASH + 1 == kFaultKinds.size(), "idl/FaultEvent.idl FaultKind: one enumerator per kind");
static_assert(swarmnet_msg_HIT_COLLISION + 1 == kHitKinds.size(), "idl/HitEvent.idl HitKind: one enumerator per kind");

swarmnet_msg_FaultKind toMsg(FaultKind k) { return static_cast<swarmnet_msg_FaultKind>(k); }
std::optional<FaultKind> fromMsg(swarmnet_msg_FaultKind k) {
  const auto v = static_cast<std::size_t>(k);
  return v < kFaultKinds.size() ? std::optional<FaultKind>(static_cast<FaultKind>(v)) : std::nullopt;
}
swarmnet_msg_HitKind toMsg(HitKind k) { return static_cast<swarmnet_msg_HitKind>(k); }
std::optional<HitKind> fromMsg(swarmnet_msg_HitKind k) {
  const auto v = static_cast<std::size_t>(k);
  return v < kHitKinds.size() ? std::optional<HitKind>(static_cast<HitKind>(v)) : std::nullopt;
}

MissionMessage::MissionMessage(const Scenario& s, std::uint64_t run_id) : name_(s.name) {
  for (const auto& t : s.threats) {
    threats_.push_back(swarmnet_msg_Threat{toMsg(t.center), t.radius});
  }
  for (const auto& u : s.uavs) {
    slots_.push_back(toMsg(u));
  }
  msg_.run_id = run_id;
  msg_.scenario_name = const_cast<char*>(name_.c_str());
  msg_.clock = s.clock == ClockMode::Lockstep ? swarmnet_msg_CLOCK_LOCKSTEP : swarmnet_msg_CLOCK_REALTIME;
#define SWARMNET_WORLD_PARAM(member, ...) msg_.member = toIdl(s.world.member);
#include "swarmnet/world_params.def"
  msg_.target = toMsg(s.target);
  msg_.threats = {static_cast<uint32_t>(threats_.size()), static_cast<uint32_t>(threats_.size()), threats_.data(), false};
  msg_.start_slots = {static_cast<uint32_t>(slots_.size()), static_cast<uint32_t>(slots_.size()), slots_.data(), false};
#define SWARMNET_PLANNER_PARAM(member, ...) msg_.planner.member = toIdl(s.planner.member);
#include "swarmnet/planner_params.def"
#define SWARMNET_BEHAVIOR_PARAM(member, ...) msg_.behavior.member = s.behavior.member;
#include "swarmnet/behavior_params.def"
  msg_.comms = s.comms == CommsMode::Direct ? swarmnet_msg_COMMS_DIRECT : swarmnet_msg_COMMS_RADIO;
#define SWARMNET_RADIO_PARAM(member, ...) msg_.radio.member = toIdl(s.radio.member);
#include "swarmnet/radio_params.def"
}

Scenario scenarioFromMission(const swarmnet_msg_Mission& msg) {
  Scenario s;
  s.source = "mission topic";
  s.name = msg.scenario_name != nullptr ? msg.scenario_name : "";
  s.clock = msg.clock == swarmnet_msg_CLOCK_REALTIME ? ClockMode::Realtime : ClockMode::Lockstep;
#define SWARMNET_WORLD_PARAM(member, yaml_key, ...) fromIdl(msg.member, s.world.member, "world." yaml_key);
#include "swarmnet/world_params.def"
  s.target = toVec2(msg.target);
  for (uint32_t i = 0; i < msg.threats._length; ++i) {
    s.threats.push_back(Threat{toVec2(msg.threats._buffer[i].center), msg.threats._buffer[i].radius});
  }
  for (uint32_t i = 0; i < msg.start_slots._length; ++i) {
    s.uavs.push_back(toVec2(msg.start_slots._buffer[i]));
  }
#define SWARMNET_PLANNER_PARAM(member, yaml_key, ...) fromIdl(msg.planner.member, s.planner.member, "planner." yaml_key);
#include "swarmnet/planner_params.def"
#define SWARMNET_BEHAVIOR_PARAM(member, ...) s.behavior.member = msg.behavior.member;
#include "swarmnet/behavior_params.def"
  s.comms = msg.comms == swarmnet_msg_COMMS_DIRECT ? CommsMode::Direct : CommsMode::Radio;
#define SWARMNET_RADIO_PARAM(member, yaml_key, ...) fromIdl(msg.radio.member, s.radio.member, "radio." yaml_key);
#include "swarmnet/radio_params.def"
  validateScenario(s);
  return s;
}

RouteMessage::RouteMessage(const RouteData& r) : mode_(r.mode), reason_(r.reason) {
  for (const auto& w : r.waypoints) {
    waypoints_.push_back(toMsg(w));
  }
  for (const auto& e : r.voronoi_edges) {
    edges_.push_back(swarmnet_msg_Segment2{toMsg(e.first), toMsg(e.second)});
  }
  msg_.run_id = r.run_id;
  msg_.version = r.version;
  msg_.waypoints = {static_cast<uint32_t>(waypoints_.size()), static_cast<uint32_t>(waypoints_.size()), waypoints_.data(), false};
  copyRouteFigures(msg_, r);
  msg_.mode = const_cast<char*>(mode_.c_str());
  msg_.voronoi_edges = {static_cast<uint32_t>(edges_.size()), static_cast<uint32_t>(edges_.size()), edges_.data(), false};
  msg_.picture_version = r.picture_version;
  msg_.reason = const_cast<char*>(reason_.c_str());
}

std::optional<RouteData> routeFromMsg(const swarmnet_msg_Route& m, std::string* why) {
  RouteData r;
  r.run_id = m.run_id;
  r.version = m.version;
  copyRouteFigures(r, m);
  r.mode = m.mode != nullptr ? m.mode : "";
  r.picture_version = m.picture_version;
  r.reason = m.reason != nullptr ? m.reason : "";
  for (uint32_t i = 0; i < m.waypoints._length; ++i) {
    const Vec2 p = toVec2(m.waypoints._buffer[i]);
    if (!isFinite(p)) {
      *why = "waypoint " + std::to_string(i) + " is not finite";
      return std::nullopt;
    }
    r.waypoints.push_back(p);
  }
  if (r.waypoints.empty()) {
    *why = "no waypoints";
    return std::nullopt;
  }
  for (uint32_t i = 0; i < m.voronoi_edges._length; ++i) {
    const Vec2 a = toVec2(m.voronoi_edges._buffer[i].a);
    const Vec2 b = toVec2(m.voronoi_edges._buffer[i].b);
    if (isFinite(a) && isFinite(b)) {
      r.voronoi_edges.emplace_back(a, b);
    }
  }
  return r;
}

PictureMessage::PictureMessage(const SwarmPicture& p) : reason_(p.reason) {
  for (const ThreatTrack& k : p.threats) {
    tracks_.push_back(swarmnet_msg_ThreatTrack{k.id, toMsg(k.base), k.base_t, k.radius, toMsg(k.velocity)});
  }
  msg_.run_id = p.run_id;
  msg_.version = p.version;
  msg_.tick = p.tick;
  msg_.t = p.t;
  msg_.replan_from = toMsg(p.replan_from);
  msg_.reason = const_cast<char*>(reason_.c_str());
  msg_.threats = {static_cast<uint32_t>(tracks_.size()), static_cast<uint32_t>(tracks_.size()), tracks_.data(), false};
}

std::optional<SwarmPicture> pictureFromMsg(const swarmnet_msg_ThreatPicture& m, std::size_t max_threats, std::string* why) {
  SwarmPicture p;
  p.run_id = m.run_id;
  p.version = m.version;
  p.tick = m.tick;
  p.t = m.t;
  p.replan_from = toVec2(m.replan_from);
  p.reason = m.reason != nullptr ? m.reason : "";
  if (p.version == 0) {
    *why = "version 0";
    return std::nullopt;
  }
  if (!std::isfinite(p.t) || p.t < 0.0 || !isFinite(p.replan_from)) {
    *why = "non-finite or negative time or replan point in picture " + std::to_string(p.version);
    return std::nullopt;
  }
  if (m.threats._length > max_threats) {
    *why = std::to_string(m.threats._length) + " threats, more than the mission can have (" + std::to_string(max_threats) + ")";
    return std::nullopt;
  }
  p.threats.reserve(m.threats._length);
  for (uint32_t i = 0; i < m.threats._length; ++i) {
    const auto& w = m.threats._buffer[i];
    ThreatTrack k{w.id, toVec2(w.base), w.base_t, w.radius, toVec2(w.velocity)};
    if (!isFinite(k.base) || !std::isfinite(k.base_t) || !isFinite(k.velocity) || !std::isfinite(k.radius) ||
        !(k.radius > 0.0)) {
      *why = "threat " + std::to_string(k.id) + " of picture " + std::to_string(p.version) +
             " has a non-finite number or a radius <= 0";
      return std::nullopt;
    }
    if (!p.threats.empty() && k.id <= p.threats.back().id) {
      *why = "threat ids of picture " + std::to_string(p.version) + " are not ascending";
      return std::nullopt;
    }
    if (!isFinite(k.centerAt(p.t))) {
      *why = "threat " + std::to_string(k.id) + " of picture " + std::to_string(p.version) + " is out of range";
      return std::nullopt;
    }
    p.threats.push_back(k);
  }
  return p;
}

namespace {
bool checkKinematics(std::uint32_t id, std::uint32_t uav_count, double x, double y, double vx, double vy, double t,
                     double max_speed, std::string* why) {
  if (id < 1 || id > uav_count) {
    *why = "unknown UAV id " + std::to_string(id) + " (mission has 1.." + std::to_string(uav_count) + ")";
    return false;
  }
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(t)) {
    *why = "non-finite field from UAV " + std::to_string(id);
    return false;
  }
  // Twice the limit leaves room for rounding and realtime jitter; far beyond it is a broken sender.
  if (std::hypot(vx, vy) > 2.0 * max_speed) {
    *why = "speed " + std::to_string(std::hypot(vx, vy)) + " m/s of UAV " + std::to_string(id) + " far beyond the limit";
    return false;
  }
  return true;
}
} // namespace

bool checkUavState(const swarmnet_msg_UavState& s, std::uint32_t uav_count, double max_speed, std::string* why) {
  return checkKinematics(s.id, uav_count, s.x, s.y, s.vx, s.vy, s.t, max_speed, why);
}

bool checkWorldState(const swarmnet_msg_WorldUavState& s, std::uint32_t uav_count, double max_speed, std::string* why) {
  if (!checkKinematics(s.id, uav_count, s.x, s.y, s.vx, s.vy, s.t, max_speed, why)) {
    return false;
  }
  std::uint32_t prev = 0;
  for (std::uint32_t i = 0; i < s.reach_ids._length; ++i) {
    const std::uint32_t r = s.reach_ids._buffer[i];
    if (r < 1 || r > uav_count || r == s.id || r <= prev) {
      *why = "world state of UAV " + std::to_string(s.id) + ": reach ids not ascending ids 1.." +
             std::to_string(uav_count) + " without its own (" + std::to_string(r) + ")";
      return false;
    }
    prev = r;
  }
  return true;
}

bool checkRadioFrame(const swarmnet_msg_RadioFrame& f, std::uint32_t uav_count, double max_speed, std::string* why) {
  if (!checkKinematics(f.id, uav_count, f.x, f.y, f.vx, f.vy, f.t, max_speed, why)) {
    return false;
  }
  std::uint32_t prev = 0;
  for (std::uint32_t i = 0; i < f.heard._length; ++i) {
    const swarmnet_msg_HeardState& h = f.heard._buffer[i];
    if (h.id < 1 || h.id > uav_count || h.id == f.id || h.id <= prev) {
      *why = "radio frame of UAV " + std::to_string(f.id) + ": heard ids not ascending ids 1.." +
             std::to_string(uav_count) + " without its own (" + std::to_string(h.id) + ")";
      return false;
    }
    if (h.tick > f.tick) {
      *why = "radio frame of UAV " + std::to_string(f.id) + " for tick " + std::to_string(f.tick) + ": UAV " +
             std::to_string(h.id) + " heard from the future (tick " + std::to_string(h.tick) + ")";
      return false;
    }
    std::string w;
    if (!checkKinematics(h.id, uav_count, h.x, h.y, h.vx, h.vy, f.t, max_speed, &w)) {
      *why = "radio frame of UAV " + std::to_string(f.id) + ": heard " + w;
      return false;
    }
    prev = h.id;
  }
  return true;
}

bool checkCommand(const swarmnet_msg_SteeringCommand& c, std::uint32_t uav_count, double max_accel, std::string* why) {
  if (c.id < 1 || c.id > uav_count) {
    *why = "command for unknown UAV id " + std::to_string(c.id);
    return false;
  }
  if (!std::isfinite(c.ax) || !std::isfinite(c.ay)) {
    *why = "non-finite command from UAV " + std::to_string(c.id);
    return false;
  }
  if (std::hypot(c.ax, c.ay) > 2.0 * max_accel) {
    *why = "acceleration demand of UAV " + std::to_string(c.id) + " far beyond the limit";
    return false;
  }
  return checkSafetyNote(c.id, c.safety_change, c.safety_relaxed, max_accel, why);
}

bool checkSafetyNote(std::uint32_t id, double change, std::uint8_t relaxed, double max_accel, std::string* why) {
  // The filter's change: |filtered - desired| <= |filtered| + |desired|, each within max_accel.
  if (!std::isfinite(change) || change < 0.0 || change > 2.0 * max_accel * (1.0 + 1e-9)) {
    *why = "safety change of UAV " + std::to_string(id) + " not in [0, 2 max_accel]";
    return false;
  }
  if (relaxed > SafetyNote::kThreats) {
    *why = "safety relaxation code " + std::to_string(static_cast<int>(relaxed)) + " of UAV " + std::to_string(id) +
           " unknown (0, 1 or 2)";
    return false;
  }
  return true;
}

bool checkSlotRequest(const swarmnet_msg_SlotRequest& r, std::string* why) {
  if (r.agent_nonce == 0) {
    *why = "slot request with agent nonce 0 (no agent), for UAV id " + std::to_string(r.requested_id);
    return false;
  }
  return true;
}

bool checkSlotGrant(const swarmnet_msg_SlotGrant& g, std::uint32_t uav_count, std::string* why) {
  if (g.run_id == 0) {
    *why = "slot grant of run 0 (no world's run)";
    return false;
  }
  if (g.granted) {
    if (g.id < 1 || g.id > uav_count) {
      *why = "slot grant of unknown UAV id " + std::to_string(g.id) +
             (uav_count != UINT32_MAX ? " (the mission has UAVs 1.." + std::to_string(uav_count) + ")" : "");
      return false;
    }
    if (g.refusal != swarmnet_msg_SLOT_GRANTED) {
      *why = "slot grant of UAV " + std::to_string(g.id) + " with a refusal code (" + std::to_string(static_cast<int>(g.refusal)) + ")";
      return false;
    }
    return true;
  }
  if (g.id != 0) {
    *why = "slot refusal naming UAV id " + std::to_string(g.id);
    return false;
  }
  switch (g.refusal) {
    case swarmnet_msg_SLOT_UNKNOWN_ID:
    case swarmnet_msg_SLOT_HELD:
    case swarmnet_msg_SLOT_OUT_OF_MISSION:
    case swarmnet_msg_SLOT_NONE_FREE:
      return true;
    default:
      *why = "slot refusal with code " + std::to_string(static_cast<int>(g.refusal)) + " (not a refusal)";
      return false;
  }
}

} // namespace swarmnet
