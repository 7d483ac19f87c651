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

SwarmTopics::SwarmTopics(const Participant& pp, dds_duration_t lease)
    : mission(pp, qos::mission()),
      route(pp, qos::route()),
      uav_state(pp, qos::state(lease)),
      command(pp, qos::command(lease)),
      world_state(pp, qos::state(lease)),
      hit(pp, qos::event()),
      status(pp, qos::status()),
      slot_request(pp, qos::claim(lease)),
      slot_grant(pp, qos::grant()),
      fault(pp, qos::event()),
      picture(pp, qos::picture()) {}

} // namespace swarmnet::dds
