#include "swarmnet/world/sim_world.hpp"
#include "swarmnet/world/slot_authority.hpp"

#include "far_apart.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::world;

namespace {

using Request = SlotAuthority::Request;

/// Three UAVs far apart (no hazards), 0.1 s ticks, a 1 s grace period.
struct Fixture {
  Scenario scenario = swarmnet::testing::farApart(3);
  SimWorld sim{scenario};
  SlotAuthority slots{sim};
  Fixture() { sim.setGracePeriod(1.0); }

  /// What the glue does at the start: the held UAVs fly, the others are absent.
  void start() {
    for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
      if (slots.holder(id) != 0) {
        sim.activate(id);
      } else {
        sim.markAbsent(id);
      }
    }
    slots.setRunning(true);
  }
  /// What the glue does when a holder's liveliness is lost.
  std::optional<SlotAuthority::Loss> lose(std::uint64_t nonce) {
    const auto l = slots.holderLost(nonce);
    if (l && l->was_flying) {
      sim.markLost(l->id);
    }
    return l;
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) {
      sim.step();
    }
  }
};

void checkGranted(const SlotAuthority::Decision& d, std::uint64_t nonce, std::uint32_t id) {
  CHECK(d.nonce == nonce);
  CHECK(d.granted);
  CHECK(d.id == id);
  CHECK(d.reason.empty());
  CHECK(d.refusal == SlotAuthority::Refusal::None);
}

void checkRefused(const SlotAuthority::Decision& d, std::uint64_t nonce, SlotAuthority::Refusal why,
                  const std::string& reason) {
  CHECK(d.nonce == nonce);
  CHECK_FALSE(d.granted);
  CHECK(d.id == 0);
  CHECK(d.refusal == why); // what the agent decides by
  CHECK(d.reason == reason);
}

} // namespace

TEST_CASE("slot authority: a requested id is granted and held", "[slot_authority]") {
  Fixture f;
  const auto d = f.slots.request(Request{0x11, 2, 0});
  checkGranted(d, 0x11, 2);
  CHECK_FALSE(d.repeat);
  CHECK_FALSE(d.automatic);
  CHECK(f.slots.holder(2) == 0x11);
  CHECK(f.slots.holder(1) == 0);
  CHECK(f.slots.slotOf(0x11) == std::optional<std::uint32_t>(2));
  CHECK_FALSE(f.slots.slotOf(0x22));
  CHECK(f.slots.takeJoins().empty()); // granted before the start: not a late join
}

TEST_CASE("slot authority: id 0 gets the lowest free slot", "[slot_authority]") {
  Fixture f;
  checkGranted(f.slots.request(Request{0x11, 1, 0}), 0x11, 1);
  const auto d = f.slots.request(Request{0x22, 0, 0});
  checkGranted(d, 0x22, 2);
  CHECK(d.automatic);
  checkGranted(f.slots.request(Request{0x33, 0, 0}), 0x33, 3);
}

TEST_CASE("slot authority: a second agent asking for a held id is refused", "[slot_authority]") {
  Fixture f;
  checkGranted(f.slots.request(Request{0x11, 3, 0}), 0x11, 3);
  checkRefused(f.slots.request(Request{0x22, 3, 0}), 0x22, SlotAuthority::Refusal::Held, "UAV id 3 is held by a live agent");
  // Asking again (a higher attempt) changes nothing while the holder lives; the holder keeps it.
  checkRefused(f.slots.request(Request{0x22, 3, 5}), 0x22, SlotAuthority::Refusal::Held, "UAV id 3 is held by a live agent");
  CHECK(f.slots.holder(3) == 0x11);
  CHECK_FALSE(f.slots.slotOf(0x22));
  // Also once the run is on.
  f.start();
  checkRefused(f.slots.request(Request{0x22, 3, 6}), 0x22, SlotAuthority::Refusal::Held, "UAV id 3 is held by a live agent");
}

TEST_CASE("slot authority: the same agent asking again gets the same grant", "[slot_authority]") {
  Fixture f;
  checkGranted(f.slots.request(Request{0x11, 0, 0}), 0x11, 1);
  for (std::uint32_t asked : {0u, 1u, 2u, 9u}) {
    const auto d = f.slots.request(Request{0x11, asked, 0});
    checkGranted(d, 0x11, 1); // whatever it asks: it holds UAV 1
    CHECK(d.repeat);
  }
  CHECK(f.slots.holder(2) == 0);
  f.start();
  const auto d = f.slots.request(Request{0x11, 1, 0});
  checkGranted(d, 0x11, 1);
  CHECK(d.repeat);
  CHECK(f.slots.takeJoins().empty()); // a heartbeat is not a join
}

TEST_CASE("slot authority: ids out of range are refused", "[slot_authority]") {
  Fixture f;
  checkRefused(f.slots.request(Request{0x11, 4, 0}), 0x11, SlotAuthority::Refusal::UnknownId, "UAV id 4 is not in the mission (it has UAVs 1..3)");
  checkRefused(f.slots.request(Request{0x11, 4000000000u, 0}), 0x11, SlotAuthority::Refusal::UnknownId,
               "UAV id 4000000000 is not in the mission (it has UAVs 1..3)");
  CHECK_FALSE(f.slots.slotOf(0x11));
}

TEST_CASE("slot authority: no free slot when all are taken", "[slot_authority]") {
  Fixture f;
  for (std::uint64_t nonce : {0x11u, 0x22u, 0x33u}) {
    REQUIRE(f.slots.request(Request{nonce, 0, 0}).granted);
  }
  checkRefused(f.slots.request(Request{0x44, 0, 0}), 0x44, SlotAuthority::Refusal::NoneFree, "no free slot: all 3 UAV slots are held or out of the mission");
  f.start();
  checkRefused(f.slots.request(Request{0x44, 0, 1}), 0x44, SlotAuthority::Refusal::NoneFree, "no free slot: all 3 UAV slots are held or out of the mission");
}

TEST_CASE("slot authority: a holder that leaves before the start frees its slot", "[slot_authority]") {
  Fixture f;
  REQUIRE(f.slots.request(Request{0x11, 2, 0}).granted);
  CHECK_FALSE(f.slots.holderLost(0x99)); // held nothing
  const auto l = f.slots.holderLost(0x11);
  REQUIRE(l);
  CHECK(l->id == 2);
  CHECK_FALSE(l->was_flying);
  CHECK(f.slots.holder(2) == 0);
  CHECK_FALSE(f.slots.holderLost(0x11)); // told twice
  checkGranted(f.slots.request(Request{0x22, 2, 0}), 0x22, 2);
}

TEST_CASE("slot authority: a lost UAV is reclaimed within the grace period, refused after", "[slot_authority]") {
  Fixture f;
  REQUIRE(f.slots.request(Request{0x11, 1, 0}).granted);
  REQUIRE(f.slots.request(Request{0x22, 2, 0}).granted);
  REQUIRE(f.slots.request(Request{0x33, 3, 0}).granted);
  f.start();
  f.steps(3);

  SECTION("within the grace period") {
    const auto l = f.lose(0x22);
    REQUIRE(l);
    CHECK(l->id == 2);
    CHECK(l->was_flying);
    REQUIRE(f.sim.status(2) == UavStatus::Lost);
    f.steps(5); // 0.5 s of 1 s
    REQUIRE(f.sim.reclaimable(2));
    checkGranted(f.slots.request(Request{0x44, 2, 0}), 0x44, 2); // the restarted agent
    CHECK(f.slots.holder(2) == 0x44);
    const auto joins = f.slots.takeJoins();
    CHECK(joins == std::vector<std::uint32_t>{2});
    CHECK(f.slots.takeJoins().empty());
    CHECK(f.sim.reclaim(2)); // what the glue does at the tick boundary
    CHECK(f.sim.status(2) == UavStatus::Active);
  }
  SECTION("any free slot: a reclaimable one when no never-flown slot is left") {
    REQUIRE(f.lose(0x33));
    checkGranted(f.slots.request(Request{0x44, 0, 0}), 0x44, 3);
  }
  SECTION("after the grace period") {
    REQUIRE(f.lose(0x22));
    f.steps(11); // 1.1 s
    REQUIRE_FALSE(f.sim.reclaimable(2));
    checkRefused(f.slots.request(Request{0x44, 2, 0}), 0x44, SlotAuthority::Refusal::OutOfMission,
                 "UAV id 2 is out of the mission (lost at t = 0.30 s, grace period over)");
    checkRefused(f.slots.request(Request{0x44, 0, 0}), 0x44, SlotAuthority::Refusal::NoneFree,
                 "no free slot: all 3 UAV slots are held or out of the mission");
    CHECK(f.slots.takeJoins().empty());
  }
}

TEST_CASE("slot authority: late joins, never-flown slots first", "[slot_authority]") {
  Fixture f;
  REQUIRE(f.slots.request(Request{0x11, 1, 0}).granted);
  REQUIRE(f.slots.request(Request{0x22, 2, 0}).granted);
  f.start(); // UAV 3 never came: absent
  REQUIRE(f.sim.status(3) == UavStatus::Absent);
  f.steps(2);
  REQUIRE(f.lose(0x11)); // UAV 1 lost, reclaimable
  // Id 0: the never-flown UAV 3 before the reclaimable UAV 1.
  checkGranted(f.slots.request(Request{0x33, 0, 0}), 0x33, 3);
  checkGranted(f.slots.request(Request{0x44, 0, 0}), 0x44, 1);
  CHECK(f.slots.takeJoins() == std::vector<std::uint32_t>{1, 3});

  // A join that has not happened yet is forgotten when its agent is gone again.
  Fixture g;
  g.start();
  REQUIRE(g.slots.request(Request{0x55, 2, 0}).granted);
  const auto l = g.slots.holderLost(0x55);
  REQUIRE(l);
  CHECK_FALSE(l->was_flying); // absent, not flying yet
  CHECK(g.slots.takeJoins().empty());
}

TEST_CASE("slot authority: every tenure is kept with its times, nonce 0 is no agent", "[slot_authority]") {
  Fixture f;
  REQUIRE(f.slots.request(Request{0x11, 2, 0}, 1.5).granted);
  REQUIRE(f.slots.request(Request{0x22, 0, 0}, 2.0).granted);    // UAV 1 (the lowest free)
  CHECK(f.slots.request(Request{0x11, 2, 0}, 3.0).repeat);       // a heartbeat: no new tenure
  CHECK_FALSE(f.slots.request(Request{0x33, 2, 0}, 3.5).granted); // held: no tenure
  REQUIRE(f.slots.holderLost(0x11, 4.25));
  CHECK_FALSE(f.slots.holderLost(0x11, 5.0));                     // lost once only
  REQUIRE(f.slots.request(Request{0x33, 2, 0}, 6.0).granted);     // the restarted agent
  const auto& t = f.slots.tenures();
  REQUIRE(t.size() == 3);
  CHECK((t[0].id == 2 && t[0].agent_nonce == 0x11 && t[0].granted_s == 1.5 && t[0].released_s == 4.25));
  CHECK((t[1].id == 1 && t[1].agent_nonce == 0x22 && t[1].granted_s == 2.0 && t[1].released_s < 0.0));
  CHECK((t[2].id == 2 && t[2].agent_nonce == 0x33 && t[2].granted_s == 6.0 && t[2].released_s < 0.0));

  // Nonce 0 marks a free slot: a request with it would make a held slot look free.
  CHECK_THROWS_AS(f.slots.request(Request{0, 3, 0}, 7.0), std::invalid_argument);
  CHECK(f.slots.holder(3) == 0);
  CHECK(f.slots.tenures().size() == 3);
}
