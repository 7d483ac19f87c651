// CommandTiming: the age of the applied commands and the ticks without a fresh one.
#include "swarmnet/world/command_timing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using swarmnet::world::CommandTiming;
using swarmnet::world::TickHistogram;

TEST_CASE("tick histogram: quantiles against a sorted recomputation", "[command_timing]") {
  std::mt19937_64 rng(3);
  std::geometric_distribution<int> g(0.4);
  for (int trial = 0; trial < 20; ++trial) {
    TickHistogram h;
    std::vector<std::uint64_t> v;
    const int n = 1 + trial * 37;
    for (int i = 0; i < n; ++i) {
      const auto x = static_cast<std::uint64_t>(g(rng));
      v.push_back(x);
      h.add(x);
    }
    std::sort(v.begin(), v.end());
    REQUIRE(h.count() == v.size());
    for (double q : {0.5, 0.9, 0.99, 1.0}) {
      // The smallest value with at least ceil(q n) samples at or below it: v[ceil(q n) - 1].
      const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
      CHECK(h.quantile(q) == v[rank - 1]);
    }
    CHECK(h.max() == v.back());
  }
  TickHistogram empty;
  CHECK(empty.quantile(0.5) == 0);
  CHECK(empty.max() == 0);
}

TEST_CASE("command timing: lock-step commands are fresh and of age 0", "[command_timing]") {
  CommandTiming t(3);
  for (std::uint64_t k = 0; k < 100; ++k) {
    for (std::uint32_t id = 1; id <= 3; ++id) {
      t.onApplied(k, id, static_cast<std::int64_t>(k));
    }
  }
  CHECK(t.age().count() == 300);
  CHECK(t.age().max() == 0);
  CHECK(t.stale().max() == 0);
}

TEST_CASE("command timing: a late agent's age and its run of stale ticks", "[command_timing]") {
  CommandTiming t(1);
  // Ticks 0..9: the command answers tick k - 1 (one tick late) from tick 1 on; at tick 0 none yet.
  t.onApplied(0, 1, -1);
  for (std::uint64_t k = 1; k < 10; ++k) {
    t.onApplied(k, 1, static_cast<std::int64_t>(k) - 1);
  }
  CHECK(t.age().count() == 9);
  CHECK(t.age().quantile(0.5) == 1);
  CHECK(t.stale().max() == 1); // tick 0: no command at all
  // Then the agent stalls: ticks 10..14 apply the answer of tick 8 again (5 stale ticks, ages 2..6).
  for (std::uint64_t k = 10; k < 15; ++k) {
    t.onApplied(k, 1, 8);
  }
  CHECK(t.stale().max() == 5);
  CHECK(t.age().max() == 6);
  // A rejoin starts the count again.
  t.reset(1);
  t.onApplied(15, 1, 8);
  CHECK(t.stale().max() == 5);
}
