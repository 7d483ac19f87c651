// The paper's scenario flown by the real processes over DDS: outcome, determinism, realtime,
// the planner's command-line route, and that no process is left behind.
#include "harness.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace swarmnet;
using namespace swarmnet::test;

namespace {

const std::string kPaper = "scenarios/paper2012.yaml";

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

std::vector<Vec2> waypointsOf(const nlohmann::json& j) {
  std::vector<Vec2> w;
  for (const auto& p : j) {
    w.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return w;
}

/// Smallest distance from the route polyline to a threat disc's edge (negative: inside), recomputed here.
double routeClearance(const std::vector<Vec2>& w, const std::vector<Disc>& threats) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    for (const auto& t : threats) {
      best = std::min(best, segmentDistance(t.center, w[i], w[i + 1]) - t.radius);
    }
  }
  return best;
}

void checkSuccessfulMission(const nlohmann::json& r, const std::string& mode) {
  CHECK(r["mode"] == mode);
  CHECK(r["uav_count"] == 10);
  CHECK(r["arrived_count"] == 10);
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["collisions"] == 0);
  CHECK(r["success"] == true);
  CHECK(r["min_threat_clearance"].get<double>() >= 0.0);
  CHECK(r["min_separation"].get<double>() >= 1.0); // the scenario's collision radius
  REQUIRE(r["uavs"].size() == 10);
  for (const auto& u : r["uavs"]) {
    CHECK(u["arrived"] == true);
    CHECK(u["threat_entries"] == 0);
    CHECK(u["arrival_time_s"].get<double>() > 0.0);
    CHECK(u["arrival_time_s"].get<double>() <= r["mission_time_s"].get<double>());
    // Start to target is at least ~150 m for every UAV; a path much longer than the route means wandering.
    CHECK(u["path_length"].get<double>() > 150.0);
    CHECK(u["path_length"].get<double>() < 400.0);
  }
  // The route the swarm flew keeps clear of every threat disc (recomputed from the waypoints).
  REQUIRE(r["route"].is_object());
  CHECK(routeClearance(waypointsOf(r["route"]["waypoints"]), threatsOf(std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper)) >= 0.0);
}

/// Arrival times and final positions of the trajectory file, for a plausibility check.
std::size_t csvRows(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) {
    n += c == '\n' ? 1 : 0;
  }
  return n == 0 ? 0 : n - 1; // minus the header
}

} // namespace

TEST_CASE("paper scenario in lock-step: all arrive, no threat entry, no collision", "[integration][mission]") {
  DomainLease domain;
  const auto out = freshDir("paper-lockstep");
  const auto res = runSwarm(kPaper, out, domain.id());
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto report = readJson(out + "/report.json");
  checkSuccessfulMission(report, "lockstep");
  // The paper's figure 6 has the swarm at the target by about 14.6 s: the whole swarm arrives
  // between 13 and 18 s.
  CHECK(report["mission_time_s"].get<double>() >= 13.0);
  CHECK(report["mission_time_s"].get<double>() <= 18.0);
  // Every UAV's trajectory is in the CSV, one row per UAV per tick.
  const auto csv = readFile(out + "/trajectories.csv");
  CHECK(csv.rfind("t,id,x,y,vx,vy,safety_change,safety_relaxed\n", 0) == 0);
  const double dt = 0.05;
  const auto ticks = static_cast<std::size_t>(std::lround(report["mission_time_s"].get<double>() / dt)) + 1;
  CHECK(csvRows(csv) == 10 * ticks);
  for (const char* svg : {"/trajectories.svg", "/snapshots.svg"}) {
    const auto text = readFile(out + svg);
    CHECK(text.find("<svg") != std::string::npos);
    CHECK(text.find("</svg>") != std::string::npos);
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("lock-step is deterministic whatever the start order", "[integration][determinism]") {
  DomainLease domain;
  const auto a = freshDir("determinism-a");
  const auto b = freshDir("determinism-b");
  const auto ra = runSwarm(kPaper, a, domain.id(), "--start-order normal");
  INFO(ra.output);
  REQUIRE(ra.exit_code == 0);
  const auto rb = runSwarm(kPaper, b, domain.id(), "--start-order reverse");
  INFO(rb.output);
  REQUIRE(rb.exit_code == 0);
  const auto ta = readFile(a + "/trajectories.csv");
  const auto tb = readFile(b + "/trajectories.csv");
  CHECK(csvRows(ta) > 100);
  CHECK(ta == tb);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("paper scenario in realtime: the mission completes", "[integration][realtime]") {
  DomainLease domain;
  const auto out = freshDir("paper-realtime");
  const auto res = runSwarm(kPaper, out, domain.id(), "--mode realtime");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto report = readJson(out + "/report.json");
  checkSuccessfulMission(report, "realtime");
  // Realtime: the wall time follows the simulated time.
  CHECK(report["wall_time_s"].get<double>() >= 0.8 * report["mission_time_s"].get<double>());
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("swarm-planner --plan-only prints the route as JSON", "[integration][planner]") {
  const auto threats = threatsOf(std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper);
  SECTION("default mode keeps out of every threat disc") {
    const auto res = run(SWARMNET_BUILD_DIR "/bin/swarm-planner --plan-only --scenario " + kPaper);
    REQUIRE(res.exit_code == 0);
    const auto j = nlohmann::json::parse(res.output);
    CHECK(j["mode"] == "safe");
    const auto w = waypointsOf(j["waypoints"]);
    REQUIRE(w.size() >= 3);
    CHECK(w.front().isApprox(Vec2(-80.9, -80.0), 1e-12)); // centroid of the UAVs' starts
    CHECK(w.back() == Vec2(90.0, 10.0));
    CHECK(routeClearance(w, threats) >= 0.0);
    // Safe mode is a constraint on top of the paper's cost, and says so.
    CHECK(j["constraint"]["kind"] == "clearance");
    CHECK(j["constraint"]["satisfied"] == true);
    CHECK(routeClearance(w, threats) >= j["constraint"]["clearance"].get<double>());
    CHECK(j["length_scale"].get<double>() == 12.5); // the mean threat radius
  }
  SECTION("paper mode: cost and length equal a recomputation from the waypoints") {
    const auto res = run(SWARMNET_BUILD_DIR "/bin/swarm-planner --plan-only --cost paper --scenario " + kPaper);
    REQUIRE(res.exit_code == 0);
    const auto j = nlohmann::json::parse(res.output);
    CHECK(j["mode"] == "paper");
    const double k = j["k"].get<double>();
    CHECK(k == 0.5);
    const double s = j["length_scale"].get<double>();
    CHECK(s == 12.5); // lengths in units of the mean threat radius
    CHECK(j["constraint"].is_null());
    const auto w = waypointsOf(j["waypoints"]);
    double length = 0.0;
    double threat = 0.0;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      const double L = (w[i + 1] - w[i]).norm();
      double sum = 0.0;
      for (const auto& t : threats) {
        for (double f : {1.0 / 6.0, 0.5, 5.0 / 6.0}) {
          const double d = (w[i] + f * (w[i + 1] - w[i]) - t.center).norm();
          sum += std::pow(s / d, 4);
        }
      }
      length += L;
      threat += L / s / 10.0 * sum;
    }
    CHECK(j["length"].get<double>() == Approx(length).epsilon(1e-9));
    CHECK(j["threat_cost"].get<double>() == Approx(threat).epsilon(1e-9));
    CHECK(j["cost"].get<double>() == Approx(k * threat + (1 - k) * length / s).epsilon(1e-9));
    // In units of s the paper's cost itself keeps the route out of every disc at the default k...
    CHECK(routeClearance(w, threats) > 0.0);
    // ...and only k = 0 (length alone) cuts through T1.
    const auto r0 = run(SWARMNET_BUILD_DIR "/bin/swarm-planner --plan-only --cost paper --k 0 --scenario " + kPaper);
    REQUIRE(r0.exit_code == 0);
    CHECK(routeClearance(waypointsOf(nlohmann::json::parse(r0.output)["waypoints"]), threats) < 0.0);
  }
  SECTION("--exact gives the same route") {
    const auto a = run(SWARMNET_BUILD_DIR "/bin/swarm-planner --plan-only --cost paper --scenario " + kPaper);
    const auto b = run(SWARMNET_BUILD_DIR "/bin/swarm-planner --plan-only --cost paper --exact --scenario " + kPaper);
    REQUIRE(a.exit_code == 0);
    REQUIRE(b.exit_code == 0);
    const auto ja = nlohmann::json::parse(a.output), jb = nlohmann::json::parse(b.output);
    CHECK(ja["waypoints"] == jb["waypoints"]);
    CHECK(ja["cost"] == jb["cost"]);
    CHECK(jb["exact"] == true);
  }
}

TEST_CASE("bad options and a missing scenario give a clear error and exit 2", "[integration][cli]") {
  const auto a = run(SWARMNET_BUILD_DIR "/bin/swarm-world --scenario does-not-exist.yaml --check");
  CHECK(a.exit_code == 2);
  CHECK(a.output.find("does-not-exist.yaml") != std::string::npos);
  const auto b = run(SWARMNET_BUILD_DIR "/bin/swarm-agent --id 1 --bogus");
  CHECK(b.exit_code == 2);
  CHECK(b.output.find("bogus") != std::string::npos);
  const auto c = run(SWARMNET_BUILD_DIR "/bin/swarm-planner --plan-only");
  CHECK(c.exit_code == 2);
  CHECK(c.output.find("--scenario") != std::string::npos);
  const auto d = run("scripts/run_swarm.sh " + kPaper + " --mode sideways --no-build --build-dir " SWARMNET_BUILD_DIR);
  CHECK(d.exit_code == 2);
  CHECK(d.output.find("--mode") != std::string::npos);
}

TEST_CASE("the in-process flight (swarm-sim) is the processes' lock-step flight, byte for byte",
          "[integration][determinism][offline]") {
  // swarm-sim runs the planner, behaviour and world cores in one process; the DDS run is the real
  // processes. Same trajectories, same report values: the offline campaigns fly what the swarm flies.
  DomainLease domain;
  const auto dir = freshDir("offline-equals-dds");
  const auto generated = dir + "/gen.yaml";
  const auto gen = run(SWARMNET_BUILD_DIR "/bin/swarm-scenario --seed 7 --uavs 30 --threats 10 --out " + generated);
  INFO(gen.output);
  REQUIRE(gen.exit_code == 0);
  // tests/unit/test_safe_flight.cpp's head-on pair: the safety filter changes both commands on most
  // ticks (neither arrives: exit 1), so its note crosses the wire (command, world state) on each.
  const auto head_on = dir + "/head-on.yaml";
  std::ofstream(head_on) << "world: {dt: 0.05, duration: 12, collision_radius: 1, target_radius: 0.5}\n"
                            "threats: []\ntarget: [50, 0.5]\nuavs:\n  - [0, 0]\n  - [100, 0]\n"
                            "behavior: {avoid_horizon: 0, weights: {neighbour: 0, separation: 0}}\n";
  for (const auto& [scenario, exit_code] : std::vector<std::pair<std::string, int>>{
           {std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper, 0}, {generated, 0}, {head_on, 1}}) {
    INFO(scenario);
    const auto dds = dir + "/dds";
    const auto sim = dir + "/sim";
    const auto rd = runSwarm(scenario, dds, domain.id());
    INFO(rd.output);
    REQUIRE(rd.exit_code == exit_code);
    const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + scenario + " --out " + sim);
    INFO(rs.output);
    REQUIRE(rs.exit_code == exit_code);
    const auto a = readFile(dds + "/trajectories.csv");
    const auto b = readFile(sim + "/trajectories.csv");
    CHECK(csvRows(a) > 100);
    CHECK(a == b);
    if (scenario == head_on) {
      CHECK(readJson(dds + "/report.json")["safety_filter"]["ticks_changed"].get<int>() > 100);
    }
    const auto ja = readJson(dds + "/report.json");
    const auto jb = readJson(sim + "/report.json");
    for (const char* key : {"arrived_count", "mission_time_s", "threat_entries_total", "collisions", "min_separation",
                            "min_threat_clearance", "uavs", "hits", "success"}) {
      INFO(key);
      CHECK(ja[key] == jb[key]);
    }
    CHECK(ja["route"]["waypoints"] == jb["route"]["waypoints"]);
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

namespace {
/// The report's replans, each flown by every UAV within `max_ticks` of its tick on a route planned
/// on it (a version that report.routes holds with that picture_version or a newer one).
void checkReplansFlown(const nlohmann::json& r, int max_ticks) {
  REQUIRE(r["replans"].is_array());
  for (const auto& p : r["replans"]) {
    INFO(p.dump());
    REQUIRE(p["route_version"].is_number());
    REQUIRE(p["latency_ticks"].is_number());
    CHECK(p["latency_ticks"].get<int>() >= 0);
    CHECK(p["latency_ticks"].get<int>() <= max_ticks);
    CHECK(p["tick_flown"].get<int>() == p["tick"].get<int>() + p["latency_ticks"].get<int>());
    CHECK(p["latency_wall_ms"].get<double>() >= 0.0);
    bool planned_on_it = false;
    for (const auto& v : r["routes"]) {
      planned_on_it = planned_on_it || (v["version"] == p["route_version"] &&
                                        v["picture_version"].get<int>() >= p["picture_version"].get<int>());
    }
    CHECK(planned_on_it);
  }
}

/// The threat entries of a report, each into threat `id`, at `from` or later.
void checkEntriesOnlyInto(const nlohmann::json& r, int id, double from) {
  for (const auto& h : r["hits"]) {
    if (h["kind"] == "threat_entry") {
      CHECK(h["other_id"] == id);
      CHECK(h["t"].get<double>() > from);
    }
  }
}
} // namespace

TEST_CASE("a pop-up threat on the route: replanned, every agent on the new route at its tick, byte for byte swarm-sim",
          "[integration][determinism][events][replan]") {
  // scenarios/paper2012-popup.yaml: T11 appears at t = 3 s on the route ahead. The world publishes
  // threat picture 2, holds the tick for the planner's new route, and names both in the states of
  // that tick: every agent flies the new route from tick 60 (0 ticks of latency, the bound is 3).
  DomainLease domain;
  const auto dir = freshDir("popup");
  const std::string scenario = std::string(SWARMNET_SOURCE_DIR) + "/scenarios/paper2012-popup.yaml";
  const auto dds = dir + "/dds";
  const auto rd = runSwarm(scenario, dds, domain.id());
  INFO(rd.output);
  REQUIRE(rd.exit_code == 0);
  const auto r = readJson(dds + "/report.json");
  CHECK(r["arrived_count"] == 10);
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["collisions"] == 0);
  CHECK(r["min_threat_clearance"].get<double>() > 0.0);
  // Two route versions: the start's and the replan on picture 2, which goes another way.
  REQUIRE(r["routes"].size() == 2);
  CHECK(r["routes"][0]["picture_version"] == 1);
  CHECK(r["routes"][1]["picture_version"] == 2);
  CHECK(r["routes"][1]["reason"] == "T11 added");
  CHECK(r["routes"][1]["tick"] == 60);
  CHECK(r["routes"][0]["version"] != r["routes"][1]["version"]);
  CHECK(r["route"]["version"] == r["routes"][1]["version"]);
  REQUIRE(r["replans"].size() == 1);
  CHECK(r["replans"][0]["picture_version"] == 2);
  CHECK(r["replans"][0]["reason"] == "T11 added");
  CHECK(r["replans"][0]["tick"] == 60);
  CHECK(r["replans"][0]["t"].get<double>() == Approx(3.0).margin(1e-9));
  CHECK(r["replans"][0]["latency_ticks"] == 0);
  checkReplansFlown(r, 3);
  // The new route keeps out of T11 grown by the clearance (10 m): the start's ran through it.
  const auto dist = [](const nlohmann::json& wps, double x, double y) {
    double best = 1e300;
    for (std::size_t i = 1; i < wps.size(); ++i) {
      const double ax = wps[i - 1][0], ay = wps[i - 1][1], bx = wps[i][0], by = wps[i][1];
      const double dx = bx - ax, dy = by - ay;
      const double u = std::clamp(((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      best = std::min(best, std::hypot(ax + u * dx - x, ay + u * dy - y));
    }
    return best;
  };
  CHECK(dist(r["routes"][0]["waypoints"], -25, -10) < 10.0);
  CHECK(dist(r["routes"][1]["waypoints"], -25, -10) >= 20.0 - 1e-9);
  // Every agent logged the new picture and switched to the new route.
  for (int id = 1; id <= 10; ++id) {
    const auto a = readFile(dds + "/logs/agent-" + std::to_string(id) + ".log");
    CHECK(a.find("threat picture 2 (T11 added)") != std::string::npos);
  }
  // The same flight in one process.
  const auto sim = dir + "/sim";
  const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + scenario + " --out " + sim);
  INFO(rs.output);
  CHECK(rs.exit_code == 0);
  CHECK(readFile(dds + "/trajectories.csv") == readFile(sim + "/trajectories.csv"));
  const auto rsj = readJson(sim + "/report.json");
  CHECK(rsj["routes"].size() == 2);
  CHECK(rsj["routes"][1]["version"] == r["routes"][1]["version"]);
  // Without replanning the swarm keeps the start's route: the threat behaviour alone does not keep
  // it out of T11 (behavior.safety false); the safety filter does (issue 24), though two UAVs are
  // held in front of it and the run ends at its time limit.
  const auto unsafe = dir + "/popup-unfiltered.yaml";
  {
    std::string text = readFile(scenario);
    const auto at = text.find("\nbehavior:\n");
    REQUIRE(at != std::string::npos);
    text.insert(at + 11, "  safety: false\n");
    std::ofstream(unsafe) << text;
  }
  const auto no = dir + "/no-replan";
  const auto rn = runSwarm(unsafe, no, domain.id(), "--no-replan");
  INFO(rn.output);
  CHECK(rn.exit_code == 1);
  const auto n = readJson(no + "/report.json");
  CHECK(n["threat_entries_total"].get<int>() > 0);
  checkEntriesOnlyInto(n, 11, 3.0);
  CHECK(n["routes"].size() == 1);
  REQUIRE(n["replans"].size() == 1);
  CHECK(n["replans"][0]["route_version"].is_null());
  CHECK(n["safety_filter"]["enabled"] == false);
  const auto kept = dir + "/no-replan-filtered";
  const auto rk = runSwarm(scenario, kept, domain.id(), "--no-replan");
  INFO(rk.output);
  const auto k = readJson(kept + "/report.json");
  CHECK(k["threat_entries_total"].get<int>() == 0);
  CHECK(k["collisions"].get<int>() == 0);
  CHECK(k["min_threat_clearance"].get<double>() >= 0.0);
  CHECK(k["safety_filter"]["ticks_changed"].get<int>() > 0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("threat events add, move and remove: a replan on each, over DDS as in swarm-sim, byte for byte",
          "[integration][determinism][events][replan]") {
  // The paper's scenario with T2 drifting from t = 0, a threat that pops up on the swarm's way at
  // t = 4 s and is removed at t = 12 s; and the moving-threat scenario (T11 crossing the last leg).
  DomainLease domain;
  const auto dir = freshDir("threat-events");
  const auto events = dir + "/events.yaml";
  {
    std::ofstream f(events);
    f << readFile(std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper)
      << "events:\n"
         "  - {t: 0, move_threat: {id: 2, velocity: [1, 0]}}\n"
         "  - {t: 4, add_threat: [-22, -17, 6]}\n"
         "  - {t: 12, remove_threat: 11}\n";
  }
  for (const std::string scenario : {events, std::string(SWARMNET_SOURCE_DIR) + "/scenarios/paper2012-moving.yaml"}) {
    INFO(scenario);
    const auto dds = dir + "/dds";
    const auto sim = dir + "/sim";
    const auto rd = runSwarm(scenario, dds, domain.id());
    INFO(rd.output);
    CHECK(rd.exit_code == 0);
    const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + scenario + " --out " + sim);
    INFO(rs.output);
    CHECK(rs.exit_code == 0);
    const auto a = readFile(dds + "/trajectories.csv");
    CHECK(csvRows(a) > 100);
    CHECK(a == readFile(sim + "/trajectories.csv"));
    const auto r = readJson(dds + "/report.json");
    const auto q = readJson(sim + "/report.json");
    for (const char* key : {"arrived_count", "threat_entries_total", "collisions", "min_threat_clearance", "uavs", "hits",
                            "success"}) {
      INFO(key);
      CHECK(r[key] == q[key]);
    }
    CHECK(r["threat_entries_total"] == 0);
    CHECK(r["arrived_count"] == 10);
    checkReplansFlown(r, 3);
    // The same pictures and routes as the in-process flight (wall times aside).
    REQUIRE(r["replans"].size() == q["replans"].size());
    for (std::size_t i = 0; i < r["replans"].size(); ++i) {
      for (const char* key : {"picture_version", "reason", "tick", "route_version", "tick_flown"}) {
        INFO(i << " " << key);
        CHECK(r["replans"][i][key] == q["replans"][i][key]);
      }
    }
    REQUIRE(r["routes"].size() == q["routes"].size());
    for (std::size_t i = 0; i < r["routes"].size(); ++i) {
      CHECK(r["routes"][i]["version"] == q["routes"][i]["version"]);
      CHECK(r["routes"][i]["waypoints"] == q["routes"][i]["waypoints"]);
    }
    if (scenario == events) {
      // T2 moves at 1 m/s (radius 10, replan_motion 0.5: a picture each 5 m), T11 added, T11 removed.
      std::vector<std::string> reasons;
      for (const auto& p : r["replans"]) {
        reasons.push_back(p["reason"].get<std::string>());
      }
      CHECK(std::count(reasons.begin(), reasons.end(), "T11 added") == 1);
      CHECK(std::count(reasons.begin(), reasons.end(), "T11 removed") == 1);
      CHECK(std::count_if(reasons.begin(), reasons.end(), [](const std::string& x) { return x.rfind("T2 moved ", 0) == 0; }) >= 2);
    } else {
      // T11 moves 4 m/s, radius 8: a picture every 4 m, i.e. each second.
      CHECK(r["replans"].size() >= 10);
      for (const auto& p : r["replans"]) {
        CHECK(p["reason"].get<std::string>().rfind("T11 moved ", 0) == 0);
      }
    }
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("lock-step trajectories are byte-identical whatever the process layout", "[integration][determinism][layout]") {
  // One UAV per process (the default), K per process sharing a participant (--agents-per-process,
  // swarm-agent --ids; uneven groups too), every UAV in one process, and per-cell partitions
  // (--cells): the same flight as the in-process reference (swarm-sim), byte for byte.
  DomainLease domain;
  const auto dir = freshDir("layouts");
  const auto generated = dir + "/gen.yaml";
  const auto gen = run(SWARMNET_BUILD_DIR "/bin/swarm-scenario --seed 11 --uavs 30 --threats 10 --out " + generated);
  INFO(gen.output);
  REQUIRE(gen.exit_code == 0);
  struct Layout {
    std::string scenario;
    std::string options;
    std::string first_log; ///< the log of the process that flies UAV 1
  };
  const std::string paper = std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper;
  // Both comms: radio (the default: the world hands each UAV what a perfect radio heard) and
  // direct (each agent reads the others' own states on the bus): the same flight, byte for byte.
  for (const Layout& l : {Layout{paper, "--agents-per-process 3", "agent-1-3.log"},
                          Layout{paper, "--agents-per-process 10", "agent-1-10.log"},
                          Layout{paper, "--comms direct", "agent-1.log"},
                          Layout{paper, "--comms direct --agents-per-process 3", "agent-1-3.log"},
                          Layout{paper, "--comms direct --cells", "agent-1.log"},
                          Layout{generated, "--agents-per-process 7", "agent-1-7.log"},
                          Layout{generated, "--comms direct --agents-per-process 7", "agent-1-7.log"},
                          Layout{generated, "--agents-per-process 30", "agent-1-30.log"},
                          Layout{generated, "--comms direct", "agent-1.log"}}) {
    INFO(l.scenario << " " << l.options);
    const auto dds = dir + "/dds";
    const auto sim = dir + "/sim";
    const auto rd = runSwarm(l.scenario, dds, domain.id(), l.options);
    INFO(rd.output);
    REQUIRE(rd.exit_code == 0);
    CHECK(std::filesystem::exists(dds + "/logs/" + l.first_log));
    const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + l.scenario + " --out " + sim);
    INFO(rs.output);
    REQUIRE(rs.exit_code == 0);
    const auto a = readFile(dds + "/trajectories.csv");
    CHECK(csvRows(a) > 100);
    CHECK(a == readFile(sim + "/trajectories.csv"));
    const auto r = readJson(dds + "/report.json");
    // On a loaded host a tick may stall past the world's 1 s re-offer, and an agent answers the
    // frame again: the repeat that comes after the tick is counted late (commands.late), never a
    // bad sample, and the flight is the same.
    CHECK(r["dropped_samples"] == 0);
    CHECK(r["commands"]["late"].get<std::uint64_t>() <= r["commands"]["applied"].get<std::uint64_t>());
    const bool direct = l.options.find("--comms direct") != std::string::npos;
    CHECK(r["radio"]["comms"] == (direct ? "direct" : "radio"));
    CHECK(r["commands"]["age_ticks"]["max"] == 0); // lock-step: every command answers its own tick
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("a lossy, late radio: the processes fly it as swarm-sim does, byte for byte, and the report measures it",
          "[integration][determinism][radio]") {
  // The radio's every decision is a hash of (seed, tick, sender, receiver), made by the world; the
  // agents dead-reckon what is late and hold what is lost. So a lossy radio is as reproducible as
  // the perfect one: the processes (one per UAV, and 3 per process) and the in-process flight agree.
  DomainLease domain;
  const auto dir = freshDir("radio-disc");
  std::string text = readFile(std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper);
  text += "\nradio:\n  model: disc\n  range: 40\n  loss: 0.2\n  latency_ticks: 2\n  seed: 5\n  hold_ticks: 3\n";
  const auto scenario = dir + "/paper-disc.yaml";
  {
    std::ofstream f(scenario);
    f << text;
  }
  const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + scenario + " --out " + dir + "/sim");
  INFO(rs.output);
  REQUIRE(rs.exit_code == 0);
  const auto sim_csv = readFile(dir + "/sim/trajectories.csv");
  for (const std::string options : {"", "--agents-per-process 3"}) {
    INFO(options);
    const auto rd = runSwarm(scenario, dir + "/dds", domain.id(), options);
    INFO(rd.output);
    REQUIRE(rd.exit_code == 0);
    CHECK(readFile(dir + "/dds/trajectories.csv") == sim_csv);
    const auto r = readJson(dir + "/dds/report.json");
    const auto& radio = r["radio"];
    CHECK(radio["model"] == "disc");
    CHECK(radio["latency_ticks"] == 2);
    const double tried = radio["offered"].get<double>();
    REQUIRE(tried > 2000);
    // 20 % lost: the measured rate within 4.5 standard errors of 0.2.
    CHECK(std::abs(radio["loss_rate"].get<double>() - 0.2) <= 4.5 * std::sqrt(0.2 * 0.8 / tried));
    CHECK(radio["lost"].get<double>() + radio["heard"].get<double>() <= tried);
    CHECK(r["collisions"] == 0);
    CHECK(r["threat_entries_total"] == 0);
  }
  // The radio made a difference: the perfect radio's flight is another.
  const auto rp = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " SWARMNET_SOURCE_DIR "/" + kPaper + " --out " + dir +
                      "/perfect");
  REQUIRE(rp.exit_code == 0);
  CHECK(readFile(dir + "/perfect/trajectories.csv") != sim_csv);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("a wall time limit ends the run with the world's report, the reason stated", "[integration][cli]") {
  DomainLease domain;
  const auto out = freshDir("time-limit");
  // Realtime: the 17 s mission cannot finish in 3 s of wall time.
  const auto res = runSwarm(kPaper, out, domain.id(), "--mode realtime --time-limit 3");
  INFO(res.output);
  CHECK(res.exit_code == 1);
  const auto r = readJson(out + "/report.json");
  CHECK(r["end_reason"] == "wall time limit (3 s)");
  CHECK(r["success"] == false);
  CHECK(r["mission_time_s"].get<double>() > 0.5);
  CHECK(r["mission_time_s"].get<double>() < 4.0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("100 UAVs in lock-step: in 10 processes the mission succeeds, byte for byte the in-process flight",
          "[integration][scale]") {
  DomainLease domain;
  const auto dir = freshDir("scale-100");
  const auto generated = dir + "/gen.yaml";
  const auto gen = run(SWARMNET_BUILD_DIR "/bin/swarm-scenario --seed 3 --uavs 100 --threats 10 --out " + generated);
  INFO(gen.output);
  REQUIRE(gen.exit_code == 0);
  const auto rd = runSwarm(generated, dir + "/dds", domain.id(), "--agents-per-process 10 --time-limit 600");
  INFO(rd.output);
  REQUIRE(rd.exit_code == 0);
  const auto r = readJson(dir + "/dds/report.json");
  CHECK(r["uav_count"] == 100);
  CHECK(r["arrived_count"] == 100);
  CHECK(r["collisions"] == 0);
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["end_reason"] == "all arrived");
  const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + generated + " --out " + dir + "/sim");
  INFO(rs.output);
  REQUIRE(rs.exit_code == 0);
  CHECK(readFile(dir + "/dds/trajectories.csv") == readFile(dir + "/sim/trajectories.csv"));
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("100 UAV processes on this machine: no wedge, the run ends with the world's report", "[integration][scale]") {
  // One process per UAV on 2 cores (docs/performance.md: with the world as the radio about 5x real
  // time once flying); what is held here is that it flies to the end, and that an overloaded host
  // neither wedges the swarm nor loses the report: the time limit would end the run.
  DomainLease domain;
  const auto dir = freshDir("scale-100-processes");
  const auto generated = dir + "/gen.yaml";
  REQUIRE(run(SWARMNET_BUILD_DIR "/bin/swarm-scenario --seed 3 --uavs 100 --threats 10 --out " + generated).exit_code == 0);
  const auto rd = runSwarm(generated, dir + "/dds", domain.id(), "--time-limit 90 --start-timeout 60");
  INFO(rd.output);
  CHECK(rd.exit_code == 0);
  const auto r = readJson(dir + "/dds/report.json");
  CHECK(r["uav_count"] == 100);
  CHECK(r["arrived_count"] == 100);
  CHECK(r["radio"]["comms"] == "radio");
  CHECK(r["collisions"] == 0);
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["mission_time_s"].get<double>() > 1.0); // it flew, and went on flying
  if (rd.exit_code == 1) {
    CHECK(r["end_reason"] == "wall time limit (90 s)");
  }
  CHECK(processesOnDomain(domain.id()).empty());
}
