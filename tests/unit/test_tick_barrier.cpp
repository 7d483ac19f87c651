#include "swarmnet/agent/tick_barrier.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::agent;

namespace {

using Kind = TickBarrier::Answer::Kind;
constexpr std::uint64_t kRun = 0xabcdef;

TickBarrier::State at(std::uint64_t tick, double x = 0.0, double y = 0.0, double vx = 0.0, double vy = 0.0) {
  return TickBarrier::State{tick, Vec2(x, y), Vec2(vx, vy)};
}

std::vector<std::uint32_t> ids(const std::vector<Neighbour>& ns) {
  std::vector<std::uint32_t> out;
  for (const auto& n : ns) {
    out.push_back(n.id);
  }
  return out;
}

/// UAV 2 of run kRun, lock-step unless told.
TickBarrier barrier(ClockMode clock = ClockMode::Lockstep) {
  TickBarrier b;
  b.start(kRun, 2, clock);
  return b;
}

} // namespace

TEST_CASE("tick barrier: nothing to answer without an own state or a status of this run", "[tick_barrier]") {
  TickBarrier b = barrier();
  CHECK(b.check().kind == Kind::Idle); // nothing at all
  b.onStatus(kRun, 0, {1, 2});
  CHECK(b.check().kind == Kind::Idle); // no own state
  CHECK_FALSE(b.pendingTick());

  TickBarrier c = barrier();
  c.onOwnState(at(0));
  CHECK(c.pendingTick() == std::optional<std::uint64_t>(0));
  CHECK(c.check().kind == Kind::Idle); // no status
  c.onStatus(kRun + 1, 0, {2});
  CHECK(c.check().kind == Kind::Idle); // a status of another run
  c.onStatus(kRun, 0, {2});
  CHECK(c.check().kind == Kind::Ready);
  c.clearOwnState();
  CHECK(c.check().kind == Kind::Idle);
  CHECK_FALSE(c.pendingTick());
}

TEST_CASE("tick barrier: lock-step waits for the status of tick k", "[tick_barrier]") {
  TickBarrier b = barrier();
  b.onStatus(kRun, 4, {1, 2, 3});
  b.onPeerState(1, at(5));
  b.onPeerState(3, at(5));
  b.onOwnState(at(5));
  auto a = b.check();
  CHECK(a.kind == Kind::Waiting);
  CHECK(a.tick == 5);
  CHECK(a.waiting_for == "the status of this tick");
  CHECK(a.neighbours.empty());
  b.onStatus(kRun, 5, {1, 2, 3});
  a = b.check();
  CHECK(a.kind == Kind::Ready);
  CHECK(a.tick == 5);
  CHECK(ids(a.neighbours) == std::vector<std::uint32_t>{1, 3});
}

TEST_CASE("tick barrier: lock-step waits for each active UAV's state of tick k and says which", "[tick_barrier]") {
  TickBarrier b = barrier();
  b.onOwnState(at(7));
  b.onStatus(kRun, 7, {1, 2, 3, 4});
  auto a = b.check();
  REQUIRE(a.kind == Kind::Waiting);
  CHECK(a.waiting_for == "the state of UAV 1");

  b.onPeerState(1, at(7));
  a = b.check();
  REQUIRE(a.kind == Kind::Waiting);
  CHECK(a.waiting_for == "the state of UAV 3");

  b.onPeerState(4, at(7));
  b.onPeerState(3, at(6)); // known, but of the previous tick
  a = b.check();
  REQUIRE(a.kind == Kind::Waiting);
  CHECK(a.waiting_for == "the state of UAV 3");
  CHECK(a.neighbours.empty());

  b.onPeerState(3, at(7));
  a = b.check();
  CHECK(a.kind == Kind::Ready);
  CHECK(ids(a.neighbours) == std::vector<std::uint32_t>{1, 3, 4});
}

TEST_CASE("tick barrier: the neighbours come in ascending id whatever the arrival order", "[tick_barrier]") {
  const std::vector<std::vector<std::uint32_t>> orders = {{5, 3, 1, 4}, {1, 3, 4, 5}, {4, 1, 5, 3}};
  for (const auto& order : orders) {
    TickBarrier b = barrier();
    b.onOwnState(at(3, 20, 0));
    for (std::uint32_t id : order) {
      b.onPeerState(id, at(3, id * 10.0, 1.0, id, -1.0));
    }
    b.onStatus(kRun, 3, {5, 4, 2, 3, 1, 3}); // any order, a duplicate: each counts once
    const auto a = b.check();
    REQUIRE(a.kind == Kind::Ready);
    REQUIRE(ids(a.neighbours) == std::vector<std::uint32_t>{1, 3, 4, 5});
    for (const auto& n : a.neighbours) {
      CHECK(n.position == Vec2(n.id * 10.0, 1.0));
      CHECK(n.velocity == Vec2(n.id, -1.0));
    }
  }
}

TEST_CASE("tick barrier: a UAV whose agent left is no longer waited for once the status drops it", "[tick_barrier]") {
  TickBarrier b = barrier();
  b.onOwnState(at(10));
  b.onPeerState(1, at(10));
  b.onPeerState(3, at(9));
  b.onStatus(kRun, 10, {1, 2, 3});
  b.onPeerGone(3);
  CHECK(b.peer(3) == nullptr);
  auto a = b.check();
  REQUIRE(a.kind == Kind::Waiting); // the status of tick 10 still has it
  CHECK(a.waiting_for == "the state of UAV 3");
  b.onStatus(kRun, 10, {1, 2}); // the world saw it lost and says so again
  a = b.check();
  REQUIRE(a.kind == Kind::Ready);
  CHECK(ids(a.neighbours) == std::vector<std::uint32_t>{1});

  // Gone with a state of the tick in: it is not a neighbour either once the status drops it.
  TickBarrier c = barrier();
  c.onOwnState(at(4));
  c.onPeerState(1, at(4));
  c.onPeerState(3, at(4));
  c.onPeerGone(1);
  c.onStatus(kRun, 4, {2, 3});
  a = c.check();
  REQUIRE(a.kind == Kind::Ready);
  CHECK(ids(a.neighbours) == std::vector<std::uint32_t>{3});
}

TEST_CASE("tick barrier: a neighbour's state older than its newest is dropped", "[tick_barrier]") {
  TickBarrier b = barrier();
  CHECK_FALSE(b.onPeerState(1, at(8, 1, 1)));
  const auto why = b.onPeerState(1, at(7, 2, 2));
  REQUIRE(why);
  CHECK(*why == "UAV 1 for tick 7, older than its newest (8)");
  REQUIRE(b.peer(1) != nullptr);
  CHECK(b.peer(1)->tick == 8);
  CHECK(b.peer(1)->position == Vec2(1, 1));
  // The same tick again (a state sent again) replaces it; a newer one too.
  CHECK_FALSE(b.onPeerState(1, at(8, 3, 3)));
  CHECK(b.peer(1)->position == Vec2(3, 3));
  CHECK_FALSE(b.onPeerState(1, at(9, 4, 4)));
  CHECK(b.peer(1)->tick == 9);
  // Its own id is ignored: never a neighbour of itself.
  CHECK_FALSE(b.onPeerState(2, at(9)));
  CHECK(b.peer(2) == nullptr);
  // A new run forgets the neighbours (a tick of the new run is not older than one of the old).
  b.start(kRun + 1, 2, ClockMode::Lockstep);
  CHECK(b.peer(1) == nullptr);
  CHECK_FALSE(b.onPeerState(1, at(0)));
}

TEST_CASE("tick barrier: a new run keeps the status, forgets the own state", "[tick_barrier]") {
  TickBarrier b;
  b.onStatus(kRun, 0, {1, 2}); // the status came before the start
  b.start(kRun, 2, ClockMode::Lockstep);
  b.onPeerState(1, at(0));
  b.onOwnState(at(0));
  CHECK(b.check().kind == Kind::Ready);
  b.start(kRun, 2, ClockMode::Lockstep);
  CHECK_FALSE(b.pendingTick());
  CHECK(b.check().kind == Kind::Idle);
}

TEST_CASE("tick barrier: realtime does not wait", "[tick_barrier]") {
  TickBarrier b = barrier(ClockMode::Realtime);
  b.onOwnState(at(12));
  b.onStatus(kRun, 9, {1, 2, 3, 4}); // an older status, UAVs never heard of: no matter
  auto a = b.check();
  REQUIRE(a.kind == Kind::Ready);
  CHECK(a.tick == 12);
  CHECK(a.neighbours.empty());
  b.onPeerState(4, at(3, 40));
  b.onPeerState(1, at(11, 10));
  a = b.check();
  REQUIRE(a.kind == Kind::Ready);
  CHECK(ids(a.neighbours) == std::vector<std::uint32_t>{1, 4}); // whatever is known, of any tick
  CHECK(a.neighbours[1].position == Vec2(40, 0));
  // Only the active ones.
  b.onStatus(kRun, 12, {2, 4});
  CHECK(ids(b.check().neighbours) == std::vector<std::uint32_t>{4});
}

TEST_CASE("tick barrier: with the world's reach list it waits only for the active UAVs in reach", "[tick_barrier]") {
  TickBarrier b = barrier(); // UAV 2
  b.onStatus(kRun, 6, {1, 2, 3, 4, 5, 6});
  // In reach at tick 6: 1, 3 and 6 (any order, duplicates once, itself ignored); 4 and 5 are not.
  b.onOwnState(at(6, 100, 0), std::vector<std::uint32_t>{6, 3, 1, 3, 2});
  b.onPeerState(1, at(6, 90, 0));
  b.onPeerState(4, at(5, 95, 0)); // near, but out of the world's list: neither waited for nor used
  auto a = b.check();
  REQUIRE(a.kind == Kind::Waiting);
  CHECK(a.waiting_for == "the state of UAV 3");
  b.onPeerState(3, at(6, 110, 0));
  a = b.check();
  REQUIRE(a.kind == Kind::Waiting);
  CHECK(a.waiting_for == "the state of UAV 6");
  // UAV 6 is lost: the status of the same tick no longer lists it, so it is not waited for.
  b.onStatus(kRun, 6, {1, 2, 3, 4, 5});
  a = b.check();
  REQUIRE(a.kind == Kind::Ready);
  CHECK(ids(a.neighbours) == std::vector<std::uint32_t>{1, 3});
  // The next own state without a list: every active UAV again.
  b.onStatus(kRun, 7, {1, 2, 3, 4});
  b.onOwnState(at(7, 100, 0));
  b.onPeerState(1, at(7, 90, 0));
  b.onPeerState(3, at(7, 110, 0));
  a = b.check();
  REQUIRE(a.kind == Kind::Waiting);
  CHECK(a.waiting_for == "the state of UAV 4");
  // An empty list: alone in the sky, ready at once.
  b.onOwnState(at(7, 100, 0), std::vector<std::uint32_t>{});
  a = b.check();
  REQUIRE(a.kind == Kind::Ready);
  CHECK(a.neighbours.empty());
}
