#pragma once
// The system's topics: generated C type <-> descriptor and topic name, from swarmnet/topics.def
// (the one topic table; swarmnet/topic_table.hpp holds it as data). See docs/architecture.md.
#include "swarmnet/dds.hpp"

#include <optional>

#include "FaultEvent.h"
#include "HitEvent.h"
#include "Mission.h"
#include "RadioFrame.h"
#include "Route.h"
#include "Slot.h"
#include "SteeringCommand.h"
#include "SwarmStatus.h"
#include "ThreatPicture.h"
#include "UavState.h"
#include "WorldUavState.h"

#define SWARMNET_TOPIC(type, topic_name)                                      \
  template <>                                                               \
  struct TopicTraits<type> {                                                \
    static const dds_topic_descriptor_t* descriptor() { return &type##_desc; } \
    static const char* name() { return topic_name; }                        \
  };

namespace swarmnet::dds {
// One trait per line of swarmnet/topics.def (the one topic table), whose C type must be its IDL type's.
namespace detail {
constexpr bool sameText(const char* a, const char* b) {
  for (; *a != '\0' && *a == *b; ++a, ++b) {
  }
  return *a == *b;
}
} // namespace detail
#define SWARMNET_TOPIC_ROW(c_type, name, idl_type, ...) \
  SWARMNET_TOPIC(c_type, name)                          \
  static_assert(detail::sameText(#c_type, "swarmnet_msg_" idl_type), "topics.def: " #c_type " is not " idl_type);
#include "swarmnet/topics.def"

/// Every topic of the system, each created on first use, once per participant, with its named QoS
/// (qos.hpp). On first use only: under DDS Security a participant may create only the topics its
/// permissions let it publish or subscribe (scripts/make_security.sh).
/// The accessors (mission(), route(), ...) and their topics' QoS are topics.def's accessor and
/// topic_qos columns (defined in common/src/qos.cpp).
class SwarmTopics {
 public:
  SwarmTopics(const Participant& pp, dds_duration_t lease) : pp_(&pp), lease_(lease) {}
#define SWARMNET_TOPIC_ROW(c_type, name, idl_type, key, qos, partition, writers, readers, accessor, topic_qos) \
  const Topic<c_type>& accessor();
#include "swarmnet/topics.def"

 private:
  template <typename T>
  const Topic<T>& get(std::optional<Topic<T>>& t, const Qos& qos) {
    if (!t) {
      t.emplace(*pp_, qos);
    }
    return *t;
  }
  const Participant* pp_;
  dds_duration_t lease_;
#define SWARMNET_TOPIC_ROW(c_type, name, idl_type, key, qos, partition, writers, readers, accessor, topic_qos) \
  std::optional<Topic<c_type>> accessor##_;
#include "swarmnet/topics.def"
};

/// [s] -> the DDS duration of a liveliness lease.
inline dds_duration_t leaseFromSeconds(double seconds) { return static_cast<dds_duration_t>(seconds * 1e9); }

} // namespace swarmnet::dds

#undef SWARMNET_TOPIC
