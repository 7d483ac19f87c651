#pragma once
// IDL <-> core conversions. A *Message class owns the storage its C struct points into, so the
// struct stays valid for dds_write while the object lives.
#include "swarmnet/event_kinds.hpp"
#include "swarmnet/route_data.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"
#include "swarmnet/topics.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet {

inline Vec2 toVec2(const swarmnet_msg_Vec2& v) { return {v.x, v.y}; }
inline swarmnet_msg_Vec2 toMsg(const Vec2& v) { return swarmnet_msg_Vec2{v.x(), v.y()}; }

/// Fault and hit kinds on the wire. fromMsg: nullopt for a value this build does not know (a
/// newer or a rogue writer): the sample is then a bad one, dropped by the reader.
swarmnet_msg_FaultKind toMsg(FaultKind k);
std::optional<FaultKind> fromMsg(swarmnet_msg_FaultKind k);
swarmnet_msg_HitKind toMsg(HitKind k);
std::optional<HitKind> fromMsg(swarmnet_msg_HitKind k);

class MissionMessage {
 public:
  MissionMessage(const Scenario& s, std::uint64_t run_id);
  MissionMessage(const MissionMessage&) = delete;
  MissionMessage& operator=(const MissionMessage&) = delete;
  const swarmnet_msg_Mission& msg() const { return msg_; }

 private:
  std::string name_;
  std::vector<swarmnet_msg_Threat> threats_;
  std::vector<swarmnet_msg_Vec2> slots_;
  swarmnet_msg_Mission msg_{};
};

/// The mission as a scenario, validated; throws ScenarioError ("mission topic: key ...: problem").
Scenario scenarioFromMission(const swarmnet_msg_Mission& m);


class RouteMessage {
 public:
  explicit RouteMessage(const RouteData& r);
  RouteMessage(const RouteMessage&) = delete;
  RouteMessage& operator=(const RouteMessage&) = delete;
  const swarmnet_msg_Route& msg() const { return msg_; }

 private:
  std::string mode_;
  std::string reason_;
  std::vector<swarmnet_msg_Vec2> waypoints_;
  std::vector<swarmnet_msg_Segment2> edges_;
  swarmnet_msg_Route msg_{};
};

/// The route, or nullopt with `why` set when a value is not finite or there are no waypoints.
std::optional<RouteData> routeFromMsg(const swarmnet_msg_Route& m, std::string* why);

class PictureMessage {
 public:
  explicit PictureMessage(const SwarmPicture& p);
  PictureMessage(const PictureMessage&) = delete;
  PictureMessage& operator=(const PictureMessage&) = delete;
  const swarmnet_msg_ThreatPicture& msg() const { return msg_; }

 private:
  std::string reason_;
  std::vector<swarmnet_msg_ThreatTrack> tracks_;
  swarmnet_msg_ThreatPicture msg_{};
};

/// The picture, or nullopt with `why` set when it is not sound: version 0, a non-finite number, a
/// radius <= 0, ids not ascending, more than max_threats threats.
std::optional<SwarmPicture> pictureFromMsg(const swarmnet_msg_ThreatPicture& m, std::size_t max_threats, std::string* why);

/// Wire checks: false (with `why`) for a sample that must be dropped.
bool checkUavState(const swarmnet_msg_UavState& s, std::uint32_t uav_count, double max_speed, std::string* why);
bool checkWorldState(const swarmnet_msg_WorldUavState& s, std::uint32_t uav_count, double max_speed, std::string* why);
/// A radio frame: its own fix as a world state, and every heard state sound (ids ascending in 1..N
/// without its own, no tick after the frame's, finite and within the speed bound).
bool checkRadioFrame(const swarmnet_msg_RadioFrame& f, std::uint32_t uav_count, double max_speed, std::string* why);
/// A command: a known id, a finite demand within twice the limit, and a sound safety note.
bool checkCommand(const swarmnet_msg_SteeringCommand& c, std::uint32_t uav_count, double max_accel, std::string* why);
/// What the safety filter did to UAV id's command, as a command or a world state carries it
/// (safety_change, safety_relaxed): a change in [0, 2 max_accel], a relaxation code 0, 1 or 2.
/// checkWorldState leaves it out (an agent does not read it); a monitor that draws it checks it too.
bool checkSafetyNote(std::uint32_t id, double change, std::uint8_t relaxed, double max_accel, std::string* why);
/// A slot request (the world's check): a nonzero agent nonce (0 is no agent: it marks a free slot).
/// Any requested id passes: one outside the mission gets a refusal that says so.
bool checkSlotRequest(const swarmnet_msg_SlotRequest& r, std::string* why);
/// A slot grant (the agent's check, before it reads the grant as its own): granted with an id in
/// 1..uav_count (UINT32_MAX: the mission is not known yet, any id >= 1) and no refusal code, or
/// refused with id 0 and one of SlotRefusal's codes other than SLOT_GRANTED; a nonzero run.
bool checkSlotGrant(const swarmnet_msg_SlotGrant& g, std::uint32_t uav_count, std::string* why);

} // namespace swarmnet
