#pragma once
// The pilot's samples: the IDL types of the agent's topics to the pilot's plain structs
// (swarmnet/agent/pilot.hpp) and back. Conversion only: the checks are convert.hpp's, made by the
// glue before it converts.
#include "swarmnet/agent/pilot.hpp"
#include "swarmnet/dds.hpp"
#include "swarmnet/topics.hpp"

#include <vector>

namespace swarmnet::agent {

WorldFix fromMsg(const swarmnet_msg_RadioFrame& m);
WorldFix fromMsg(const swarmnet_msg_WorldUavState& m);
std::vector<HeardTable::Heard> heardOf(const swarmnet_msg_RadioFrame& m);
SampleMeta metaOf(const dds_sample_info_t& info);
PeerState peerOf(const swarmnet_msg_UavState& m);
Grant grantOf(const swarmnet_msg_SlotGrant& g);
StatusUpdate statusOf(const swarmnet_msg_SwarmStatus& m);
swarmnet_msg_SteeringCommand toMsg(const CommandOut& c);
swarmnet_msg_UavState toMsg(const StateOut& s);
/// `process_nonce`: the agent process's, whose partition the world answers in.
swarmnet_msg_SlotRequest toMsg(const SlotRequestOut& r, std::uint64_t process_nonce);

} // namespace swarmnet::agent
