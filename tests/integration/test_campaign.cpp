// scripts/campaign.sh end to end: generated scenarios flown by the real processes, aggregated by
// swarm-campaign. Asserts the bookkeeping (entries equal the reports, the rate, the exit code),
// not that the missions succeed. Also the bad options of swarm-scenario, swarm-campaign and the script.
#include "harness.hpp"

#include "swarmnet/scenario.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace swarmnet::test;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

const std::string kBin = std::string(SWARMNET_BUILD_DIR) + "/bin/";

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) {
    ++n;
  }
  return n;
}

/// Table rows of campaign.md: lines "| <UAVs> | <seed> | ...".
std::vector<std::string> tableRows(const std::string& md) {
  std::vector<std::string> rows;
  std::istringstream in(md);
  const std::regex row(R"(^\| [0-9]+ \| [0-9]+ \| .*\|$)");
  for (std::string line; std::getline(in, line);) {
    if (std::regex_match(line, row)) {
      rows.push_back(line);
    }
  }
  return rows;
}

/// A number or null from a report, compared with the campaign's copy.
void checkSame(const json& campaign_value, const json& report_value, const std::string& what) {
  INFO(what << ": campaign " << campaign_value.dump() << ", report " << report_value.dump());
  if (report_value.is_null()) {
    CHECK(campaign_value.is_null());
  } else {
    REQUIRE(campaign_value.is_number());
    CHECK(campaign_value.get<double>() == report_value.get<double>());
  }
}

} // namespace

TEST_CASE("campaign.sh: 2 seeds x 2 swarm sizes, entries equal the reports", "[campaign]") {
  const std::string out = freshDir("campaign");
  const auto r = run("timeout -k 10 600 scripts/campaign.sh --seeds 1..2 --uavs 3,5 --out '" + out +
                     "' --no-build --build-dir '" SWARMNET_BUILD_DIR "'");
  INFO(r.output);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));

  const json c = readJson(out + "/campaign.json");
  REQUIRE(c["runs"].size() == 4);
  CHECK(c["totals"]["scenarios"] == 4);

  // Swarm size outer, seed inner, each in its own folder.
  const std::vector<std::pair<int, int>> expected = {{3, 1}, {3, 2}, {5, 1}, {5, 2}};
  int successes = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto [n, seed] = expected[i];
    const json& e = c["runs"][i];
    INFO("entry " << i << ": " << e.dump());
    const std::string dir = out + "/n" + std::to_string(n) + "-s" + std::to_string(seed);
    CHECK(e["run"] == dir);
    CHECK(e["uavs"] == n);
    CHECK(e["seed"] == seed);
    CHECK(e["threats"] == 10);
    CHECK(e["popups"] == 0);
    CHECK(e["generator_exit_code"] == 0);

    // The generated scenario loads and is what was asked for.
    const auto s = swarmnet::loadScenarioFile(dir + "/scenario.yaml");
    CHECK(s.uavs.size() == static_cast<std::size_t>(n));
    CHECK(s.threats.size() == 10);
    CHECK(s.name == "gen-s" + std::to_string(seed) + "-n" + std::to_string(n) + "-m10");

    REQUIRE(e["exit_code"].is_number_integer());
    const int exit_code = e["exit_code"].get<int>();
    if (std::filesystem::exists(dir + "/report.json")) {
      // Read the report again, independently of swarm-campaign.
      const json rep = readJson(dir + "/report.json");
      CHECK(e["report"] == true);
      CHECK(e["scenario"] == rep["scenario"]);
      CHECK(e["uav_count"] == rep["uav_count"]);
      CHECK(e["arrived"] == rep["arrived_count"]);
      CHECK(e["entries"] == rep["threat_entries_total"]);
      CHECK(e["collisions"] == rep["collisions"]);
      checkSame(e["min_separation"], rep["min_separation"], "min_separation");
      checkSame(e["min_threat_clearance"], rep["min_threat_clearance"], "min_threat_clearance");
      checkSame(e["mission_time_s"], rep["mission_time_s"], "mission_time_s");
      checkSame(e["wall_time_s"], rep["wall_time_s"], "wall_time_s");
      const bool ok = rep["success"].get<bool>() && exit_code == 0;
      CHECK(e["success"] == ok);
      // run_swarm.sh: 0 exactly when the world reports success.
      CHECK((exit_code == 0) == rep["success"].get<bool>());
    } else {
      CHECK(e["report"] == false);
      CHECK(e["success"] == false);
      CHECK_THAT(e["reason"].get<std::string>(), Contains("no report"));
    }
    CHECK(e["reason"].is_null() == e["success"].get<bool>());
    successes += e["success"].get<bool>() ? 1 : 0;
  }
  CHECK(c["totals"]["successes"] == successes);
  CHECK(c["totals"]["success_rate"].get<double>() == Approx(successes / 4.0));
  CHECK(r.exit_code == (successes == 4 ? 0 : 1));

  // The table: 4 rows and the closing line, also printed.
  const std::string md = readFile(out + "/campaign.md");
  CHECK(tableRows(md).size() == 4);
  const std::string rate_line = "Success rate: " + std::to_string(successes) + "/4";
  CHECK_THAT(md, Contains(rate_line));
  CHECK_THAT(r.output, Contains(rate_line));
  CHECK(tableRows(r.output).size() == 4);

  // The picture: one dot per scenario.
  const std::string svg = readFile(out + "/campaign.svg");
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(count(svg, "class=\"dot ") == 4);
  CHECK(count(svg, "class=\"dot success") == static_cast<std::size_t>(successes));
}

TEST_CASE("campaign.sh --popups: pop-ups on the route, replanned around, every run succeeds", "[campaign][replan]") {
  // In one process (swarm-sim, byte-identical to the processes' lock-step flight). Each run has
  // two pop-ups that the same swarm without replanning flies into; with replanning none is entered.
  const std::string out = freshDir("campaign-popups");
  const auto r = run("timeout -k 10 600 scripts/campaign.sh --seeds 1..3 --uavs 10,30 --popups 2 --engine sim --out '" +
                     out + "' --no-build --build-dir '" SWARMNET_BUILD_DIR "'");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  const json c = readJson(out + "/campaign.json");
  REQUIRE(c["runs"].size() == 6);
  for (const json& e : c["runs"]) {
    INFO(e.dump());
    CHECK(e["popups"] == 2);
    CHECK(e["success"] == true);
    const std::string dir = e["run"].get<std::string>();
    const json rep = readJson(dir + "/report.json");
    CHECK(rep["threat_entries_total"] == 0);
    CHECK(rep["collisions"] == 0);
    // Both pop-ups replanned, each flown by every UAV at its tick.
    REQUIRE(rep["replans"].size() == 2);
    for (const json& p : rep["replans"]) {
      CHECK(p["latency_ticks"] == 0);
      CHECK(p["route_version"].is_number());
    }
    // Without replanning, and without the safety filter (issue 24), the pop-ups are entered.
    const auto n = run("sed 's/^  safety: true$/  safety: false/' '" + dir + "/scenario.yaml' > '" + dir +
                       "/unfiltered.yaml' && " + kBin + "swarm-sim --no-replan --scenario '" + dir +
                       "/unfiltered.yaml' --out '" + dir + "/no-replan'");
    CHECK(n.exit_code == 1);
    const json nr = readJson(dir + "/no-replan/report.json");
    CHECK(nr["safety_filter"]["enabled"] == false);
    CHECK(nr["threat_entries_total"].get<int>() > 0);
    const int threats = e["threats"].get<int>(); // the scenario's own: 1..threats; pop-ups after
    for (const json& h : nr["hits"]) {
      if (h["kind"] == "threat_entry") {
        CHECK(h["other_id"].get<int>() > threats); // only into the pop-ups
      }
    }
    // With the filter, not replanning, none is entered.
    const auto k = run(kBin + "swarm-sim --no-replan --scenario '" + dir + "/scenario.yaml' --out '" + dir + "/no-replan-filtered'");
    const json kr = readJson(dir + "/no-replan-filtered/report.json");
    CHECK(kr["threat_entries_total"] == 0);
    CHECK(kr["collisions"] == 0);
    CHECK(kr["safety_filter"]["ticks_changed"].get<int>() > 0);
  }
}

TEST_CASE("campaign.sh --safety off: the same generated fields, the filter off in each", "[campaign]") {
  const std::string out = freshDir("campaign-safety-off");
  const auto r = run("timeout -k 10 600 scripts/campaign.sh --seeds 1..2 --uavs 5 --engine sim --safety off --out '" + out +
                     "' --no-build --build-dir '" SWARMNET_BUILD_DIR "'");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("safety filter off"));
  const json c = readJson(out + "/campaign.json");
  REQUIRE(c["runs"].size() == 2);
  for (const json& e : c["runs"]) {
    const json rep = readJson(e["run"].get<std::string>() + "/report.json");
    CHECK(rep["safety_filter"]["enabled"] == false);
  }
  const auto bad = run("scripts/campaign.sh --seeds 1 --uavs 5 --safety maybe --no-build");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Contains("--safety must be on or off"));
}

TEST_CASE("campaign.sh --jobs 2: the folders and campaign.json of --jobs 1, with --density and --moving", "[campaign]") {
  // Generated with a density and two moving threats, flown one at a time and two at a time.
  const std::string one = freshDir("campaign-jobs1");
  const std::string two = freshDir("campaign-jobs2");
  const std::string args = " --seeds 1..3 --uavs 5,10 --density 1 --moving 2 --engine sim --no-build --build-dir '" SWARMNET_BUILD_DIR "'";
  const auto r1 = run("timeout -k 10 600 scripts/campaign.sh" + args + " --out '" + one + "'");
  const auto r2 = run("timeout -k 10 600 scripts/campaign.sh" + args + " --jobs 2 --out '" + two + "'");
  INFO(r1.output << "\n" << r2.output);
  CHECK(r1.exit_code == r2.exit_code);
  CHECK_THAT(r2.output, Contains("density 1 threats/ha, 2 moving"));
  CHECK_THAT(r2.output, Contains("2 at once"));
  const json c1 = readJson(one + "/campaign.json");
  const json c2 = readJson(two + "/campaign.json");
  REQUIRE(c1["runs"].size() == 6);
  REQUIRE(c2["runs"].size() == 6);
  CHECK(c1["totals"] == c2["totals"]);
  const std::vector<std::pair<int, int>> order = {{5, 1}, {5, 2}, {5, 3}, {10, 1}, {10, 2}, {10, 3}};
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto [n, seed] = order[i];
    json a = c1["runs"][i], b = c2["runs"][i];
    INFO("entry " << i << ": " << a.dump() << "\n" << b.dump());
    const std::string folder = "/n" + std::to_string(n) + "-s" + std::to_string(seed);
    CHECK(a["run"] == one + folder);
    CHECK(b["run"] == two + folder);
    CHECK(a["uavs"] == n);
    CHECK(a["seed"] == seed);
    // The generated field's M, and two move_threat events in each scenario.
    const auto s = swarmnet::loadScenarioFile(two + folder + "/scenario.yaml");
    CHECK(b["threats"] == static_cast<int>(s.threats.size()));
    CHECK(std::count_if(s.events.begin(), s.events.end(), [](const swarmnet::ThreatEvent& e) {
            return e.kind == swarmnet::ThreatEvent::Kind::Move;
          }) == 2);
    const json meta = readJson(two + folder + "/campaign-run.json");
    CHECK(meta["density"] == 1);
    CHECK(meta["moving"] == 2);
    // The same flight: the same scenario bytes and trajectories; the entries equal but for the
    // folder and the wall-clock time.
    CHECK(readFile(one + folder + "/scenario.yaml") == readFile(two + folder + "/scenario.yaml"));
    CHECK(readFile(one + folder + "/trajectories.csv") == readFile(two + folder + "/trajectories.csv"));
    for (json* e : {&a, &b}) {
      e->erase("run");
      e->erase("wall_time_s");
    }
    CHECK(a == b);
  }
  // The same files in every folder.
  const auto listing = [](const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& f : std::filesystem::recursive_directory_iterator(dir)) {
      names.push_back(std::filesystem::relative(f.path(), dir).string());
    }
    std::sort(names.begin(), names.end());
    return names;
  };
  CHECK(listing(one) == listing(two));
}

TEST_CASE("campaign.sh, swarm-scenario and swarm-campaign reject bad options with exit 2", "[campaign]") {
  const std::string script = "scripts/campaign.sh ";
  const std::vector<std::pair<std::string, std::string>> bad_script = {
      {"--uavs 3", "--seeds is missing"},
      {"--seeds 1..2", "--uavs is missing"},
      {"--seeds 2..1 --uavs 3", "--seeds A..B needs A <= B"},
      {"--seeds 1...2 --uavs 3", "--seeds must be A..B"},
      {"--seeds 1..x --uavs 3", "--seeds must be A..B"},
      {"--seeds -1 --uavs 3", "--seeds must be A..B"},
      {"--seeds 1..2 --uavs 3,,5", "--uavs must be a comma-separated list"},
      {"--seeds 1..2 --uavs 0", "--uavs: each swarm size must be 1..10000"},
      {"--seeds 1 --uavs 3 --threats many", "--threats must be a whole number"},
      {"--seeds 1 --uavs 3 --mode fast", "--mode must be lockstep or realtime"},
      {"--seeds 1 --uavs 3 --popups 11", "--popups must be a whole number 0..10, got '11'"},
      {"--seeds 1 --uavs 3 --bogus", "unknown option '--bogus'"},
      {"--seeds 1 --uavs 3 stray", "unexpected argument 'stray'"},
      {"--seeds", "--seeds needs"},
      {"--seeds 1 --uavs 3 --threats 5 --density 1", "--threats and --density exclude each other"},
      {"--seeds 1 --uavs 3 --density 1..2", "--density must be a number of threats per hectare"},
      {"--seeds 1 --uavs 3 --density 01", "--density must be a number of threats per hectare"},
      {"--seeds 1 --uavs 3 --moving x", "--moving must be a whole number"},
      {"--seeds 1 --uavs 3 --threats 4 --moving 5", "--moving 5: more moving threats than --threats 4"},
      {"--seeds 1 --uavs 3 --engine sim --jobs 0", "--jobs must be a whole number 1..64, got '0'"},
      {"--seeds 1 --uavs 3 --engine sim --jobs 65", "--jobs must be a whole number 1..64"},
      {"--seeds 1 --uavs 3 --jobs 2", "--jobs 2 needs --engine sim"},
  };
  for (const auto& [args, message] : bad_script) {
    const auto r = run(script + args + " --no-build --build-dir '" SWARMNET_BUILD_DIR "'");
    INFO(args << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(message));
    CHECK_THAT(r.output, Contains("usage: scripts/campaign.sh"));
  }

  const std::vector<std::pair<std::string, std::string>> bad_gen = {
      {"--uavs 3 --threats 2", "'--seed' is required"},
      {"--seed 1 --uavs 0 --threats 2", "option '--uavs' must be a whole number 1..10000, got '0'"},
      {"--seed 1 --uavs 3.5 --threats 2", "option '--uavs'"},
      {"--seed -3 --uavs 3 --threats 2", "option '--seed'"},
      {"--seed 1 --uavs 3 --threats -2", "option '--threats'"},
      {"--seed 1 --uavs 3 --threats 2 --spacing 0.5", "option '--spacing' must exceed the collision radius"},
      {"--seed 1 --uavs 3 --threats 2 --spacing x", "option '--spacing'"},
      {"--seed 1 --uavs 3 --threats 2 --clearance -1", "option '--clearance'"},
      {"--seed 1 --uavs 3 --threats 2 --popups 11", "option '--popups' must be a whole number 0..10, got '11'"},
      {"--seed 1 --uavs 3 --threats 2 --popups x", "option '--popups'"},
      {"--seed 1 --uavs 3 --threats 2 --base /nonexistent.yaml", "option '--base'"},
      {"--seed 1 --uavs 3", "one of the options '--threats' and '--density' is required"},
      {"--seed 1 --uavs 3 --threats 2 --density 1", "the options '--threats' and '--density' exclude each other"},
      {"--seed 1 --uavs 3 --density -1", "option '--density' must be a number of threats per hectare >= 0, got '-1'"},
      {"--seed 1 --uavs 3 --density x", "option '--density'"},
      {"--seed 1 --uavs 3 --density 50", "option '--density': 50 threats per hectare is denser than any field"},
      {"--seed 1 --uavs 3 --threats 2 --moving 3", "option '--moving' must be 0..2 (the field's threats), got 3"},
      {"--seed 1 --uavs 3 --threats 2 --moving -1", "option '--moving' must be a whole number"},
      {"--seed 1 --uavs 3 --threats 2 extra", "too many positional options"},
      {"--seed 1 --uavs 3 --threats 2 --colour red", "unrecognised option '--colour'"},
  };
  for (const auto& [args, message] : bad_gen) {
    const auto r = run(kBin + "swarm-scenario " + args);
    INFO(args << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains(message));
    CHECK_THAT(r.output, Contains("usage: swarm-scenario"));
  }

  const auto bad_campaign = run(kBin + "swarm-campaign --out /tmp");
  CHECK(bad_campaign.exit_code == 2);
  CHECK_THAT(bad_campaign.output, Contains("no run folders"));
  CHECK(run(kBin + "swarm-campaign /tmp/x").exit_code == 2); // --out missing
}

TEST_CASE("swarm-scenario writes a file that loads, with --base and --out", "[campaign]") {
  const std::string out = freshDir("campaign-gen");
  const auto r = run(kBin + "swarm-scenario --seed 4 --uavs 12 --threats 6 --base scenarios/paper2012.yaml --out '" +
                     out + "/a.yaml'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto s = swarmnet::loadScenarioFile(out + "/a.yaml");
  CHECK(s.uavs.size() == 12);
  CHECK(s.threats.size() == 6);
  CHECK(s.name == "gen-s4-n12-m6");
  const std::string text = readFile(out + "/a.yaml");
  CHECK(text.rfind("# Generated by: swarm-scenario --seed 4 --uavs 12 --threats 6 --base scenarios/paper2012.yaml", 0) == 0);
  // Standard output: the same bytes as the file.
  const auto again = run(kBin + "swarm-scenario --seed 4 --uavs 12 --threats 6 --base scenarios/paper2012.yaml");
  CHECK(again.exit_code == 0);
  CHECK(again.output == text);
}

TEST_CASE("swarm-campaign on hand-made folders: a missing report makes exit 1", "[campaign]") {
  const std::string out = freshDir("campaign-hand");
  const auto report = [](bool success) {
    return json{{"scenario", "hand"},       {"uav_count", 2},         {"arrived_count", 2},
                {"mission_time_s", 10.0},   {"wall_time_s", 1.0},     {"threat_entries_total", 0},
                {"collisions", 0},          {"min_separation", 4.0},  {"min_threat_clearance", 2.0},
                {"success", success},       {"end_reason", "x"}};
  };
  for (const std::string d : {"a", "b"}) {
    std::filesystem::create_directories(out + "/" + d);
    std::ofstream(out + "/" + d + "/report.json") << report(true).dump();
  }
  std::filesystem::create_directories(out + "/c");
  {
    std::ofstream list(out + "/runs.txt");
    list << "# runs\n" << out << "/a\n\n" << out << "/b\n";
  }
  const auto r = run(kBin + "swarm-campaign --out '" + out + "/agg' --list '" + out + "/runs.txt' '" + out + "/c'");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("Success rate: 2/3 (66.7 %)"));
  const json c = readJson(out + "/agg/campaign.json");
  REQUIRE(c["runs"].size() == 3);
  CHECK(c["runs"][2]["reason"] == "no report");
  const auto ok = run(kBin + "swarm-campaign --quiet --out '" + out + "/agg2' '" + out + "/a' '" + out + "/b'");
  CHECK(ok.exit_code == 0);
  CHECK(ok.output.empty());
}
