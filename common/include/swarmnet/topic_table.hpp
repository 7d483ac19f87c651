#pragma once
// The topic table (swarmnet/topics.def) as data, without DDS: name, IDL type, key, named QoS,
// partition and the roles that write and read each topic. swarmnet/topics.hpp makes the topic
// traits from the same list; tests/unit/test_topics.cpp holds the permissions, the interop reader
// and the docs to it.
#include <vector>

namespace swarmnet {

struct TopicRow {
  const char* name;      ///< "swarmnet_mission"
  const char* idl_type;  ///< "Mission" (module swarmnet::msg, idl/Mission.idl)
  const char* key;       ///< "" when keyless
  const char* qos;       ///< the writers' named QoS (qos::<qos>)
  const char* partition; ///< "" the default partition
  const char* writers;   ///< roles, space-separated: world planner agent fault
  const char* readers;   ///< roles, space-separated; a monitor may read every topic
};

/// Every topic, in the order of topics.def.
inline const std::vector<TopicRow>& topicTable() {
  static const std::vector<TopicRow> table = {
#define SWARMNET_TOPIC_ROW(c_type, name, idl_type, key, qos, partition, writers, readers, ...) \
  {name, idl_type, key, #qos, partition, writers, readers},
#include "swarmnet/topics.def"
  };
  return table;
}

} // namespace swarmnet
