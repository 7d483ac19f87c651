// trajectories.csv: every trajectory sample, exact and locale independent, written and read back.
#include "swarmnet/world/report_json.hpp"

#include "swarmnet/output_util.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnet::world {
namespace {

constexpr const char* kHeader = "t,id,x,y,vx,vy,safety_change,safety_relaxed";
/// The header of a file written before the safety filter's columns (issue 24): read with no note.
constexpr const char* kHeaderV1 = "t,id,x,y,vx,vy";

} // namespace

void writeTrajectoriesCsv(std::ostream& out, const std::vector<TrajectorySample>& samples) {
  const auto field = [](double v) { return std::isfinite(v) ? g17(v) : std::string(); };
  std::string buf = std::string(kHeader) + "\n";
  for (const TrajectorySample& s : samples) {
    buf += field(s.t);
    buf += ',';
    buf += std::to_string(s.id);
    buf += ',';
    buf += field(s.position.x());
    buf += ',';
    buf += field(s.position.y());
    buf += ',';
    buf += field(s.velocity.x());
    buf += ',';
    buf += field(s.velocity.y());
    buf += ',';
    buf += field(s.safety.change);
    buf += ',';
    buf += std::to_string(static_cast<int>(s.safety.relaxed));
    buf += '\n';
    if (buf.size() > (1u << 16)) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

std::vector<TrajectorySample> readTrajectoriesCsv(std::istream& in, const std::string& name) {
  std::string line;
  if (!std::getline(in, line)) {
    line.clear();
  }
  // The newer header first: the old one is a prefix of it.
  const std::string header = line.rfind(kHeader, 0) == 0 ? kHeader : line.rfind(kHeaderV1, 0) == 0 ? kHeaderV1 : "";
  if (header.empty()) {
    throw std::runtime_error(name + ": line 1: expected the header '" + kHeader + "' (or '" + kHeaderV1 + "')");
  }
  const int fields = header == kHeader ? 8 : 6;
  const std::string expected = "expected " + std::to_string(fields) + " numbers " + header;
  std::vector<TrajectorySample> samples;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) {
      continue;
    }
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(name + ": line " + std::to_string(n) + ": " + what);
    };
    // Six (or eight) fields; an empty one is a number that was not finite (NaN). from_chars: no locale.
    double v[8];
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    for (int k = 0; k < fields; ++k) {
      const char* stop = p;
      while (stop != end && *stop != ',') {
        ++stop;
      }
      v[k] = std::nan("");
      if (stop != p && (std::from_chars(p, stop, v[k]).ptr != stop)) {
        fail(expected);
      }
      if ((k < fields - 1 && stop == end) || (k == fields - 1 && stop != end)) {
        fail(expected);
      }
      p = stop + (k < fields - 1 ? 1 : 0);
    }
    if (!(v[1] >= 1.0 && v[1] <= 4294967295.0) || !std::isfinite(v[0])) {
      fail("bad time or id");
    }
    TrajectorySample s{v[0], static_cast<std::uint32_t>(v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[5]), {}};
    if (fields == 8) {
      // The safety filter's note: a change >= 0 [m/s^2] and a relaxation code SafetyNote::Relaxed.
      if (!(std::isfinite(v[6]) && v[6] >= 0.0) ||
          !(v[7] == SafetyNote::kNone || v[7] == SafetyNote::kNeighbours || v[7] == SafetyNote::kThreats)) {
        fail("bad safety note (safety_change finite and >= 0, safety_relaxed 0, 1 or 2)");
      }
      s.safety = SafetyNote{v[6], static_cast<std::uint8_t>(v[7])};
    }
    samples.push_back(s);
  }
  return samples;
}

} // namespace swarmnet::world
