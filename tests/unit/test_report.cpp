// The run report: JSON keys and types, CSV round trip, SVG structure, output directory.
#include "swarmnet/world/report.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using swarmnet::Threat;
using swarmnet::Vec2;
using swarmnet::SafetyNote;
using namespace swarmnet::world;
using nlohmann::json;

namespace {

RunReport sampleReport() {
  RunReport r;
  r.scenario = "paper2012";
  r.scenario_source = "scenarios/paper2012.yaml";
  r.mode = "lockstep";
  r.uav_count = 2;
  r.arrived_count = 1;
  r.mission_time_s = 15.25;
  r.wall_time_s = 0.5;
  r.threat_entries_total = 1;
  r.collisions = 0;
  r.min_separation = 4.5;
  r.min_threat_clearance = -0.25;
  for (double v : {0.9, 0.95, 1.0}) {
    r.order.add(v);
    r.safety.add(1.0);
    r.union_.add(1.0);
  }
  // connectivity left empty: its min/mean/final are null.
  r.route.present = true;
  r.route.waypoints = {{-75.0, -80.0}, {-40.0, -20.0}, {90.0, 10.0}};
  r.route.cost = 123.5;
  r.route.length = 210.0;
  r.route.threat_cost = 1e-4;
  r.route.k = 0.5;
  r.route.mode = "safe";
  r.route.version = 1;
  r.uavs.push_back({1, "arrived", true, 14.5, 220.0, 1, -1.0, "", {}});
  r.uavs.push_back({2, "lost", false, -1.0, 80.0, 0, 6.0, "agent crashed (SIGSEGV)", {}});
  r.hits.push_back({swarmnet::HitKind::ThreatEntry, 1, 1, 0.0, Vec2(-50.0, -80.0), 15.0});
  r.faults.push_back({swarmnet::FaultKind::Pause, 2, 5.0, -1.0, -1.0, "lost"});
  r.slots.push_back({2, 0x2a24e7b6fe7c3fc4ull, 0.8125, 4.25});
  r.slots.push_back({2, 0xabcull, 5.0, -1.0});
  r.dropped_samples = 3;
  r.comms.radio.model = swarmnet::RadioModel::Disc;
  r.comms.radio.range = 30.0;
  r.comms.radio.loss = 0.1;
  r.comms.radio.latency_ticks = 1;
  r.comms.radio.hold_ticks = 3;
  r.comms.radio_measured = true;
  r.comms.offered = 1000;
  r.comms.lost = 97;
  r.comms.heard = 900;
  r.comms.loss_rate = 0.097;
  r.comms.applied = 500;
  r.comms.age_p99 = 1;
  r.comms.age_max = 2;
  r.comms.stale_max = 4;
  r.comms.late = 3;
  r.success = false;
  r.end_reason = "time_limit";
  r.warnings = {"U1 starts inside T1"};
  return r;
}

/// The threats of scenarios/paper2012.yaml, T1..T10.
std::vector<Threat> paperThreats() {
  return {{Vec2(-50, -80), 15}, {Vec2(-75, -10), 10}, {Vec2(-60, 50), 15}, {Vec2(-25, -40), 10},
          {Vec2(-30, 20), 10},  {Vec2(-5, 60), 15},   {Vec2(25, -70), 10}, {Vec2(25, 0), 10},
          {Vec2(60, -40), 15},  {Vec2(50, 50), 15}};
}

/// A small synthetic run: `n` UAVs flying along the route at 15 m/s for `duration` s.
std::vector<TrajectorySample> syntheticRun(const SceneGeometry& scene, std::size_t n,
                                           double duration, double dt) {
  const swarmnet::Polyline route(scene.route);
  std::vector<TrajectorySample> out;
  for (int k = 0; k * dt <= duration + 1e-9; ++k) {
    const double t = k * dt;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = 15.0 * t;
      const Vec2 offset(4.0 * std::cos(0.7 * static_cast<double>(i)),
                        4.0 * std::sin(0.7 * static_cast<double>(i)));
      const Vec2 blend = scene.starts[i] * std::max(0.0, 1.0 - t / 3.0) +
                         (route.pointAt(s) + offset) * std::min(1.0, t / 3.0);
      const Vec2 next = route.pointAt(s + 15.0 * dt) + offset;
      out.push_back({t, static_cast<std::uint32_t>(i + 1), blend, (next - blend) / dt, {}});
    }
  }
  return out;
}

SceneGeometry paperScene() {
  SceneGeometry g;
  g.threats = paperThreats();
  g.target = Vec2(90.0, 10.0);
  g.starts = {{-50, -80}, {-93, -80}, {-70, -75}, {-95, -95}, {-82, -90},
              {-84, -75}, {-90, -65}, {-78, -70}, {-90, -90}, {-77, -80}};
  g.route = {{-80.9, -80.0}, {-48.0, -52.0}, {-45.0, -12.0}, {0.0, -22.0},
             {45.0, -10.0}, {70.0, 0.0}, {90.0, 10.0}};
  g.voronoi_edges = {{Vec2(-48.0, -52.0), Vec2(-45.0, -12.0)},
                     {Vec2(-45.0, -12.0), Vec2(0.0, -22.0)},
                     {Vec2(0.0, -22.0), Vec2(45.0, -10.0)},
                     {Vec2(-45.0, -12.0), Vec2(-55.0, 25.0)},
                     {Vec2(0.0, -22.0), Vec2(2.0, -55.0)}};
  return g;
}

std::size_t countOf(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) {
    ++n;
  }
  return n;
}

/// Elements <tag ...> whose attributes include class="cls" (and `extra`, when given).
std::size_t countElements(const std::string& svg, const std::string& tag, const std::string& cls,
                          const std::string& extra = "") {
  std::size_t n = 0;
  const std::string open = "<" + tag + " ";
  for (std::size_t p = svg.find(open); p != std::string::npos; p = svg.find(open, p + 1)) {
    const std::string element = svg.substr(p, svg.find('>', p) - p);
    if (element.find("class=\"" + cls + "\"") != std::string::npos &&
        (extra.empty() || element.find(extra) != std::string::npos)) {
      ++n;
    }
  }
  return n;
}

/// True when the tags nest properly (enough of XML for our own output: no CDATA, no comments
/// containing '>', '<' never in text because text is escaped).
bool tagsBalanced(const std::string& xml, std::string& why) {
  std::vector<std::string> stack;
  std::size_t p = 0;
  while ((p = xml.find('<', p)) != std::string::npos) {
    const std::size_t e = xml.find('>', p);
    if (e == std::string::npos) {
      why = "unterminated tag";
      return false;
    }
    const std::string tag = xml.substr(p + 1, e - p - 1);
    p = e + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') {
      continue;
    }
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) {
        why = "unexpected </" + name + ">";
        return false;
      }
      stack.pop_back();
      continue;
    }
    if (tag.back() == '/') {
      continue;
    }
    stack.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
  }
  if (!stack.empty()) {
    why = "unclosed <" + stack.back() + ">";
    return false;
  }
  return true;
}

bool hasNonFiniteText(const std::string& s) {
  for (const char* bad : {"nan", "NaN", "inf", "Infinity"}) {
    if (s.find(bad) != std::string::npos) {
      return true;
    }
  }
  return false;
}

std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("swarmnet_test_report_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// FNV-1a, 64 bits: a fingerprint of a picture's bytes.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : s) {
    h = (h ^ c) * 1099511628211ull;
  }
  return h;
}

/// The text of the first element `<tag ` at or after `from` whose attributes hold `has`.
std::string elementWith(const std::string& svg, const std::string& tag, const std::string& has,
                        std::size_t from = 0) {
  const std::string open = "<" + tag + " ";
  for (std::size_t p = svg.find(open, from); p != std::string::npos; p = svg.find(open, p + 1)) {
    const std::string element = svg.substr(p, svg.find('>', p) - p);
    if (element.find(has) != std::string::npos) {
      return element;
    }
  }
  return {};
}

/// The number in attribute `name` of an element's text (NaN when absent).
double attribute(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t p = element.find(key);
  return p == std::string::npos ? std::numeric_limits<double>::quiet_NaN()
                                : std::strtod(element.c_str() + p + key.size(), nullptr);
}

/// paperScene() after replans and threat events: two earlier route versions; T2 moving east at
/// 2 m/s from 3 s; T4 removed at 8 s; T11 added at 4 s and removed at 12 s; T12 added at 6 s at
/// (60, 20), moving south at 2 m/s until 15 s.
SceneGeometry replannedScene() {
  SceneGeometry g = paperScene();
  g.earlier_routes = {{{-80.9, -80.0}, {-45.0, -12.0}, {90.0, 10.0}},
                      {{-80.9, -80.0}, {-48.0, -52.0}, {0.0, -22.0}, {90.0, 10.0}}};
  ThreatHistory t2;
  t2.id = 2;
  t2.radius = 10;
  t2.track = {{0.0, Vec2(-75, -10)}, {3.0, Vec2(-75, -10)}, {15.0, Vec2(-51, -10)}};
  ThreatHistory t4;
  t4.id = 4;
  t4.radius = 10;
  t4.t_removed = 8.0;
  t4.track = {{0.0, Vec2(-25, -40)}};
  ThreatHistory t11;
  t11.id = 11;
  t11.radius = 8;
  t11.added = true;
  t11.t_appeared = 4.0;
  t11.t_removed = 12.0;
  t11.track = {{4.0, Vec2(10, 30)}};
  ThreatHistory t12;
  t12.id = 12;
  t12.radius = 6;
  t12.added = true;
  t12.t_appeared = 6.0;
  t12.track = {{6.0, Vec2(60, 20)}, {15.0, Vec2(60, 2)}};
  g.threat_history = {t2, t4, t11, t12};
  return g;
}

} // namespace

TEST_CASE("reportJson has every key with the right type", "[report]") {
  const std::string text = reportJson(sampleReport());
  CHECK_FALSE(hasNonFiniteText(text));
  const json j = json::parse(text);

  const std::vector<std::string> keys = {
      "scenario",     "scenario_source",      "mode",           "uav_count",
      "arrived_count", "mission_time_s",      "wall_time_s",    "threat_entries_total",
      "collisions",   "min_separation",       "min_threat_clearance", "metrics",
      "timeline",     "scene",                "route",          "routes",
      "replans",      "uavs",
      "hits",         "faults",               "slots",           "dropped_samples", "radio",
      "commands",     "safety_filter",        "success",         "end_reason",      "warnings"};
  REQUIRE(j.is_object());
  CHECK(j.size() == keys.size());
  for (const auto& k : keys) {
    INFO(k);
    CHECK(j.contains(k));
  }
  // The keys come in the documented order.
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(text);
  std::size_t i = 0;
  for (auto it = ordered.begin(); it != ordered.end() && i < keys.size(); ++it, ++i) {
    CHECK(it.key() == keys[i]);
  }

  CHECK(j["scenario"] == "paper2012");
  CHECK(j["scenario_source"].is_string());
  CHECK(j["mode"] == "lockstep");
  CHECK(j["uav_count"].is_number_unsigned());
  CHECK(j["uav_count"] == 2);
  CHECK(j["arrived_count"] == 1);
  CHECK(j["mission_time_s"].get<double>() == 15.25);
  CHECK(j["wall_time_s"].is_number());
  CHECK(j["threat_entries_total"].is_number_unsigned());
  CHECK(j["collisions"].is_number_unsigned());
  CHECK(j["min_separation"].get<double>() == 4.5);
  CHECK(j["min_threat_clearance"].get<double>() == -0.25);

  const json& m = j["metrics"];
  for (const char* name : {"order", "safety", "union", "algebraic_connectivity"}) {
    INFO(name);
    REQUIRE(m.contains(name));
    CHECK(m[name].size() == 3);
    for (const char* field : {"min", "mean", "final"}) {
      REQUIRE(m[name].contains(field));
    }
  }
  CHECK(m["order"]["min"].get<double>() == 0.9);
  CHECK(m["order"]["mean"].get<double>() == Approx(0.95));
  CHECK(m["order"]["final"].get<double>() == 1.0);
  CHECK(m["algebraic_connectivity"]["min"].is_null());
  CHECK(m["algebraic_connectivity"]["mean"].is_null());
  CHECK(m["algebraic_connectivity"]["final"].is_null());

  const json& route = j["route"];
  REQUIRE(route.is_object());
  for (const char* field : {"waypoints", "cost", "length", "threat_cost", "k", "mode", "version"}) {
    CHECK(route.contains(field));
  }
  REQUIRE(route["waypoints"].is_array());
  REQUIRE(route["waypoints"].size() == 3);
  CHECK(route["waypoints"][2] == json::array({90.0, 10.0}));
  CHECK(route["mode"] == "safe");
  CHECK(route["version"] == 1);
  CHECK(route["k"].get<double>() == 0.5);

  REQUIRE(j["uavs"].size() == 2);
  const json& u1 = j["uavs"][0];
  for (const char* field : {"id", "status", "arrived", "arrival_time_s", "path_length",
                            "threat_entries", "lost_time_s", "loss_reason", "safety_filter"}) {
    CHECK(u1.contains(field));
  }
  for (const char* field : {"ticks_changed", "change_sum", "change_max", "ticks_relaxed", "ticks_relaxed_threats"}) {
    CHECK(u1["safety_filter"].contains(field));
    CHECK(j["safety_filter"].contains(field));
  }
  CHECK(j["safety_filter"]["enabled"].is_boolean());
  CHECK(j["safety_filter"]["uavs_changed"].is_number_unsigned());
  CHECK(u1["id"] == 1);
  CHECK(u1["status"] == "arrived");
  CHECK(u1["arrived"] == true);
  CHECK(u1["arrival_time_s"].get<double>() == 14.5);
  CHECK(u1["lost_time_s"].is_null());
  CHECK(u1["loss_reason"].is_null());
  const json& u2 = j["uavs"][1];
  CHECK(u2["arrived"] == false);
  CHECK(u2["arrival_time_s"].is_null()); // never arrived
  CHECK(u2["lost_time_s"].get<double>() == 6.0);
  CHECK(u2["loss_reason"] == "agent crashed (SIGSEGV)");

  REQUIRE(j["hits"].size() == 1);
  const json& h = j["hits"][0];
  CHECK(h["kind"] == "threat_entry");
  CHECK(h["uav_id"] == 1);
  CHECK(h["other_id"] == 1);
  CHECK(h["t"].is_number());
  CHECK(h["position"] == json::array({-50.0, -80.0}));
  CHECK(h["depth"].get<double>() == 15.0);

  REQUIRE(j["faults"].size() == 1);
  CHECK(j["faults"][0]["kind"] == "pause");
  CHECK(j["faults"][0]["t_injected"].get<double>() == 5.0);
  CHECK(j["faults"][0]["detection_delay_s"].is_null());
  // Slot tenures: the agent's nonce as its logs write it, a slot still held released null.
  REQUIRE(j["slots"].size() == 2);
  CHECK(j["slots"][0] == json::parse(R"({"uav": 2, "agent": "0x2a24e7b6fe7c3fc4", "granted_s": 0.8125, "released_s": 4.25})"));
  CHECK(j["slots"][1] == json::parse(R"({"uav": 2, "agent": "0x0000000000000abc", "granted_s": 5.0, "released_s": null})"));
  CHECK(j["dropped_samples"] == 3);
  // The radio block: the scenario's radio and what the world's radio did (sampleReport: a disc
  // radio, 1000 tries of which 97 lost); the commands' age and staleness quantiles.
  const json& radio = j["radio"];
  CHECK(radio["comms"] == "radio");
  CHECK(radio["model"] == "disc");
  CHECK(radio["range"].get<double>() == 30.0);
  CHECK(radio["loss"].get<double>() == 0.1);
  CHECK(radio["latency_ticks"] == 1);
  CHECK(radio["hold_ticks"] == 3);
  CHECK(radio["offered"] == 1000);
  CHECK(radio["lost"] == 97);
  CHECK(radio["heard"] == 900);
  CHECK(radio["loss_rate"].get<double>() == 0.097);
  const json& cmd = j["commands"];
  CHECK(cmd["applied"] == 500);
  CHECK(cmd["late"] == 3);
  CHECK(cmd["age_ticks"]["median"] == 0);
  CHECK(cmd["age_ticks"]["p99"] == 1);
  CHECK(cmd["age_ticks"]["max"] == 2);
  CHECK(cmd["ticks_without_fresh"]["max"] == 4);
  CHECK(j["faults"][0]["t_detected"].is_null());
  CHECK(j["faults"][0]["outcome"] == "lost");

  CHECK(j["success"].is_boolean());
  CHECK(j["end_reason"] == "time_limit");
  CHECK(j["warnings"] == json::array({"U1 starts inside T1"}));
}

TEST_CASE("reportJson writes null for values that do not exist", "[report]") {
  RunReport r; // nothing measured, no route
  r.mission_time_s = std::numeric_limits<double>::quiet_NaN();
  r.uavs.push_back({1, "active", false, -1.0, std::numeric_limits<double>::infinity(), 0, -1.0, "", {}});
  const std::string text = reportJson(r);
  CHECK_FALSE(hasNonFiniteText(text));
  const json j = json::parse(text);
  CHECK(j["route"].is_null());
  CHECK(j["min_separation"].is_null());
  CHECK(j["min_threat_clearance"].is_null());
  CHECK(j["mission_time_s"].is_null());
  CHECK(j["metrics"]["order"]["mean"].is_null());
  CHECK(j["uavs"][0]["arrival_time_s"].is_null());
  CHECK(j["uavs"][0]["path_length"].is_null());
  CHECK(j["uavs"][0]["lost_time_s"].is_null());
  CHECK(j["hits"].is_array());
  CHECK(j["hits"].empty());
  CHECK(j["faults"].empty());
  CHECK(j["warnings"].empty());
  CHECK(j["routes"] == json::array());
  CHECK(j["replans"] == json::array());
  CHECK(text.find("\n  \"routes\": [],\n  \"replans\": [],\n  \"uavs\": ") != std::string::npos);
  // Pretty, indent 2.
  CHECK(text.rfind("{\n  \"scenario\": ", 0) == 0);
}

TEST_CASE("reportJson writes the route versions and the replans", "[report]") {
  RunReport r = sampleReport();
  RouteVersionRecord first;
  first.version = 0xdeadbeefu;
  first.picture_version = 0;
  first.reason = "mission";
  first.t = 0.0;
  first.tick = 0;
  first.length = 210.0;
  first.cost = 123.5;
  first.waypoints = {{-75.0, -80.0}, {90.0, 10.0}};
  RouteVersionRecord second;
  second.version = 42;
  second.picture_version = 2;
  second.reason = "T11 added";
  second.t = 4.05;
  second.tick = 81;
  second.length = 230.25;
  second.cost = 140.0;
  second.waypoints = {{-40.0, -20.0}, {10.0, -5.0}, {90.0, 10.0}};
  r.routes = {first, second};
  ReplanRecord flown;
  flown.picture_version = 2;
  flown.reason = "T11 added";
  flown.t = 4.0;
  flown.tick = 80;
  flown.route_version = 42;
  flown.t_flown = 4.1;
  flown.tick_flown = 82;
  flown.latency_ticks = 2;
  flown.latency_wall_ms = 3.5;
  ReplanRecord never; // the run ended before a route came
  never.picture_version = 3;
  never.reason = "T2 moved 6.3 m";
  never.t = 15.0;
  never.tick = 300;
  r.replans = {flown, never};

  const std::string text = reportJson(r);
  CHECK_FALSE(hasNonFiniteText(text));
  const json j = json::parse(text);
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(text);
  // Right after "route" (which follows the timeline and the scene).
  std::vector<std::string> keys;
  for (auto it = ordered.begin(); it != ordered.end(); ++it) {
    keys.push_back(it.key());
  }
  REQUIRE(keys.size() > 17);
  CHECK(keys[12] == "timeline");
  CHECK(keys[13] == "scene");
  CHECK(keys[14] == "route");
  CHECK(keys[15] == "routes");
  CHECK(keys[16] == "replans");
  CHECK(keys[17] == "uavs");

  REQUIRE(j["routes"].size() == 2);
  const auto& r0 = j["routes"][0];
  std::vector<std::string> route_keys;
  for (auto it = ordered["routes"][0].begin(); it != ordered["routes"][0].end(); ++it) {
    route_keys.push_back(it.key());
  }
  CHECK(route_keys == std::vector<std::string>{"version", "picture_version", "reason", "t", "tick",
                                               "length", "cost", "waypoints"});
  CHECK(r0["version"] == 0xdeadbeefu);
  CHECK(r0["picture_version"] == 0);
  CHECK(r0["reason"] == "mission");
  CHECK(r0["t"].get<double>() == 0.0);
  CHECK(r0["tick"] == 0);
  CHECK(r0["length"].get<double>() == 210.0);
  CHECK(r0["cost"].get<double>() == 123.5);
  CHECK(r0["waypoints"] == json::parse("[[-75.0, -80.0], [90.0, 10.0]]"));
  const auto& r1 = j["routes"][1];
  CHECK(r1["version"] == 42);
  CHECK(r1["picture_version"] == 2);
  CHECK(r1["reason"] == "T11 added");
  CHECK(r1["t"].get<double>() == 4.05);
  CHECK(r1["tick"] == 81);
  CHECK(r1["length"].get<double>() == 230.25);
  CHECK(r1["cost"].get<double>() == 140.0);
  REQUIRE(r1["waypoints"].size() == 3);
  CHECK(r1["waypoints"][1] == json::array({10.0, -5.0}));

  REQUIRE(j["replans"].size() == 2);
  const auto& p0 = j["replans"][0];
  std::vector<std::string> replan_keys;
  for (auto it = ordered["replans"][0].begin(); it != ordered["replans"][0].end(); ++it) {
    replan_keys.push_back(it.key());
  }
  CHECK(replan_keys == std::vector<std::string>{"picture_version", "reason", "t", "tick", "route_version",
                                                "t_flown", "tick_flown", "latency_ticks",
                                                "latency_wall_ms"});
  CHECK(p0["picture_version"] == 2);
  CHECK(p0["reason"] == "T11 added");
  CHECK(p0["t"].get<double>() == 4.0);
  CHECK(p0["tick"] == 80);
  CHECK(p0["route_version"] == 42);
  CHECK(p0["t_flown"].get<double>() == 4.1);
  CHECK(p0["tick_flown"] == 82);
  CHECK(p0["latency_ticks"] == 2);
  CHECK(p0["latency_wall_ms"].get<double>() == 3.5);
  const auto& p1 = j["replans"][1];
  CHECK(p1["picture_version"] == 3);
  CHECK(p1["reason"] == "T2 moved 6.3 m");
  CHECK(p1["t"].get<double>() == 15.0);
  CHECK(p1["tick"] == 300);
  for (const char* never_key : {"route_version", "t_flown", "tick_flown", "latency_ticks", "latency_wall_ms"}) {
    INFO(never_key);
    CHECK(p1[never_key].is_null());
  }

  // The rest of the report does not change.
  RunReport plain = sampleReport();
  plain.wall_time_s = r.wall_time_s;
  std::string without = reportJson(plain);
  const std::size_t at = without.find("  \"routes\": [],\n  \"replans\": [],\n");
  REQUIRE(at != std::string::npos);
  const std::size_t from = text.find("  \"routes\": [");
  const std::size_t to = text.find("  \"uavs\": [");
  REQUIRE(from != std::string::npos);
  REQUIRE(to != std::string::npos);
  CHECK(text.substr(0, from) + text.substr(to) ==
        without.substr(0, at) + without.substr(at + std::string("  \"routes\": [],\n  \"replans\": [],\n").size()));
}

TEST_CASE("trajectory CSV round trip is exact and byte-identical", "[report]") {
  const std::vector<TrajectorySample> samples = {
      {0.0, 1, Vec2(0.1, -0.2), Vec2(1.0 / 3.0, 2.0 / 3.0), {}},
      {0.05, 2, Vec2(-93.0, -80.0), Vec2(1e-300, -1e300), {0.1 + 0.2, SafetyNote::kNone}},
      {0.1 + 0.2, 10, Vec2(123456.789012345678, -5e-324), Vec2(-0.0, 15.000000000000002), {1.0 / 3.0, SafetyNote::kNeighbours}},
      {14.6, 4294967295u, Vec2(3.14159265358979311600, 2.71828182845904509080), Vec2(0, 0), {16.0, SafetyNote::kThreats}}};
  std::ostringstream a, b;
  writeTrajectoriesCsv(a, samples);
  writeTrajectoriesCsv(b, samples);
  CHECK(a.str() == b.str());

  std::istringstream in(a.str());
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(line == "t,id,x,y,vx,vy,safety_change,safety_relaxed");
  std::size_t row = 0;
  while (std::getline(in, line)) {
    REQUIRE(row < samples.size());
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) {
      f.push_back(cell);
    }
    REQUIRE(f.size() == 8);
    const TrajectorySample& s = samples[row];
    CHECK(std::strtod(f[0].c_str(), nullptr) == s.t);
    CHECK(std::strtoul(f[1].c_str(), nullptr, 10) == s.id);
    CHECK(std::strtod(f[2].c_str(), nullptr) == s.position.x());
    CHECK(std::strtod(f[3].c_str(), nullptr) == s.position.y());
    CHECK(std::strtod(f[4].c_str(), nullptr) == s.velocity.x());
    CHECK(std::strtod(f[5].c_str(), nullptr) == s.velocity.y());
    CHECK(std::strtod(f[6].c_str(), nullptr) == s.safety.change);
    CHECK(f[7] == std::to_string(static_cast<int>(s.safety.relaxed)));
    ++row;
  }
  CHECK(row == samples.size());
  // Numbers are exactly printf's %.17g.
  const auto g = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::string expected = "t,id,x,y,vx,vy,safety_change,safety_relaxed\n";
  for (const auto& s : samples) {
    expected += g(s.t) + "," + std::to_string(s.id) + "," + g(s.position.x()) + "," + g(s.position.y()) + "," +
                g(s.velocity.x()) + "," + g(s.velocity.y()) + "," + g(s.safety.change) + "," +
                std::to_string(static_cast<int>(s.safety.relaxed)) + "\n";
  }
  CHECK(a.str() == expected);
  CHECK(a.str().find("\n0,1,0.10000000000000001,-0.20000000000000001,") != std::string::npos);
  CHECK(a.str().find(",0.66666666666666663,0,0\n") != std::string::npos); // an unchanged command: 0,0
}

TEST_CASE("trajectory CSV leaves non-finite numbers empty", "[report]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::ostringstream out;
  writeTrajectoriesCsv(out, {{1.0, 3, Vec2(nan, 2.0), Vec2(std::numeric_limits<double>::infinity(), 0.0), {}}});
  CHECK(out.str() == "t,id,x,y,vx,vy,safety_change,safety_relaxed\n1,3,,2,,0,0,0\n");
}

TEST_CASE("trajectory SVG is well formed and draws every threat and UAV", "[report]") {
  const SceneGeometry scene = paperScene();
  const auto samples = syntheticRun(scene, scene.starts.size(), 15.0, 0.1);
  const std::string svg = trajectorySvg(scene, samples, "paper2012 <fig. 3> & co");
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(countOf(svg, "<svg") == countOf(svg, "</svg>"));
  std::string why;
  const bool balanced = tagsBalanced(svg, why);
  INFO(why);
  CHECK(balanced);
  CHECK_FALSE(hasNonFiniteText(svg));
  CHECK(countElements(svg, "circle", "threat") == scene.threats.size());
  CHECK(countElements(svg, "polyline", "trajectory") == scene.starts.size());
  for (std::size_t i = 1; i <= scene.threats.size(); ++i) {
    CHECK(svg.find(">T" + std::to_string(i) + "<") != std::string::npos);
  }
  for (std::size_t i = 1; i <= scene.starts.size(); ++i) {
    CHECK(svg.find(">U" + std::to_string(i) + "<") != std::string::npos);
    CHECK(svg.find("data-uav=\"" + std::to_string(i) + "\"") != std::string::npos);
  }
  CHECK(svg.find("Target (90, 10)") != std::string::npos);
  CHECK(svg.find("paper2012 &lt;fig. 3&gt; &amp; co") != std::string::npos); // escaped title
  CHECK(svg.find("x [m]") != std::string::npos);
  CHECK(svg.find("stroke-dasharray") != std::string::npos); // Voronoi edges
}

TEST_CASE("trajectory SVG of an empty run is still a picture", "[report]") {
  const std::string svg = trajectorySvg(SceneGeometry{}, {}, "");
  CHECK(svg.rfind("<svg", 0) == 0);
  std::string why;
  CHECK(tagsBalanced(svg, why));
  CHECK_FALSE(hasNonFiniteText(svg));
}

TEST_CASE("snapshot SVG has one panel per time with the time written", "[report]") {
  const SceneGeometry scene = paperScene();
  const auto samples = syntheticRun(scene, scene.starts.size(), 15.0, 0.1);
  const std::vector<double> times = {5.4, 9.7, 14.6};
  const std::string svg = snapshotsSvg(scene, samples, times, "snapshots");
  CHECK(svg.rfind("<svg", 0) == 0);
  std::string why;
  const bool balanced = tagsBalanced(svg, why);
  INFO(why);
  CHECK(balanced);
  CHECK_FALSE(hasNonFiniteText(svg));
  CHECK(countOf(svg, "id=\"panel-") == times.size());
  CHECK(svg.find("t = 5.4 s") != std::string::npos);
  CHECK(svg.find("t = 9.7 s") != std::string::npos);
  CHECK(svg.find("t = 14.6 s") != std::string::npos);
  CHECK(countElements(svg, "circle", "threat") == times.size() * scene.threats.size());
  CHECK(countElements(svg, "circle", "uav") == times.size() * scene.starts.size());
  CHECK(countElements(svg, "polyline", "trail") == times.size() * scene.starts.size());

  SECTION("a UAV with no sample near the panel time is not drawn; no data is said") {
    std::vector<TrajectorySample> early;
    for (const auto& s : samples) {
      if (s.id != 3 || s.t <= 4.0) {
        early.push_back(s);
      }
    }
    const std::string svg2 = snapshotsSvg(scene, early, {9.7, 100.0}, "lost U3");
    CHECK(countElements(svg2, "circle", "uav", "data-uav=\"3\"") == 0);
    CHECK(svg2.find("t = 15.0 s (asked 100.0 s)") != std::string::npos);
    const std::string svg3 = snapshotsSvg(scene, {}, {5.4}, "empty");
    CHECK(svg3.find("(no data)") != std::string::npos);
  }
}

TEST_CASE("pictures without threat history or earlier routes are the bytes they were before them", "[report]") {
  // Fingerprints of the pictures as they were before issue 10 added earlier_routes and
  // threat_history (the same scene and run as the tests above). A deliberate change of the
  // pictures updates them.
  const SceneGeometry scene = paperScene();
  const auto samples = syntheticRun(scene, scene.starts.size(), 15.0, 0.1);
  const std::string trajectory = trajectorySvg(scene, samples, "paper2012");
  const std::string snapshots = snapshotsSvg(scene, samples, {5.4, 9.7, 14.6}, "snapshots");
  CHECK(fnv1a(trajectory) == 0x561331c2fcb9c0cdull);
  CHECK(fnv1a(snapshots) == 0x9388d051bec45a38ull);
  for (const std::string* svg : {&trajectory, &snapshots}) {
    CHECK(svg->find("threat-history") == std::string::npos);
    CHECK(svg->find("earlier-route") == std::string::npos);
    CHECK(svg->find("added-threat") == std::string::npos);
  }
}

TEST_CASE("trajectory SVG draws the earlier routes and the threats' histories", "[report]") {
  const SceneGeometry scene = replannedScene();
  const auto samples = syntheticRun(scene, scene.starts.size(), 15.0, 0.1);
  const std::string svg = trajectorySvg(scene, samples, "replanned");
  std::string why;
  const bool balanced = tagsBalanced(svg, why);
  INFO(why);
  CHECK(balanced);
  CHECK_FALSE(hasNonFiniteText(svg));
  // The scenario's discs as before; the added threats dashed in their own colour.
  CHECK(countElements(svg, "circle", "threat") == scene.threats.size());
  CHECK(countElements(svg, "circle", "added-threat") == 2);
  CHECK(countElements(svg, "circle", "added-threat", "stroke-dasharray") == 2);
  CHECK(countElements(svg, "polyline", "earlier-route") == 2);
  CHECK(countElements(svg, "polyline", "earlier-route", "stroke-dasharray") == 2);
  CHECK(svg.find("Earlier route versions") != std::string::npos);
  CHECK(svg.find("Added threat") != std::string::npos);
  // Under the current route.
  CHECK(svg.find("class=\"earlier-route\"") < svg.find("<g id=\"route\">"));
  // The moving T2 and T12: their tracks, arrows, and a solid disc where they were last.
  CHECK(countElements(svg, "polyline", "threat-track") == 2);
  CHECK(countElements(svg, "polygon", "threat-arrow") == 2); // T2: 1 of its 2 segments moves; T12: 1
  CHECK(countElements(svg, "circle", "threat-end") == 2);
  CHECK(svg.find(">T2 at 15.0 s<") != std::string::npos);
  CHECK(svg.find(">T12 at 15.0 s<") != std::string::npos);
  CHECK(svg.find(">T11 (4.0-12.0 s)<") != std::string::npos);
  CHECK(svg.find(">T12 (from 6.0 s)<") != std::string::npos);
  CHECK(svg.find(">(until 8.0 s)<") != std::string::npos); // T4 removed
  CHECK(svg.find(">T2<") != std::string::npos);            // T2's scenario label as before

  SECTION("the view takes in the tracks") {
    SceneGeometry far = scene;
    far.threat_history.back().track.back().second = Vec2(400, 20); // T12 ends far east
    const std::string wide = trajectorySvg(far, samples, "far");
    const std::string plot = elementWith(wide, "rect", "", wide.find("<clipPath id=\"plot-clip\">"));
    const std::string end = elementWith(wide, "circle", "class=\"threat-end\"", wide.find(">T2 at 15.0 s<"));
    REQUIRE_FALSE(plot.empty());
    REQUIRE_FALSE(end.empty());
    CHECK(attribute(end, "cx") + attribute(end, "r") <= attribute(plot, "x") + attribute(plot, "width"));
    CHECK(attribute(end, "cx") - attribute(end, "r") >= attribute(plot, "x"));
  }
}

TEST_CASE("snapshot SVG draws each threat as it was at the panel's time", "[report]") {
  const SceneGeometry scene = replannedScene();
  const auto samples = syntheticRun(scene, scene.starts.size(), 15.0, 0.1);
  const std::string svg = snapshotsSvg(scene, samples, {5.4, 9.7, 14.6}, "replanned");
  std::string why;
  const bool balanced = tagsBalanced(svg, why);
  INFO(why);
  CHECK(balanced);
  CHECK_FALSE(hasNonFiniteText(svg));
  CHECK(countElements(svg, "polyline", "earlier-route") == 3 * 2);
  CHECK(svg.find("Earlier routes") != std::string::npos);
  CHECK(svg.find("Added threat") != std::string::npos);
  const auto panel = [&svg](int k) {
    const std::size_t from = svg.find("<g id=\"panel-" + std::to_string(k) + "\">");
    const std::size_t to = svg.find("<g id=\"panel-" + std::to_string(k + 1) + "\">");
    return svg.substr(from, to == std::string::npos ? std::string::npos : to - from);
  };
  // 5.4 s: T1..T10 (T4 not yet removed) and T11; 9.7 s: T4 gone, T12 there; 14.6 s: T11 gone.
  const std::string p0 = panel(0), p1 = panel(1), p2 = panel(2);
  CHECK(countElements(p0, "circle", "threat") == 10);
  CHECK(countElements(p0, "circle", "added-threat") == 1);
  CHECK(countOf(p0, ">T4<") == 1);
  CHECK(countOf(p0, ">T11<") == 1);
  CHECK(countOf(p0, ">T12<") == 0);
  CHECK(countElements(p1, "circle", "threat") == 9);
  CHECK(countElements(p1, "circle", "added-threat") == 2);
  CHECK(countOf(p1, ">T4<") == 0);
  CHECK(countOf(p1, ">T11<") == 1);
  CHECK(countOf(p1, ">T12<") == 1);
  CHECK(countElements(p2, "circle", "threat") == 9);
  CHECK(countElements(p2, "circle", "added-threat") == 1);
  CHECK(countOf(p2, ">T11<") == 0);
  CHECK(countOf(p2, ">T12<") == 1);
  for (const std::string* p : {&p0, &p1, &p2}) {
    CHECK(countOf(*p, ">T2<") == 1); // once, where it is, not also at its start
  }
  // Where they are, against T1 at (-50, -80), radius 15, drawn first: T2 at
  // (-75 + 2 (9.7 - 3), -10) = (-61.6, -10) at 9.7 s; T12 at (60, 20 - 2 (14.6 - 6)) = (60, 2.8).
  const auto checkAt = [](const std::string& p, const std::string& cls, Vec2 c) {
    const std::string t1 = elementWith(p, "circle", "class=\"threat\"");
    const std::string disc = elementWith(p, "circle", "class=\"" + cls + "\"", p.find("id=\"threat-history\""));
    REQUIRE_FALSE(disc.empty());
    const double scale = attribute(t1, "r") / 15.0; // [px/m]
    CHECK(attribute(disc, "cx") - attribute(t1, "cx") == Approx((c.x() + 50.0) * scale).margin(0.05));
    CHECK(attribute(t1, "cy") - attribute(disc, "cy") == Approx((c.y() + 80.0) * scale).margin(0.05));
  };
  checkAt(p1, "threat", Vec2(-61.6, -10.0));
  checkAt(p2, "added-threat", Vec2(60.0, 2.8));
  // T2's track so far, dashed.
  CHECK(countElements(p1, "polyline", "threat-track") == 2); // T2 and T12
}

TEST_CASE("default snapshot times", "[report]") {
  using V = std::vector<double>;
  CHECK(defaultSnapshotTimes(20.0) == V{5.4, 9.7, 14.6, 20.0});
  CHECK(defaultSnapshotTimes(15.0) == V{5.4, 9.7, 14.6});
  CHECK(defaultSnapshotTimes(14.6) == V{5.4, 9.7, 14.6});
  CHECK(defaultSnapshotTimes(12.0) == V{5.4, 9.7, 12.0});
  CHECK(defaultSnapshotTimes(8.0) == V{2.0, 4.0, 6.0, 8.0});
  CHECK(defaultSnapshotTimes(0.0).empty());
  CHECK(defaultSnapshotTimes(-1.0).empty());
  CHECK(defaultSnapshotTimes(std::numeric_limits<double>::quiet_NaN()).empty());
}

TEST_CASE("reportJson writes the timeline and the scene", "[report][timeline]") {
  RunReport r = sampleReport();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  r.timeline = {{0.0, 0.123456, 1.0, 0.8888888, 0.5, 7.0710678, -0.25, 0, 2, 0},
                {0.1 + 0.2, 0.99996, 0.75, 1.0, nan, 4.31765, 5.6155281, 1, 2, 2},
                {0.35, -0.5, 1.0, 1.0, 0.0123456, inf, inf, 1, 1, 1}};
  const SceneGeometry scene = replannedScene();
  const std::string text = reportJson(r, scene);
  CHECK_FALSE(hasNonFiniteText(text));
  const json j = json::parse(text);
  const json& tl = j["timeline"];
  const std::vector<std::string> keys = {"t", "order", "safety", "union", "algebraic_connectivity",
                                         "min_separation", "min_clearance", "arrived", "active", "intervening"};
  std::vector<std::string> got;
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(text);
  for (auto it = ordered["timeline"].begin(); it != ordered["timeline"].end(); ++it) {
    got.push_back(it.key());
  }
  CHECK(got == keys);
  for (const auto& k : keys) {
    INFO(k);
    REQUIRE(tl[k].is_array());
    CHECK(tl[k].size() == 3);
  }
  CHECK(tl["t"] == json::parse("[0.0, 0.3, 0.35]")); // to the microsecond: not 0.30000000000000004
  CHECK(tl["order"] == json::parse("[0.1235, 1.0, -0.5]"));
  CHECK(tl["union"][0].get<double>() == 0.8889);
  CHECK(tl["algebraic_connectivity"] == json::parse("[0.5, null, 0.01235]"));
  CHECK(tl["min_separation"] == json::parse("[7.071, 4.318, null]"));
  CHECK(tl["min_clearance"] == json::parse("[-0.25, 5.616, null]"));
  CHECK(tl["arrived"] == json::parse("[0, 1, 1]"));
  CHECK(tl["active"] == json::parse("[2, 2, 1]"));
  CHECK(tl["intervening"] == json::parse("[0, 2, 1]"));
  // Each array on one line, the rest pretty.
  CHECK(text.find("\n    \"order\": [0.1235, 1.0, -0.5],\n") != std::string::npos);
  CHECK(text.find("\n  },\n  \"scene\": {\n") != std::string::npos);

  const json& sc = j["scene"];
  REQUIRE(sc.is_object());
  CHECK(sc["target"] == json::array({90.0, 10.0}));
  CHECK(sc["target_radius"].get<double>() == 0.0);
  CHECK(sc["collision_radius"].is_null()); // not known
  REQUIRE(sc["threats"].size() == paperThreats().size());
  for (std::size_t i = 0; i < paperThreats().size(); ++i) {
    INFO("T" << i + 1);
    CHECK(sc["threats"][i]["id"] == i + 1);
    CHECK(sc["threats"][i]["center"] ==
          json::array({paperThreats()[i].center.x(), paperThreats()[i].center.y()}));
    CHECK(sc["threats"][i]["radius"].get<double>() == paperThreats()[i].radius);
  }
  CHECK(sc["starts"].size() == scene.starts.size());
  CHECK(sc["starts"][1] == json::array({-93.0, -80.0}));
  REQUIRE(sc["voronoi_edges"].size() == scene.voronoi_edges.size());
  CHECK(sc["voronoi_edges"][0] == json::parse("[[-48.0, -52.0], [-45.0, -12.0]]"));
  REQUIRE(sc["threat_history"].size() == 4);
  const json& t2 = sc["threat_history"][0];
  CHECK(t2["id"] == 2);
  CHECK(t2["t_removed"].is_null());
  CHECK(t2["added"] == false);
  CHECK(t2["track"] == json::parse("[[0.0, -75.0, -10.0], [3.0, -75.0, -10.0], [15.0, -51.0, -10.0]]"));
  const json& t11 = sc["threat_history"][2];
  CHECK(t11["id"] == 11);
  CHECK(t11["added"] == true);
  CHECK(t11["radius"].get<double>() == 8.0);
  CHECK(t11["t_appeared"].get<double>() == 4.0);
  CHECK(t11["t_removed"].get<double>() == 12.0);

  SceneGeometry known = scene;
  known.target_radius = 15.0;
  known.collision_radius = 1.0;
  const json k = json::parse(reportJson(r, known));
  CHECK(k["scene"]["target_radius"].get<double>() == 15.0);
  CHECK(k["scene"]["collision_radius"].get<double>() == 1.0);
  // Without a scene: null, and the timeline empty but there.
  const json plain = json::parse(reportJson(sampleReport()));
  CHECK(plain["scene"].is_null());
  CHECK(plain["timeline"]["t"] == json::array());
}

TEST_CASE("report.html is one self-contained, escaped page with its plots and tables", "[report][html]") {
  RunReport r = sampleReport();
  r.scenario = "a<b & \"c\"";
  for (int k = 0; k <= 3000; ++k) { // more ticks than a plot's line has points
    const double t = 0.05 * k;
    r.timeline.push_back({t, std::cos(0.01 * k), 1.0, 1.0, k % 4 == 0 ? 0.3 : std::numeric_limits<double>::quiet_NaN(),
                          5.0 + std::sin(0.02 * k), 3.0 - 0.001 * k, static_cast<std::uint32_t>(k / 1500), 2});
  }
  SceneGeometry scene = replannedScene();
  scene.collision_radius = 1.0;
  const auto samples = syntheticRun(scene, 2, 15.0, 0.1);
  const std::string trajectory = trajectorySvg(scene, samples, r.scenario);
  const std::string snapshots = snapshotsSvg(scene, samples, {5.4, 9.7}, r.scenario);
  const std::string html = reportHtml(r, scene, trajectory, snapshots);
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  for (const char* bad : {"http://", "https://", "<script", "<link", "@import", "url(http", "src="}) {
    INFO(bad);
    CHECK(html.find(bad) == std::string::npos);
  }
  CHECK_FALSE(hasNonFiniteText(html));
  std::string why;
  const bool balanced = tagsBalanced(html.substr(html.find("<html")), why);
  INFO(why);
  CHECK(balanced);
  // The name escaped everywhere, never raw.
  CHECK(html.find("a<b") == std::string::npos);
  CHECK(html.find("<h1 id=\"scenario\">a&lt;b &amp; &quot;c&quot;</h1>") != std::string::npos);
  CHECK(html.find("<title>a&lt;b &amp; &quot;c&quot;: swarmnet run report</title>") != std::string::npos);
  CHECK(html.find("<span id=\"success\">FAILED</span>") != std::string::npos);
  // One row per UAV.
  CHECK(countOf(html, "<tr data-uav=\"") == r.uavs.size());
  CHECK(countOf(html, "<tr data-uav=\"2\">") == 1);
  for (const char* plot : {"plot-order", "plot-safety", "plot-union", "plot-connectivity", "plot-min-separation",
                           "plot-min-clearance", "plot-arrivals"}) {
    INFO(plot);
    CHECK(countOf(html, std::string("<svg id=\"") + plot + "\"") == 1);
  }
  // Both pictures inline, their ids unique on the page.
  CHECK(countOf(html, "<svg ") == 2 + 7);
  CHECK(html.find("id=\"trj-plot-clip\"") != std::string::npos);
  CHECK(html.find("url(#trj-plot-clip)") != std::string::npos);
  CHECK(html.find("id=\"snp-panel-1\"") != std::string::npos);
  CHECK(html.find("id=\"legend\"") == std::string::npos);
  // The collision radius and the zero line of the clearance.
  CHECK(html.find(">collision radius 1.00 m<") != std::string::npos);
  CHECK(html.find(">threat edge<") != std::string::npos);
  // Decimated: no line of more than kHtmlPlotPoints points.
  for (std::size_t p = html.find("class=\"series\""); p != std::string::npos; p = html.find("class=\"series\"", p + 1)) {
    const std::size_t open = html.rfind("<polyline points=\"", p);
    const std::string points = html.substr(open, p - open);
    CHECK(countOf(points, ",") <= kHtmlPlotPoints * 2); // steps double the arrivals' points
  }
  // The tables, "none" where empty.
  for (const char* t : {"routes", "replans", "uavs", "faults", "hits"}) {
    CHECK(countOf(html, std::string("<table id=\"") + t + "\">") == 1);
  }
  CHECK(countOf(html, ">none</td>") == 2); // no route versions, no replans
  // Deterministic.
  CHECK(reportHtml(r, scene, trajectory, snapshots) == html);
}

TEST_CASE("writeRunOutputs writes the five files", "[report]") {
  const auto root = scratchDir("ok");
  const auto dir = root / "nested" / "run";
  const SceneGeometry scene = paperScene();
  const auto samples = syntheticRun(scene, 3, 4.0, 0.5);
  writeRunOutputs(dir.string(), sampleReport(), scene, samples, defaultSnapshotTimes(4.0));
  for (const char* name : {"report.json", "trajectories.csv", "trajectories.svg", "snapshots.svg", "report.html"}) {
    INFO(name);
    CHECK(std::filesystem::is_regular_file(dir / name));
  }
  CHECK(json::parse(slurp(dir / "report.json"))["scenario"] == "paper2012");
  std::ostringstream csv;
  writeTrajectoriesCsv(csv, samples);
  CHECK(slurp(dir / "trajectories.csv") == csv.str());
  CHECK(slurp(dir / "snapshots.svg").rfind("<svg", 0) == 0);
  CHECK(json::parse(slurp(dir / "report.json"))["scene"]["threats"].size() == scene.threats.size());
  CHECK(slurp(dir / "report.html").find("<svg id=\"plot-order\"") != std::string::npos);
  // Writing again into the existing directory works and gives the same bytes.
  const std::string first = slurp(dir / "trajectories.svg");
  writeRunOutputs(dir.string(), sampleReport(), scene, samples, defaultSnapshotTimes(4.0));
  CHECK(slurp(dir / "trajectories.svg") == first);
  std::filesystem::remove_all(root);
}

TEST_CASE("writeRunOutputs throws naming a path it cannot create", "[report]") {
  const auto root = scratchDir("fail");
  std::filesystem::create_directories(root);
  const auto blocker = root / "a_file";
  { std::ofstream(blocker) << "not a directory\n"; }
  const std::string dir = (blocker / "sub").string();
  try {
    writeRunOutputs(dir, sampleReport(), paperScene(), {}, {});
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(dir) != std::string::npos);
  }
  // The directory exists but a file inside cannot be opened: report.json is a directory.
  const auto dir2 = root / "d";
  std::filesystem::create_directories(dir2 / "report.json");
  try {
    writeRunOutputs(dir2.string(), sampleReport(), paperScene(), {}, {});
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find((dir2 / "report.json").string()) != std::string::npos);
  }
  std::filesystem::remove_all(root);
}

TEST_CASE("report.json read back through its schema is what was written (metrics aside)", "[report][schema]") {
  RunReport r = sampleReport();
  r.routes = {RouteVersionRecord{42, 2, "T11 added", 4.05, 81, 230.25, 140.0, {{-40.0, -20.0}, {90.0, 10.0}}}};
  r.replans = {ReplanRecord{3, "T2 moved 6.3 m", 15.0, 300}}; // no route came: route_version, t_flown, ... null
  r.timeline.push_back({0.1 + 0.2, 0.123456, 1.0, 1.0, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(), -0.25, 0, 2});
  r.timeline.push_back({0.35, 0.9, 0.5, 1.0, 0.25, 3.5, 1.0, 1, 2, 1});
  r.safety_filter = SafetyRecord{true, 40, 12.5, 3.25, 3, 1, 2};
  r.uavs[0].safety_filter = SafetyRecord{true, 25, 7.5, 3.25, 2, 1, 0};
  const SceneGeometry g = replannedScene();
  const ReportJson written = ReportJson::parse(reportJson(r, g));

  const auto back = written.get<RunReport>();
  CHECK(back.slots[0].agent_nonce == 0x2a24e7b6fe7c3fc4ull);
  CHECK(back.slots[1].released_s == -1.0);
  CHECK(back.uavs[0].loss_reason.empty());
  CHECK(back.uavs[1].arrival_time_s == -1.0);
  CHECK(back.replans[0].route_version == 0);
  CHECK(back.replans[0].tick_flown == -1);
  CHECK(back.comms.radio.model == swarmnet::RadioModel::Disc);
  REQUIRE(back.timeline.size() == 2);
  CHECK(back.timeline[0].t == 0.3);            // to the microsecond
  CHECK(back.timeline[0].order == 0.1235);     // 4 significant digits
  CHECK(std::isnan(back.timeline[0].connectivity));
  CHECK(std::isinf(back.timeline[0].min_separation));
  CHECK(back.timeline[1].intervening == 1);
  CHECK(back.safety_filter.ticks_changed == 40);
  CHECK(back.safety_filter.change_max == 3.25);
  CHECK(back.safety_filter.uavs_changed == 2);
  CHECK(back.uavs[0].safety_filter.ticks_relaxed_threats == 1);
  const auto scene = written.at("scene").get<SceneGeometry>();
  CHECK(scene.threats.size() == g.threats.size());
  CHECK(scene.threat_history[3].track[1].second == Vec2(60, 2));
  CHECK(scene.threat_history[3].t_removed == -1.0);

  ReportJson again = back;
  again["scene"] = scene;
  ReportJson expected = written;
  expected.erase("metrics");
  again.erase("metrics");
  CHECK(again == expected);
}

TEST_CASE("report.json's reader: a missing key is its default, a key of the wrong type is named", "[report][schema]") {
  const auto old = ReportJson::parse(R"({"scenario": "old", "uav_count": 3, "min_separation": null})").get<RunReport>();
  CHECK(old.scenario == "old");
  CHECK(old.mode == "lockstep");
  CHECK(old.uav_count == 3);
  CHECK(std::isinf(old.min_separation));
  CHECK(old.uavs.empty());
  CHECK_FALSE(old.route.present);
  CHECK_THROWS_WITH(ReportJson::parse(R"({"uav_count": "three"})").get<RunReport>(),
                    "key 'uav_count' must be a whole number >= 0");
  CHECK_THROWS_WITH(ReportJson::parse(R"({"hits": [{"t": "soon"}]})").get<RunReport>(), "key 't' must be a number");
  CHECK_THROWS_WITH(ReportJson::parse(R"({"starts": 3})").get<SceneGeometry>(), "key 'starts' must be an array");
  // Kinds are a closed list (event_kinds.hpp): every name reads back as its kind, others are named.
  for (const auto& [kind, name] : swarmnet::kFaultKinds) {
    const auto j = ReportJson::parse(std::string(R"({"faults": [{"kind": ")") + name + R"("}]})").get<RunReport>();
    REQUIRE(j.faults.size() == 1);
    CHECK(j.faults[0].kind == kind);
  }
  for (const auto& [kind, name] : swarmnet::kHitKinds) {
    const auto j = ReportJson::parse(std::string(R"({"hits": [{"kind": ")") + name + R"("}]})").get<RunReport>();
    REQUIRE(j.hits.size() == 1);
    CHECK(j.hits[0].kind == kind);
  }
  CHECK_THROWS_WITH(ReportJson::parse(R"({"faults": [{"kind": "silence"}]})").get<RunReport>(),
                    "key 'kind': unknown kind 'silence' (one of kill, restart, kill-planner, restart-planner, "
                    "kill-world, pause, resume, crash)");
  CHECK_THROWS_WITH(ReportJson::parse(R"({"hits": [{"kind": "near_miss"}]})").get<RunReport>(),
                    "key 'kind': unknown kind 'near_miss' (one of threat_entry, collision)");
  CHECK_THROWS_WITH(ReportJson::parse(R"({"hits": [{"kind": 1}]})").get<RunReport>(), "key 'kind' must be a string");
}

TEST_CASE("trajectory CSV read back: the samples written, empty fields NaN, bad rows named", "[report]") {
  const std::vector<TrajectorySample> samples = {
      {0.0, 1, Vec2(0.1, -0.2), Vec2(1.0 / 3.0, 2.0 / 3.0), {}},
      {0.1 + 0.2, 10, Vec2(123456.789012345678, -5e-324), Vec2(-0.0, 15.000000000000002), {2.0 / 3.0, SafetyNote::kNeighbours}},
      {14.6, 4294967295u, Vec2(1e-300, -1e300), Vec2(0, 0), {0.0, SafetyNote::kThreats}}};
  std::stringstream csv;
  writeTrajectoriesCsv(csv, samples);
  const auto back = readTrajectoriesCsv(csv, "t.csv");
  REQUIRE(back.size() == samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    CHECK(back[i].t == samples[i].t);
    CHECK(back[i].id == samples[i].id);
    CHECK(back[i].position == samples[i].position);
    CHECK(back[i].velocity == samples[i].velocity);
    CHECK(back[i].safety.change == samples[i].safety.change);
    CHECK(back[i].safety.relaxed == samples[i].safety.relaxed);
  }
  std::istringstream empty("t,id,x,y,vx,vy,safety_change,safety_relaxed\n1,3,,2,,0,0.5,1\n\n");
  const auto e = readTrajectoriesCsv(empty, "e.csv");
  REQUIRE(e.size() == 1);
  CHECK(std::isnan(e[0].position.x()));
  CHECK(e[0].position.y() == 2.0);
  CHECK(std::isnan(e[0].velocity.x()));
  CHECK(e[0].safety.change == 0.5);
  CHECK(e[0].safety.relaxed == SafetyNote::kNeighbours);
  // A file written before the safety filter's columns: read, with no note.
  std::istringstream old("t,id,x,y,vx,vy\n1,3,,2,,0\n0.5,1,1,2,3,4\n");
  const auto o = readTrajectoriesCsv(old, "o.csv");
  REQUIRE(o.size() == 2);
  CHECK(o[1].velocity == Vec2(3.0, 4.0));
  CHECK_FALSE(o[0].safety.changed());
  CHECK_FALSE(o[1].safety.changed());
  std::istringstream old_long("t,id,x,y,vx,vy\n0,1,0,0,1,0,0,0\n");
  CHECK_THROWS_WITH(readTrajectoriesCsv(old_long, "l.csv"), "l.csv: line 2: expected 6 numbers t,id,x,y,vx,vy");
  std::istringstream header("t,x\n");
  CHECK_THROWS_WITH(readTrajectoriesCsv(header, "h.csv"),
                    "h.csv: line 1: expected the header 't,id,x,y,vx,vy,safety_change,safety_relaxed' (or 't,id,x,y,vx,vy')");
  std::istringstream short_row("t,id,x,y,vx,vy,safety_change,safety_relaxed\n0,1,0,0,1,0,0,0\n0.1,1,2,3,4,5\n");
  CHECK_THROWS_WITH(readTrajectoriesCsv(short_row, "s.csv"),
                    "s.csv: line 3: expected 8 numbers t,id,x,y,vx,vy,safety_change,safety_relaxed");
  std::istringstream no_id("t,id,x,y,vx,vy,safety_change,safety_relaxed\n0,0,0,0,1,0,0,0\n");
  CHECK_THROWS_WITH(readTrajectoriesCsv(no_id, "i.csv"), "i.csv: line 2: bad time or id");
  // A note the filter cannot have made: a change not finite or negative, an unknown relaxation.
  for (const char* bad : {"0,1,0,0,1,0,,0", "0,1,0,0,1,0,-0.5,0", "0,1,0,0,1,0,inf,0", "0,1,0,0,1,0,0,3",
                          "0,1,0,0,1,0,0,1.5", "0,1,0,0,1,0,0,"}) {
    INFO(bad);
    std::istringstream in(std::string("t,id,x,y,vx,vy,safety_change,safety_relaxed\n") + bad + "\n");
    CHECK_THROWS_WITH(readTrajectoriesCsv(in, "n.csv"),
                      "n.csv: line 2: bad safety note (safety_change finite and >= 0, safety_relaxed 0, 1 or 2)");
  }
}
