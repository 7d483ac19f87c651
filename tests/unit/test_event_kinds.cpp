// Fault and hit kinds (swarmnet/event_kinds.hpp): every kind goes name -> enumerator -> IDL value
// and back to itself, and what is not in the lists is refused, by name and from the wire.
#include "swarmnet/convert.hpp"
#include "swarmnet/event_kinds.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <string>

using namespace swarmnet;

namespace {

template <typename K, std::size_t N, typename Parse>
void checkRoundTrips(const std::array<std::pair<K, const char*>, N>& table, Parse parse) {
  std::set<std::string> names;
  for (const auto& [kind, name] : table) {
    INFO(name);
    CHECK(std::string(toString(kind)) == name);
    REQUIRE(parse(name).has_value());
    CHECK(*parse(name) == kind);
    const auto back = fromMsg(toMsg(kind));
    REQUIRE(back.has_value());
    CHECK(*back == kind);
    names.insert(name);
  }
  CHECK(names.size() == N); // no name twice
}

} // namespace

TEST_CASE("fault kinds: every kind round-trips name <-> enumerator <-> IDL, others are refused", "[kinds]") {
  checkRoundTrips(kFaultKinds, parseFaultKind);
  // The names the launcher and the report use (scripts/run_swarm.sh, report.json).
  CHECK(faultKindNames() == "kill, restart, kill-planner, restart-planner, kill-world, pause, resume, crash");
  CHECK(toMsg(FaultKind::KillWorld) == swarmnet_msg_FAULT_KILL_WORLD);
  CHECK(toMsg(FaultKind::Crash) == swarmnet_msg_FAULT_CRASH);
  CHECK_FALSE(parseFaultKind("nonsense").has_value());
  CHECK_FALSE(parseFaultKind("").has_value());
  CHECK_FALSE(parseFaultKind("Kill").has_value()); // names are exact: no case folding
  CHECK_FALSE(parseFaultKind("kill ").has_value());
  // A value past the list (a newer or a rogue writer) is not a kind.
  CHECK_FALSE(fromMsg(static_cast<swarmnet_msg_FaultKind>(kFaultKinds.size())).has_value());
  CHECK_FALSE(fromMsg(static_cast<swarmnet_msg_FaultKind>(-1)).has_value());
}

TEST_CASE("hit kinds: every kind round-trips name <-> enumerator <-> IDL, others are refused", "[kinds]") {
  checkRoundTrips(kHitKinds, parseHitKind);
  CHECK(hitKindNames() == "threat_entry, collision");
  CHECK(toMsg(HitKind::ThreatEntry) == swarmnet_msg_HIT_THREAT_ENTRY);
  CHECK(toMsg(HitKind::Collision) == swarmnet_msg_HIT_COLLISION);
  CHECK_FALSE(parseHitKind("threat-entry").has_value());
  CHECK_FALSE(parseHitKind("").has_value());
  CHECK_FALSE(fromMsg(static_cast<swarmnet_msg_HitKind>(kHitKinds.size())).has_value());
  CHECK_FALSE(fromMsg(static_cast<swarmnet_msg_HitKind>(-1)).has_value());
}
