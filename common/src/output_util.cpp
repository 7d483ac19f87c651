#include "swarmnet/output_util.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace swarmnet {
namespace {

std::string chars(double v, std::chars_format format, int precision) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, format, precision);
  return std::string(buf.data(), r.ptr);
}

} // namespace

std::string g17(double v) { return chars(v, std::chars_format::general, 17); }

std::string general(double v, int digits) { return chars(v, std::chars_format::general, digits); }

std::string fixed(double v, int decimals, const char* if_not_finite) {
  if (!std::isfinite(v)) {
    return if_not_finite;
  }
  std::string s = chars(v, std::chars_format::fixed, decimals);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1); // no "-0.00"
  }
  return s;
}

double roundSignificant(double v, int digits) {
  if (!std::isfinite(v)) {
    return v;
  }
  // to_chars rounds correctly and from_chars reads back exactly: deterministic.
  std::array<char, 64> buf{};
  const auto w = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::scientific, digits - 1);
  double out = v;
  std::from_chars(buf.data(), w.ptr, out);
  return out == 0.0 ? 0.0 : out;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

double niceStep(double span, double count) {
  const double raw = std::max(span, 1e-9) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double f = norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0;
  return f * mag;
}

void ensureDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error("cannot create output directory " + dir.string() +
                             (ec ? ": " + ec.message() : std::string(": not a directory")));
  }
}

void writeFile(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw std::runtime_error("cannot open " + path.string() + " for writing");
  }
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.flush();
  if (!out) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

} // namespace swarmnet
