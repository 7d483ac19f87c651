// trajectories.csv: every trajectory sample, exact and locale independent.
#include "swarmnet/world/report.hpp"

#include "report/numbers.hpp"

#include <cmath>
#include <string>

namespace swarmnet::world {

using report_detail::g17;

void writeTrajectoriesCsv(std::ostream& out, const std::vector<TrajectorySample>& samples) {
  const auto field = [](double v) { return std::isfinite(v) ? g17(v) : std::string(); };
  std::string buf = "t,id,x,y,vx,vy\n";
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

} // namespace swarmnet::world
