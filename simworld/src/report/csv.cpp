// trajectories.csv: every trajectory sample, exact and locale independent, written and read back.
#include "swarmnet/world/report_json.hpp"

#include "swarmnet/output_util.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnet::world {
namespace {

constexpr const char* kHeader = "t,id,x,y,vx,vy";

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
  if (!std::getline(in, line) || line.rfind(kHeader, 0) != 0) {
    throw std::runtime_error(name + ": line 1: expected the header '" + kHeader + "'");
  }
  std::vector<TrajectorySample> samples;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) {
      continue;
    }
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(name + ": line " + std::to_string(n) + ": " + what);
    };
    // Six fields; an empty one is a number that was not finite (NaN). from_chars: no locale.
    double v[6];
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    for (int k = 0; k < 6; ++k) {
      const char* stop = p;
      while (stop != end && *stop != ',') {
        ++stop;
      }
      v[k] = std::nan("");
      if (stop != p && (std::from_chars(p, stop, v[k]).ptr != stop)) {
        fail("expected 6 numbers t,id,x,y,vx,vy");
      }
      if ((k < 5 && stop == end) || (k == 5 && stop != end)) {
        fail("expected 6 numbers t,id,x,y,vx,vy");
      }
      p = stop + (k < 5 ? 1 : 0);
    }
    if (!(v[1] >= 1.0 && v[1] <= 4294967295.0) || !std::isfinite(v[0])) {
      fail("bad time or id");
    }
    samples.push_back(TrajectorySample{v[0], static_cast<std::uint32_t>(v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[5])});
  }
  return samples;
}

} // namespace swarmnet::world
