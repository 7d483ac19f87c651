#pragma once
// The named QoS of each topic class. Why each is so: docs/architecture.md and the IDL comments.
#include "swarmnet/dds.hpp"

namespace swarmnet::qos {

/// Default liveliness lease of the state and command writers: a killed agent is noticed within it.
constexpr dds_duration_t kDefaultLease = DDS_SECS(1);

/// The data representations every named QoS below carries: XCDR1 (what the writers write) and
/// XCDR2 (also accepted by the readers). Why: common/src/qos.cpp, docs/interop.md.
const std::vector<dds_data_representation_id_t>& wireRepresentations();

/// Mission: reliable, transient-local, keep-last 1.
dds::Qos mission();
/// Route: reliable, transient-local, keep-last 1.
dds::Qos route();
/// Threat picture: reliable, transient-local, keep-last 1 (as the route: the newest picture to every
/// late joiner).
dds::Qos picture();
/// The world's UAV states: reliable, transient-local, keep-last 1 per UAV, automatic liveliness
/// `lease`. Transient-local so that an agent that joins mid-run gets its UAV's newest state at once
/// (in lock-step it may have been written before the new reader matched).
dds::Qos state(dds_duration_t lease = kDefaultLease);
/// Agents' UAV states for their neighbours: best-effort, volatile, keep-last 1 per UAV, no
/// liveliness lease and no dispose when a writer goes (idl/UavState.idl says why). With --cells a
/// UAV's writer changes with its cell (interest.hpp); who is gone is the swarm status's to say
/// (the world learns it from the slot request's lease), so no lease is needed here. (Cyclone
/// 0.10.2 also loses a remote participant's lease when one of its leased writers is deleted:
/// seen here as every agent that changed cells taken for dead.)
dds::Qos neighbourState();
/// Steering commands: reliable, transient-local, keep-last 1 per UAV, automatic liveliness `lease`.
/// Transient-local: the first command of an agent that joins mid-run may be written before the
/// world's reader has matched its writer; it must not be lost (lock-step would wait for ever).
dds::Qos command(dds_duration_t lease = kDefaultLease);
/// The agents' writers of commands and slot requests (read by the world alone): as command() and
/// claim(), but with MANUAL_BY_TOPIC liveliness, asserted by the agent (every write, and
/// kLivelinessAssertPeriod when idle). An AUTOMATIC lease is kept by the participant's liveliness
/// messages, which go to every participant on the domain: with N agents, N x N messages twice a
/// lease even when idle (60 idle agents used 0.9 of a core on it). A MANUAL_BY_TOPIC lease is kept
/// by heartbeats to the writer's matched readers only: the world. (Readers request AUTOMATIC, which
/// a MANUAL_BY_TOPIC offer satisfies.)
dds::Qos commandWriter(dds_duration_t lease = kDefaultLease);
dds::Qos claimWriter(dds_duration_t lease = kDefaultLease);
/// How often an agent asserts its MANUAL_BY_TOPIC writers' liveliness: a quarter of the lease.
inline dds_duration_t livelinessAssertPeriod(dds_duration_t lease) { return lease / 4; }
/// Hazard events: reliable, transient-local, keep-all.
dds::Qos event();
/// Swarm status: reliable, transient-local, keep-last 1.
dds::Qos status();
/// Slot requests: reliable, transient-local, keep-last 1 per agent, automatic liveliness `lease`.
dds::Qos claim(dds_duration_t lease = kDefaultLease);
/// Slot grants: reliable, transient-local, keep-last 1 per agent.
dds::Qos grant();

} // namespace swarmnet::qos
