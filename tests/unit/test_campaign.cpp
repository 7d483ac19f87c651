// swarm-campaign's aggregation on hand-made run folders: entries, totals, verdicts and outputs.
#include "swarmnet/tools/campaign.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace tools = swarmnet::tools;
using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

/// A fresh folder under the temp directory, removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("swarmnet-test-campaign-" + std::to_string(::getpid()) + "-" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p);
  out << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json report(int uavs, int arrived, int entries, int collisions, const json& min_sep, double mission, double wall,
            bool success, const std::string& end_reason = "all arrived") {
  return json{{"scenario", "hand"},
              {"scenario_source", "/nonexistent/hand.yaml"},
              {"mode", "lockstep"},
              {"uav_count", uavs},
              {"arrived_count", arrived},
              {"mission_time_s", mission},
              {"wall_time_s", wall},
              {"threat_entries_total", entries},
              {"collisions", collisions},
              {"min_separation", min_sep},
              {"min_threat_clearance", 3.25},
              {"success", success},
              {"end_reason", end_reason}};
}

std::string meta(int seed, int uavs, int threats, const json& exit_code, int generator_exit_code = 0,
                 const json& popups = 0) {
  json j{{"seed", seed},          {"uavs", uavs},
         {"threats", threats},    {"popups", popups}, {"scenario", "/nonexistent/scenario.yaml"},
         {"generator_exit_code", generator_exit_code}, {"exit_code", exit_code}};
  if (popups.is_null()) {
    j.erase("popups"); // a campaign made before --popups
  }
  return j.dump();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) {
    ++n;
  }
  return n;
}

} // namespace

TEST_CASE("two successes and a run without a report: rate 2/3, exit 1", "[campaign]") {
  TempDir tmp("two-of-three");
  const fs::path a = tmp.path / "n5-s1", b = tmp.path / "n5-s2", c = tmp.path / "n10-s1";
  write(a / "report.json", report(5, 5, 0, 0, 7.5, 30.25, 1.5, true).dump(2));
  write(a / tools::kRunMetaFile, meta(1, 5, 10, 0));
  write(b / "report.json", report(5, 5, 0, 0, 6.125, 31.0, 2.0, true).dump(2));
  write(b / tools::kRunMetaFile, meta(2, 5, 10, 0));
  fs::create_directories(c); // crashed: no report.json
  write(c / tools::kRunMetaFile, meta(1, 10, 10, 2));

  const auto campaign = tools::aggregate({a.string(), b.string(), c.string()});
  REQUIRE(campaign.entries.size() == 3);
  CHECK(campaign.successes == 2);
  CHECK(campaign.success_rate == Approx(2.0 / 3.0));
  CHECK(tools::campaignExitCode(campaign) == 1);
  CHECK(tools::successLine(campaign) == "Success rate: 2/3 (66.7 %)");

  const auto& e0 = campaign.entries[0];
  CHECK(e0.success);
  CHECK(e0.reason.empty());
  CHECK(e0.seed == 1u);
  CHECK(e0.uavs == 5);
  CHECK(e0.threats == 10);
  CHECK(e0.arrived == 5u);
  CHECK(e0.entries == 0u);
  CHECK(e0.collisions == 0u);
  CHECK(e0.min_separation == 7.5);
  CHECK(e0.min_threat_clearance == 3.25);
  CHECK(e0.mission_time_s == 30.25);
  CHECK(e0.wall_time_s == 1.5);
  CHECK(e0.exit_code == 0);
  const auto& e2 = campaign.entries[2];
  CHECK_FALSE(e2.success);
  CHECK_FALSE(e2.have_report);
  CHECK(e2.reason == "no report (exit 2)");
  CHECK(e2.uavs == 10);
  CHECK_FALSE(e2.min_separation.has_value());

  const fs::path out = tmp.path / "out";
  tools::writeCampaign(out.string(), campaign);
  const json j = json::parse(read(out / "campaign.json"));
  CHECK(j["totals"]["scenarios"] == 3);
  CHECK(j["totals"]["successes"] == 2);
  CHECK(j["totals"]["success_rate"].get<double>() == Approx(2.0 / 3.0));
  REQUIRE(j["runs"].size() == 3);
  CHECK(j["runs"][0]["run"] == a.string());
  CHECK(j["runs"][0]["min_separation"] == 7.5);
  CHECK(j["runs"][1]["min_separation"] == 6.125);
  CHECK(j["runs"][1]["seed"] == 2);
  CHECK(j["runs"][1]["popups"] == 0);
  CHECK(j["runs"][2]["success"] == false);
  CHECK(j["runs"][2]["reason"] == "no report (exit 2)");
  CHECK(j["runs"][2]["exit_code"] == 2);
  CHECK(j["runs"][2]["min_separation"].is_null());
  CHECK(j["runs"][2]["arrived"].is_null());
  CHECK(j["runs"][2]["report"] == false);

  const std::string md = read(out / "campaign.md");
  CHECK(count(md, "\n| ") == 4); // the header and three rows
  CHECK_THAT(md, Contains("| UAVs | seed | threats | pop-ups | arrived |"));
  CHECK_THAT(md, Contains("| 5 | 1 | 10 | 0 | 5/5 | 0 | 0 | 7.50 | 30.2 | 1.5 | ok |"));
  CHECK_THAT(md, Contains("| 10 | 1 | 10 | 0 | - | - | - | - | - | - | FAILED: no report (exit 2) |"));
  CHECK_THAT(md, Contains("Success rate: 2/3 (66.7 %)"));

  const std::string svg = read(out / "campaign.svg");
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(count(svg, "class=\"dot ") == 3);
  CHECK(count(svg, "class=\"dot success\"") == 2);
  CHECK(count(svg, "class=\"dot failure no-value\"") == 1);
  CHECK_THAT(svg, Contains("swarm size N [UAVs]"));
  CHECK_THAT(svg, Contains("minimum separation [m]"));
  CHECK_THAT(svg, Contains("collision radius 1.00 m"));
}

TEST_CASE("every scenario succeeded: exit 0", "[campaign]") {
  TempDir tmp("all");
  std::vector<std::string> dirs;
  for (int s = 1; s <= 2; ++s) {
    const fs::path d = tmp.path / ("n3-s" + std::to_string(s));
    write(d / "report.json", report(3, 3, 0, 0, 9.0, 20.0, 0.5, true).dump());
    write(d / tools::kRunMetaFile, meta(s, 3, 4, 0));
    dirs.push_back(d.string());
  }
  const auto c = tools::aggregate(dirs, 2.5);
  CHECK(c.successes == 2);
  CHECK(c.success_rate == 1.0);
  CHECK(tools::campaignExitCode(c) == 0);
  CHECK(c.collision_radius == 2.5);
  CHECK_THAT(tools::campaignSvg(c), Contains("collision radius 2.50 m"));
  CHECK(tools::successLine(c) == "Success rate: 2/2 (100.0 %)");
  CHECK(tools::campaignExitCode(tools::Campaign{}) == 1); // nothing ran: not a success
}

TEST_CASE("failure verdicts and their reasons", "[campaign]") {
  TempDir tmp("reasons");
  SECTION("a failed mission") {
    write(tmp.path / "r/report.json", report(5, 3, 2, 1, 0.5, 60.0, 3.0, false, "time limit").dump());
    write(tmp.path / "r" / tools::kRunMetaFile, meta(1, 5, 10, 1));
    const auto e = tools::readRun((tmp.path / "r").string());
    CHECK_FALSE(e.success);
    CHECK(e.reason == "mission failed: time limit (exit 1)");
    CHECK(e.entries == 2u);
    CHECK(e.collisions == 1u);
    CHECK(e.arrived == 3u);
  }
  SECTION("a successful report but a non-zero exit code") {
    write(tmp.path / "r/report.json", report(5, 5, 0, 0, 5.0, 20.0, 1.0, true).dump());
    write(tmp.path / "r" / tools::kRunMetaFile, meta(1, 5, 10, 3));
    const auto e = tools::readRun((tmp.path / "r").string());
    CHECK_FALSE(e.success);
    CHECK_THAT(e.reason, Contains("exit code 3"));
  }
  SECTION("the generator failed") {
    write(tmp.path / "r" / tools::kRunMetaFile, meta(1, 5, 10, nullptr, 1));
    const auto e = tools::readRun((tmp.path / "r").string());
    CHECK_FALSE(e.success);
    CHECK(e.reason == "scenario generation failed (exit 1)");
    CHECK_FALSE(e.exit_code.has_value());
  }
  SECTION("a broken report") {
    write(tmp.path / "r/report.json", "{\"uav_count\": 5, ");
    write(tmp.path / "r" / tools::kRunMetaFile, meta(1, 5, 10, 139));
    const auto e = tools::readRun((tmp.path / "r").string());
    CHECK_FALSE(e.success);
    CHECK_THAT(e.reason, Contains("unreadable report"));
    CHECK_THAT(e.reason, Contains("(exit 139)"));
  }
  SECTION("a folder of run_swarm.sh alone (no campaign-run.json), one UAV: no separation") {
    write(tmp.path / "r/report.json", report(1, 1, 0, 0, nullptr, 20.0, 1.0, true).dump());
    const auto c = tools::aggregate({(tmp.path / "r").string()});
    const auto& e = c.entries[0];
    CHECK(e.success);
    CHECK(e.uavs == 1);
    CHECK_FALSE(e.seed.has_value());
    CHECK_FALSE(e.exit_code.has_value());
    CHECK_FALSE(e.min_separation.has_value());
    CHECK_THAT(tools::campaignMarkdown(c), Contains("| 1 | - | - | - | 1/1 | 0 | 0 | - | 20.0 | 1.0 | ok |"));
    CHECK_FALSE(e.popups.has_value());
    CHECK(json::parse(tools::campaignJson(c))["runs"][0]["popups"].is_null());
    CHECK(count(tools::campaignSvg(c), "class=\"dot success no-value\"") == 1);
    CHECK(json::parse(tools::campaignJson(c))["runs"][0]["seed"].is_null());
  }
  SECTION("a folder that does not exist") {
    const auto e = tools::readRun((tmp.path / "missing").string());
    CHECK_FALSE(e.success);
    CHECK(e.reason == "no report");
  }
}

TEST_CASE("pop-ups: from campaign-run.json, else counted in the run's scenario file", "[campaign]") {
  TempDir tmp("popups");
  // Recorded by campaign.sh.
  write(tmp.path / "a/report.json", report(5, 5, 7, 0, 4.0, 30.0, 1.0, false, "all arrived").dump());
  write(tmp.path / "a" / tools::kRunMetaFile, meta(1, 5, 8, 1, 0, 2));
  // Not recorded (campaign.sh before --popups): the scenario file's add_threat events.
  const fs::path scenario = tmp.path / "b/scenario.yaml";
  write(scenario, R"(
world: {dt: 0.05, duration: 60, collision_radius: 1, target_radius: 15}
threats: [[50, 50, 10]]
target: [200, 200]
uavs: [[0, 0], [12, 0]]
events:
  - {t: 3, add_threat: [100, 100, 9]}
  - {t: 4, move_threat: {id: 2, velocity: [1, 0]}}
  - {t: 5, add_threat: [150, 150, 8]}
  - {t: 6, remove_threat: 1}
)");
  json rb = report(2, 2, 0, 0, 5.0, 30.0, 1.0, true);
  rb["scenario_source"] = scenario.string();
  write(tmp.path / "b/report.json", rb.dump());
  json mb = json::parse(meta(2, 2, 1, 0, 0, nullptr));
  mb["scenario"] = scenario.string();
  write(tmp.path / "b" / tools::kRunMetaFile, mb.dump());

  const auto c = tools::aggregate({(tmp.path / "a").string(), (tmp.path / "b").string()});
  REQUIRE(c.entries.size() == 2);
  CHECK(c.entries[0].popups == 2);
  CHECK(c.entries[1].popups == 2);
  const json j = json::parse(tools::campaignJson(c));
  CHECK(j["runs"][0]["popups"] == 2);
  CHECK(j["runs"][1]["popups"] == 2);
  const std::string md = tools::campaignMarkdown(c);
  CHECK_THAT(md, Contains("| 5 | 1 | 8 | 2 | 5/5 | 7 | 0 | 4.00 | 30.0 | 1.0 | FAILED: mission failed: all arrived (exit 1) |"));
  CHECK_THAT(md, Contains("| 2 | 2 | 1 | 2 | 2/2 | 0 | 0 | 5.00 | 30.0 | 1.0 | ok |"));
  CHECK_THAT(tools::campaignSvg(c), Contains(", 2 pop-ups, "));
}
