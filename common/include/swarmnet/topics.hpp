#pragma once
// The system's topics: generated C type <-> descriptor and topic name. See docs/architecture.md.
#include "swarmnet/dds.hpp"

#include "FaultEvent.h"
#include "HitEvent.h"
#include "Mission.h"
#include "Route.h"
#include "Slot.h"
#include "SteeringCommand.h"
#include "SwarmStatus.h"
#include "UavState.h"
#include "WorldUavState.h"

#define SWARMNET_TOPIC(type, topic_name)                                      \
  template <>                                                               \
  struct TopicTraits<type> {                                                \
    static const dds_topic_descriptor_t* descriptor() { return &type##_desc; } \
    static const char* name() { return topic_name; }                        \
  };

namespace swarmnet::dds {
SWARMNET_TOPIC(swarmnet_msg_Mission, "swarmnet_mission")
SWARMNET_TOPIC(swarmnet_msg_Route, "swarmnet_route")
SWARMNET_TOPIC(swarmnet_msg_UavState, "swarmnet_uav_state")
SWARMNET_TOPIC(swarmnet_msg_SteeringCommand, "swarmnet_steering_command")
SWARMNET_TOPIC(swarmnet_msg_WorldUavState, "swarmnet_world_state")
SWARMNET_TOPIC(swarmnet_msg_HitEvent, "swarmnet_hit_event")
SWARMNET_TOPIC(swarmnet_msg_SwarmStatus, "swarmnet_swarm_status")
SWARMNET_TOPIC(swarmnet_msg_SlotRequest, "swarmnet_slot_request")
SWARMNET_TOPIC(swarmnet_msg_SlotGrant, "swarmnet_slot_grant")
SWARMNET_TOPIC(swarmnet_msg_FaultEvent, "swarmnet_fault_event")
} // namespace swarmnet::dds

#undef SWARMNET_TOPIC
