#include "swarmnet/scenario.hpp"

#include "swarmnet/convert.hpp"
#include "swarmnet/params.hpp"

#include <catch2/catch.hpp>


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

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

using KeyValues = std::vector<std::pair<std::string, std::string>>;

/// A YAML flow mapping of (key, value text) pairs, dotted keys nested: {d: 1, weights: {path: 2}}.
std::string flowMapping(const KeyValues& kv) {
  std::string out;
  std::vector<std::string> groups; // nested mappings, in order of first appearance
  std::map<std::string, KeyValues> nested;
  for (const auto& [key, value] : kv) {
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      out += (out.empty() ? "" : ", ") + key + ": " + value;
    } else {
      const auto group = key.substr(0, dot);
      if (nested.count(group) == 0) {
        groups.push_back(group);
      }
      nested[group].emplace_back(key.substr(dot + 1), value);
    }
  }
  for (const auto& g : groups) {
    out += (out.empty() ? "" : ", ") + g + ": " + flowMapping(nested[g]);
  }
  return "{" + out + "}";
}

/// kGood with a `behavior:` mapping holding `kv` (keys as in the table, e.g. "weights.path").
std::string withBehavior(const KeyValues& kv) { return kGood + "behavior: " + flowMapping(kv) + "\n"; }

/// The value the round trip gives row i: distinct, exact in binary, increasing (so r > d holds);
/// a switch (Bound::Flag) off, a fraction 0.25 (in (0, 1], not its default).
double rowValue(std::size_t i) {
  switch (swarmnet::behaviorParamTable()[i].bound) {
    case swarmnet::Bound::Flag: return 0.0;
    case swarmnet::Bound::Fraction: return 0.25;
    default: return 1.5 + static_cast<double>(i);
  }
}
/// Row i's value as the file writes it.
std::string rowText(std::size_t i) {
  return swarmnet::behaviorParamTable()[i].bound == swarmnet::Bound::Flag ? std::string("false") : std::to_string(rowValue(i));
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
  CHECK(s.planner.length_scale == 0.0); // the planner's default: the mean threat radius
  CHECK(parseScenario(kGood + "planner: {length_scale: 7.5}\n", "good.yaml").planner.length_scale == 7.5);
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
  CHECK_THAT(errorOf(kGood + "planner: {length_scale: -2}\n"), Contains("planner.length_scale") && Contains("> 0") && Contains("-2"));
  CHECK_THAT(errorOf(kGood + "planner: {length_scale: 0}\n"), Contains("planner.length_scale") && Contains("> 0"));
  CHECK_THAT(errorOf(kGood + "planner: {length_scale: .nan}\n"), Contains("planner.length_scale") && Contains("finite"));
  CHECK_THAT(errorOf(kGood + "planner: {length_scale: .inf}\n"), Contains("planner.length_scale") && Contains("finite"));
  CHECK_THAT(errorOf(kGood + "planner: {length_scale: big}\n"), Contains("planner.length_scale") && Contains("number"));
  CHECK_THAT(errorOf(kGood + "behavior: {d: 30, r: 20}\n"), Contains("behavior.r"));
  CHECK_THAT(errorOf(kGood + "clock: sometimes\n"), Contains("clock"));
  CHECK_THAT(errorOf(replace(kGood, "threats:\n  - [0, 0, 10]", "threats: 3")), Contains("threats") && Contains("list"));
}

TEST_CASE("a missing file is named", "[scenario]") {
  CHECK_THROWS_WITH(swarmnet::loadScenarioFile("/nonexistent/x.yaml"), Contains("/nonexistent/x.yaml"));
}

TEST_CASE("the behaviour parameter table covers struct BehaviorParams, one documented row per member", "[scenario][params]") {
  const auto& table = swarmnet::behaviorParamTable();
  REQUIRE_FALSE(table.empty());
  // Every member of BehaviorParams is a double with a row, in member order (the order half is also
  // a static_assert in scenario.cpp). A member without a row is neither read, checked nor sent.
  CHECK(sizeof(swarmnet::BehaviorParams) == table.size() * sizeof(double));
  const swarmnet::BehaviorParams p;
  std::set<std::string> keys, members;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& row = table[i];
    INFO("row " << i << ": " << row.yaml_key);
    CHECK(reinterpret_cast<const char*>(&(p.*row.member)) - reinterpret_cast<const char*>(&p) ==
          static_cast<std::ptrdiff_t>(i * sizeof(double)));
    CHECK(std::string(row.unit) != "");
    CHECK(std::string(row.doc) != "");
    CHECK(std::string(row.yaml_key) != "");
    CHECK(keys.insert(row.yaml_key).second);        // no key twice
    CHECK(members.insert(row.member_name).second);  // no member twice
  }
  // A key is either a value or a nested mapping, never both ("weights" and "weights.path").
  for (const auto& k : keys) {
    for (const auto& other : keys) {
      CHECK_FALSE(other.rfind(k + ".", 0) == 0);
    }
  }
  // The docs text lists every row with its key.
  const std::string docs = swarmnet::describeBehaviorParams();
  for (const auto& row : table) {
    CHECK_THAT(docs, Contains("| `behavior." + std::string(row.yaml_key) + "` | " + row.unit + " | "));
  }
  CHECK_THAT(docs, Contains("| `behavior.d` | m | > 0 | 12 | "));
  CHECK_THAT(docs, Contains("| `behavior.weights.path` | - | >= 0 | 0.5 | "));
}

TEST_CASE("every behaviour parameter goes YAML -> scenario -> mission message -> scenario exactly", "[scenario][params]") {
  const auto& table = swarmnet::behaviorParamTable();
  KeyValues kv;
  for (std::size_t i = 0; i < table.size(); ++i) {
    kv.emplace_back(table[i].yaml_key, rowText(i));
  }
  const auto s = parseScenario(withBehavior(kv), "good.yaml");
  const swarmnet::MissionMessage message(s, 42);
  const auto back = swarmnet::scenarioFromMission(message.msg());
  for (std::size_t i = 0; i < table.size(); ++i) {
    INFO("behavior." << table[i].yaml_key);
    CHECK(s.behavior.*table[i].member == rowValue(i));
    CHECK(back.behavior.*table[i].member == rowValue(i));
  }
  // The planner's parameters travel too.
  const auto p = parseScenario(kGood + "planner: {k: 0.25, cost: paper, clearance: 4, length_scale: 7.5}\n", "good.yaml");
  const auto pb = swarmnet::scenarioFromMission(swarmnet::MissionMessage(p, 7).msg());
  CHECK(pb.planner.k == 0.25);
  CHECK(pb.planner.mode == swarmnet::CostMode::Paper);
  CHECK(pb.planner.clearance == 4.0);
  CHECK(pb.planner.length_scale == 7.5);
  CHECK(pb.planner.replan); // the default
  CHECK(pb.planner.replan_motion == 0.5);
  const auto q = parseScenario(kGood + "planner: {replan: false, replan_motion: 0.25}\n", "good.yaml");
  const auto qb = swarmnet::scenarioFromMission(swarmnet::MissionMessage(q, 7).msg());
  CHECK_FALSE(q.planner.replan);
  CHECK_FALSE(qb.planner.replan);
  CHECK(qb.planner.replan_motion == 0.25);
  // The IDL side by name, for two rows whose keys differ from their field names.
  CHECK(message.msg().behavior.desired_distance == s.behavior.desired_distance);
  CHECK(message.msg().behavior.w_path == s.behavior.w_path);
}

TEST_CASE("planner.replan and planner.replan_motion: bad values name their key", "[scenario][params]") {
  using Catch::Matchers::Contains;
  auto errorOfPlanner = [](const std::string& p) {
    try {
      parseScenario(kGood + "planner: " + p + "\n", "bad.yaml");
    } catch (const swarmnet::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(errorOfPlanner("{replan: maybe}"), Contains("bad.yaml") && Contains("planner.replan") && Contains("true or false"));
  CHECK_THAT(errorOfPlanner("{replan_motion: 0}"), Contains("planner.replan_motion") && Contains("(0, 10]"));
  CHECK_THAT(errorOfPlanner("{replan_motion: -1}"), Contains("planner.replan_motion"));
  CHECK_THAT(errorOfPlanner("{replan_motion: .nan}"), Contains("planner.replan_motion"));
}

TEST_CASE("a threat picture goes picture -> message -> picture exactly, unsound ones are refused", "[scenario][picture]") {
  using Catch::Matchers::Contains;
  swarmnet::SwarmPicture p;
  p.run_id = 9;
  p.version = 3;
  p.tick = 120;
  p.t = 6.0;
  p.replan_from = {-12.5, 3.25};
  p.reason = "T11 added";
  p.threats = {{1, {0.1, -0.2}, 0.0, 10.0, {0.0, 0.0}}, {11, {-25.0, -10.0}, 3.0, 8.0, {1.5, -0.5}}};
  const swarmnet::PictureMessage m(p);
  std::string why;
  const auto back = swarmnet::pictureFromMsg(m.msg(), 100, &why);
  REQUIRE(back);
  CHECK(back->run_id == 9);
  CHECK(back->version == 3);
  CHECK(back->tick == 120);
  CHECK(back->t == 6.0);
  CHECK(back->replan_from == p.replan_from);
  CHECK(back->reason == "T11 added");
  REQUIRE(back->threats.size() == 2);
  CHECK(back->threats[1].id == 11);
  CHECK(back->threats[1].base == swarmnet::Vec2(-25.0, -10.0));
  CHECK(back->threats[1].base_t == 3.0);
  CHECK(back->threats[1].velocity == swarmnet::Vec2(1.5, -0.5));
  // c(t) = base + v (t - base_t): at t = 7, (-25 + 1.5 * 4, -10 - 0.5 * 4).
  CHECK(back->discsAt(7.0)[1].center == swarmnet::Vec2(-19.0, -12.0));
  CHECK(back->discsAt(7.0)[0].center == swarmnet::Vec2(0.1, -0.2));
  CHECK(back->moving());
  auto refused = [&](const std::function<void(swarmnet::SwarmPicture&)>& spoil, std::size_t max = 100) {
    swarmnet::SwarmPicture q = p;
    spoil(q);
    const swarmnet::PictureMessage qm(q);
    std::string w;
    const bool bad = !swarmnet::pictureFromMsg(qm.msg(), max, &w);
    return bad ? w : std::string("accepted");
  };
  CHECK_THAT(refused([](auto& q) { q.version = 0; }), Contains("version 0"));
  CHECK_THAT(refused([](auto& q) { q.t = std::nan(""); }), Contains("non-finite"));
  CHECK_THAT(refused([](auto& q) { q.replan_from.x() = INFINITY; }), Contains("non-finite"));
  CHECK_THAT(refused([](auto& q) { q.threats[1].radius = 0.0; }), Contains("threat 11") && Contains("radius"));
  CHECK_THAT(refused([](auto& q) { q.threats[0].velocity.y() = std::nan(""); }), Contains("threat 1 "));
  CHECK_THAT(refused([](auto& q) { std::swap(q.threats[0], q.threats[1]); }), Contains("not ascending"));
  CHECK_THAT(refused([](auto& q) { q.threats[1].velocity = {1e308, 0}; q.threats[1].base_t = -1e10; }), Contains("out of range"));
  CHECK_THAT(refused([](auto&) {}, 1), Contains("2 threats"));
}

TEST_CASE("every behaviour parameter's bound is enforced, naming its key", "[scenario][params]") {
  for (const auto& row : swarmnet::behaviorParamTable()) {
    const std::string key = std::string("behavior.") + row.yaml_key;
    if (row.bound == swarmnet::Bound::Flag || row.bound == swarmnet::Bound::Fraction) {
      continue; // the next test case
    }
    const bool positive = row.bound == swarmnet::Bound::Positive;
    const std::string must = std::string("must be a finite number ") + (positive ? "> 0" : ">= 0") + ", got ";
    INFO(key);
    CHECK(errorOf(withBehavior({{row.yaml_key, "-1"}})) == "bad.yaml: key '" + key + "': " + must + "-1.000000");
    if (positive) {
      CHECK(errorOf(withBehavior({{row.yaml_key, "0"}})) == "bad.yaml: key '" + key + "': " + must + "0.000000");
    } else {
      CHECK(errorOf(withBehavior({{row.yaml_key, "0"}})) == "");
    }
    CHECK_THAT(errorOf(withBehavior({{row.yaml_key, ".nan"}})),
               Contains("bad.yaml:") && Contains(": key '" + key + "': must be a finite number, got '.nan'"));
    CHECK_THAT(errorOf(withBehavior({{row.yaml_key, "fast"}})),
               Contains(": key '" + key + "': expected a number, got 'fast'"));
    // The same check on a mission received over DDS.
    auto s = parseScenario(kGood, "good.yaml");
    s.behavior.*row.member = -1.0;
    const swarmnet::MissionMessage message(s, 1);
    CHECK_THROWS_WITH(swarmnet::scenarioFromMission(message.msg()),
                      "mission topic: key '" + key + "': " + must + "-1.000000");
  }
}

TEST_CASE("a switch and a fraction among the behaviour parameters, their bounds enforced naming the key", "[scenario][params]") {
  const auto& table = swarmnet::behaviorParamTable();
  std::size_t flags = 0, fractions = 0;
  for (const auto& row : table) {
    const std::string key = std::string("behavior.") + row.yaml_key;
    INFO(key);
    auto s = parseScenario(kGood, "good.yaml");
    if (row.bound == swarmnet::Bound::Flag) {
      ++flags;
      CHECK(parseScenario(withBehavior({{row.yaml_key, "false"}}), "good.yaml").behavior.*row.member == 0.0);
      CHECK(parseScenario(withBehavior({{row.yaml_key, "true"}}), "good.yaml").behavior.*row.member == 1.0);
      CHECK_THAT(errorOf(withBehavior({{row.yaml_key, "1"}})),
                 Contains("bad.yaml:") && Contains(": key '" + key + "': expected true or false, got '1'"));
      s.behavior.*row.member = 0.5;
      const swarmnet::MissionMessage message(s, 1);
      CHECK_THROWS_WITH(swarmnet::scenarioFromMission(message.msg()),
                        "mission topic: key '" + key + "': must be true (1) or false (0), got 0.500000");
    } else if (row.bound == swarmnet::Bound::Fraction) {
      ++fractions;
      CHECK(errorOf(withBehavior({{row.yaml_key, "1"}})) == "");
      CHECK(errorOf(withBehavior({{row.yaml_key, "0"}})) == "bad.yaml: key '" + key + "': must lie in (0, 1], got 0.000000");
      CHECK(errorOf(withBehavior({{row.yaml_key, "1.5"}})) == "bad.yaml: key '" + key + "': must lie in (0, 1], got 1.500000");
      s.behavior.*row.member = 2.0;
      const swarmnet::MissionMessage message(s, 1);
      CHECK_THROWS_WITH(swarmnet::scenarioFromMission(message.msg()), "mission topic: key '" + key + "': must lie in (0, 1], got 2.000000");
    }
  }
  CHECK(flags == 1);     // behavior.safety
  CHECK(fractions == 1); // behavior.safety_gain
  const swarmnet::BehaviorParams defaults;
  CHECK(defaults.safety == 1.0); // on by default
  CHECK_THAT(swarmnet::describeBehaviorParams(), Contains("| `behavior.safety` | - | true, false | true | "));
}

TEST_CASE("unknown behaviour keys list the table's keys of that mapping alphabetically", "[scenario][params]") {
  std::set<std::string> top, weights;
  for (const auto& row : swarmnet::behaviorParamTable()) {
    const std::string key = row.yaml_key;
    top.insert(key.substr(0, key.find('.')));
    if (key.rfind("weights.", 0) == 0) {
      weights.insert(key.substr(8));
    }
  }
  auto list = [](const std::set<std::string>& keys) {
    std::string out;
    for (const auto& k : keys) {
      out += (out.empty() ? "" : ", ") + k;
    }
    return out;
  };
  CHECK_THAT(errorOf(withBehavior({{"bogus", "1"}})),
             Contains(": key 'behavior.bogus': unknown key (allowed: " + list(top) + ")"));
  CHECK_THAT(errorOf(withBehavior({{"weights.bogus", "1"}})),
             Contains(": key 'behavior.weights.bogus': unknown key (allowed: " + list(weights) + ")"));
  CHECK_THAT(errorOf(kGood + "behavior: {weights: 3}\n"), Contains(": key 'behavior.weights': expected a mapping"));
  // The keys scenario files use, spelt out once: the table must not lose or rename one.
  for (const char* k : {"avoid_distance", "avoid_horizon", "d", "l", "max_accel", "max_speed", "migration_lookahead",
                        "path_lookahead", "path_predict_time", "path_radius", "r", "response_time", "safety", "safety_gain",
                        "safety_threat_margin", "safety_uav_margin", "separation_brake_accel", "separation_gain", "separation_radius", "separation_stop", "settle_gain", "settle_margin",
                        "threat_gain", "threat_push_max", "v", "weights"}) {
    CHECK(top.count(k) == 1);
  }
  for (const char* k : {"migration", "neighbour", "path", "separation", "settle", "threat"}) {
    CHECK(weights.count(k) == 1);
  }
  CHECK(errorOf(kGood + "behavior: {d: 30, r: 20}\n") ==
        "bad.yaml: key 'behavior.r': the sense radius must be larger than behavior.d");
}

TEST_CASE("threat events: add, remove and move parse with ids in list order", "[scenario][events]") {
  using Kind = swarmnet::ThreatEvent::Kind;
  const auto s = parseScenario(kGood + R"(events:
  - {t: 0, move_threat: {id: 1, velocity: [0, 2.5]}}
  - {t: 5, add_threat: [40, 5, 6]}
  - {t: 5, add_threat: [60, -5, 4]}
  - {t: 9.5, remove_threat: 2}
  - {t: 12, move_threat: {id: 3, velocity: [-1, 0]}}
)", "good.yaml");
  REQUIRE(s.events.size() == 5);
  CHECK(s.events[0].kind == Kind::Move);
  CHECK(s.events[0].id == 1);
  CHECK(s.events[0].velocity == swarmnet::Vec2(0, 2.5));
  CHECK(s.events[1].kind == Kind::Add);
  CHECK(s.events[1].id == 2); // after the scenario's one threat
  CHECK(s.events[1].threat.center == swarmnet::Vec2(40, 5));
  CHECK(s.events[1].threat.radius == 6);
  CHECK(s.events[2].id == 3);
  CHECK(s.events[3].kind == Kind::Remove);
  CHECK(s.events[3].id == 2);
  CHECK(s.events[3].t == 9.5);
  CHECK(s.events[4].id == 3);
  CHECK(parseScenario(kGood, "good.yaml").events.empty());
}

TEST_CASE("bad threat events are rejected naming the event and the problem", "[scenario][events]") {
  auto ev = [](const std::string& list) { return errorOf(kGood + "events:\n" + list); };
  CHECK_THAT(ev("  - {add_threat: [1, 2, 3]}\n"), Contains("events[0].t") && Contains("missing"));
  CHECK_THAT(ev("  - {t: -1, add_threat: [40, 2, 3]}\n"), Contains("events[0].t") && Contains(">= 0"));
  CHECK_THAT(ev("  - {t: 1}\n"), Contains("events[0]") && Contains("exactly one of"));
  CHECK_THAT(ev("  - {t: 1, add_threat: [40, 2, 3], remove_threat: 1}\n"), Contains("events[0]") && Contains("exactly one of"));
  CHECK_THAT(ev("  - {t: 1, spawn: [1, 2, 3]}\n"), Contains("events[0].spawn") && Contains("unknown key"));
  CHECK_THAT(ev("  - {t: 1, add_threat: [40, 2]}\n"), Contains("events[0].add_threat") && Contains("[x, y, radius]"));
  CHECK_THAT(ev("  - {t: 1, add_threat: [40, 2, 0]}\n"), Contains("events[0].add_threat[2]") && Contains("> 0"));
  CHECK_THAT(ev("  - {t: 1, add_threat: [98, 0, 5]}\n"), Contains("events[0].add_threat") && Contains("target lies inside"));
  CHECK_THAT(ev("  - {t: 1, remove_threat: 2}\n"), Contains("events[0].remove_threat") && Contains("no threat 2"));
  CHECK_THAT(ev("  - {t: 1, remove_threat: 0}\n"), Contains("events[0].remove_threat") && Contains("threat id"));
  CHECK_THAT(ev("  - {t: 1, remove_threat: 1.5}\n"), Contains("events[0].remove_threat") && Contains("threat id"));
  CHECK_THAT(ev("  - {t: 1, remove_threat: 1}\n  - {t: 2, remove_threat: 1}\n"),
             Contains("events[1].remove_threat") && Contains("was removed"));
  CHECK_THAT(ev("  - {t: 1, remove_threat: 1}\n  - {t: 2, move_threat: {id: 1, velocity: [1, 0]}}\n"),
             Contains("events[1].move_threat") && Contains("was removed"));
  CHECK_THAT(ev("  - {t: 2, add_threat: [40, 2, 3]}\n  - {t: 1, remove_threat: 2}\n"),
             Contains("events[1].t") && Contains("time order"));
  CHECK_THAT(ev("  - {t: 1, move_threat: {id: 1}}\n"), Contains("events[0].move_threat.velocity") && Contains("missing"));
  CHECK_THAT(ev("  - {t: 1, move_threat: {id: 1, velocity: [.nan, 0]}}\n"), Contains("events[0].move_threat.velocity"));
  CHECK_THAT(ev("  - {t: 1, move_threat: {id: 1, velocity: [1, 0], speed: 3}}\n"), Contains("speed") && Contains("unknown key"));
  CHECK_THAT(ev("  - {t: 1, move_threat: [1, 0]}\n"), Contains("events[0].move_threat") && Contains("{id: ID"));
  CHECK_THAT(errorOf(kGood + "events: {t: 1}\n"), Contains("events") && Contains("expected a list"));
  // One after the duration is allowed, with a warning.
  const auto s = parseScenario(kGood + "events:\n  - {t: 100, remove_threat: 1}\n", "good.yaml");
  bool told = false;
  for (const auto& w : s.warnings) {
    told = told || (w.find("events[0]") != std::string::npos && w.find("never happens") != std::string::npos);
  }
  CHECK(told);
}

TEST_CASE("the plain threats block is read as yaml-cpp reads it", "[scenario]") {
  // The same threats written plainly (the fast reader) and as nested block lists (yaml-cpp).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  std::string plain = "world: {dt: 0.05, duration: 60, collision_radius: 1, target_radius: 15}\nthreats:   # a comment\n";
  std::string nested = "world: {dt: 0.05, duration: 60, collision_radius: 1, target_radius: 15}\nthreats:\n";
  const std::vector<std::string> forms = {"%.17g", "%.3f", "%.6e", "%.0f", "%.2E"};
  for (int i = 0; i < 200; ++i) {
    char x[64], y[64], r[64];
    const std::string& f = forms[i % forms.size()];
    std::snprintf(x, sizeof x, f.c_str(), u(rng) + 3e4);
    std::snprintf(y, sizeof y, f.c_str(), u(rng) + 3e4);
    std::snprintf(r, sizeof r, "%.1f", 1.0 + std::fabs(u(rng)) / 1e3);
    plain += std::string(i % 7 == 0 ? "\n  # between items\n" : "") + "  - [" + x + ", " + y + (i % 3 == 0 ? " ,  " : ", ") +
             r + "]" + (i % 5 == 0 ? "   # T" + std::to_string(i + 1) : "") + "\n";
    nested += std::string("  - - ") + x + "\n    - " + y + "\n    - " + r + "\n";
  }
  const std::string rest = "target: [0, 0]\nuavs:\n  - [-50, 0]\n";
  const auto a = parseScenario(plain + rest, "plain.yaml");
  const auto b = parseScenario(nested + rest, "nested.yaml");
  REQUIRE(a.threats.size() == 200);
  REQUIRE(b.threats.size() == 200);
  for (std::size_t i = 0; i < a.threats.size(); ++i) {
    CHECK(a.threats[i].center == b.threats[i].center); // bit for bit
    CHECK(a.threats[i].radius == b.threats[i].radius);
  }
  // Errors after the block still name their line; a bad item names its key.
  const std::string bad = plain + "target: [0, 0]\nuavs:\n  - [-50, zero]\n";
  const int line = static_cast<int>(std::count(bad.begin(), bad.end(), '\n'));
  CHECK_THAT(errorOf(bad), Contains(":" + std::to_string(line) + ": key 'uavs[0][1]'"));
  CHECK_THAT(errorOf(replace(kGood, "[0, 0, 10]", "[0, 0, -10]")), Contains("threats[0][2]") && Contains("> 0"));
  // Not plain (a tab, a flow list, odd indentation, an item of another shape): yaml-cpp decides.
  CHECK(parseScenario(replace(kGood, "threats:\n  - [0, 0, 10]", "threats: [[0, 0, 10]]"), "f.yaml").threats.size() == 1);
  CHECK(parseScenario(replace(kGood, "  - [0, 0, 10]", "  - [0, 0, 10]\n  - [0, 40, 5]"), "f.yaml").threats.size() == 2);
  CHECK_THAT(errorOf(replace(kGood, "  - [0, 0, 10]", "  - [0, 0, 10]\n   - [0, 40, 5]")), Contains("bad.yaml"));
  CHECK_THAT(errorOf(replace(kGood, "  - [0, 0, 10]", "  - [0, 0]")), Contains("threats[0]") && Contains("[x, y, radius]"));
  CHECK_THAT(errorOf(replace(kGood, "  - [0, 0, 10]", "  - [0, 0, .nan]")), Contains("threats[0][2]") && Contains("finite"));
  CHECK_THAT(errorOf(replace(kGood, "threats:\n", "threats:\nthreats:\n")), Contains("threats"));
  // Out of range: left to yaml-cpp, the same outcome either way (1e400: an error; 1e-400: 0).
  for (const char* big : {"1e400", "-1e400", "1e-400"}) {
    INFO(big);
    const std::string t = replace(kGood, "[0, 0, 10]", std::string("[") + big + ", 0, 10]");
    const std::string nested = replace(kGood, "  - [0, 0, 10]", std::string("  - - ") + big + "\n    - 0\n    - 10");
    CHECK(errorOf(t) == errorOf(nested));
    if (errorOf(t).empty()) {
      CHECK(parseScenario(t, "bad.yaml").threats[0].center == parseScenario(nested, "bad.yaml").threats[0].center);
    }
  }
}

TEST_CASE("radio: a disc block parses with all its values", "[scenario][radio]") {
  const auto s = parseScenario(kGood + "radio: {model: disc, range: 40.5, loss: 0.125, latency_ticks: 2, seed: "
                                       "18446744073709551615, path_loss_exponent: 3, shadowing_db: 6, hold_ticks: 5}\n",
                               "good.yaml");
  CHECK(s.radio.model == swarmnet::RadioModel::Disc);
  CHECK(s.radio.range == 40.5);
  CHECK(s.radio.loss == 0.125);
  CHECK(s.radio.latency_ticks == 2);
  CHECK(s.radio.seed == 18446744073709551615ULL); // all 64 bits, not through a double
  CHECK(s.radio.path_loss_exponent == 3.0);
  CHECK(s.radio.shadowing_db == 6.0);
  CHECK(s.radio.hold_ticks == 5);
  const auto l = parseScenario(kGood + "radio:\n  model: log_distance\n  range: 30\n  path_loss_exponent: 2\n"
                                       "  shadowing_db: 20\n  seed: 1e3\n",
                               "good.yaml");
  CHECK(l.radio.model == swarmnet::RadioModel::LogDistance);
  CHECK(l.radio.range == 30.0);
  CHECK(l.radio.path_loss_exponent == 2.0);
  CHECK(l.radio.shadowing_db == 20.0);
  CHECK(l.radio.seed == 1000);
  CHECK(std::string(swarmnet::toString(swarmnet::RadioModel::Perfect)) == "perfect");
  CHECK(std::string(swarmnet::toString(swarmnet::RadioModel::Disc)) == "disc");
  CHECK(std::string(swarmnet::toString(swarmnet::RadioModel::LogDistance)) == "log_distance");
}

TEST_CASE("radio: defaults, hold_ticks by model", "[scenario][radio]") {
  const swarmnet::RadioParams none;
  const auto s = parseScenario(kGood, "good.yaml"); // no radio key: the perfect radio
  CHECK(s.radio.model == swarmnet::RadioModel::Perfect);
  CHECK(s.radio.range == 0.0);
  CHECK(s.radio.loss == 0.0);
  CHECK(s.radio.latency_ticks == 0);
  CHECK(s.radio.seed == 1);
  CHECK(s.radio.hold_ticks == 0);
  CHECK(parseScenario(kGood + "radio: {model: perfect}\n", "good.yaml").radio.hold_ticks == 0);
  CHECK(parseScenario(kGood + "radio: {seed: 4}\n", "good.yaml").radio.hold_ticks == 0); // perfect by default
  CHECK(parseScenario(kGood + "radio: {model: perfect, hold_ticks: 2}\n", "good.yaml").radio.hold_ticks == 2);
  // The perfect radio takes explicit zeros (what toYaml writes when another key is set).
  CHECK_NOTHROW(parseScenario(kGood + "radio: {model: perfect, range: 0, loss: 0, latency_ticks: 0}\n", "good.yaml"));
  const auto d = parseScenario(kGood + "radio: {model: disc, range: 20}\n", "good.yaml");
  CHECK(d.radio.hold_ticks == 3); // the parsed scenario holds the effective value
  CHECK(d.radio.loss == 0.0);
  CHECK(d.radio.latency_ticks == 0);
  CHECK(d.radio.seed == none.seed);
  CHECK(d.radio.path_loss_exponent == none.path_loss_exponent);
  CHECK(d.radio.shadowing_db == none.shadowing_db);
  CHECK(parseScenario(kGood + "radio: {model: disc, range: 20, hold_ticks: 0}\n", "good.yaml").radio.hold_ticks == 0);
  const auto l = parseScenario(kGood + "radio: {model: log_distance, range: 20}\n", "good.yaml");
  CHECK(l.radio.hold_ticks == 3);
  CHECK(l.radio.path_loss_exponent == 2.7);
  CHECK(l.radio.shadowing_db == 4.0);
}

TEST_CASE("radio: bad values are rejected naming radio.<key>", "[scenario][radio]") {
  auto errorOfRadio = [](const std::string& r) { return errorOf(kGood + "radio: " + r + "\n"); };
  CHECK_THAT(errorOfRadio("{model: mesh}"), Contains("bad.yaml") && Contains("radio.model") && Contains("mesh") &&
                                                Contains("log_distance"));
  CHECK_THAT(errorOfRadio("{model: disc, ranje: 5}"), Contains("radio.ranje") && Contains("unknown key"));
  CHECK_THAT(errorOfRadio("3"), Contains("radio") && Contains("mapping"));
  // The perfect radio: no range, loss or latency (its range is the behaviours' reach).
  CHECK_THAT(errorOfRadio("{range: 40}"), Contains("radio.range") && Contains("perfect radio has no range") &&
                                              Contains("use model: disc"));
  CHECK_THAT(errorOfRadio("{model: perfect, loss: 0.1}"), Contains("radio.loss") && Contains("perfect"));
  CHECK_THAT(errorOfRadio("{model: perfect, latency_ticks: 1}"),
             Contains("radio.latency_ticks") && Contains("perfect"));
  // Disc and log-distance need a range.
  CHECK_THAT(errorOfRadio("{model: disc}"), Contains("radio.range") && Contains("> 0"));
  CHECK_THAT(errorOfRadio("{model: disc, range: 0}"), Contains("radio.range") && Contains("> 0"));
  CHECK_THAT(errorOfRadio("{model: disc, range: -5}"), Contains("radio.range") && Contains("> 0"));
  CHECK_THAT(errorOfRadio("{model: disc, range: .inf}"), Contains("radio.range") && Contains("finite"));
  CHECK_THAT(errorOfRadio("{model: disc, range: far}"), Contains("radio.range") && Contains("number"));
  CHECK_THAT(errorOfRadio("{model: log_distance}"), Contains("radio.range") && Contains("> 0"));
  // loss in [0, 1).
  CHECK_THAT(errorOfRadio("{model: disc, range: 5, loss: 1}"), Contains("radio.loss") && Contains("[0, 1)"));
  CHECK_THAT(errorOfRadio("{model: disc, range: 5, loss: -0.1}"), Contains("radio.loss") && Contains("[0, 1)"));
  CHECK_THAT(errorOfRadio("{model: disc, range: 5, loss: .nan}"), Contains("radio.loss") && Contains("finite"));
  CHECK_NOTHROW(parseScenario(kGood + "radio: {model: disc, range: 5, loss: 0.999}\n", "good.yaml"));
  // Log-distance: n in [1, 6], sigma in (0, 20].
  const std::string ld = "{model: log_distance, range: 20, ";
  CHECK_THAT(errorOfRadio(ld + "path_loss_exponent: 0.5}"), Contains("radio.path_loss_exponent") && Contains("[1, 6]"));
  CHECK_THAT(errorOfRadio(ld + "path_loss_exponent: 6.5}"), Contains("radio.path_loss_exponent") && Contains("[1, 6]"));
  CHECK_THAT(errorOfRadio(ld + "shadowing_db: 0}"), Contains("radio.shadowing_db") && Contains("(0, 20]"));
  CHECK_THAT(errorOfRadio(ld + "shadowing_db: 20.5}"), Contains("radio.shadowing_db") && Contains("(0, 20]"));
  CHECK_NOTHROW(parseScenario(kGood + "radio: " + ld + "path_loss_exponent: 1, shadowing_db: 0.1}\n", "good.yaml"));
  CHECK_NOTHROW(parseScenario(kGood + "radio: " + ld + "path_loss_exponent: 6}\n", "good.yaml"));
  // Whole numbers >= 0, at most 100 ticks.
  CHECK_THAT(errorOfRadio("{model: disc, range: 5, latency_ticks: 1.5}"),
             Contains("bad.yaml") && Contains("radio.latency_ticks") &&
                 Contains("expected a whole number >= 0, got 1.5"));
  CHECK_THAT(errorOfRadio("{model: disc, range: 5, latency_ticks: -1}"),
             Contains("radio.latency_ticks") && Contains("whole number >= 0") && Contains("-1"));
  const std::string d5 = "{model: disc, range: 5, ";
  CHECK_THAT(errorOfRadio(d5 + "latency_ticks: soon}"), Contains("radio.latency_ticks") && Contains("number"));
  CHECK_THAT(errorOfRadio(d5 + "latency_ticks: 101}"), Contains("radio.latency_ticks") && Contains("100"));
  CHECK_NOTHROW(parseScenario(kGood + "radio: " + d5 + "latency_ticks: 100, hold_ticks: 100}\n", "good.yaml"));
  CHECK_THAT(errorOfRadio(d5 + "hold_ticks: 101}"), Contains("radio.hold_ticks") && Contains("100"));
  CHECK_THAT(errorOfRadio(d5 + "hold_ticks: 2.5}"), Contains("radio.hold_ticks") && Contains("whole number"));
  CHECK_THAT(errorOfRadio("{model: disc, range: 5, hold_ticks: 99999999999}"), Contains("radio.hold_ticks"));
  CHECK_THAT(errorOfRadio("{seed: 0.5}"), Contains("radio.seed") && Contains("whole number"));
  CHECK_THAT(errorOfRadio("{seed: 18446744073709551616}"), Contains("radio.seed")); // 2^64
  CHECK_THAT(errorOfRadio("{seed: [1]}"), Contains("radio.seed"));
}

TEST_CASE("radio: validateScenario checks a scenario built in code (a mission) the same way", "[scenario][radio]") {
  auto s = parseScenario(kGood, "mission");
  auto errorOfValidate = [&](const swarmnet::RadioParams& r) {
    auto t = s;
    t.radio = r;
    try {
      swarmnet::validateScenario(t);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  swarmnet::RadioParams r;
  r.model = swarmnet::RadioModel::Disc;
  r.range = 10.0;
  CHECK(errorOfValidate(r).empty());
  r.range = std::nan("");
  CHECK_THAT(errorOfValidate(r), Contains("radio.range"));
  r.range = 10.0;
  r.loss = std::nan("");
  CHECK_THAT(errorOfValidate(r), Contains("radio.loss"));
  r.loss = 0.0;
  r.latency_ticks = 1000;
  CHECK_THAT(errorOfValidate(r), Contains("radio.latency_ticks"));
  r.latency_ticks = 0;
  r.model = static_cast<swarmnet::RadioModel>(7);
  CHECK_THAT(errorOfValidate(r), Contains("radio.model"));
  r = swarmnet::RadioParams{};
  r.range = std::nan(""); // NaN is not 0 either
  CHECK_THAT(errorOfValidate(r), Contains("radio.range") && Contains("perfect"));
}
