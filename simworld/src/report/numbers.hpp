#pragma once
// Numbers as text for the report's writers, independent of the C and C++ locales (private to
// simworld/src/report).
#include <array>
#include <charconv>
#include <cmath>
#include <string>

namespace swarmnet::world::report_detail {

/// Like printf("%.17g"): 17 significant digits, an exact round trip through strtod.
inline std::string g17(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v,
                               std::chars_format::general, 17);
  return std::string(buf.data(), r.ptr);
}

/// Fixed-point with `decimals` digits; non-finite gives "0" (callers skip such values anyway).
inline std::string fx(double v, int decimals = 2) {
  if (!std::isfinite(v)) {
    return "0";
  }
  if (v == 0.0) {
    v = 0.0; // no "-0"
  }
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v,
                               std::chars_format::fixed, decimals);
  std::string s(buf.data(), r.ptr);
  // "-0.00" -> "0.00"
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1);
  }
  return s;
}

} // namespace swarmnet::world::report_detail
