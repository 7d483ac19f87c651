#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

namespace swarmnet::qos {

dds::Qos mission() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos picture() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos route() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos state(dds_duration_t lease) {
  return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos neighbourState() {
  // Liveliness set explicitly: unset, it would come from the topic QoS (a lease).
  return dds::Qos().bestEffort().volatileDurability().keepLast(1).livelinessAutomatic(DDS_INFINITY).autodispose(false);
}
dds::Qos command(dds_duration_t lease) {
  return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos commandWriter(dds_duration_t lease) { return command(lease).livelinessManualByTopic(lease); }
dds::Qos claimWriter(dds_duration_t lease) { return claim(lease).livelinessManualByTopic(lease); }
dds::Qos event() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepAll(); }
dds::Qos status() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos claim(dds_duration_t lease) {
  return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos grant() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }

} // namespace swarmnet::qos

namespace swarmnet::dds {

const Topic<swarmnet_msg_Mission>& SwarmTopics::mission() { return get(mission_, qos::mission()); }
const Topic<swarmnet_msg_Route>& SwarmTopics::route() { return get(route_, qos::route()); }
const Topic<swarmnet_msg_UavState>& SwarmTopics::uav_state() { return get(uav_state_, qos::state(lease_)); }
const Topic<swarmnet_msg_SteeringCommand>& SwarmTopics::command() { return get(command_, qos::command(lease_)); }
const Topic<swarmnet_msg_WorldUavState>& SwarmTopics::world_state() { return get(world_state_, qos::state(lease_)); }
const Topic<swarmnet_msg_HitEvent>& SwarmTopics::hit() { return get(hit_, qos::event()); }
const Topic<swarmnet_msg_SwarmStatus>& SwarmTopics::status() { return get(status_, qos::status()); }
const Topic<swarmnet_msg_SlotRequest>& SwarmTopics::slot_request() { return get(slot_request_, qos::claim(lease_)); }
const Topic<swarmnet_msg_SlotGrant>& SwarmTopics::slot_grant() { return get(slot_grant_, qos::grant()); }
const Topic<swarmnet_msg_FaultEvent>& SwarmTopics::fault() { return get(fault_, qos::event()); }
const Topic<swarmnet_msg_ThreatPicture>& SwarmTopics::picture() { return get(picture_, qos::picture()); }

} // namespace swarmnet::dds
