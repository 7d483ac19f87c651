#pragma once
// The named QoS of each topic class. Why each is so: docs/architecture.md and the IDL comments.
#include "swarmnet/dds.hpp"

namespace swarmnet::qos {

/// Default liveliness lease of the state and command writers: a killed agent is noticed within it.
constexpr dds_duration_t kDefaultLease = DDS_SECS(1);

/// Mission: reliable, transient-local, keep-last 1.
dds::Qos mission();
/// Route: reliable, transient-local, keep-last 1.
dds::Qos route();
/// UAV states (agent's and world's): reliable, transient-local, keep-last 1 per UAV, automatic
/// liveliness `lease`. Transient-local so that an agent that joins mid-run gets every neighbour's
/// newest state at once (in lock-step it may have been written before the new reader matched).
dds::Qos state(dds_duration_t lease = kDefaultLease);
/// Steering commands: reliable, transient-local, keep-last 1 per UAV, automatic liveliness `lease`.
/// Transient-local: the first command of an agent that joins mid-run may be written before the
/// world's reader has matched its writer; it must not be lost (lock-step would wait for ever).
dds::Qos command(dds_duration_t lease = kDefaultLease);
/// Hazard events: reliable, transient-local, keep-all.
dds::Qos event();
/// Swarm status: reliable, transient-local, keep-last 1.
dds::Qos status();
/// Slot requests: reliable, transient-local, keep-last 1 per agent, automatic liveliness `lease`.
dds::Qos claim(dds_duration_t lease = kDefaultLease);
/// Slot grants: reliable, transient-local, keep-last 1 per agent.
dds::Qos grant();

} // namespace swarmnet::qos
