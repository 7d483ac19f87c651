#include "swarmnet/world/metrics.hpp"

#include "swarmnet/world/hazards.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace swarmnet::world {
namespace {

/// Edge of the sense graph. A NaN distance compares false, so a UAV with a non-finite position
/// has no edge.
bool senses(const Vec2& a, const Vec2& b, double sense_radius) {
  return (a - b).norm() < sense_radius;
}

/// Cosine of the angle between two velocities; 0 when either is (nearly) still or not finite.
double velocityCosine(const Vec2& a, const Vec2& b) {
  const double na = a.norm();
  const double nb = b.norm();
  if (!(na > kStillSpeed) || !(nb > kStillSpeed) || !std::isfinite(na) || !std::isfinite(nb)) {
    return 0.0;
  }
  return std::clamp(a.dot(b) / (na * nb), -1.0, 1.0);
}

/// Disjoint-set root with path halving.
std::size_t findRoot(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/// For each UAV, the UAVs closer than `within` [m], ascending: the candidates of the exact tests
/// below, from the uniform grid of sweptPairsWithin (O(N) for a spread swarm instead of O(N^2)),
/// in one flat table (row i is neighbours[first[i] .. first[i + 1])). The grid is asked for a
/// slightly larger distance, so rounding can never drop a candidate; a UAV with a non-finite
/// position has none. The exact tests then run in the same order (ascending j for each i) as a loop
/// over all j, so every sum is bit for bit what that loop gives.
struct Near {
  std::vector<std::size_t> first;      // n + 1 offsets
  std::vector<std::size_t> neighbours; // both directions of every pair
  /// [m] the smallest distance of a pair in the table; +infinity when it has none.
  double closest = std::numeric_limits<double>::infinity();

  struct Row {
    const std::size_t* b;
    const std::size_t* e;
    const std::size_t* begin() const { return b; }
    const std::size_t* end() const { return e; }
  };
  Row operator[](std::size_t i) const { return Row{neighbours.data() + first[i], neighbours.data() + first[i + 1]}; }
};

Near candidates(const std::vector<Vec2>& pos, double within) {
  const std::size_t n = pos.size();
  std::vector<bool> present(n);
  for (std::size_t i = 0; i < n; ++i) {
    present[i] = std::isfinite(pos[i].x()) && std::isfinite(pos[i].y());
  }
  const double wide = std::isfinite(within) ? within * (1.0 + 1e-9) + 1e-9 : within;
  const std::vector<PairApproach> pairs = sweptPairsWithin(pos, pos, present, wide);
  Near out;
  out.first.assign(n + 1, 0);
  for (const auto& pr : pairs) {
    ++out.first[pr.i + 1];
    ++out.first[pr.j + 1];
  }
  for (std::size_t i = 1; i <= n; ++i) {
    out.first[i] += out.first[i - 1];
  }
  out.neighbours.resize(out.first[n]);
  std::vector<std::size_t> fill(out.first.begin(), out.first.end() - 1);
  // The pairs come in ascending (i, j). Row r thus gets its i < r while the pairs (i, r) go by,
  // ascending, and then its j > r from the pairs (r, j), ascending: every row ends up ascending
  // without a sort.
  for (const auto& pr : pairs) {
    out.neighbours[fill[pr.i]++] = pr.j;
    out.neighbours[fill[pr.j]++] = pr.i;
    out.closest = std::min(out.closest, pr.approach.distance); // a static pair's: its distance
  }
  return out;
}

std::size_t components(const std::vector<Vec2>& pos, double sense_radius, const Near& near) {
  const std::size_t n = pos.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::size_t count = n;
  for (std::size_t i = 0; i < n; ++i) {
    for (const std::size_t j : near[i]) {
      if (j <= i || !senses(pos[i], pos[j], sense_radius)) {
        continue;
      }
      const std::size_t ri = findRoot(parent, i);
      const std::size_t rj = findRoot(parent, j);
      if (ri != rj) {
        parent[std::max(ri, rj)] = std::min(ri, rj);
        --count;
      }
    }
  }
  return count;
}

} // namespace

std::size_t senseComponents(const std::vector<Vec2>& pos, double sense_radius) {
  return components(pos, sense_radius, candidates(pos, sense_radius));
}

SwarmMetrics computeMetrics(const std::vector<Vec2>& pos, const std::vector<Vec2>& vel,
                            double sense_radius, double collision_radius, bool with_connectivity) {
  if (pos.size() != vel.size()) {
    throw std::invalid_argument("computeMetrics: " + std::to_string(pos.size()) +
                                " positions but " + std::to_string(vel.size()) + " velocities");
  }
  const std::size_t n = pos.size();
  SwarmMetrics m;
  if (n == 0) {
    m.order = 0.0;
    m.safety = 1.0;
    m.union_ = 0.0;
    m.connectivity = 0.0;
    return m;
  }

  const double close_distance = 2.0 * collision_radius; // [m]
  const auto near = candidates(pos, std::max(sense_radius, close_distance));
  // Order: per UAV the mean cosine with its neighbours, then the mean over UAVs that have any.
  double order_sum = 0.0;
  std::size_t order_count = 0;
  // Safety: pairs closer than twice the collision radius.
  std::size_t close_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double cos_sum = 0.0;
    std::size_t neighbours = 0;
    for (const std::size_t j : near[i]) {
      const double d = (pos[i] - pos[j]).norm(); // [m]
      if (j > i && d < close_distance) {
        ++close_pairs;
      }
      if (d < sense_radius) {
        cos_sum += velocityCosine(vel[i], vel[j]);
        ++neighbours;
      }
    }
    if (neighbours > 0) {
      order_sum += cos_sum / static_cast<double>(neighbours);
      ++order_count;
    }
  }
  m.order = order_count > 0 ? std::clamp(order_sum / static_cast<double>(order_count), -1.0, 1.0)
                            : 0.0;

  if (n < 2) {
    m.safety = 1.0;
    m.union_ = 1.0;
    m.connectivity = 0.0;
    return m;
  }
  // Every pair not in the table is farther apart than every pair in it.
  m.min_separation = std::isfinite(near.closest) ? near.closest : minSeparation(pos);
  const double pairs = static_cast<double>(n) * static_cast<double>(n - 1) / 2.0;
  m.safety = std::clamp(1.0 - static_cast<double>(close_pairs) / pairs, 0.0, 1.0);

  const std::size_t parts = components(pos, sense_radius, near);
  m.union_ = static_cast<double>(n - parts) / static_cast<double>(n - 1);

  if (parts > 1 || !with_connectivity) {
    // lambda_2 of a disconnected graph is exactly 0; do not let round-off make it 1e-16.
    m.connectivity = 0.0;
  } else {
    // Connected: lambda_2 >= 4 / (N * diameter) >= 4 / N^2, far above round-off. Unweighted
    // Laplacian of the sense graph; the dense solver is O(N^3) (SimWorld samples it sparingly
    // for large swarms).
    Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      for (const std::size_t j : near[i]) {
        if ((pos[i] - pos[j]).norm() < sense_radius) {
          const auto ei = static_cast<Eigen::Index>(i);
          laplacian(ei, static_cast<Eigen::Index>(j)) = -1.0;
          laplacian(ei, ei) += 1.0;
        }
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(laplacian,
                                                                Eigen::EigenvaluesOnly);
    double lambda2 = 0.0;
    if (solver.info() == Eigen::Success) {
      lambda2 = solver.eigenvalues()(1); // ascending order
    }
    m.connectivity = std::clamp(lambda2 / static_cast<double>(n), 0.0, 1.0);
  }
  return m;
}

double minSeparation(const std::vector<Vec2>& pos) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pos.size(); ++i) {
    for (std::size_t j = i + 1; j < pos.size(); ++j) {
      const double d = (pos[i] - pos[j]).norm();
      if (d < best) { // NaN compares false and is skipped
        best = d;
      }
    }
  }
  return best;
}

double minThreatClearance(const std::vector<Vec2>& pos, const std::vector<Threat>& threats) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : pos) {
    for (const Threat& t : threats) {
      const double c = (p - t.center).norm() - t.radius;
      if (c < best) {
        best = c;
      }
    }
  }
  return best;
}

void MetricSeries::add(double value) {
  if (!std::isfinite(value)) {
    return;
  }
  if (count_ == 0 || value < min_) {
    min_ = value;
  }
  sum_ += value;
  last_ = value;
  ++count_;
}

double MetricSeries::min() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN() : min_;
}

double MetricSeries::mean() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN()
                     : sum_ / static_cast<double>(count_);
}

double MetricSeries::last() const {
  return count_ == 0 ? std::numeric_limits<double>::quiet_NaN() : last_;
}

} // namespace swarmnet::world
