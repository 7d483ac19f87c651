#include "world_out.hpp"

#include "swarmnet/convert.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/qos.hpp"

#include <cmath>
#include <string>

namespace swarmnet::world {

namespace {

swarmnet_msg_UavStatus toMsg(UavStatus s) {
  switch (s) {
    case UavStatus::Waiting: return swarmnet_msg_UAV_WAITING;
    case UavStatus::Active: return swarmnet_msg_UAV_ACTIVE;
    case UavStatus::Arrived: return swarmnet_msg_UAV_ARRIVED;
    case UavStatus::Lost: return swarmnet_msg_UAV_LOST;
    case UavStatus::Absent: return swarmnet_msg_UAV_ABSENT;
  }
  return swarmnet_msg_UAV_LOST;
}

swarmnet_msg_SlotRefusal toMsg(SlotAuthority::Refusal r) {
  switch (r) {
    case SlotAuthority::Refusal::None: return swarmnet_msg_SLOT_GRANTED;
    case SlotAuthority::Refusal::UnknownId: return swarmnet_msg_SLOT_UNKNOWN_ID;
    case SlotAuthority::Refusal::Held: return swarmnet_msg_SLOT_HELD;
    case SlotAuthority::Refusal::OutOfMission: return swarmnet_msg_SLOT_OUT_OF_MISSION;
    case SlotAuthority::Refusal::NoneFree: return swarmnet_msg_SLOT_NONE_FREE;
  }
  return swarmnet_msg_SLOT_NONE_FREE;
}

/// The fields a world state and a radio frame share: UAV id's fix of this tick, its status, and
/// the picture and route to fly the tick on.
template <typename M>
void fillFix(M& m, const SimWorld& sim, std::uint32_t id, std::uint64_t run_id, WorldOut::Versions v) {
  const auto& b = sim.body(id);
  m.id = id;
  m.run_id = run_id;
  m.tick = sim.tick();
  m.t = sim.time();
  m.x = b.position.x();
  m.y = b.position.y();
  m.vx = b.velocity.x();
  m.vy = b.velocity.y();
  m.status = toMsg(sim.status(id));
  m.picture_version = v.picture;
  m.route_version = v.route;
}

/// The status's metrics from the world's newest timeline sample, in the wire's conventions
/// (idl/SwarmStatus.idl: no NaN or infinity; -1 or a flag for "not measured").
void setMetrics(swarmnet_msg_SwarmStatus& st, const TimelineSample* s) {
  st.metrics_valid = s != nullptr;
  st.order = s != nullptr ? s->order : 0.0;
  st.safety = s != nullptr ? s->safety : 0.0;
  st.union_metric = s != nullptr ? s->union_ : 0.0;
  st.connectivity = s != nullptr && std::isfinite(s->connectivity) ? s->connectivity : -1.0;
  st.min_separation = s != nullptr && std::isfinite(s->min_separation) ? s->min_separation : -1.0;
  st.clearance_valid = s != nullptr && std::isfinite(s->min_clearance);
  st.min_clearance = st.clearance_valid ? s->min_clearance : 0.0;
}

} // namespace

/// What the world writes to one agent process alone, in its partition (interest::processPartition):
/// its slot grants, and under comms radio its UAVs' radio frames. Made at the process's first slot
/// request, so that discovery is done before tick 0; the one remote reader of each makes both
/// unicast. A grant reaches only the process that asked: with one grant writer for all, every grant
/// went to every agent process (at 300 processes, with the grants again after each lapsed lease and
/// their repairs, most of the start-up's traffic).
struct WorldOut::ProcessOut {
  ProcessOut(WorldOut& w, std::uint64_t process)
      : pub(w.pp_, dds::Qos().partition({interest::processPartition(process)})),
        grant(pub, w.topics_.slot_grant(), qos::grant()) {
    if (w.radio_comms_) {
      frames.emplace(pub, w.topics_.radio_frame(), qos::state(w.lease_));
    }
  }
  dds::Publisher pub;
  dds::Writer<swarmnet_msg_SlotGrant> grant;
  std::optional<dds::Writer<swarmnet_msg_RadioFrame>> frames; ///< comms radio only
  void flush() {
    grant.flush();
    if (frames) {
      frames->flush();
    }
  }
};

WorldOut::WorldOut(const dds::Participant& pp, dds::SwarmTopics& topics, dds_duration_t lease, bool radio_comms,
                   std::uint64_t run_id)
    : pp_(pp),
      topics_(topics),
      lease_(lease),
      radio_comms_(radio_comms),
      run_id_(run_id),
      mission_(pp, topics.mission(), qos::mission()),
      pub_world_(pp, dds::Qos().partition({interest::kWorldPartition})),
      world_(pub_world_, topics.world_state(), qos::state(lease)),
      hit_(pp, topics.hit(), qos::event()),
      status_(pp, topics.status(), qos::status()),
      pub_end_(pp, dds::Qos().partition({interest::kRunEndPartition})),
      status_end_(pub_end_, topics.status(), qos::status()),
      picture_(pp, topics.picture(), qos::picture()) {}

WorldOut::~WorldOut() = default;

WorldOut::ProcessOut& WorldOut::processOut(std::uint64_t process) {
  auto it = process_out_.find(process);
  if (it == process_out_.end()) {
    it = process_out_.emplace(process, std::make_unique<ProcessOut>(*this, process)).first;
  }
  return *it->second;
}

void WorldOut::mission(const Scenario& scenario) {
  MissionMessage m(scenario, run_id_);
  mission_.write(m.msg());
}

void WorldOut::picture(const SwarmPicture& p) {
  PictureMessage m(p);
  picture_.write(m.msg());
}

void WorldOut::status(const SimWorld& sim, swarmnet_msg_RunPhase phase, bool success) {
  std::vector<std::uint32_t> ids = sim.flyingIds();
  swarmnet_msg_SwarmStatus st{};
  st.run_id = run_id_;
  st.phase = phase;
  st.tick = sim.tick();
  st.t = sim.time();
  st.uav_count = sim.uavCount();
  st.active_count = static_cast<std::uint32_t>(ids.size());
  st.arrived_count = sim.arrivedCount();
  st.lost_count = sim.lostCount();
  st.threat_entries = sim.threatEntries();
  st.collisions = sim.collisions();
  st.success = success;
  setMetrics(st, sim.latestSample());
  st.active_ids = {static_cast<uint32_t>(ids.size()), static_cast<uint32_t>(ids.size()), ids.data(), false};
  status_.write(st);
  if (phase == swarmnet_msg_RUN_FINISHED) {
    status_end_.write(st);
  }
}

void WorldOut::state(const SimWorld& sim, std::uint32_t id, Versions v, const std::vector<std::uint32_t>* reach) {
  swarmnet_msg_WorldUavState s{};
  fillFix(s, sim, id, run_id_, v);
  const SafetyNote& note = sim.appliedSafety(id);
  s.safety_change = note.change;
  s.safety_relaxed = note.relaxed;
  if (reach != nullptr) {
    s.reach_ids = {static_cast<uint32_t>(reach->size()), static_cast<uint32_t>(reach->size()),
                   const_cast<std::uint32_t*>(reach->data()), false};
  }
  world_.write(s);
}

void WorldOut::frame(const SimWorld& sim, std::uint32_t id, Versions v, const std::vector<Radio::Heard>& heard,
                     bool run_finished, std::uint64_t process) {
  ProcessOut& out = processOut(process);
  swarmnet_msg_RadioFrame f{};
  fillFix(f, sim, id, run_id_, v);
  heard_buf_.clear();
  for (const Radio::Heard& h : heard) {
    heard_buf_.push_back(swarmnet_msg_HeardState{h.id, h.tick, h.position.x(), h.position.y(), h.velocity.x(),
                                                 h.velocity.y(), h.obstacle});
  }
  f.heard = {static_cast<uint32_t>(heard_buf_.size()), static_cast<uint32_t>(heard_buf_.size()), heard_buf_.data(), false};
  f.run_finished = run_finished;
  out.frames->write(f);
}

void WorldOut::flushFrames(std::uint64_t process) { processOut(process).frames->flush(); }

void WorldOut::hits(const SimWorld& sim, const std::vector<Hazard>& hits) {
  for (const auto& h : hits) {
    swarmnet_msg_HitEvent e{};
    e.run_id = run_id_;
    e.kind = toMsg(h.kind);
    e.uav_id = h.uav_id;
    e.other_id = h.other_id;
    e.tick = sim.tick();
    e.t = sim.time();
    e.x = h.position.x();
    e.y = h.position.y();
    e.depth = h.depth;
    hit_.write(e);
  }
}

void WorldOut::grant(const SlotAuthority::Decision& d, std::uint64_t process) {
  swarmnet_msg_SlotGrant g{};
  g.agent_nonce = d.nonce;
  g.run_id = run_id_;
  g.id = d.granted ? d.id : 0;
  g.granted = d.granted;
  g.refusal = toMsg(d.refusal);
  std::string text = d.reason;
  g.reason = const_cast<char*>(text.c_str());
  processOut(process).grant.write(g);
}

void WorldOut::flush() {
  mission_.flush();
  world_.flush();
  for (auto& [process, out] : process_out_) {
    out->flush();
  }
  hit_.flush();
  status_.flush();
  status_end_.flush();
  picture_.flush();
}

void WorldOut::logRetransmitted(spdlog::logger& log) const {
  std::uint64_t grant_bytes = 0, frame_bytes = 0;
  for (const auto& [process, out] : process_out_) {
    grant_bytes += out->grant.retransmittedBytes();
    frame_bytes += out->frames ? out->frames->retransmittedBytes() : 0;
  }
  log.info("retransmitted: world states {} bytes, swarm status {} bytes, slot grants {} bytes, radio frames {} bytes, "
           "mission {} bytes",
           world_.retransmittedBytes(), status_.retransmittedBytes(), grant_bytes, frame_bytes,
           mission_.retransmittedBytes());
}

} // namespace swarmnet::world
