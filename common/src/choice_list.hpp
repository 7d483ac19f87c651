#pragma once
// "'a', 'b' or 'c'": an enumeration's names (param::choices) for an error message. Internal to the
// scenario loader: its reader (common/src/scenario.cpp) and its checks (scenario_check.cpp).
#include "swarmnet/params.hpp"

#include <cstddef>
#include <iterator>
#include <string>

namespace swarmnet::detail {

template <class E>
std::string choiceList() {
  const auto& cs = param::choices(E{});
  std::string out;
  const std::size_t n = std::size(cs);
  for (std::size_t i = 0; i < n; ++i) {
    out += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string("'") + cs[i].name + "'";
  }
  return out;
}

} // namespace swarmnet::detail
