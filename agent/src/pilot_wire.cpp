#include "pilot_wire.hpp"

namespace swarmnet::agent {

namespace {
/// The fields a world state and a radio frame share: the world's fix of the UAV this tick.
template <typename M>
WorldFix fixOf(const M& m) {
  WorldFix w;
  w.id = m.id;
  w.run_id = m.run_id;
  w.tick = m.tick;
  w.t = m.t;
  w.position = {m.x, m.y};
  w.velocity = {m.vx, m.vy};
  w.in_flight = m.status == swarmnet_msg_UAV_ACTIVE || m.status == swarmnet_msg_UAV_ARRIVED;
  w.picture_version = m.picture_version;
  w.route_version = m.route_version;
  return w;
}
/// What a command and a state say of their sender: its UAV, its agent, the run and the tick.
template <typename M, typename Out>
void stamp(M& m, const Out& o) {
  m.id = o.id;
  m.agent_nonce = o.agent_nonce;
  m.run_id = o.run_id;
  m.tick = o.tick;
}
} // namespace

WorldFix fromMsg(const swarmnet_msg_RadioFrame& m) {
  WorldFix w = fixOf(m);
  w.run_finished = m.run_finished;
  return w;
}

WorldFix fromMsg(const swarmnet_msg_WorldUavState& m) {
  WorldFix w = fixOf(m);
  w.reach.assign(m.reach_ids._buffer, m.reach_ids._buffer + m.reach_ids._length);
  return w;
}

std::vector<HeardTable::Heard> heardOf(const swarmnet_msg_RadioFrame& m) {
  std::vector<HeardTable::Heard> out;
  out.reserve(m.heard._length);
  for (std::uint32_t i = 0; i < m.heard._length; ++i) {
    const swarmnet_msg_HeardState& h = m.heard._buffer[i];
    out.push_back(HeardTable::Heard{h.id, h.tick, {h.x, h.y}, {h.vx, h.vy}, h.obstacle});
  }
  return out;
}

SampleMeta metaOf(const dds_sample_info_t& info) {
  return {info.valid_data, info.instance_state == DDS_IST_ALIVE, info.publication_handle};
}

PeerState peerOf(const swarmnet_msg_UavState& m) {
  return {m.id, m.run_id, m.tick, {m.x, m.y}, {m.vx, m.vy}, m.phase == swarmnet_msg_AGENT_FLYING};
}

Grant grantOf(const swarmnet_msg_SlotGrant& g) {
  return {g.granted, g.id, g.run_id, g.refusal == swarmnet_msg_SLOT_HELD, g.reason != nullptr ? g.reason : "refused"};
}

StatusUpdate statusOf(const swarmnet_msg_SwarmStatus& m) {
  StatusUpdate s;
  s.run_id = m.run_id;
  s.tick = m.tick;
  s.phase = m.phase == swarmnet_msg_RUN_RUNNING    ? StatusUpdate::Phase::Running
            : m.phase == swarmnet_msg_RUN_FINISHED ? StatusUpdate::Phase::Finished
                                                   : StatusUpdate::Phase::Waiting;
  s.active.assign(m.active_ids._buffer, m.active_ids._buffer + m.active_ids._length);
  return s;
}

swarmnet_msg_SteeringCommand toMsg(const CommandOut& c) {
  swarmnet_msg_SteeringCommand m{};
  stamp(m, c);
  m.ax = c.acceleration.x();
  m.ay = c.acceleration.y();
  m.picture_version = c.picture_version;
  m.route_version = c.route_version;
  m.safety_change = c.safety.change;
  m.safety_relaxed = c.safety.relaxed;
  return m;
}

swarmnet_msg_UavState toMsg(const StateOut& s) {
  swarmnet_msg_UavState m{};
  stamp(m, s);
  m.t = s.t;
  m.x = s.position.x();
  m.y = s.position.y();
  m.vx = s.velocity.x();
  m.vy = s.velocity.y();
  m.phase = s.flying ? swarmnet_msg_AGENT_FLYING : swarmnet_msg_AGENT_WAITING;
  m.route_version = s.route_version;
  return m;
}

swarmnet_msg_SlotRequest toMsg(const SlotRequestOut& r, std::uint64_t process_nonce) {
  swarmnet_msg_SlotRequest q{};
  q.agent_nonce = r.agent_nonce;
  q.requested_id = r.requested_id;
  q.attempt = r.attempt;
  q.route_version = r.route_version;
  q.process_nonce = process_nonce;
  return q;
}

} // namespace swarmnet::agent
