#pragma once
// The generator's number text, shared by its field layout (scenario_gen.cpp: messages) and its
// writer (scenario_writer.cpp: the YAML and its header). Internal to swarmnet_scenario_gen.
#include "swarmnet/params.hpp"

#include <ios>
#include <sstream>
#include <string>

namespace swarmnet::tools::detail {

/// Shortest text that reads back as the same double (swarmnet/params.hpp).
inline std::string num(double v) { return shortestNumber(v); }

/// Fixed-point with `decimals` decimals (for messages and the header).
inline std::string fixed(double v, int decimals) {
  std::ostringstream f;
  f.setf(std::ios::fixed);
  f.precision(decimals);
  f << v;
  return f.str();
}

} // namespace swarmnet::tools::detail
