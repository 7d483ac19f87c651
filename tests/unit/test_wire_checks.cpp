// The checks on received slot requests and grants (common/src/convert.cpp): what passes, and what
// each refusal says; a route through its message and back. (The other wire checks are exercised by
// tests/fuzz/fuzz_wire.cpp.)
#include "swarmnet/convert.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

using namespace swarmnet;

namespace {

swarmnet_msg_SlotGrant grant(std::uint32_t id, bool granted, swarmnet_msg_SlotRefusal refusal) {
  swarmnet_msg_SlotGrant g{};
  g.agent_nonce = 0x1234;
  g.run_id = 0xabcd;
  g.id = id;
  g.granted = granted;
  g.refusal = refusal;
  g.reason = nullptr;
  return g;
}

} // namespace

TEST_CASE("wire checks: a slot request needs an agent nonce, any id passes", "[wire]") {
  swarmnet_msg_SlotRequest r{};
  r.agent_nonce = 7;
  r.requested_id = 4000000000u; // outside any mission: the world refuses it with a reason, not drops it
  std::string why;
  CHECK(checkSlotRequest(r, &why));
  r.agent_nonce = 0;
  CHECK_FALSE(checkSlotRequest(r, &why));
  CHECK(why == "slot request with agent nonce 0 (no agent), for UAV id 4000000000");
}

TEST_CASE("wire checks: a slot grant's id, refusal code and run", "[wire]") {
  std::string why;
  CHECK(checkSlotGrant(grant(1, true, swarmnet_msg_SLOT_GRANTED), 10, &why));
  CHECK(checkSlotGrant(grant(10, true, swarmnet_msg_SLOT_GRANTED), 10, &why));
  CHECK(checkSlotGrant(grant(500, true, swarmnet_msg_SLOT_GRANTED), UINT32_MAX, &why)); // mission not known yet
  for (const auto code : {swarmnet_msg_SLOT_UNKNOWN_ID, swarmnet_msg_SLOT_HELD, swarmnet_msg_SLOT_OUT_OF_MISSION,
                          swarmnet_msg_SLOT_NONE_FREE}) {
    CHECK(checkSlotGrant(grant(0, false, code), 10, &why));
  }

  CHECK_FALSE(checkSlotGrant(grant(11, true, swarmnet_msg_SLOT_GRANTED), 10, &why));
  CHECK(why == "slot grant of unknown UAV id 11 (the mission has UAVs 1..10)");
  CHECK_FALSE(checkSlotGrant(grant(0, true, swarmnet_msg_SLOT_GRANTED), UINT32_MAX, &why));
  CHECK(why == "slot grant of unknown UAV id 0");
  CHECK_FALSE(checkSlotGrant(grant(3, true, swarmnet_msg_SLOT_HELD), 10, &why));
  CHECK(why == "slot grant of UAV 3 with a refusal code (2)");
  CHECK_FALSE(checkSlotGrant(grant(3, false, swarmnet_msg_SLOT_HELD), 10, &why));
  CHECK(why == "slot refusal naming UAV id 3");
  CHECK_FALSE(checkSlotGrant(grant(0, false, swarmnet_msg_SLOT_GRANTED), 10, &why));
  CHECK(why == "slot refusal with code 0 (not a refusal)");
  CHECK_FALSE(checkSlotGrant(grant(0, false, static_cast<swarmnet_msg_SlotRefusal>(7)), 10, &why));
  CHECK(why == "slot refusal with code 7 (not a refusal)");
  auto g = grant(2, true, swarmnet_msg_SLOT_GRANTED);
  g.run_id = 0;
  CHECK_FALSE(checkSlotGrant(g, 10, &why));
  CHECK(why == "slot grant of run 0 (no world's run)");
}

TEST_CASE("wire checks: a route comes back from its message as it was written", "[wire]") {
  RouteData r;
  r.run_id = 0xabcd;
  r.version = 3;
  r.waypoints = {Vec2(0.0, 0.0), Vec2(50.0, 25.0), Vec2(100.0, 100.0)};
  r.cost = 1.25;
  r.length = 150.5;
  r.threat_cost = 0.375;
  r.k = 0.5;
  r.length_scale = 40.0;
  r.mode = "safe";
  r.voronoi_edges = {{Vec2(10.0, 0.0), Vec2(10.0, 30.0)}};
  r.picture_version = 2;
  r.reason = "threat 4 added";
  const RouteMessage m(r);
  CHECK(m.msg().cost == 1.25);
  CHECK(m.msg().length == 150.5);
  CHECK(m.msg().threat_cost == 0.375);
  CHECK(m.msg().k == 0.5);
  CHECK(m.msg().length_scale == 40.0);
  std::string why;
  const auto back = routeFromMsg(m.msg(), &why);
  REQUIRE(back);
  CHECK(back->run_id == 0xabcd);
  CHECK(back->version == 3);
  CHECK(back->waypoints == r.waypoints);
  CHECK(back->cost == 1.25);
  CHECK(back->length == 150.5);
  CHECK(back->threat_cost == 0.375);
  CHECK(back->k == 0.5);
  CHECK(back->length_scale == 40.0);
  CHECK(back->mode == "safe");
  REQUIRE(back->voronoi_edges.size() == 1);
  CHECK(back->voronoi_edges[0].first == Vec2(10.0, 0.0));
  CHECK(back->voronoi_edges[0].second == Vec2(10.0, 30.0));
  CHECK(back->picture_version == 2);
  CHECK(back->reason == "threat 4 added");
}
