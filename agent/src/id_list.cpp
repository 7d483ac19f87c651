#include "swarmnet/agent/id_list.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace swarmnet::agent {

std::vector<std::uint32_t> parseIdList(const std::string& text) {
  auto number = [&](const std::string& part) -> std::uint32_t {
    std::size_t used = 0;
    unsigned long v = 0;
    try {
      v = std::stoul(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size() || !std::isdigit(static_cast<unsigned char>(part[0])) || v == 0 || v > 100000) {
      throw std::invalid_argument("'" + part + "' in '" + text + "' is not a UAV id 1..100000");
    }
    return static_cast<std::uint32_t>(v);
  };
  std::vector<std::uint32_t> ids;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (const std::size_t dash = item.find('-'); dash != std::string::npos) {
      const std::uint32_t a = number(item.substr(0, dash));
      const std::uint32_t b = number(item.substr(dash + 1));
      if (b < a) {
        throw std::invalid_argument("range '" + item + "' in '" + text + "' runs backwards");
      }
      for (std::uint32_t i = a; i <= b; ++i) {
        ids.push_back(i);
      }
    } else {
      ids.push_back(number(item));
    }
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  std::sort(ids.begin(), ids.end());
  if (const auto d = std::adjacent_find(ids.begin(), ids.end()); d != ids.end()) {
    throw std::invalid_argument("UAV " + std::to_string(*d) + " is named twice in '" + text + "'");
  }
  return ids;
}

} // namespace swarmnet::agent
