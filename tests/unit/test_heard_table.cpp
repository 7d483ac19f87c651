// HeardTable: the neighbours an agent steers by under comms radio.
#include "swarmnet/agent/heard_table.hpp"

#include <catch2/catch.hpp>

#include <random>

using swarmnet::Vec2;
using swarmnet::agent::HeardTable;
using swarmnet::agent::Neighbour;

namespace {
HeardTable::Heard heard(std::uint32_t id, std::uint64_t tick, Vec2 p, Vec2 v, bool obstacle = false) {
  return HeardTable::Heard{id, tick, p, v, obstacle};
}
} // namespace

TEST_CASE("heard table: a frame of this tick's states is used bit for bit, ascending, never itself", "[heard_table]") {
  HeardTable t;
  t.start(5, 0, 0.05);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<HeardTable::Heard> frame;
  for (std::uint32_t id : {9u, 2u, 5u, 7u, 1u}) {
    frame.push_back(heard(id, 12, {u(rng), u(rng)}, {u(rng) / 10, u(rng) / 10}));
  }
  REQUIRE(t.onFrame(12, frame));
  const std::vector<Neighbour> n = t.neighbours();
  REQUIRE(n.size() == 4);
  const std::vector<std::uint32_t> ids = {1, 2, 7, 9};
  for (std::size_t i = 0; i < n.size(); ++i) {
    CHECK(n[i].id == ids[i]);
    for (const auto& f : frame) {
      if (f.id == n[i].id) {
        CHECK(n[i].position.x() == f.position.x()); // exact: no dead reckoning at age 0
        CHECK(n[i].position.y() == f.position.y());
        CHECK(n[i].velocity == f.velocity);
        CHECK_FALSE(n[i].obstacle);
      }
    }
  }
  CHECK(t.heldUsed() == 0);
}

TEST_CASE("heard table: a late state is dead-reckoned to the frame's tick", "[heard_table]") {
  HeardTable t;
  t.start(1, 0, 0.05);
  // Heard at tick 10, sent at tick 7 (3 ticks of latency): moved on 3 x 0.05 s at (2, -4) m/s.
  REQUIRE(t.onFrame(10, {heard(2, 7, {10.0, 20.0}, {2.0, -4.0})}));
  const auto n = t.neighbours();
  REQUIRE(n.size() == 1);
  CHECK(n[0].position.x() == Approx(10.3).margin(1e-12));
  CHECK(n[0].position.y() == Approx(19.4).margin(1e-12));
  CHECK(n[0].velocity == Vec2(2.0, -4.0));
}

TEST_CASE("heard table: a neighbour not heard is held for hold_ticks frames, then dropped", "[heard_table]") {
  HeardTable t;
  t.start(1, 2, 0.1);
  REQUIRE(t.onFrame(1, {heard(2, 1, {0.0, 0.0}, {1.0, 0.0}), heard(3, 1, {5.0, 0.0}, {0.0, 1.0})}));
  // Tick 2: only UAV 3 heard; UAV 2 held (1 tick past), dead-reckoned 0.1 m east.
  REQUIRE(t.onFrame(2, {heard(3, 2, {5.0, 0.1}, {0.0, 1.0})}));
  auto n = t.neighbours();
  REQUIRE(n.size() == 2);
  CHECK(n[0].id == 2);
  CHECK(n[0].position.x() == Approx(0.1).margin(1e-12));
  CHECK(n[1].id == 3);
  CHECK(n[1].position.y() == 0.1);
  CHECK(t.heldUsed() == 1);
  // Tick 3: UAV 2 still held (2 ticks past its frame), 0.2 m on.
  REQUIRE(t.onFrame(3, {}));
  n = t.neighbours();
  REQUIRE(n.size() == 2);
  CHECK(n[0].position.x() == Approx(0.2).margin(1e-12));
  // Tick 4: 3 ticks past: gone; UAV 3 (last heard at 3) still held.
  REQUIRE(t.onFrame(4, {}));
  n = t.neighbours();
  REQUIRE(n.size() == 1);
  CHECK(n[0].id == 3);
}

TEST_CASE("heard table: with hold 0 only the frame counts, obstacles are never held", "[heard_table]") {
  HeardTable t;
  t.start(1, 0, 0.05);
  REQUIRE(t.onFrame(1, {heard(2, 1, {1.0, 0.0}, {0.0, 0.0})}));
  REQUIRE(t.onFrame(2, {}));
  CHECK(t.neighbours().empty());

  HeardTable h;
  h.start(1, 5, 0.05);
  REQUIRE(h.onFrame(1, {heard(4, 1, {1.0, 1.0}, {0.0, 0.0}, true)}));
  auto n = h.neighbours();
  REQUIRE(n.size() == 1);
  CHECK(n[0].obstacle);
  REQUIRE(h.onFrame(2, {}));
  CHECK(h.neighbours().empty()); // a silent airframe is sensed each tick it is there
}

TEST_CASE("heard table: older or repeated frames are refused, its own id and future states are left out", "[heard_table]") {
  HeardTable t;
  t.start(3, 1, 0.05);
  REQUIRE(t.onFrame(5, {heard(3, 5, {0.0, 0.0}, {0.0, 0.0}), heard(4, 6, {1.0, 0.0}, {0.0, 0.0}),
                        heard(6, 5, {2.0, 0.0}, {0.0, 0.0}), heard(6, 5, {2.0, 0.0}, {0.0, 0.0})}));
  auto n = t.neighbours();
  REQUIRE(n.size() == 1);
  CHECK(n[0].id == 6);
  CHECK_FALSE(t.onFrame(5, {}));
  CHECK_FALSE(t.onFrame(4, {}));
  CHECK(t.tick() == 5);
  REQUIRE(t.neighbours().size() == 1);
}

TEST_CASE("heard table: the neighbours are ascending and unique over random frames", "[heard_table]") {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::uint32_t> id(1, 40);
  std::bernoulli_distribution coin(0.3);
  HeardTable t;
  t.start(1, 3, 0.05);
  for (std::uint64_t k = 1; k <= 300; ++k) {
    std::vector<HeardTable::Heard> f;
    const int m = static_cast<int>(id(rng) % 15);
    for (int i = 0; i < m; ++i) {
      f.push_back(heard(id(rng), k - (coin(rng) ? 1 : 0), {1.0 * i, 2.0}, {0.5, 0.5}, coin(rng) && coin(rng)));
    }
    REQUIRE(t.onFrame(k, f));
    const auto n = t.neighbours();
    for (std::size_t i = 0; i < n.size(); ++i) {
      CHECK(n[i].id != 1);
      if (i > 0) {
        CHECK(n[i - 1].id < n[i].id);
      }
    }
  }
}
