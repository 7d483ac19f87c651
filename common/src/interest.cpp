#include "swarmnet/interest.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmnet::interest {

namespace {
/// Cell indices are clamped here: far enough for any scenario, and never an overflow.
constexpr double kMaxIndex = 1e12;

std::int64_t index(double v, double size) {
  return static_cast<std::int64_t>(std::clamp(std::floor(v / size), -kMaxIndex, kMaxIndex));
}
} // namespace

double reach(const BehaviorParams& b, double dt) { return b.sense_radius + 2.0 * b.max_speed * dt; }

double hearingRange(const BehaviorParams& b) { return b.sense_radius * (1.0 + 1e-9); }

double filterRadius(const BehaviorParams& b, double dt) { return reach(b, dt) + 2.0 * b.max_speed * dt; }

double safetyReach(const Scenario& s, double closing) {
  const BehaviorParams& b = s.behavior;
  if (b.safety == 0.0) {
    return 0.0;
  }
  const double dt = s.world.dt, v = b.max_speed, am = b.max_accel, g = b.safety_gain;
  const double w = std::clamp(closing, 0.0, 2.0 * v); // no pair closes faster than 2 v_max
  const double a = am * std::cos(M_PI / 16.0);
  const double lead = w + 2.0 * (am + a) * dt;
  const double r0 = (lead * lead - 4.0 * a * a * dt * dt) / (4.0 * a);
  const double slack = std::max(0.0, (r0 - (1.0 - g) * (w * w) / (4.0 * a)) / g);
  const double stale = 2.0 * v * static_cast<double>(s.radio.latency_ticks + s.radio.hold_ticks) * dt;
  return s.world.collision_radius + b.safety_uav_margin + slack + stale;
}

double safetyReach(const Scenario& s) { return safetyReach(s, 2.0 * s.behavior.max_speed); }

double neighbourRange(const Scenario& s) { return std::max(s.behavior.sense_radius, safetyReach(s)); }

namespace {
BehaviorParams withRange(const Scenario& s) {
  BehaviorParams b = s.behavior;
  b.sense_radius = neighbourRange(s);
  return b;
}
} // namespace

double reach(const Scenario& s) { return reach(withRange(s), s.world.dt); }
double hearingRange(const Scenario& s) { return hearingRange(withRange(s)); }
double filterRadius(const Scenario& s) { return filterRadius(withRange(s), s.world.dt); }

double cellSize(double reach) { return 1.5 * reach; }

std::string processPartition(std::uint64_t process_nonce) {
  char hex[17];
  static const char* digits = "0123456789abcdef";
  for (int i = 15; i >= 0; --i) {
    hex[i] = digits[process_nonce & 0xf];
    process_nonce >>= 4;
  }
  hex[16] = '\0';
  return std::string("swarmnet.process.") + hex;
}

std::string cellPartition(const Cell& c) { return "swarmnet.cell." + std::to_string(c.x) + "." + std::to_string(c.y); }


CellTracker::CellTracker(double reach) : size_(cellSize(reach)), h_(0.2 * reach) {
  if (!(reach > 0.0) || !std::isfinite(reach)) {
    throw std::invalid_argument("interest reach must be finite and > 0, got " + std::to_string(reach));
  }
}

Cell CellTracker::cellOf(const Vec2& p) const { return Cell{index(p.x(), size_), index(p.y(), size_)}; }

bool CellTracker::update(const Vec2& p) {
  if (cell_) {
    const double x0 = static_cast<double>(cell_->x) * size_ - h_;
    const double y0 = static_cast<double>(cell_->y) * size_ - h_;
    const double w = size_ + 2.0 * h_;
    if (p.x() >= x0 && p.x() <= x0 + w && p.y() >= y0 && p.y() <= y0 + w) {
      return false;
    }
  }
  const Cell c = cellOf(p);
  const bool changed = !cell_ || *cell_ != c;
  cell_ = c;
  return changed;
}

std::vector<std::string> CellTracker::neighbourhood() const {
  std::vector<std::string> out;
  if (!cell_) {
    return out;
  }
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      out.push_back(cellPartition(Cell{cell_->x + dx, cell_->y + dy}));
    }
  }
  return out;
}

} // namespace swarmnet::interest
