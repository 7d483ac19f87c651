#pragma once
// The generator's shared pieces: its random numbers, the rounding of the values it writes, the
// start block's layout and the moving threats' placement (scenario_moving.cpp), used by the field
// layout (scenario_gen.cpp). Internal to swarmnet_scenario_gen; the rules are scenario_gen.hpp's.
#include "swarmnet/scenario.hpp"
#include "swarmnet/tools/scenario_gen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace swarmnet::tools::detail {

inline constexpr double kPi = 3.14159265358979323846;

/// Uniform doubles from a 64-bit Mersenne Twister, the same on every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// [0, 1): the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * unit(); }

 private:
  std::mt19937_64 engine_;
};

/// The double nearest k / scale for k = round(v * scale): prints as a short decimal. No -0.
inline double roundToScale(double v, double scale) {
  const double q = std::round(v * scale) / scale;
  return q == 0.0 ? 0.0 : q;
}
inline double round2(double v) { return roundToScale(v, 100.0); } // 0.01 m
inline double round1(double v) { return roundToScale(v, 10.0); }  // 0.1 m

/// Distance from p to the axis-aligned rectangle [lo, hi] (0 inside).
inline double distanceToBox(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::hypot(dx, dy);
}

/// The start block and the keep-outs, which do not depend on the threats.
struct Layout {
  int rows = 0, cols = 0;
  double d = 0.0, l = 0.0;
  std::vector<Vec2> uavs;
  Vec2 block_lo = Vec2::Zero(), block_hi = Vec2::Zero(), centroid = Vec2::Zero();
  double block_keepout = 0.0, target_keepout = 0.0, gap = 0.0;
};

/// Gives o.moving of the field's threats a move_threat event at t = 0 (s has no events yet),
/// drawing from `rng` after the field's draws. The rule: scenario_gen.hpp's top comment.
/// Throws GeneratorError when no threat is left to move.
void placeMovers(const GeneratorOptions& o, Scenario& s, Random& rng, const Layout& a, GeneratorInfo& info);

} // namespace swarmnet::tools::detail
