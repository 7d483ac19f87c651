#include "swarmnet/qos.hpp"

namespace swarmnet::qos {

dds::Qos mission() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos route() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos state(dds_duration_t lease) {
  return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos command(dds_duration_t lease) {
  return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos event() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepAll(); }
dds::Qos status() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos claim(dds_duration_t lease) {
  return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos grant() { return dds::Qos().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }

} // namespace swarmnet::qos
