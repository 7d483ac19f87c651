#include "plain_threats.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <utility>

namespace swarmnet::detail {

namespace {

/// A plain decimal number at line[i..] (-?digits[.digits][(e|E)[+-]digits]); advances i.
bool plainNumber(const std::string& line, std::size_t* i, double* out) {
  const std::size_t b = *i;
  std::size_t k = b;
  auto digits = [&] {
    const std::size_t d = k;
    while (k < line.size() && line[k] >= '0' && line[k] <= '9') {
      ++k;
    }
    return k > d;
  };
  if (k < line.size() && line[k] == '-') {
    ++k;
  }
  if (!digits()) {
    return false;
  }
  if (k < line.size() && line[k] == '.') {
    ++k;
    digits();
  }
  if (k < line.size() && (line[k] == 'e' || line[k] == 'E')) {
    ++k;
    if (k < line.size() && (line[k] == '+' || line[k] == '-')) {
      ++k;
    }
    if (!digits()) {
      return false;
    }
  }
  // The same conversion as yaml-cpp's (a stream's >> double, which is strtod's correctly rounded
  // value); out of range (over- or underflow) is left to yaml-cpp and its own message.
  errno = 0;
  const double v = std::strtod(line.substr(b, k - b).c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(v)) {
    return false;
  }
  *out = v;
  *i = k;
  return true;
}

/// " *" then, optionally, " #..." (a comment needs a space before it) to the end of the line.
bool restIsBlank(const std::string& line, std::size_t i) {
  while (i < line.size() && line[i] == ' ') {
    ++i;
  }
  return i == line.size() || (line[i] == '#' && i > 0 && line[i - 1] == ' ');
}

/// An item line "<indent>- [X, Y, R]" (spaces anywhere between the tokens, a comment after).
bool plainThreatItem(const std::string& line, std::size_t* indent, Threat* t) {
  std::size_t i = 0;
  while (i < line.size() && line[i] == ' ') {
    ++i;
  }
  *indent = i;
  if (line.compare(i, 3, "- [") != 0) {
    return false;
  }
  i += 3;
  double v[3];
  for (int n = 0; n < 3; ++n) {
    while (i < line.size() && line[i] == ' ') {
      ++i;
    }
    if (!plainNumber(line, &i, &v[n])) {
      return false;
    }
    while (i < line.size() && line[i] == ' ') {
      ++i;
    }
    if (i >= line.size() || line[i] != (n < 2 ? ',' : ']')) {
      return false;
    }
    ++i;
  }
  t->center = {v[0], v[1]};
  t->radius = v[2];
  return restIsBlank(line, i);
}

} // namespace

/// The first top-level "threats:" block when every line of it is a plain item, a blank line or a
/// comment, with one indentation, up to a line that starts a new top-level key (or the end).
/// Its item lines are emptied in the returned text (line numbers stay), the key becomes "threats: []".
PlainThreats plainThreats(const std::string& text) {
  PlainThreats out;
  std::size_t key = std::string::npos;
  for (std::size_t pos = 0; pos < text.size();) {
    if (text.compare(pos, 8, "threats:") == 0) {
      key = pos;
      break;
    }
    const std::size_t nl = text.find('\n', pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
  }
  if (key == std::string::npos) {
    return out;
  }
  const std::size_t key_end = std::min(text.find('\n', key), text.size());
  if (!restIsBlank(text.substr(key, key_end - key), 8)) {
    return out; // "threats: [...]" or anything else on the key's line
  }
  std::vector<std::pair<std::size_t, std::size_t>> items; // [begin, end) of each item line
  std::size_t indent = std::string::npos;
  std::size_t pos = key_end + 1;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string line = text.substr(pos, end - pos);
    std::size_t ind = 0;
    Threat t;
    if (plainThreatItem(line, &ind, &t)) {
      if (indent != std::string::npos && ind != indent) {
        return out;
      }
      indent = ind;
      out.threats.push_back(t);
      items.emplace_back(pos, end);
    } else if (!restIsBlank(line, 0) && line.find_first_not_of(' ') != std::string::npos &&
               line[line.find_first_not_of(' ')] != '#') {
      if (line[0] == ' ' || line[0] == '-' || line[0] == '\t' || line[0] == '\r') {
        return out; // not a plain block: let yaml-cpp read (or reject) it
      }
      break; // the next top-level key
    }
    pos = end + 1;
  }
  if (items.empty()) {
    return out;
  }
  // The text without the items (each leaves its newline, so line numbers stay) and with
  // "threats: []" for the key; yaml-cpp then scans a few hundred bytes, not the whole field.
  out.text.reserve(text.size() - (items.empty() ? 0 : items.back().second - items.front().first));
  out.text.append(text, 0, key);
  out.text += "threats: []";
  std::size_t from = key_end;
  for (const auto& [b, e] : items) {
    out.text.append(text, from, b - from);
    from = e;
  }
  out.text.append(text, from, std::string::npos);
  out.used = true;
  return out;
}


} // namespace swarmnet::detail
