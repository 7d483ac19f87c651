// The parameter tables (swarmnet/params.hpp: behavior_params.def, world_params.def,
// planner_params.def, radio_params.def): every key of every table goes through toYaml and the
// parser, and through the mission message, exactly; each range is enforced naming its key; the
// docs hold the tables as the code makes them.
#include "swarmnet/convert.hpp"
#include "swarmnet/params.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/tools/scenario_gen.hpp"

#include "read_text.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

using Catch::Matchers::Contains;
using swarmnet::Scenario;
using swarmnet::SettingSpec;

using swarmnet::test::readText;

namespace {

Scenario base() { return swarmnet::loadScenarioFile(SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml"); }

/// A value for `row` that differs from the default `d` and lies in the row's range: for an
/// interval, 37 % of the way in; for a half-line, 1.5 d + 0.25; the other flag or choice; d + 1
/// for a whole number.
template <class S>
void setOther(const SettingSpec<S>& row, const S& d, S& out) {
  std::visit(
      [&](auto member) {
        using T = std::decay_t<decltype(d.*member)>;
        if constexpr (std::is_same_v<T, double>) {
          const auto& r = row.range;
          const double v = std::isinf(r.hi) || std::isinf(r.lo) ? 1.5 * (d.*member) + 0.25 : r.lo + 0.37 * (r.hi - r.lo);
          out.*member = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          out.*member = !(d.*member);
        } else if constexpr (std::is_integral_v<T>) {
          out.*member = d.*member + 1;
        } else {
          for (const auto& c : swarmnet::param::choices(T{})) {
            if (c.value != d.*member) {
              out.*member = c.value;
              break;
            }
          }
        }
      },
      row.member);
}

template <class S>
void checkAllSame(const std::string& group, const std::vector<SettingSpec<S>>& table, const S& want, const S& got) {
  for (const auto& row : table) {
    INFO(group << "." << row.yaml_key << ": want " << swarmnet::settingText(row, want) << ", got "
                << swarmnet::settingText(row, got));
    CHECK(swarmnet::sameSetting(row, want, got));
  }
}

template <class S>
void checkAllDiffer(const std::vector<SettingSpec<S>>& table, const S& a, const S& b) {
  for (const auto& row : table) {
    INFO(row.yaml_key);
    CHECK_FALSE(swarmnet::sameSetting(row, a, b));
  }
}


/// Each numeric row of `table` set just outside its range (in a scenario whose radio uses every
/// row) is refused by validateScenario, which a mission received over DDS goes through too,
/// naming the key and the range. radio.range is left out: its rule depends on the model
/// (checked first, tested in test_scenario.cpp).
template <class S>
void refuseOutside(const std::string& group, const std::vector<SettingSpec<S>>& table, S Scenario::*field) {
  for (const auto& row : table) {
    const auto* member = std::get_if<double S::*>(&row.member);
    const auto& r = row.range;
    if (member == nullptr || (std::isinf(r.lo) && std::isinf(r.hi)) || group + "." + row.yaml_key == "radio.range") {
      continue;
    }
    const double v = std::isinf(r.hi) ? (r.lo_open ? r.lo : r.lo - 1.0) : (r.hi_open ? r.hi : r.hi + 0.5);
    if (row.presence.kind == swarmnet::param::Presence::Unset && v == 0.0) {
      continue; // 0 is "unset", allowed
    }
    const std::string key = group + "." + row.yaml_key;
    INFO(key << " = " << v);
    Scenario s = base();
    s.radio.model = swarmnet::RadioModel::LogDistance;
    s.radio.range = 30.0;
    s.radio.hold_ticks = 3;
    (s.*field).*(*member) = v;
    CHECK_THROWS_WITH(swarmnet::validateScenario(s), Contains("key '" + key + "': ") && Contains(r.text()));
    const swarmnet::MissionMessage message(s, 3);
    CHECK_THROWS_WITH(swarmnet::scenarioFromMission(message.msg()),
                      Contains("mission topic: key '" + key + "': ") && Contains(r.text()));
  }
}

} // namespace

TEST_CASE("every key of every parameter table goes toYaml -> parser -> mission -> scenario exactly", "[params]") {
  const Scenario paper = base();
  Scenario s = paper;
  const Scenario defaults_holder;
  for (const auto& row : swarmnet::worldParamTable()) {
    setOther(row, paper.world, s.world);
  }
  for (const auto& row : swarmnet::plannerParamTable()) {
    setOther(row, defaults_holder.planner, s.planner);
  }
  for (const auto& row : swarmnet::radioParamTable()) {
    setOther(row, defaults_holder.radio, s.radio);
  }
  for (const auto& row : swarmnet::behaviorParamTable()) {
    const double v = paper.behavior.*row.member;
    s.behavior.*row.member = row.bound == swarmnet::Bound::Flag       ? 1.0 - v
                             : row.bound == swarmnet::Bound::Fraction ? 0.5 * v
                                                                      : 1.5 * v + 0.25;
  }
  s.warnings.clear();
  REQUIRE_NOTHROW(swarmnet::validateScenario(s)); // the values chosen are valid together
  // Each value really differs from the default, so that a key the writer leaves out is caught.
  checkAllDiffer(swarmnet::worldParamTable(), paper.world, s.world);
  checkAllDiffer(swarmnet::plannerParamTable(), defaults_holder.planner, s.planner);
  checkAllDiffer(swarmnet::radioParamTable(), defaults_holder.radio, s.radio);

  const std::string text = swarmnet::tools::toYaml(s, "round trip");
  const Scenario back = swarmnet::parseScenario(text, "back.yaml");
  INFO(text);
  checkAllSame("world", swarmnet::worldParamTable(), s.world, back.world);
  checkAllSame("planner", swarmnet::plannerParamTable(), s.planner, back.planner);
  checkAllSame("radio", swarmnet::radioParamTable(), s.radio, back.radio);
  for (const auto& row : swarmnet::behaviorParamTable()) {
    INFO("behavior." << row.yaml_key);
    CHECK(back.behavior.*row.member == s.behavior.*row.member);
  }
  CHECK(swarmnet::tools::toYaml(back, "round trip") == text);

  // And over the wire: the mission message carries every row.
  const swarmnet::MissionMessage message(back, 11);
  const Scenario wire = swarmnet::scenarioFromMission(message.msg());
  checkAllSame("world", swarmnet::worldParamTable(), s.world, wire.world);
  checkAllSame("planner", swarmnet::plannerParamTable(), s.planner, wire.planner);
  checkAllSame("radio", swarmnet::radioParamTable(), s.radio, wire.radio);
}

TEST_CASE("the default values go toYaml -> parser exactly, an unset length scale left out", "[params]") {
  const Scenario paper = base();
  const std::string text = swarmnet::tools::toYaml(paper, "");
  CHECK(text.find("length_scale") == std::string::npos); // 0: the mean threat radius, the key left out
  CHECK(text.find("radio:") == std::string::npos);       // the default radio: no block
  const Scenario back = swarmnet::parseScenario(text, "back.yaml");
  checkAllSame("world", swarmnet::worldParamTable(), paper.world, back.world);
  checkAllSame("planner", swarmnet::plannerParamTable(), paper.planner, back.planner);
  checkAllSame("radio", swarmnet::radioParamTable(), paper.radio, back.radio);
}

TEST_CASE("the settings tables: one documented row per key, ranges enforced naming the key", "[params]") {
  std::set<std::string> keys;
  auto rows = [&](const std::string& group, const auto& table) {
    for (const auto& row : table) {
      INFO(group << "." << row.yaml_key);
      CHECK(keys.insert(group + "." + row.yaml_key).second);
      CHECK(std::string(row.unit) != "");
      CHECK(std::string(row.doc) != "");
    }
  };
  rows("world", swarmnet::worldParamTable());
  rows("planner", swarmnet::plannerParamTable());
  rows("radio", swarmnet::radioParamTable());
  CHECK(keys.size() == 4 + 6 + 8);

  // Each numeric row just outside its range is refused, naming the key (refuseOutside).
  refuseOutside("world", swarmnet::worldParamTable(), &Scenario::world);
  refuseOutside("planner", swarmnet::plannerParamTable(), &Scenario::planner);
  refuseOutside("radio", swarmnet::radioParamTable(), &Scenario::radio);

  // A whole number above its range; an enumeration's name it does not know; a flag not true/false.
  const std::string good = "threats: []\ntarget: [100, 100]\nuavs: [[0, 0], [5, 0]]\n";
  const std::string world = "world: {dt: 0.05, duration: 60, collision_radius: 1, target_radius: 15}\n";
  auto errorOf = [&](const std::string& extra) {
    try {
      swarmnet::parseScenario(good + (extra.rfind("world:", 0) == 0 ? "" : world) + extra, "bad.yaml");
    } catch (const swarmnet::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(errorOf("radio: {model: disc, range: 5, hold_ticks: 101}\n"),
             Contains("key 'radio.hold_ticks': must be at most 100 [ticks], got 101"));
  CHECK_THAT(errorOf("planner: {cost: cheap}\n"), Contains("key 'planner.cost': expected 'paper' or 'safe', got 'cheap'"));
  CHECK_THAT(errorOf("radio: {model: mesh}\n"),
             Contains("key 'radio.model': expected 'perfect', 'disc' or 'log_distance', got 'mesh'"));
  CHECK_THAT(errorOf("planner: {replan: yes}\n"), Contains("key 'planner.replan': expected true or false, got 'yes'"));
  CHECK_THAT(errorOf("world: {dt: 0.05, duration: 60, collision_radius: 1}\n"), Contains("key 'world.target_radius': missing"));
}

TEST_CASE("ranges say what they are", "[params]") {
  using namespace swarmnet::param;
  CHECK(positive.text() == "> 0");
  CHECK(nonNegative.text() == ">= 0");
  CHECK(closed(0, 1).text() == "[0, 1]");
  CHECK(leftOpen(0, 10).text() == "(0, 10]");
  CHECK(rightOpen(0, 1).text() == "[0, 1)");
  CHECK(positive.must("m") == "must be a finite number > 0");
  CHECK(leftOpen(0, 20).must("dB") == "must lie in (0, 20] [dB]");
  CHECK(closed(0, 1).must("-") == "must lie in [0, 1]");
  CHECK_FALSE(positive.contains(0.0));
  CHECK(nonNegative.contains(0.0));
  CHECK_FALSE(rightOpen(0, 1).contains(1.0));
  CHECK(leftOpen(0, 10).contains(10.0));
  CHECK_FALSE(closed(0, 1).contains(std::nan("")));
  CHECK_FALSE(nonNegative.contains(std::numeric_limits<double>::infinity()));
  CHECK(swarmnet::shortestNumber(0.05) == "0.05");
  CHECK(swarmnet::shortestNumber(-0.0) == "0");
  CHECK(swarmnet::shortestNumber(1e-05) == "1e-05");
}

TEST_CASE("docs/running.md holds every parameter table as the code makes it", "[params][docs]") {
  const std::string docs = readText(SWARMNET_SOURCE_DIR "/docs/running.md");
  CHECK_THAT(docs, Contains(swarmnet::describeSettings("world", swarmnet::worldParamTable())));
  CHECK_THAT(docs, Contains(swarmnet::describeSettings("planner", swarmnet::plannerParamTable())));
  CHECK_THAT(docs, Contains(swarmnet::describeSettings("radio", swarmnet::radioParamTable())));
  CHECK_THAT(docs, Contains(swarmnet::describeBehaviorParams()));
}
