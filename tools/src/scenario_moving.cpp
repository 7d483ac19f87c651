// --moving K: the field's threats that move from t = 0, and their velocities (the rule:
// tools/include/swarmnet/tools/scenario_gen.hpp).
#include "gen_field.hpp"
#include "gen_text.hpp"

#include "swarmnet/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet::tools::detail {

namespace {

/// Distance from the segment [a, b] to the axis-aligned rectangle [lo, hi] (0 when they meet).
double segmentToBox(const Vec2& a, const Vec2& b, const Vec2& lo, const Vec2& hi) {
  // Clip the segment to the rectangle (slabs): it meets it when an interval of t is left.
  double t0 = 0.0, t1 = 1.0;
  const Vec2 ab = b - a;
  bool meets = true;
  for (int k = 0; k < 2 && meets; ++k) {
    if (ab[k] == 0.0) {
      meets = a[k] >= lo[k] && a[k] <= hi[k];
      continue;
    }
    double u = (lo[k] - a[k]) / ab[k], w = (hi[k] - a[k]) / ab[k];
    if (u > w) {
      std::swap(u, w);
    }
    t0 = std::max(t0, u);
    t1 = std::min(t1, w);
    meets = t0 <= t1;
  }
  if (meets) {
    return 0.0;
  }
  // Apart: the nearest pair has an end of the segment or a corner of the rectangle in it.
  double best = std::min(distanceToBox(a, lo, hi), distanceToBox(b, lo, hi));
  for (const Vec2& corner : {lo, hi, Vec2(lo.x(), hi.y()), Vec2(hi.x(), lo.y())}) {
    best = std::min(best, pointSegmentDistance(corner, a, b));
  }
  return best;
}

} // namespace

void placeMovers(const GeneratorOptions& o, Scenario& s, Random& rng, const Layout& a, GeneratorInfo& info) {
  const double v = s.behavior.migration_speed;
  const double s_hi = std::min(kMoveSpeedMax, kMoveSpeedFraction * v);
  const double s_lo = 0.25 * s_hi;
  const double block_time = kMoveBlockTime + (a.block_hi - a.block_lo).norm() / v;
  const double duration = s.world.duration;
  info.speed_min = s_lo;
  info.speed_max = s_hi;
  info.block_time = block_time;
  std::vector<std::uint32_t> free_ids; // 1-based threat ids not chosen nor set aside
  for (std::size_t i = 0; i < s.threats.size(); ++i) {
    free_ids.push_back(static_cast<std::uint32_t>(i + 1));
  }
  std::vector<MoverInfo> movers;
  while (static_cast<int>(movers.size()) < o.moving) {
    if (free_ids.empty()) {
      throw GeneratorError("moving threats: only " + std::to_string(movers.size()) + " of " +
                           std::to_string(o.moving) + " found a velocity (" + std::to_string(kMoveDraws) +
                           " draws each) that keeps them off the start block for " + fixed(block_time, 1) +
                           " s and off the target for the mission (try fewer --moving)");
    }
    const auto pick = std::min(free_ids.size() - 1, static_cast<std::size_t>(rng.unit() * free_ids.size()));
    const std::uint32_t id = free_ids[pick];
    free_ids.erase(free_ids.begin() + static_cast<std::ptrdiff_t>(pick));
    const Threat& th = s.threats[id - 1];
    bool kept = false;
    for (int draw = 1; draw <= kMoveDraws && !kept; ++draw) {
      const double speed = rng.uniform(s_lo, s_hi);
      const double heading = rng.uniform(0.0, 2.0 * kPi);
      const Vec2 vel(round2(speed * std::cos(heading)), round2(speed * std::sin(heading)));
      const double norm = vel.norm();
      if (norm < s_lo || norm > s_hi) {
        continue;
      }
      if (segmentToBox(th.center, th.center + vel * block_time, a.block_lo, a.block_hi) <
          th.radius + a.block_keepout) {
        continue;
      }
      if (pointSegmentDistance(s.target, th.center, th.center + vel * duration) < th.radius + a.target_keepout) {
        continue;
      }
      movers.push_back(MoverInfo{id, vel, draw});
      kept = true;
    }
    info.set_aside += kept ? 0 : 1;
  }
  std::sort(movers.begin(), movers.end(), [](const MoverInfo& x, const MoverInfo& y) { return x.id < y.id; });
  for (const MoverInfo& mv : movers) {
    ThreatEvent ev;
    ev.t = 0.0;
    ev.kind = ThreatEvent::Kind::Move;
    ev.id = mv.id;
    ev.velocity = mv.velocity;
    s.events.push_back(ev);
  }
  info.movers = std::move(movers);
}

} // namespace swarmnet::tools::detail
