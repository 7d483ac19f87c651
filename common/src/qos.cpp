#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

namespace swarmnet::qos {

namespace {
/// Every named QoS (topics, writers, readers) says its data representation. Writers write the
/// first: XCDR1, which every DDS decodes, also one whose readers announce no representation
/// (Fast DDS 2.x: no announcement means XCDR1 only). Readers take XCDR1 and XCDR2, so a
/// vendor whose writers write XCDR2 is read too. Cyclone 0.10.2
/// allows XCDR1 only for types without @appendable or @mutable: the topic types are @final
/// (idl/), and a type made @appendable again fails here at once (BAD_PARAMETER) rather than
/// being silently unreadable to other vendors. docs/architecture.md, docs/interop.md.
/// (SWARMNET_WIRE_APPENDABLE: the bench's build of the old @appendable types, XCDR2 only.)
#ifdef SWARMNET_WIRE_APPENDABLE
const std::vector<dds_data_representation_id_t> kWire{DDS_DATA_REPRESENTATION_XCDR2};
#else
const std::vector<dds_data_representation_id_t> kWire{DDS_DATA_REPRESENTATION_XCDR1, DDS_DATA_REPRESENTATION_XCDR2};
#endif
dds::Qos base() { return dds::Qos().dataRepresentation(kWire); }
} // namespace

const std::vector<dds_data_representation_id_t>& wireRepresentations() { return kWire; }

dds::Qos mission() { return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos picture() { return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos route() { return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos state(dds_duration_t lease) {
  return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos neighbourState() {
  // Liveliness set explicitly: unset, it would come from the topic QoS (a lease).
  return base().bestEffort().volatileDurability().keepLast(1).livelinessAutomatic(DDS_INFINITY).autodispose(false);
}
dds::Qos command(dds_duration_t lease) {
  return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos commandWriter(dds_duration_t lease) { return command(lease).livelinessManualByTopic(lease); }
dds::Qos claimWriter(dds_duration_t lease) { return claim(lease).livelinessManualByTopic(lease); }
dds::Qos event() { return base().reliable(DDS_SECS(1)).transientLocal().keepAll(); }
dds::Qos status() { return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }
dds::Qos claim(dds_duration_t lease) {
  return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1).livelinessAutomatic(lease);
}
dds::Qos grant() { return base().reliable(DDS_SECS(1)).transientLocal().keepLast(1); }

// Every topic's writer QoS in the topic table (swarmnet/topics.def) is one of the named QoS above.
#define SWARMNET_TOPIC_ROW(c_type, name, idl_type, key, qos_fn, ...) \
  static_assert(sizeof(&qos_fn) > 0, "topics.def: " name "'s qos " #qos_fn " is not a named QoS of qos.hpp");
#include "swarmnet/topics.def"

} // namespace swarmnet::qos

namespace swarmnet::dds {

namespace {
/// A topic's named QoS (topics.def's topic_qos), given the lease when it takes one.
Qos topicQos(Qos (*named)(), dds_duration_t /*lease*/) { return named(); }
Qos topicQos(Qos (*named)(dds_duration_t), dds_duration_t lease) { return named(lease); }
} // namespace

// Each topic made on first use with its topic QoS (topics.def: accessor, topic_qos).
#define SWARMNET_TOPIC_ROW(c_type, name, idl_type, key, qos_fn, partition, writers, readers, accessor, topic_qos) \
  const Topic<c_type>& SwarmTopics::accessor() { return get(accessor##_, topicQos(&qos::topic_qos, lease_)); }
#include "swarmnet/topics.def"

} // namespace swarmnet::dds
