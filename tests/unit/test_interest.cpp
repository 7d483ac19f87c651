#include "swarmnet/convert.hpp"
#include "swarmnet/interest.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>

using namespace swarmnet;
using namespace swarmnet::interest;

TEST_CASE("interest: reach, filter radius and cell size from the paper's values", "[interest]") {
  BehaviorParams b; // r = 15 m, v_max = 20 m/s
  b.sense_radius = 15.0;
  b.max_speed = 20.0;
  CHECK(reach(b, 0.05) == Approx(17.0));        // r + 2 v_max dt
  CHECK(filterRadius(b, 0.05) == Approx(19.0)); // R + 2 v_max dt
  CHECK(cellSize(17.0) == Approx(25.5));        // 1.5 R
  CHECK(mayMatter(Vec2(0, 0), Vec2(19, 0), 19.0));
  CHECK_FALSE(mayMatter(Vec2(0, 0), Vec2(19.001, 0), 19.0));
}

TEST_CASE("interest: a cell is kept within the hysteresis band and left beyond it", "[interest]") {
  CellTracker t(17.0); // cells of 25.5 m, h = 3.4 m
  CHECK_FALSE(t.cell().has_value());
  CHECK(t.neighbourhood().empty());
  CHECK(t.update(Vec2(1, 1)));
  CHECK(*t.cell() == Cell{0, 0});
  CHECK_FALSE(t.update(Vec2(28.8, 1)));  // 3.3 m past the edge: kept
  CHECK(t.update(Vec2(29.0, 1)));        // 3.5 m past: the next cell
  CHECK(*t.cell() == Cell{1, 0});
  CHECK_FALSE(t.update(Vec2(22.2, -3))); // back over the edge, within h of cell (1, 0): kept
  CHECK(t.update(Vec2(-0.1, -3.5)));     // far back: the cell of the point
  CHECK(*t.cell() == Cell{-1, -1});
  const auto n = t.neighbourhood();
  REQUIRE(n.size() == 9);
  CHECK(n.front() == "swarmnet.cell.-2.-2");
  CHECK(n[4] == "swarmnet.cell.-1.-1");
  CHECK(n.back() == "swarmnet.cell.0.0");
  CHECK_THROWS_AS(CellTracker(0.0), std::invalid_argument);
  CHECK_THROWS_AS(CellTracker(std::nan("")), std::invalid_argument);
}

TEST_CASE("interest: two UAVs within reach are always in the same or adjacent cells (random walks)", "[interest]") {
  // The guarantee the per-cell partitions rest on, over random walks at up to full speed.
  const double r = 17.0;
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    CellTracker a(r), b(r);
    Vec2 pa(step(rng) * 60.0, step(rng) * 60.0);
    Vec2 pb = pa + Vec2(step(rng) * 20.0, step(rng) * 20.0);
    for (int k = 0; k < 2000; ++k) {
      pa += Vec2(step(rng), step(rng)) * 1.5; // up to v_max dt per axis (20 m/s, 0.05 s: 1 m) and more
      pb += Vec2(step(rng), step(rng)) * 1.5;
      a.update(pa);
      b.update(pb);
      if ((pa - pb).norm() <= r) {
        INFO("trial " << trial << " step " << k);
        CHECK(std::llabs(a.cell()->x - b.cell()->x) <= 1);
        CHECK(std::llabs(a.cell()->y - b.cell()->y) <= 1);
      }
    }
  }
}

TEST_CASE("interest: a world state's reach ids must be ascending ids of the mission, never its own", "[interest]") {
  swarmnet_msg_WorldUavState s{};
  s.id = 3;
  s.x = 1.0;
  s.y = 2.0;
  std::uint32_t ids[4] = {1, 2, 5, 7};
  auto with = [&](std::uint32_t n) {
    s.reach_ids = {n, n, ids, false};
    std::string why;
    return checkWorldState(s, 7, 20.0, &why) ? std::string("ok") : why;
  };
  CHECK(with(0) == "ok");
  CHECK(with(4) == "ok");
  ids[1] = 3; // its own
  CHECK(with(4) == "world state of UAV 3: reach ids not ascending ids 1..7 without its own (3)");
  ids[1] = 1; // twice
  CHECK(with(4) == "world state of UAV 3: reach ids not ascending ids 1..7 without its own (1)");
  ids[1] = 2;
  ids[3] = 8; // beyond N
  CHECK(with(4) == "world state of UAV 3: reach ids not ascending ids 1..7 without its own (8)");
}
