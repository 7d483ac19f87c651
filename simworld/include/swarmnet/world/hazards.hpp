#pragma once
// Continuous (swept) proximity checks over one integration step. No DDS.
//
// Within a step of world::step (semi-implicit Euler: v_{k+1} = clamp(v_k + a dt),
// x_{k+1} = x_k + v_{k+1} dt) every UAV moves on the straight segment x_k -> x_{k+1} at constant
// velocity, so the motion of one UAV relative to another (or to a fixed point) within the step is
// linear too: p(t) = d0 + t (d1 - d0), t in [0, 1], with d0, d1 the relative positions at the two
// ticks. The functions below find the minimum of |p(t)| over the step, which the tick-instant checks
// miss when UAVs move further per step than the distances of interest.
#include "swarmnet/geometry.hpp"

#include <cstddef>
#include <vector>

namespace swarmnet::world {

/// Closest approach within one step.
struct Approach {
  double t = 0.0;        ///< [-] fraction of the step at the closest instant, in [0, 1] (0: previous tick)
  double distance = 0.0; ///< [m] the minimum distance over the step
};

/// Closest approach of a point moving on a0 -> a1 and one moving on b0 -> b1 over the same step
/// (both at constant velocity). A zero relative motion keeps the distance constant (t = 0). The
/// distance is never larger than the computed distances at either tick, |a0 - b0| and |a1 - b1|
/// (ties go to the earlier instant). Finite and NaN-free for finite input.
Approach closestApproach(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1);

/// Closest approach of a point moving on a0 -> a1 to the fixed point c: the distance from c to the
/// segment (closestApproach(a0, a1, c, c)).
Approach closestApproach(const Vec2& a0, const Vec2& a1, const Vec2& c);

/// One pair of UAVs and its closest approach within a step.
struct PairApproach {
  std::size_t i = 0; ///< index of the first UAV (i < j)
  std::size_t j = 0; ///< index of the second UAV
  Approach approach;
};

/// Every pair i < j of present UAVs whose closest approach within the step is strictly below
/// `within` [m], in (i, j) order. UAV i moves on prev[i] -> next[i]; only UAVs with present[i] take
/// part. prev, next and present must have the same length (std::invalid_argument otherwise).
///
/// Uniform grid: every present UAV goes into the cell of its position prev[i]; the cell size h is
/// within + 2 D (D: the largest displacement |next[i] - prev[i]| of the step) plus a small
/// rounding margin, and only pairs in the same or adjacent cells are examined. A pair in no
/// adjacent cell starts more than h apart, and |d0 + t e| >= |d0| - |e| >= h - 2 D > within, so
/// no pair below `within` is skipped: the result is identical (same pairs, bit for bit the same
/// values, same order) to sweptPairsWithinBruteForce(). An infinite `within` (or cells too fine
/// for the extent of the swarm) falls back to the all-pairs loop; a `within` <= 0 (or NaN) finds
/// nothing.
std::vector<PairApproach> sweptPairsWithin(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                                           const std::vector<bool>& present, double within);

/// The pairs of sweptPairsWithin(at, at, present, within) (UAVs that stand still: the distance
/// apart), with the same values, in no stated order (the perfect radio's search: it sorts what
/// each receiver hears by id, and a sort of the candidates was a tenth of a 1000-UAV flight).
std::vector<PairApproach> pairsWithin(const std::vector<Vec2>& at, const std::vector<bool>& present, double within);

/// The same as sweptPairsWithin() by examining all pairs (the reference for tests; O(N^2)).
std::vector<PairApproach> sweptPairsWithinBruteForce(const std::vector<Vec2>& prev, const std::vector<Vec2>& next,
                                                     const std::vector<bool>& present, double within);

} // namespace swarmnet::world
