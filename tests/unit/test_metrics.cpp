// Swarm metrics against hand-computed values, and range properties over random swarms.
#include "swarmnet/world/metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using swarmnet::Threat;
using swarmnet::Vec2;
using swarmnet::world::computeMetrics;
using swarmnet::world::MetricSeries;
using swarmnet::world::minSeparation;
using swarmnet::world::minThreatClearance;
using swarmnet::world::senseComponents;
using swarmnet::world::SwarmMetrics;

namespace {

std::vector<Vec2> same(std::size_t n, const Vec2& v) { return std::vector<Vec2>(n, v); }

} // namespace

TEST_CASE("three UAVs on a line: path graph, then no graph", "[metrics]") {
  const std::vector<Vec2> pos = {{0.0, 0.0}, {10.0, 0.0}, {20.0, 0.0}}; // [m]
  const auto vel = same(3, Vec2(1.0, 0.0));

  SECTION("sense radius 15 m: edges 1-2 and 2-3 (path P3, Laplacian spectrum 0, 1, 3)") {
    const SwarmMetrics m = computeMetrics(pos, vel, 15.0, 1.0);
    CHECK(senseComponents(pos, 15.0) == 1);
    CHECK(m.union_ == Approx(1.0));
    CHECK(m.connectivity == Approx(1.0 / 3.0));
    CHECK(m.order == Approx(1.0));
    CHECK(m.safety == Approx(1.0));
  }
  SECTION("sense radius 25 m: complete graph K3, lambda2 = 3") {
    const SwarmMetrics m = computeMetrics(pos, vel, 25.0, 1.0);
    CHECK(m.union_ == Approx(1.0));
    CHECK(m.connectivity == Approx(1.0));
  }
  SECTION("sense radius 9 m: three components") {
    const SwarmMetrics m = computeMetrics(pos, vel, 9.0, 1.0);
    CHECK(senseComponents(pos, 9.0) == 3);
    CHECK(m.union_ == Approx(0.0).margin(1e-15));
    CHECK(m.connectivity == 0.0);
    CHECK(m.order == 0.0); // nobody has a neighbour
  }
  SECTION("the neighbour relation is strict: exactly at the sense radius is no edge") {
    const SwarmMetrics m = computeMetrics(pos, vel, 10.0, 1.0);
    CHECK(senseComponents(pos, 10.0) == 3);
    CHECK(m.union_ == Approx(0.0).margin(1e-15));
  }
}

TEST_CASE("two disconnected pairs", "[metrics]") {
  const std::vector<Vec2> pos = {{0.0, 0.0}, {5.0, 0.0}, {100.0, 0.0}, {105.0, 0.0}};
  const SwarmMetrics m = computeMetrics(pos, same(4, Vec2(0.0, 2.0)), 10.0, 1.0);
  CHECK(senseComponents(pos, 10.0) == 2);
  CHECK(m.union_ == Approx(2.0 / 3.0)); // (4 - 2) / (4 - 1)
  CHECK(m.connectivity == 0.0);         // exactly, not round-off
  CHECK(m.order == Approx(1.0));
}

TEST_CASE("complete graph K_n: lambda2 = n, connectivity 1", "[metrics]") {
  for (std::size_t n : {2u, 3u, 5u, 8u}) {
    std::vector<Vec2> pos;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 2.0 * 3.14159265358979 * static_cast<double>(i) / static_cast<double>(n);
      pos.emplace_back(3.0 * std::cos(a), 3.0 * std::sin(a)); // all within 6 m of each other
    }
    const SwarmMetrics m = computeMetrics(pos, same(n, Vec2(1.0, 1.0)), 10.0, 0.5);
    INFO("n = " << n);
    CHECK(m.connectivity * static_cast<double>(n) == Approx(static_cast<double>(n)));
    CHECK(m.union_ == Approx(1.0));
  }
}

TEST_CASE("other graphs with known Laplacian spectra", "[metrics]") {
  SECTION("cycle C4 (square of side 10, diagonal 14.1 > r = 12): spectrum 0, 2, 2, 4") {
    const std::vector<Vec2> pos = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}};
    const SwarmMetrics m = computeMetrics(pos, same(4, Vec2(1.0, 0.0)), 12.0, 1.0);
    CHECK(m.connectivity == Approx(2.0 / 4.0));
  }
  SECTION("star S3 (a centre and three leaves 10 m away, 120 degrees apart): spectrum 0, 1, 1, 4") {
    const std::vector<Vec2> pos = {{0.0, 0.0}, {10.0, 0.0}, {-5.0, 8.660254}, {-5.0, -8.660254}};
    const SwarmMetrics m = computeMetrics(pos, same(4, Vec2(1.0, 0.0)), 12.0, 1.0);
    CHECK(m.connectivity == Approx(1.0 / 4.0));
  }
}

TEST_CASE("order: parallel, opposite, still, mixed", "[metrics]") {
  const std::vector<Vec2> two = {{0.0, 0.0}, {5.0, 0.0}};
  CHECK(computeMetrics(two, {{3.0, 4.0}, {6.0, 8.0}}, 10.0, 1.0).order == Approx(1.0));
  CHECK(computeMetrics(two, {{3.0, 4.0}, {-0.3, -0.4}}, 10.0, 1.0).order == Approx(-1.0));
  CHECK(computeMetrics(two, {{3.0, 4.0}, {-4.0, 3.0}}, 10.0, 1.0).order ==
        Approx(0.0).margin(1e-12));
  CHECK(computeMetrics(two, {{3.0, 4.0}, {0.0, 0.0}}, 10.0, 1.0).order == 0.0);

  SECTION("mixed: A (1,0), B (0,1), C (1,0), all neighbours: (0.5 + 0 + 0.5) / 3") {
    const std::vector<Vec2> pos = {{0.0, 0.0}, {3.0, 0.0}, {0.0, 3.0}};
    const SwarmMetrics m = computeMetrics(pos, {{1.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}}, 10.0, 1.0);
    CHECK(m.order == Approx(1.0 / 3.0));
  }
  SECTION("a UAV without neighbours is left out of the mean") {
    // Pair 1-2 opposite (cosine -1 each), UAV 3 far away flying any direction.
    const std::vector<Vec2> pos = {{0.0, 0.0}, {3.0, 0.0}, {500.0, 0.0}};
    const SwarmMetrics m = computeMetrics(pos, {{1.0, 0.0}, {-1.0, 0.0}, {1.0, 0.0}}, 10.0, 1.0);
    CHECK(m.order == Approx(-1.0));
  }
  SECTION("a non-finite velocity counts as still") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const SwarmMetrics m = computeMetrics(two, {{1.0, 0.0}, {nan, 0.0}}, 10.0, 1.0);
    CHECK(m.order == 0.0);
  }
}

TEST_CASE("safety counts pairs closer than twice the collision radius", "[metrics]") {
  // collision radius 1 m -> close below 2 m. Pairs: (1,2) 1 m close, (3,4) 1.5 m close,
  // (4,5) exactly 2 m not close; 10 pairs in all -> 1 - 2/10.
  const std::vector<Vec2> pos = {{0.0, 0.0}, {1.0, 0.0}, {10.0, 0.0}, {11.5, 0.0}, {13.5, 0.0}};
  const SwarmMetrics m = computeMetrics(pos, same(5, Vec2(1.0, 0.0)), 5.0, 1.0);
  CHECK(m.safety == Approx(0.8));
  CHECK(computeMetrics({{0.0, 0.0}, {0.5, 0.0}}, same(2, Vec2::Zero()), 5.0, 1.0).safety == 0.0);
}

TEST_CASE("degenerate swarms", "[metrics]") {
  SECTION("no UAV") {
    const SwarmMetrics m = computeMetrics({}, {}, 10.0, 1.0);
    CHECK(m.order == 0.0);
    CHECK(m.safety == 1.0);
    CHECK(m.union_ == 0.0);
    CHECK(m.connectivity == 0.0);
  }
  SECTION("one UAV") {
    const SwarmMetrics m = computeMetrics({{1.0, 2.0}}, {{1.0, 0.0}}, 10.0, 1.0);
    CHECK(m.order == 0.0);
    CHECK(m.safety == 1.0);
    CHECK(m.union_ == 1.0);
    CHECK(m.connectivity == 0.0);
  }
  SECTION("sizes differ") {
    CHECK_THROWS_AS(computeMetrics({{0.0, 0.0}}, {}, 10.0, 1.0), std::invalid_argument);
  }
  SECTION("a non-finite position has no neighbours and no close pair") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const SwarmMetrics m =
        computeMetrics({{0.0, 0.0}, {nan, 0.0}, {1.0, 0.0}}, same(3, Vec2(1.0, 0.0)), 10.0, 1.0);
    CHECK(std::isfinite(m.order));
    CHECK(m.union_ == Approx(0.5)); // (3 - 2) / 2
    CHECK(m.connectivity == 0.0);
    CHECK(m.safety == Approx(2.0 / 3.0)); // only (1, 3) is close
  }
}

TEST_CASE("random swarms: finite metrics within their ranges", "[metrics]") {
  std::mt19937 rng(20120807u);
  std::uniform_int_distribution<int> count(1, 14);
  std::uniform_real_distribution<double> coord(-40.0, 40.0); // [m]
  std::uniform_real_distribution<double> speed(-15.0, 15.0); // [m/s]
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int connected_seen = 0;
  int disconnected_seen = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const auto n = static_cast<std::size_t>(count(rng));
    std::vector<Vec2> pos, vel;
    for (std::size_t i = 0; i < n; ++i) {
      pos.emplace_back(coord(rng), coord(rng));
      vel.push_back(unit(rng) < 0.1 ? Vec2::Zero() : Vec2(speed(rng), speed(rng)));
    }
    const double sense = 5.0 + 40.0 * unit(rng); // [m]
    const double collision = 3.0 * unit(rng);    // [m]
    const SwarmMetrics m = computeMetrics(pos, vel, sense, collision);
    INFO("trial " << trial << ", n = " << n);
    REQUIRE(std::isfinite(m.order));
    REQUIRE(std::isfinite(m.safety));
    REQUIRE(std::isfinite(m.union_));
    REQUIRE(std::isfinite(m.connectivity));
    CHECK(m.order >= -1.0);
    CHECK(m.order <= 1.0);
    CHECK(m.safety >= 0.0);
    CHECK(m.safety <= 1.0);
    CHECK(m.union_ >= 0.0);
    CHECK(m.union_ <= 1.0);
    CHECK(m.connectivity >= 0.0);
    CHECK(m.connectivity <= 1.0);
    if (n >= 2) {
      CHECK((m.connectivity > 0.0) == (m.union_ == 1.0));
      (m.union_ == 1.0 ? connected_seen : disconnected_seen)++;
    }
    const double sep = minSeparation(pos);
    CHECK((n < 2 ? std::isinf(sep) : std::isfinite(sep)));
    CHECK(m.min_separation == sep); // from the grid's pairs (or all pairs when none is near): exact

  }
  // The generator covers both cases of the equivalence.
  CHECK(connected_seen > 20);
  CHECK(disconnected_seen > 20);
}

TEST_CASE("minimum separation and threat clearance", "[metrics]") {
  const std::vector<Vec2> pos = {{0.0, 0.0}, {3.0, 4.0}, {10.0, 0.0}};
  CHECK(minSeparation(pos) == Approx(5.0));
  CHECK(std::isinf(minSeparation({{1.0, 1.0}})));
  CHECK(std::isinf(minSeparation({})));

  const std::vector<Threat> threats = {{Vec2(0.0, 20.0), 5.0}, {Vec2(10.0, 3.0), 2.0}};
  // UAV 3 is 3 m from T2's centre, radius 2 -> clearance 1 m; UAV 2 to T1: 16.28 - 5.
  CHECK(minThreatClearance(pos, threats) == Approx(1.0));
  // Inside a disc: negative.
  CHECK(minThreatClearance({{10.0, 2.5}}, threats) == Approx(-1.5));
  CHECK(std::isinf(minThreatClearance(pos, {})));
  CHECK(std::isinf(minThreatClearance({}, threats)));
}

TEST_CASE("MetricSeries min, mean and last", "[metrics]") {
  MetricSeries s;
  CHECK(s.count() == 0);
  CHECK(s.empty());
  CHECK(std::isnan(s.min()));
  CHECK(std::isnan(s.mean()));
  CHECK(std::isnan(s.last()));

  s.add(0.75);
  CHECK(s.min() == 0.75);
  CHECK(s.mean() == 0.75);
  CHECK(s.last() == 0.75);

  s.add(0.25);
  s.add(std::numeric_limits<double>::quiet_NaN()); // ignored
  s.add(std::numeric_limits<double>::infinity());  // ignored
  s.add(0.5);
  CHECK(s.count() == 3);
  CHECK(s.min() == 0.25);
  CHECK(s.mean() == Approx(0.5));
  CHECK(s.last() == 0.5);
}
