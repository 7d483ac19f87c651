#pragma once
// The threats block of a scenario file in its plain form (what the generators and the paper's file
// write), read without yaml-cpp. yaml-cpp builds a node per scalar: a field of 10 000 threats took
// it about 150 ms, longer than planning the route. Anything that is not the plain form goes to
// yaml-cpp as before. Internal to the scenario loader (common/src/scenario.cpp).
#include "swarmnet/scenario.hpp"

#include <string>
#include <vector>

namespace swarmnet::detail {

struct PlainThreats {
  bool used = false;
  std::string text;            ///< the input with the block's item lines emptied and "threats: []"
  std::vector<Threat> threats;
};

/// The first top-level "threats:" block when every line of it is a plain item, a blank line or a
/// comment, with one indentation, up to a line that starts a new top-level key (or the end).
/// Its item lines are emptied in the returned text (line numbers stay), the key becomes "threats: []".
PlainThreats plainThreats(const std::string& text);

} // namespace swarmnet::detail
