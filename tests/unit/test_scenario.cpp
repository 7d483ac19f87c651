#include "swarmnet/scenario.hpp"

#include <catch2/catch.hpp>

#include <string>

using Catch::Matchers::Contains;
using swarmnet::parseScenario;
using swarmnet::ScenarioError;

namespace {
const std::string kGood = R"(
world: {dt: 0.05, duration: 60, collision_radius: 1, target_radius: 15}
threats:
  - [0, 0, 10]
target: [100, 0]
uavs:
  - [-50, 0]
  - [-50, 10]
)";

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}
} // namespace

TEST_CASE("the paper scenario loads with its values and one warning", "[scenario]") {
  const auto s = swarmnet::loadScenarioFile(SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml");
  CHECK(s.name == "paper2012");
  REQUIRE(s.uavs.size() == 10);
  REQUIRE(s.threats.size() == 10);
  CHECK(s.uavs[0] == swarmnet::Vec2(-50, -80));
  CHECK(s.uavs[9] == swarmnet::Vec2(-77, -80));
  CHECK(s.threats[0].center == swarmnet::Vec2(-50, -80));
  CHECK(s.threats[0].radius == 15);
  CHECK(s.threats[9].center == swarmnet::Vec2(50, 50));
  CHECK(s.target == swarmnet::Vec2(90, 10));
  CHECK(s.clock == swarmnet::ClockMode::Lockstep);
  // U1 and T1 share (-50, -80): kept, and reported.
  REQUIRE(s.warnings.size() == 1);
  CHECK_THAT(s.warnings[0], Contains("UAV 1") && Contains("threat 1"));
  // The swarm's start is the centroid of the UAVs.
  CHECK(swarmnet::swarmStart(s).isApprox(swarmnet::Vec2(-80.9, -80.0), 1e-12));
}

TEST_CASE("defaults fill what the file leaves out", "[scenario]") {
  const auto s = parseScenario(kGood, "good.yaml");
  CHECK(s.name == "good");
  CHECK(s.planner.mode == swarmnet::CostMode::Safe);
  CHECK(s.behavior.desired_distance == swarmnet::BehaviorParams{}.desired_distance);
}

TEST_CASE("bad scenarios are rejected with the file, the key and the problem", "[scenario]") {
  CHECK_THAT(errorOf(replace(kGood, "dt: 0.05, ", "")), Contains("bad.yaml") && Contains("world.dt") && Contains("missing"));
  CHECK_THAT(errorOf(replace(kGood, "dt: 0.05", "dt: fast")), Contains("world.dt") && Contains("expected a number"));
  CHECK_THAT(errorOf(replace(kGood, "[0, 0, 10]", "[0, 0, -10]")), Contains("threats[0][2]") && Contains("> 0"));
  CHECK_THAT(errorOf(replace(kGood, "[0, 0, 10]", "[.nan, 0, 10]")), Contains("threats[0][0]") && Contains("finite"));
  CHECK_THAT(errorOf(replace(kGood, "[0, 0, 10]", "[0, .inf, 10]")), Contains("threats[0][1]") && Contains("finite"));
  CHECK_THAT(errorOf(replace(kGood, "  - [-50, 0]\n  - [-50, 10]\n", "")), Contains("uavs"));
  CHECK_THAT(errorOf(replace(kGood, "uavs:\n  - [-50, 0]\n  - [-50, 10]\n", "uavs: []\n")), Contains("uavs") && Contains("no UAVs"));
  CHECK_THAT(errorOf(replace(kGood, "[-50, 10]", "[-50, 0]")), Contains("uavs[1]") && Contains("duplicate"));
  CHECK_THAT(errorOf(replace(kGood, "target: [100, 0]", "target: [5, 0]")), Contains("target") && Contains("inside threat 1"));
  CHECK_THAT(errorOf("world: [unclosed"), Contains("bad.yaml") && Contains("not valid YAML"));
  CHECK_THAT(errorOf("just a string"), Contains("expected a mapping"));
  CHECK_THAT(errorOf(""), Contains("empty"));
  CHECK_THAT(errorOf(replace(kGood, "target:", "tagret: [1, 1]\ntarget:")), Contains("tagret") && Contains("unknown key"));
  CHECK_THAT(errorOf(replace(kGood, "target: [100, 0]", "target: [100]")), Contains("target") && Contains("[x, y]"));
  CHECK_THAT(errorOf(kGood + "planner: {k: 2}\n"), Contains("planner.k"));
  CHECK_THAT(errorOf(kGood + "planner: {cost: cheap}\n"), Contains("planner.cost") && Contains("cheap"));
  CHECK_THAT(errorOf(kGood + "behavior: {d: 30, r: 20}\n"), Contains("behavior.r"));
  CHECK_THAT(errorOf(kGood + "clock: sometimes\n"), Contains("clock"));
  CHECK_THAT(errorOf(replace(kGood, "threats:\n  - [0, 0, 10]", "threats: 3")), Contains("threats") && Contains("list"));
}

TEST_CASE("a missing file is named", "[scenario]") {
  CHECK_THROWS_WITH(swarmnet::loadScenarioFile("/nonexistent/x.yaml"), Contains("/nonexistent/x.yaml"));
}
