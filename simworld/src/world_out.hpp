#pragma once
// WorldOut: what swarm-world writes, and the conversion of its plain data to the IDL samples
// (WorldApp's glue; its private header). It owns the writers: the mission, the threat pictures,
// the world states, the hits, the status (and again, the status that ends the run, in partition
// swarmnet.run_end), and each agent process's own writers (its slot grants, its UAVs' radio
// frames). Every writer batches (dds::withWriteBatch): flush() sends what they hold. Used under
// the world's one lock, as the rest of WorldApp.
#include "swarmnet/dds.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"
#include "swarmnet/topics.hpp"
#include "swarmnet/world/hazards.hpp"
#include "swarmnet/world/radio.hpp"
#include "swarmnet/world/sim_world.hpp"
#include "swarmnet/world/slot_authority.hpp"

#include <spdlog/spdlog.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace swarmnet::world {

class WorldOut {
 public:
  /// What every state and frame of a tick says besides the UAV's own fix.
  struct Versions {
    std::uint32_t picture = 0; ///< the newest threat picture told
    std::uint32_t route = 0;   ///< the route to fly the tick on
  };

  WorldOut(const dds::Participant& pp, dds::SwarmTopics& topics, dds_duration_t lease, bool radio_comms,
           std::uint64_t run_id);
  ~WorldOut();

  void mission(const Scenario& scenario);
  void picture(const SwarmPicture& p);
  /// The swarm's status now; phase RUN_FINISHED also goes to partition swarmnet.run_end.
  void status(const SimWorld& sim, swarmnet_msg_RunPhase phase, bool success);
  /// The world's state of UAV id (also of a lost one: its status then says so, and the
  /// transient-local history an agent that joins later receives is not mistaken for a live tick);
  /// `reach`: its reach list (comms direct), or nullptr. With it, what the safety filter did to the
  /// command applied to reach it (SimWorld::appliedSafety), for monitors.
  void state(const SimWorld& sim, std::uint32_t id, Versions v, const std::vector<std::uint32_t>* reach);
  /// Comms radio: UAV id's frame of this tick (its fix and what it heard) into the writer of
  /// agent process `process` (sent at its flushFrames()).
  void frame(const SimWorld& sim, std::uint32_t id, Versions v, const std::vector<Radio::Heard>& heard,
             bool run_finished, std::uint64_t process);
  /// Sends the radio frames agent process `process` holds.
  void flushFrames(std::uint64_t process);
  void hits(const SimWorld& sim, const std::vector<Hazard>& hits);
  /// A slot decision as a SlotGrant sample to the agent process that asked. The first answer to a
  /// process makes its writers, so that discovery is done before tick 0.
  void grant(const SlotAuthority::Decision& d, std::uint64_t process);
  void flush();
  /// Logs what the reliable writers sent again because a reader missed it (a lossy network shows here).
  void logRetransmitted(spdlog::logger& log) const;

 private:
  struct ProcessOut;
  ProcessOut& processOut(std::uint64_t process);

  const dds::Participant& pp_;
  dds::SwarmTopics& topics_;
  dds_duration_t lease_;
  bool radio_comms_;
  std::uint64_t run_id_;
  dds::Writer<swarmnet_msg_Mission> mission_;
  dds::Publisher pub_world_; ///< partition swarmnet.world
  dds::Writer<swarmnet_msg_WorldUavState> world_;
  dds::Writer<swarmnet_msg_HitEvent> hit_;
  dds::Writer<swarmnet_msg_SwarmStatus> status_;
  dds::Publisher pub_end_; ///< partition swarmnet.run_end: the status that ends the run, again
  dds::Writer<swarmnet_msg_SwarmStatus> status_end_;
  dds::Writer<swarmnet_msg_ThreatPicture> picture_;
  std::map<std::uint64_t, std::unique_ptr<ProcessOut>> process_out_; ///< by agent process
  std::vector<swarmnet_msg_HeardState> heard_buf_;
};

} // namespace swarmnet::world
