#include "swarmnet/world/hazards.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace swarmnet::world {
namespace {

void checkSizes(const std::vector<Vec2>& prev, const std::vector<Vec2>& next, const std::vector<bool>& present,
                const char* who) {
  if (prev.size() != next.size() || prev.size() != present.size()) {
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(prev.size()) + " previous positions, " +
                                std::to_string(next.size()) + " positions and " + std::to_string(present.size()) +
                                " presence flags");
  }
}

/// A UAV in the grid: its cell (cx, cy) and its index.
struct CellEntry {
  std::int64_t cx = 0;
  std::int64_t cy = 0;
  std::size_t idx = 0;
};

bool operator<(const CellEntry& a, const CellEntry& b) {
  return std::tie(a.cx, a.cy, a.idx) < std::tie(b.cx, b.cy, b.idx);
}

/// [-] the grid falls back to all pairs when the swarm spans more cells than this along an axis
/// (keeps the cell indices far from the limits of int64 and of double's integer precision).
constexpr double kMaxCellsPerAxis = 1e12;

} // namespace

Approach closestApproach(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const Vec2 d0 = a0 - b0; // relative position at the previous tick
  const Vec2 d1 = a1 - b1; // ... and at this tick
  const Vec2 e = d1 - d0;  // relative motion over the step
  // Candidates in time order (start, interior minimum, end); a strict < keeps the earliest of ties.
  Approach best{0.0, d0.norm()};
  const double ee = e.squaredNorm();
  if (ee > 0.0) { // else the distance is constant over the step
    // ee > 0 and d0.e finite: the quotient is finite or +-inf, never NaN; the clamp keeps it in [0, 1].
    const double t = std::clamp(-d0.dot(e) / ee, 0.0, 1.0);
    const double dist = (d0 + t * e).norm();
    if (dist < best.distance) {
      best = Approach{t, dist};
    }
  }
  const double end = d1.norm();
  if (end < best.distance) {
    best = Approach{1.0, end};
  }
  return best;
}

Approach closestApproach(const Vec2& a0, const Vec2& a1, const Vec2& c) { return closestApproach(a0, a1, c, c); }

std::vector<PairApproach> sweptPairsWithinBruteForce(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                                                     const std::vector<bool>& present, double within) {
  checkSizes(prev, next, present, "sweptPairsWithinBruteForce");
  std::vector<PairApproach> out;
  if (!(within > 0.0)) {
    return out;
  }
  const std::size_t n = prev.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!present[i]) {
      continue;
    }
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!present[j]) {
        continue;
      }
      const Approach a = closestApproach(prev[i], next[i], prev[j], next[j]);
      if (a.distance < within) {
        out.push_back(PairApproach{i, j, a});
      }
    }
  }
  return out;
}

namespace {
/// sweptPairsWithin() (ordered) or pairsWithin() (not: the pairs in the grid's order).
std::vector<PairApproach> gridPairs(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                                    const std::vector<bool>& present, double within, bool ordered);
} // namespace

std::vector<PairApproach> sweptPairsWithin(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                                           const std::vector<bool>& present, double within) {
  checkSizes(prev, next, present, "sweptPairsWithin");
  return gridPairs(prev, next, present, within, true);
}

std::vector<PairApproach> pairsWithin(const std::vector<Vec2>& at, const std::vector<bool>& present, double within) {
  checkSizes(at, at, present, "pairsWithin");
  return gridPairs(at, at, present, within, false);
}

namespace {
std::vector<PairApproach> gridPairs(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                                    const std::vector<bool>& present, double within, bool ordered) {
  if (!(within > 0.0)) {
    return {};
  }
  if (!std::isfinite(within)) {
    return sweptPairsWithinBruteForce(prev, next, present, within);
  }
  const std::size_t n = prev.size();
  std::vector<std::size_t> ids;
  double max_step = 0.0; // [m] the largest displacement of the step
  double scale = 0.0;    // [m] the largest coordinate magnitude (for the rounding margin)
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!present[i]) {
      continue;
    }
    ids.push_back(i);
    max_step = std::max(max_step, (next[i] - prev[i]).norm());
    scale = std::max({scale, std::abs(prev[i].x()), std::abs(prev[i].y())});
    lo = lo.cwiseMin(prev[i]);
    hi = hi.cwiseMax(prev[i]);
  }
  if (ids.size() < 2) {
    return {};
  }
  // [m] cell size: within + 2 D, widened so that rounding in the cell indices and in the
  // distances can never make a pair below `within` fall outside the adjacent cells.
  const double h = (within + 2.0 * max_step + 1e-9 * (1.0 + scale)) * (1.0 + 1e-9);
  const double span = (hi - lo).maxCoeff();
  if (!(span / h < kMaxCellsPerAxis)) {
    return sweptPairsWithinBruteForce(prev, next, present, within);
  }
  std::vector<CellEntry> cell_of(n);
  std::int64_t ncx = 0, ncy = 0; // cells along each axis (every index is >= 0: lo is the corner)
  for (std::size_t i : ids) {
    const Vec2 rel = (prev[i] - lo) / h;
    cell_of[i] = CellEntry{static_cast<std::int64_t>(std::floor(rel.x())), static_cast<std::int64_t>(std::floor(rel.y())), i};
    ncx = std::max(ncx, cell_of[i].cx + 1);
    ncy = std::max(ncy, cell_of[i].cy + 1);
  }
  // A swarm that fills its box (the usual case) gets a dense table of cells: each cell's entries
  // found by index, in ascending idx (a counting sort over ascending i). A sparse one (few UAVs in
  // a wide box) keeps the sorted list and a binary search per cell. Both give the same candidates
  // in the same order.
  const bool dense = ncx <= static_cast<std::int64_t>(4 * ids.size() + 1024) &&
                     ncy <= static_cast<std::int64_t>(4 * ids.size() + 1024) &&
                     ncx * ncy <= static_cast<std::int64_t>(4 * ids.size() + 1024);
  std::vector<CellEntry> grid;
  std::vector<std::size_t> start, members; // dense: cell c = cx * ncy + cy holds members[start[c] .. start[c + 1])
  const auto cellIndex = [ncy](std::int64_t cx, std::int64_t cy) { return static_cast<std::size_t>(cx * ncy + cy); };
  if (dense) {
    start.assign(static_cast<std::size_t>(ncx * ncy) + 1, 0);
    for (std::size_t i : ids) {
      ++start[cellIndex(cell_of[i].cx, cell_of[i].cy) + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) {
      start[c] += start[c - 1];
    }
    members.resize(ids.size());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i : ids) {
      members[fill[cellIndex(cell_of[i].cx, cell_of[i].cy)]++] = i;
    }
  } else {
    grid.reserve(ids.size());
    for (std::size_t i : ids) {
      grid.push_back(cell_of[i]);
    }
    std::sort(grid.begin(), grid.end());
  }

  std::vector<PairApproach> out;
  std::vector<std::size_t> candidates;
  for (std::size_t i : ids) { // ascending i, and ascending j below: (i, j) order like the brute force
    candidates.clear();
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t cx = cell_of[i].cx + dx;
        const std::int64_t cy = cell_of[i].cy + dy;
        if (dense) {
          if (cx < 0 || cy < 0 || cx >= ncx || cy >= ncy) {
            continue;
          }
          const std::size_t c = cellIndex(cx, cy);
          // Entries of a cell are in ascending index: start at the first one after i.
          auto it = std::upper_bound(members.begin() + static_cast<std::ptrdiff_t>(start[c]),
                                     members.begin() + static_cast<std::ptrdiff_t>(start[c + 1]), i);
          candidates.insert(candidates.end(), it, members.begin() + static_cast<std::ptrdiff_t>(start[c + 1]));
          continue;
        }
        // Entries of a cell are sorted by index: start at the first one after i.
        auto it = std::lower_bound(grid.begin(), grid.end(), CellEntry{cx, cy, i + 1});
        for (; it != grid.end() && it->cx == cx && it->cy == cy; ++it) {
          candidates.push_back(it->idx);
        }
      }
    }
    if (ordered) {
      std::sort(candidates.begin(), candidates.end());
    }
    for (std::size_t j : candidates) {
      const Approach a = closestApproach(prev[i], next[i], prev[j], next[j]);
      if (a.distance < within) {
        out.push_back(PairApproach{i, j, a});
      }
    }
  }
  return out;
}

} // namespace

} // namespace swarmnet::world
