#include "swarmnet/planner/cost.hpp"

#include "check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarmnet::planner {

namespace {

constexpr double kFloor2 = kThreatDistanceFloor * kThreatDistanceFloor; // [m^2]

/// 1/d'^4 of one sample point and one threat centre, d floored at kThreatDistanceFloor [m];
/// inv_s2 = 1/s^2 [1/m^2].
inline double inverseFourth(double px, double py, double cx, double cy, double inv_s2) {
  const double dx = px - cx;
  const double dy = py - cy;
  const double d2 = std::max(dx * dx + dy * dy, kFloor2) * inv_s2; // d'^2 [-]
  return 1.0 / (d2 * d2);
}

constexpr std::int64_t kCellClamp = std::int64_t{1} << 40; // keeps cell arithmetic far from overflow

} // namespace

double meanThreatRadius(const std::vector<Threat>& threats) {
  if (threats.empty()) {
    return 1.0;
  }
  double sum = 0.0;
  for (const auto& t : threats) {
    sum += t.radius;
  }
  const double mean = sum / static_cast<double>(threats.size());
  return mean > 0.0 ? mean : 1.0; // all radii 0: no size to go by
}

double resolveLengthScale(const PlannerConfig& config, const std::vector<Threat>& threats) {
  return config.length_scale > 0.0 ? config.length_scale : meanThreatRadius(threats);
}

std::array<Vec2, 3> samplePoints(const Vec2& a, const Vec2& b) {
  // From the lexicographically smaller end: [a, b] and [b, a] give the same points, bit for bit,
  // so an edge costs the same whichever way a route runs along it.
  const bool swap = b.x() < a.x() || (b.x() == a.x() && b.y() < a.y());
  const Vec2& p = swap ? b : a;
  const Vec2 pq = (swap ? a : b) - p;
  return {p + (1.0 / 6.0) * pq, p + 0.5 * pq, p + (5.0 / 6.0) * pq};
}

double threatSumExact(const std::array<Vec2, 3>& samples, const std::vector<Threat>& threats, double length_scale) {
  const double inv_s2 = 1.0 / (length_scale * length_scale);
  const double p0x = samples[0].x(), p0y = samples[0].y(), p1x = samples[1].x(), p1y = samples[1].y();
  const double p2x = samples[2].x(), p2y = samples[2].y();
  auto term = [&](const Threat& t) {
    const double cx = t.center.x(), cy = t.center.y();
    return inverseFourth(p0x, p0y, cx, cy, inv_s2) + inverseFourth(p1x, p1y, cx, cy, inv_s2) +
           inverseFourth(p2x, p2y, cx, cy, inv_s2);
  };
  // Four partial sums, threat j into sum j mod 4, then (s0 + s1) + (s2 + s3): a fixed order (the
  // same result wherever the data lie), and four independent lanes for the compiler's SIMD.
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  const std::size_t n = threats.size();
  std::size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    acc[0] += term(threats[j]);
    acc[1] += term(threats[j + 1]);
    acc[2] += term(threats[j + 2]);
    acc[3] += term(threats[j + 3]);
  }
  for (std::size_t lane = 0; j < n; ++j, ++lane) {
    acc[lane] += term(threats[j]);
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

double threatCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, double length_scale) {
  detail::requireFinite(a, "edge start");
  detail::requireFinite(b, "edge end");
  detail::validateThreats(threats);
  if (!(std::isfinite(length_scale) && length_scale > 0.0)) {
    throw std::invalid_argument("swarmnet planner: length_scale = " + detail::num(length_scale) +
                                " m must be finite and > 0");
  }
  const double length = (b - a).norm();
  if (!(length > 0.0) || threats.empty()) {
    return 0.0;
  }
  return length / length_scale / 10.0 * threatSumExact(samplePoints(a, b), threats, length_scale);
}

double lengthInsideDiscsExact(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, double grow) {
  double sum = 0.0;
  for (const auto& t : threats) {
    sum += segmentLengthInsideDisc(a, b, t.center, t.radius + grow);
  }
  return sum;
}

EdgeCost edgeCost(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& config) {
  validate(config);
  detail::requireFinite(a, "edge start");
  detail::requireFinite(b, "edge end");
  detail::validateThreats(threats);
  return detail::edgeCostUnchecked(a, b, threats, config, resolveLengthScale(config, threats));
}

namespace detail {

EdgeCost edgeCostUnchecked(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& config,
                           double length_scale, const ThreatField* field) {
  auto inside = [&](double grow) {
    return field != nullptr ? field->lengthInsideDiscs(a, b, grow) : lengthInsideDiscsExact(a, b, threats, grow);
  };
  EdgeCost c;
  c.length = (b - a).norm();
  c.fuel = c.length / length_scale;
  c.threat = c.length > 0.0 && !threats.empty()
                 ? c.length / length_scale / 10.0 * threatSumExact(samplePoints(a, b), threats, length_scale)
                 : 0.0;
  c.total = config.k * c.threat + (1.0 - config.k) * c.fuel;
  c.intrusion = inside(0.0);
  c.violation = config.mode == CostMode::Safe ? inside(config.clearance) : 0.0;
  return c;
}

} // namespace detail

// ---- ThreatField ----------------------------------------------------------------------------------

ThreatField::ThreatField(const std::vector<Threat>& threats, double length_scale)
    : threats_(&threats), s_(length_scale), origin_(Vec2::Zero()) {
  const std::size_t n = threats.size();
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  if (n > 0) {
    lo = hi = threats[0].center;
    for (const auto& t : threats) {
      lo = lo.cwiseMin(t.center);
      hi = hi.cwiseMax(t.center);
      max_radius_ = std::max(max_radius_, t.radius);
    }
  }
  const double ex = hi.x() - lo.x();
  const double ey = hi.y() - lo.y();
  const double span = std::max({ex, ey, 1.0e-3});
  const double kmax = static_cast<double>(kMaxCellsPerSide);
  const double area = std::max(ex, span / kmax) * std::max(ey, span / kmax);
  h_ = n > 0 ? std::sqrt(2.0 * area / static_cast<double>(n)) : span;
  h_ = std::max({h_, ex / (kmax - 1.0), ey / (kmax - 1.0), 1.0e-6});
  origin_ = lo;
  nx_ = static_cast<int>(std::min(std::floor(ex / h_) + 1.0, kmax));
  ny_ = static_cast<int>(std::min(std::floor(ey / h_) + 1.0, kmax));

  // Cells by counting sort; within a cell threats stay in index order.
  std::vector<int> cell(n);
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const auto cx = std::clamp<std::int64_t>(cellX(threats[j].center.x()), 0, nx_ - 1);
    const auto cy = std::clamp<std::int64_t>(cellY(threats[j].center.y()), 0, ny_ - 1);
    cell[j] = static_cast<int>(cy * nx_ + cx);
    ++cell_start_[cell[j] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) {
    cell_start_[c] += cell_start_[c - 1];
  }
  order_.resize(n);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t j = 0; j < n; ++j) {
    order_[fill[cell[j]]++] = static_cast<int>(j);
  }
  xs_.resize(n);
  ys_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    xs_[i] = threats[order_[i]].center.x();
    ys_[i] = threats[order_[i]].center.y();
  }
  // Summed-area table: sat_[y * (nx + 1) + x] = threats in cells [0, x) x [0, y).
  const std::size_t w = static_cast<std::size_t>(nx_) + 1;
  sat_.assign(w * (static_cast<std::size_t>(ny_) + 1), 0);
  for (int y = 0; y < ny_; ++y) {
    std::int64_t row = 0;
    for (int x = 0; x < nx_; ++x) {
      const int c = y * nx_ + x;
      row += cell_start_[c + 1] - cell_start_[c];
      sat_[(y + 1) * w + (x + 1)] = sat_[y * w + (x + 1)] + row;
    }
  }
}

std::int64_t ThreatField::cellX(double x) const {
  const double c = std::floor((x - origin_.x()) / h_);
  return static_cast<std::int64_t>(std::clamp(c, -static_cast<double>(kCellClamp), static_cast<double>(kCellClamp)));
}

std::int64_t ThreatField::cellY(double y) const {
  const double c = std::floor((y - origin_.y()) / h_);
  return static_cast<std::int64_t>(std::clamp(c, -static_cast<double>(kCellClamp), static_cast<double>(kCellClamp)));
}

std::int64_t ThreatField::count(std::int64_t x0, std::int64_t y0, std::int64_t x1, std::int64_t y1) const {
  x0 = std::max<std::int64_t>(x0, 0);
  y0 = std::max<std::int64_t>(y0, 0);
  x1 = std::min<std::int64_t>(x1, nx_ - 1);
  y1 = std::min<std::int64_t>(y1, ny_ - 1);
  if (x0 > x1 || y0 > y1) {
    return 0;
  }
  const std::int64_t w = nx_ + 1;
  return sat_[(y1 + 1) * w + (x1 + 1)] - sat_[y0 * w + (x1 + 1)] - sat_[(y1 + 1) * w + x0] + sat_[y0 * w + x0];
}

double ThreatField::sumRange(int i0, int i1, const std::array<Vec2, 3>& samples) const {
  const double inv_s2 = 1.0 / (s_ * s_);
  const double p0x = samples[0].x(), p0y = samples[0].y(), p1x = samples[1].x(), p1y = samples[1].y();
  const double p2x = samples[2].x(), p2y = samples[2].y();
  const double* xs = xs_.data();
  const double* ys = ys_.data();
  double acc = 0.0;
  // Any order will do here (the bracket is widened for rounding): let the compiler use SIMD lanes.
#pragma omp simd reduction(+ : acc)
  for (int i = i0; i < i1; ++i) {
    acc += inverseFourth(p0x, p0y, xs[i], ys[i], inv_s2) + inverseFourth(p1x, p1y, xs[i], ys[i], inv_s2) +
           inverseFourth(p2x, p2y, xs[i], ys[i], inv_s2);
  }
  return acc;
}

// Proof of the bracket. Let B be the cells [bx0, bx1] x [by0, by1] that hold the three sample
// points and R(r) the cells within r of B ([bx0 - r, bx1 + r] x [by0 - r, by1 + r]). A threat in a
// cell outside R(r) differs from every point of B by more than r h in x or in y (cells are half-open
// [o + c h, o + (c + 1) h)), so its distance d from every sample point exceeds r h and each of its
// three terms is below (s / (r h))^4. With R(r) summed exactly (S), split the rest into the shells
// R(r_(m+1)) \ R(r_m), r_0 = r, r_(m+1) = max(r_m + 1, floor((5 r_m + 3) / 4)) (a quarter wider),
// until R covers the grid; a shell's n_m threats lie outside R(r_m), so
//     0 <= sum - S <= T = sum_m 3 n_m (s / (r_m h))^4,
// with n_m from the summed-area table in O(1). r grows by half (at least by one) until
// T <= tolerance * S, or R(r) covers the grid: then S is the whole sum. [lo, hi] = [S, S + T].
// The floor of d (1 mm) only lowers terms, so it never breaks the bound. Cell indices come from a
// floor in floating point; the distance bound is taken as r h (1 - 1e-9) against a
// sample that sits within rounding of a cell border.
ThreatField::Bracket ThreatField::threatSum(const std::array<Vec2, 3>& samples, double tolerance) const {
  Bracket b;
  if (threats_->empty()) {
    b.exact = true;
    return b;
  }
  std::int64_t bx0 = kCellClamp, bx1 = -kCellClamp, by0 = kCellClamp, by1 = -kCellClamp;
  for (const auto& p : samples) {
    const std::int64_t cx = cellX(p.x()), cy = cellY(p.y());
    bx0 = std::min(bx0, cx);
    bx1 = std::max(bx1, cx);
    by0 = std::min(by0, cy);
    by1 = std::max(by1, cy);
  }
  auto covers = [&](std::int64_t r) { return bx0 - r <= 0 && by0 - r <= 0 && bx1 + r >= nx_ - 1 && by1 + r >= ny_ - 1; };
  // Adds the cells of R(r_new) \ R(r_old) (r_old < 0: none summed yet). The cells of a row are
  // consecutive in the threat order: each row is one or two contiguous runs.
  auto run = [&](std::int64_t y, std::int64_t x0, std::int64_t x1, double* sum) {
    if (x0 <= x1) {
      *sum += sumRange(cell_start_[y * nx_ + x0], cell_start_[y * nx_ + x1 + 1], samples);
    }
  };
  auto addRing = [&](std::int64_t r_old, std::int64_t r_new, double* sum) {
    const std::int64_t y0 = std::max<std::int64_t>(by0 - r_new, 0), y1 = std::min<std::int64_t>(by1 + r_new, ny_ - 1);
    const std::int64_t x0 = std::max<std::int64_t>(bx0 - r_new, 0), x1 = std::min<std::int64_t>(bx1 + r_new, nx_ - 1);
    for (std::int64_t y = y0; y <= y1; ++y) {
      if (r_old >= 0 && y >= by0 - r_old && y <= by1 + r_old) { // a row through the inner block
        run(y, x0, std::min(x1, bx0 - r_old - 1), sum);
        run(y, std::max(x0, bx1 + r_old + 1), x1, sum);
      } else {
        run(y, x0, x1, sum);
      }
    }
    b.summed = static_cast<int>(count(bx0 - r_new, by0 - r_new, bx1 + r_new, by1 + r_new));
  };
  auto rect = [&](std::int64_t r) { return count(bx0 - r, by0 - r, bx1 + r, by1 + r); };

  std::int64_t r = 1;
  addRing(-1, r, &b.lo);
  for (;;) {
    if (covers(r)) {
      b.hi = b.lo;
      b.exact = true;
      return b;
    }
    // Shells growing by a quarter: each threat's bound uses its shell's inner distance.
    double tail = 0.0;
    std::int64_t inner = rect(r);
    for (std::int64_t rr = r; !covers(rr);) {
      const std::int64_t next = std::max(rr + 1, (5 * rr + 3) / 4);
      const std::int64_t outer = rect(next);
      const double dist = static_cast<double>(rr) * h_ * (1.0 - 1.0e-9) / s_; // d' lower bound
      const double d2 = dist * dist;
      tail += 3.0 * static_cast<double>(outer - inner) / (d2 * d2);
      inner = outer;
      rr = next;
    }
    if (tail <= tolerance * b.lo) {
      b.hi = b.lo + tail;
      return b;
    }
    const std::int64_t grown = std::max(r + 1, (3 * r + 1) / 2);
    addRing(r, grown, &b.lo);
    r = grown;
  }
}

std::pair<double, int> ThreatField::clearance(const Vec2& a, const Vec2& b) const {
  std::pair<double, int> best{std::numeric_limits<double>::max(), -1};
  if (threats_->empty()) {
    return best;
  }
  const Vec2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const std::int64_t bx0 = cellX(lo.x()), bx1 = cellX(hi.x()), by0 = cellY(lo.y()), by1 = cellY(hi.y());
  auto visit = [&](std::int64_t x, std::int64_t y) {
    const int c = static_cast<int>(y * nx_ + x);
    for (int i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
      const int j = order_[i];
      const double cl = pointSegmentDistance((*threats_)[j].center, a, b) - (*threats_)[j].radius;
      if (cl < best.first || (cl == best.first && j < best.second)) {
        best = {cl, j};
      }
    }
  };
  // Rings of cells around the segment's box: a threat outside R(r) is farther than r h from the
  // segment, so its clearance exceeds r h - max_radius; stop once that cannot beat the best.
  for (std::int64_t r = 0;; r = r == 0 ? 1 : 2 * r) {
    const std::int64_t r_old = r == 0 ? -1 : r / 2;
    const std::int64_t y0 = std::max<std::int64_t>(by0 - r, 0), y1 = std::min<std::int64_t>(by1 + r, ny_ - 1);
    const std::int64_t x0 = std::max<std::int64_t>(bx0 - r, 0), x1 = std::min<std::int64_t>(bx1 + r, nx_ - 1);
    for (std::int64_t y = y0; y <= y1; ++y) {
      const bool inner_row = r_old >= 0 && y >= by0 - r_old && y <= by1 + r_old;
      for (std::int64_t x = x0; x <= x1; ++x) {
        if (inner_row && x >= bx0 - r_old && x <= bx1 + r_old) {
          x = bx1 + r_old; // done before
          continue;
        }
        visit(x, y);
      }
    }
    const bool covers = bx0 - r <= 0 && by0 - r <= 0 && bx1 + r >= nx_ - 1 && by1 + r >= ny_ - 1;
    if (covers || (best.second >= 0 && best.first < static_cast<double>(r) * h_ * (1.0 - 1.0e-9) - max_radius_)) {
      return best;
    }
  }
}

double ThreatField::lengthInsideDiscs(const Vec2& a, const Vec2& b, double grow) const {
  if (threats_->empty()) {
    return 0.0;
  }
  const double reach = (max_radius_ + grow) * (1.0 + 1.0e-9) + 1.0e-9; // [m]
  const Vec2 lo = a.cwiseMin(b) - Vec2::Constant(reach);
  const Vec2 hi = a.cwiseMax(b) + Vec2::Constant(reach);
  const std::int64_t x0 = std::max<std::int64_t>(cellX(lo.x()) - 1, 0), x1 = std::min<std::int64_t>(cellX(hi.x()) + 1, nx_ - 1);
  const std::int64_t y0 = std::max<std::int64_t>(cellY(lo.y()) - 1, 0), y1 = std::min<std::int64_t>(cellY(hi.y()) + 1, ny_ - 1);
  std::vector<int> near;
  for (std::int64_t y = y0; y <= y1; ++y) {
    for (std::int64_t x = x0; x <= x1; ++x) {
      const int c = static_cast<int>(y * nx_ + x);
      near.insert(near.end(), order_.begin() + cell_start_[c], order_.begin() + cell_start_[c + 1]);
    }
  }
  // Every threat outside these cells is more than a cell beyond its reach and adds exactly 0 to the
  // exact sum; in index order the others are the same terms in the same order.
  std::sort(near.begin(), near.end());
  double sum = 0.0;
  for (const int j : near) {
    const Threat& t = (*threats_)[j];
    sum += segmentLengthInsideDisc(a, b, t.center, t.radius + grow);
  }
  return sum;
}

} // namespace swarmnet::planner
