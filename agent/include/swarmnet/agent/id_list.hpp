#pragma once
// The UAV ids of one swarm-agent process (--ids). No DDS.
#include <cstdint>
#include <string>
#include <vector>

namespace swarmnet::agent {

/// Parses a UAV id list: "1-100", "3", "1,4,7-9" (ids 1..100000, each once; returned ascending).
/// Throws std::invalid_argument saying what is wrong.
std::vector<std::uint32_t> parseIdList(const std::string& text);

} // namespace swarmnet::agent
