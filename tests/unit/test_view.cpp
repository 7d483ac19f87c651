// swarm-view's core (the model the page draws, the stream's deltas, the replay loader) and its
// web server, without DDS: the server on a loopback port of its own, asked by raw sockets.
#include "swarmnet/view/http_server.hpp"
#include "swarmnet/view/replay.hpp"
#include "swarmnet/view/run_view.hpp"
#include "swarmnet/view/view_app.hpp"
#include "loopback_client.hpp"

#include <catch2/catch.hpp>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <atomic>
#include <mutex>
#include <thread>

using namespace swarmnet;
using namespace swarmnet::view;
using Json = nlohmann::json;

namespace {

Scenario twoUavs() {
  Scenario s;
  s.name = "unit";
  s.world.dt = 0.1;
  s.world.duration = 10.0;
  s.world.target_radius = 5.0;
  s.world.collision_radius = 1.0;
  s.target = Vec2(100.0, 0.0);
  s.uavs = {Vec2(0.0, 0.0), Vec2(0.0, 10.0)};
  s.threats = {Threat{Vec2(50.0, 5.0), 8.0}};
  return s;
}

UavFix fix(std::uint32_t id, double x, double y, SafetyNote safety = {}) {
  return UavFix{id, x, y, 1.0, 0.0, UavMark::Active, safety};
}

} // namespace

TEST_CASE("frames: a tick's fixes become one frame when the next tick starts or the tick is whole", "[view]") {
  RunView v;
  v.setMission(twoUavs(), 7);
  v.addFix(0, 0.0, fix(2, 0.0, 10.0));
  v.addFix(0, 0.0, fix(1, 0.0, 0.0));
  CHECK(v.newestFrame() == nullptr);
  CHECK_FALSE(v.flushFrame(false)); // no frame yet to say how many fly: wait for the next tick
  v.addFix(1, 0.1, fix(1, 0.1, 0.0));
  REQUIRE(v.newestFrame() != nullptr);
  CHECK(v.newestFrame()->tick == 0);
  REQUIRE(v.newestFrame()->uavs.size() == 2);
  CHECK(v.newestFrame()->uavs[0].id == 1); // ascending ids
  CHECK(v.newestFrame()->uavs[1].y == 10.0);
  // Tick 1 is whole once both UAVs are in: no need to wait for tick 2.
  CHECK_FALSE(v.flushFrame(false));
  v.addFix(1, 0.1, fix(2, 0.1, 10.0));
  CHECK(v.flushFrame(false));
  CHECK(v.newestFrame()->tick == 1);
  CHECK(v.newestFrame()->uavs[0].x == 0.1);
  // An older tick's fix (a late word) does not move the frame back.
  v.addFix(0, 0.0, fix(1, -5.0, 0.0));
  CHECK_FALSE(v.flushFrame(true));
  CHECK(v.newestFrame()->tick == 1);
  // UAV 2 stops coming: forced, the frame shows it lost where it was last.
  v.addFix(2, 0.2, fix(1, 0.2, 0.0));
  CHECK_FALSE(v.flushFrame(false));
  CHECK(v.flushFrame(true));
  REQUIRE(v.newestFrame()->uavs.size() == 2);
  CHECK(v.newestFrame()->uavs[1].status == UavMark::Lost);
  CHECK(v.newestFrame()->uavs[1].x == 0.1);
  // Its fix of that tick comes after all (the frame was forced early): the frame shows it as it is.
  const auto seq = v.frameSeq();
  v.addFix(2, 0.2, UavFix{2, 0.2, 10.0, 1.0, 0.0, UavMark::Arrived, {}});
  CHECK(v.frameSeq() == seq + 1);
  REQUIRE(v.newestFrame()->tick == 2);
  REQUIRE(v.newestFrame()->uavs.size() == 2);
  CHECK(v.newestFrame()->uavs[1].id == 2);
  CHECK(v.newestFrame()->uavs[1].status == UavMark::Arrived);
  CHECK(v.newestFrame()->uavs[1].x == 0.2);
  CHECK(v.newestFrame()->uavs[0].x == 0.2); // UAV 1 as it was
}

TEST_CASE("frames: a UAV whose command the safety filter changed carries the mark, the others do not", "[view][safety]") {
  RunView v;
  v.setMission(twoUavs(), 7);
  v.addFix(0, 0.0, fix(1, 0.0, 0.0));
  v.addFix(0, 0.0, fix(2, 0.0, 10.0));
  v.addFix(1, 0.1, fix(1, 0.1, 0.0, SafetyNote{1.23456, SafetyNote::kNone}));
  v.addFix(1, 0.1, fix(2, 0.1, 10.0));
  REQUIRE(v.flushFrame(false));
  Json d = v.document();
  const Json& uavs = d["frame"]["uavs"];
  REQUIRE(uavs.size() == 2);
  REQUIRE(uavs[0].size() == 8);
  CHECK(uavs[0][0] == 1);
  CHECK(uavs[0][6].get<double>() == 1.23); // [m/s^2], 3 significant digits
  CHECK(uavs[0][7] == 0);
  CHECK(uavs[1][0] == 2);
  CHECK(uavs[1][6] == 0); // the behaviours' own command
  CHECK(uavs[1][7] == 0);
  CHECK(uavs[1].dump() == "[2,0.1,10.0,1.0,0.0,0,0,0]"); // an unchanged command costs ",0,0"
  // Boxed in: the relaxation travels with the change; the stream's delta carries the same frame.
  Cursor c;
  (void)v.delta(c);
  v.addFix(2, 0.2, fix(1, 0.2, 0.0, SafetyNote{0.5, SafetyNote::kThreats}));
  v.addFix(2, 0.2, fix(2, 0.2, 10.0, SafetyNote{0.0, SafetyNote::kNeighbours}));
  REQUIRE(v.flushFrame(false));
  const Json m = v.delta(c);
  CHECK(m["frame"]["uavs"][0][6].get<double>() == 0.5);
  CHECK(m["frame"]["uavs"][0][7] == 2);
  CHECK(m["frame"]["uavs"][1][6] == 0);
  CHECK(m["frame"]["uavs"][1][7] == 1);
  // A UAV that stops coming is drawn lost, and flies no command any more: no mark.
  v.addFix(3, 0.3, fix(2, 0.3, 10.0));
  REQUIRE(v.flushFrame(true));
  d = v.document();
  CHECK(d["frame"]["uavs"][0][5] == static_cast<int>(UavMark::Lost));
  CHECK(d["frame"]["uavs"][0][6] == 0);
  CHECK(d["frame"]["uavs"][0][7] == 0);
}

TEST_CASE("live: a world state's safety note becomes the fix's mark, a bad one drops the sample", "[view][safety]") {
  swarmnet_msg_WorldUavState s{};
  s.id = 2;
  s.tick = 4;
  s.t = 0.2;
  s.x = 1.0;
  s.y = 2.0;
  s.vx = 3.0;
  s.status = swarmnet_msg_UAV_ARRIVED;
  s.safety_change = 2.5;
  s.safety_relaxed = SafetyNote::kNeighbours;
  std::string why;
  const auto f = fixFromMsg(s, 3, 20.0, 5.0, &why);
  REQUIRE(f);
  CHECK(f->id == 2);
  CHECK(f->x == 1.0);
  CHECK(f->status == UavMark::Arrived);
  CHECK(f->safety.change == 2.5);
  CHECK(f->safety.relaxed == SafetyNote::kNeighbours);
  s.safety_change = 0.0;
  s.safety_relaxed = SafetyNote::kNone;
  REQUIRE(fixFromMsg(s, 3, 20.0, 5.0, &why));
  CHECK_FALSE(fixFromMsg(s, 3, 20.0, 5.0, &why)->safety.changed());
  auto bad = [&](double change, std::uint8_t relaxed) {
    s.safety_change = change;
    s.safety_relaxed = relaxed;
    why.clear();
    return fixFromMsg(s, 3, 20.0, 5.0, &why) ? std::string("kept") : why;
  };
  CHECK(bad(std::nan(""), 0) == "safety change of UAV 2 not in [0, 2 max_accel]");
  CHECK(bad(-0.1, 0) == "safety change of UAV 2 not in [0, 2 max_accel]");
  CHECK(bad(INFINITY, 0) == "safety change of UAV 2 not in [0, 2 max_accel]");
  CHECK(bad(10.1, 0) == "safety change of UAV 2 not in [0, 2 max_accel]"); // beyond 2 max_accel
  CHECK(bad(10.0, 2) == "kept");
  CHECK(bad(1.0, 3) == "safety relaxation code 3 of UAV 2 unknown (0, 1 or 2)");
  // The fix's own checks still come first.
  s.safety_change = 0.0;
  s.safety_relaxed = 0;
  s.x = std::nan("");
  CHECK_FALSE(fixFromMsg(s, 3, 20.0, 5.0, &why));
}

TEST_CASE("threats over time: the page's corners give the picture's centres at every time", "[view]") {
  // Property: for random tracks published in pictures at random times, the centre the page computes
  // from the marks (last corner at or before t, moved on at its velocity) is the track's centerAt(t).
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int trial = 0; trial < 50; ++trial) {
    RunView v;
    Scenario s = twoUavs();
    s.threats.clear();
    v.setMission(s, 1);
    std::vector<std::pair<double, ThreatTrack>> published; // (from t, track)
    double t = 0.0;
    ThreatTrack tr{1, Vec2(u(rng), u(rng)), 0.0, 5.0, Vec2(u(rng) / 10, u(rng) / 10)};
    for (std::uint32_t version = 1; version <= 5; ++version) {
      SwarmPicture p;
      p.run_id = 1;
      p.version = version;
      p.t = t;
      if (version > 1) {
        // the threat turns: a new track from where it is
        tr = ThreatTrack{1, tr.centerAt(t), t, 5.0, Vec2(u(rng) / 10, u(rng) / 10)};
      }
      p.threats = {tr};
      v.setPicture(p);
      published.emplace_back(t, tr);
      t += 1.0 + std::abs(u(rng)) / 10;
    }
    const Json d = v.document();
    REQUIRE(d["threats"].size() == 1);
    const Json& track = d["threats"][0]["track"];
    REQUIRE(track.size() == 5);
    for (double q = 0.0; q < t + 3.0; q += 0.37) {
      std::size_t i = 0;
      while (i + 1 < published.size() && published[i + 1].first <= q) {
        ++i;
      }
      const Vec2 want = published[i].second.centerAt(q);
      std::size_t k = 0;
      while (k + 1 < track.size() && track[k + 1][0].get<double>() <= q) {
        ++k;
      }
      const auto& c = track[k];
      const double dt = q - c[0].get<double>();
      CHECK(c[1].get<double>() + c[3].get<double>() * dt == Approx(want.x()).margin(1e-3));
      CHECK(c[2].get<double>() + c[4].get<double>() * dt == Approx(want.y()).margin(1e-3));
    }
  }
}

TEST_CASE("threats that appear and vanish get their times, a picture never goes back", "[view]") {
  RunView v;
  v.setMission(twoUavs(), 3);
  SwarmPicture p;
  p.run_id = 3;
  p.version = 2;
  p.t = 3.0;
  p.threats = {ThreatTrack{1, Vec2(50.0, 5.0), 0.0, 8.0, Vec2::Zero()}, ThreatTrack{2, Vec2(70.0, 0.0), 3.0, 4.0, Vec2::Zero()}};
  v.setPicture(p);
  p.version = 3;
  p.t = 6.5;
  p.threats.erase(p.threats.begin()); // T1 gone
  v.setPicture(p);
  SwarmPicture old = p;
  old.version = 2;
  old.threats.clear();
  v.setPicture(old); // older: ignored
  const Json d = v.document();
  REQUIRE(d["threats"].size() == 2);
  CHECK(d["threats"][0]["id"] == 1);
  CHECK(d["threats"][0]["t_off"] == 6.5);
  CHECK(d["threats"][0]["added"] == false);
  CHECK(d["threats"][1]["id"] == 2);
  CHECK(d["threats"][1]["t_on"] == 3.0);
  CHECK(d["threats"][1]["t_off"].is_null());
  CHECK(d["threats"][1]["added"] == true);
}

TEST_CASE("the stream: the whole document first, then only what a client lacks", "[view]") {
  RunView v;
  Cursor c;
  CHECK(v.delta(c).is_null()); // nothing before a mission
  v.setMission(twoUavs(), 5);
  v.addStatus(StatusPoint{0.0}, "running", false);
  Json m = v.delta(c);
  REQUIRE(m.is_object());
  CHECK(m["reset"] == true);
  CHECK(m["scenario"] == "unit");
  CHECK(m["uav_count"] == 2);
  CHECK(m["timeline"]["t"].size() == 1);
  CHECK(v.delta(c).is_null()); // up to date
  v.addHit(HitMark{HitKind::Collision, 1, 2, 0.5, 3.0, 4.0, 0.1});
  v.addHit(HitMark{HitKind::ThreatEntry, 2, 1, 0.6, 3.0, 4.0, 0.2});
  StatusPoint s;
  s.t = 0.1;
  s.arrived = 1;
  v.addStatus(s, "running", false);
  m = v.delta(c);
  CHECK_FALSE(m.contains("reset"));
  CHECK_FALSE(m.contains("threats")); // the scene did not change
  REQUIRE(m["hits"].size() == 2);
  CHECK(m["hits"][1]["kind"] == "threat_entry");
  CHECK(m["timeline"]["arrived"] == Json::array({1}));
  CHECK(v.delta(c).is_null());
  // A new run: the client starts over.
  v.setMission(twoUavs(), 6);
  m = v.delta(c);
  CHECK(m["reset"] == true);
  CHECK(m["hits"].empty());
  // Thinning: the timeline stays bounded and goes to the client whole.
  for (std::size_t i = 1; i <= RunView::kMaxTimeline + 10; ++i) {
    StatusPoint q;
    q.t = 0.1 * static_cast<double>(i);
    v.addStatus(q, "running", false);
  }
  CHECK(v.timelineSize() <= RunView::kMaxTimeline);
  m = v.delta(c);
  CHECK(m["timeline_reset"] == true);
  CHECK(m["timeline"]["t"].size() == v.timelineSize());
  CHECK(m["timeline"]["t"].back().get<double>() == Approx(0.1 * (RunView::kMaxTimeline + 10)));
}

TEST_CASE("no NaN on the page: a number that is not finite is null", "[view]") {
  CHECK(rounded(std::nan("")).is_null());
  CHECK(rounded(INFINITY).is_null());
  CHECK(rounded(1.23456789, 4).get<double>() == 1.235);
  RunView v;
  v.setMission(twoUavs(), 1);
  v.addStatus(StatusPoint{0.0}, "running", false); // metrics not sent: NaN
  const Json d = v.document();
  CHECK(d["timeline"]["order"][0].is_null());
  CHECK(d.dump().find("NaN") == std::string::npos);
}

namespace {

/// trajectories.csv of writeRun as swarm-world writes it now: UAV 1's command changed by the safety
/// filter on the step to t = 0.1 (2.5 m/s^2) and, boxed in, to t = 0.2; UAV 2's never.
constexpr const char* kSafetyCsv = "t,id,x,y,vx,vy,safety_change,safety_relaxed\n"
                                   "0,1,0,0,1,0,0,0\n0,2,0,2,1,0,0,0\n"
                                   "0.1,1,0.1,0,1,0,2.5,0\n0.1,2,0.1,2,1,0,0,0\n"
                                   "0.2,1,0.2,0,1,0,0.25,1\n";

/// A run folder written by hand: 2 UAVs, 3 ticks; UAV 2 lost after t = 0.1, UAV 1 arrived at 0.2.
/// trajectories.csv as a run before the safety filter's columns wrote it, or `csv`.
std::string writeRun(const std::string& name, const char* csv = nullptr) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarmnet-view-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "report.json") << R"({"scenario": "hand", "mode": "lockstep", "mission_time_s": 0.2, "success": false,
    "scene": {"target": [10, 0], "target_radius": 2, "threats": [{"id": 1, "center": [5, 5], "radius": 1}],
              "starts": [[0, 0], [0, 2]], "voronoi_edges": [[[0, 1], [2, 3]]],
              "threat_history": [{"id": 2, "radius": 1.5, "t_appeared": 0.1, "t_removed": null, "added": true,
                                  "track": [[0.1, 8, 8], [0.2, 9, 8]]}]},
    "routes": [{"version": 17, "picture_version": 1, "reason": "start", "t": 0, "tick": 0, "length": 10, "cost": 1,
                "waypoints": [[0, 1], [10, 0]]}],
    "uavs": [{"id": 1, "arrival_time_s": 0.2, "lost_time_s": null}, {"id": 2, "arrival_time_s": null, "lost_time_s": 0.15}],
    "hits": [{"kind": "collision", "uav_id": 1, "other_id": 2, "t": 0.1, "position": [1, 1], "depth": 0.2}],
    "faults": [{"kind": "kill", "uav_id": 2, "t_injected": 0.12}],
    "timeline": {"t": [0, 0.1, 0.2], "order": [1, 0.9, null], "arrived": [0, 0, 1], "active": [2, 2, 1]}})";
  std::ofstream(dir / "trajectories.csv")
      << (csv != nullptr ? csv : "t,id,x,y,vx,vy\n0,1,0,0,1,0\n0,2,0,2,1,0\n0.1,1,0.1,0,1,0\n0.1,2,0.1,2,1,0\n0.2,1,0.2,0,1,0\n");
  return dir.string();
}

} // namespace

TEST_CASE("replay: a run folder read back into frames, threats, routes and the timeline", "[view]") {
  const std::string dir = writeRun("good");
  const RunView v = loadRun(dir);
  const Json d = v.document();
  CHECK(d["mode"] == "replay");
  CHECK(d["scenario"] == "hand");
  CHECK(d["dt"].get<double>() == Approx(0.1));
  REQUIRE(d["frames"].size() == 3);
  CHECK(d["frames"][0]["tick"] == 0);
  CHECK(d["frames"][2]["tick"] == 2);
  // t = 0.2: UAV 1 has arrived; UAV 2 is gone, drawn lost where it was last.
  const Json& last = d["frames"][2]["uavs"];
  REQUIRE(last.size() == 2);
  CHECK(last[0][5] == static_cast<int>(UavMark::Arrived));
  CHECK(last[1][0] == 2);
  CHECK(last[1][1].get<double>() == 0.1);
  CHECK(last[1][5] == static_cast<int>(UavMark::Lost));
  CHECK(d["frames"][1]["uavs"][0][5] == static_cast<int>(UavMark::Active));
  // The added threat moves between its corners: 1 m/s east from t = 0.1.
  REQUIRE(d["threats"].size() == 2);
  CHECK(d["threats"][1]["t_on"] == 0.1);
  CHECK(d["threats"][1]["track"][0][3].get<double>() == Approx(10.0)); // (9 - 8) / 0.1
  CHECK(d["routes"][0]["version"] == 17);
  CHECK(d["voronoi"][0] == Json::array({0, 1, 2, 3}));
  CHECK(d["hits"][0]["kind"] == "collision");
  CHECK(d["faults"][0]["t"] == 0.12);
  CHECK(d["timeline"]["order"][2].is_null());
  CHECK(d["timeline"]["arrived"][2] == 1);
  // At most max_frames frames, the last kept.
  const Json thin = loadRun(dir, 2).document();
  REQUIRE(thin["frames"].size() == 2);
  CHECK(thin["frames"][1]["t"].get<double>() == Approx(0.2));
  std::filesystem::remove_all(dir);
}

TEST_CASE("replay: the safety filter's mark on the UAV whose command it changed, kept across thinned ticks", "[view][safety]") {
  const std::string dir = writeRun("safety", kSafetyCsv);
  const Json d = loadRun(dir).document();
  REQUIRE(d["frames"].size() == 3);
  auto mark = [&](const Json& frame, std::size_t i) { return std::make_pair(frame["uavs"][i][6].get<double>(), frame["uavs"][i][7].get<int>()); };
  CHECK(mark(d["frames"][0], 0) == std::make_pair(0.0, 0)); // tick 0: no command applied yet
  CHECK(mark(d["frames"][0], 1) == std::make_pair(0.0, 0));
  CHECK(mark(d["frames"][1], 0) == std::make_pair(2.5, 0));
  CHECK(mark(d["frames"][1], 1) == std::make_pair(0.0, 0)); // UAV 2: never changed
  CHECK(mark(d["frames"][2], 0) == std::make_pair(0.25, 1));
  CHECK(d["frames"][2]["uavs"][1][5] == static_cast<int>(UavMark::Lost));
  CHECK(mark(d["frames"][2], 1) == std::make_pair(0.0, 0));
  // Two frames of three: t = 0 and t = 0.2, which carries UAV 1's largest note since t = 0
  // (the change of the step to 0.1, the relaxation of the step to 0.2).
  const Json thin = loadRun(dir, 2).document();
  REQUIRE(thin["frames"].size() == 2);
  CHECK(mark(thin["frames"][0], 0) == std::make_pair(0.0, 0));
  CHECK(mark(thin["frames"][1], 0) == std::make_pair(2.5, 1));
  CHECK(mark(thin["frames"][1], 1) == std::make_pair(0.0, 0));
  // A run written before the columns: no UAV marked.
  const std::string old = writeRun("safety-old");
  const Json before = loadRun(old).document(); // a copy: the run loaded is a temporary
  for (const Json& f : before["frames"]) {
    for (const Json& u : f["uavs"]) {
      CHECK(u[6] == 0);
      CHECK(u[7] == 0);
    }
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(old);
}

TEST_CASE("replay: a bad run folder is named with what is wrong", "[view]") {
  const std::string dir = writeRun("bad");
  std::ofstream(dir + "/trajectories.csv") << "t,id,x,y,vx,vy\n0,1,0,0,1,0\n0.1,1,abc,0,1,0\n";
  CHECK_THROWS_WITH(loadRun(dir), dir + "/trajectories.csv: line 3: expected 6 numbers t,id,x,y,vx,vy");
  std::ofstream(dir + "/report.json") << "{\"scene\": {\"starts\": 3}}";
  CHECK_THROWS_WITH(loadRun(dir), dir + "/report.json: key 'starts' must be an array");
  std::ofstream(dir + "/report.json") << "{\"scenario\": \"old\"}";
  CHECK_THROWS_WITH(loadRun(dir), Catch::Contains("key 'scene' is missing"));
  std::filesystem::remove(dir + "/report.json");
  CHECK_THROWS_WITH(loadRun(dir), dir + "/report.json: cannot read (is this a run folder?)");
  std::filesystem::remove_all(dir);
}

namespace {

using Conn = swarmnet::test::LoopbackClient;

struct Served {
  ViewState state;
  HttpServer server;
  std::thread thread;
  Served(RunView v, ServerOptions o)
      : state(std::move(v)), server(o, state, spdlog::default_logger()), thread([this] { server.run(); }) {}
  ~Served() {
    server.stop();
    thread.join();
  }
};

ServerOptions quick() {
  ServerOptions o;
  o.port = 0;
  o.io_timeout = std::chrono::milliseconds(400);
  o.max_clients = 8;
  return o;
}

} // namespace

TEST_CASE("the server: page, files, run document, unknown paths, methods and huge headers refused", "[view][http]") {
  RunView v;
  v.setMission(twoUavs(), 9);
  Served s(std::move(v), quick());
  const auto port = s.server.port();
  {
    Conn c(port);
    c.send("GET / HTTP/1.1\r\nHost: x\r\n\r\nGET /view.js HTTP/1.1\r\nHost: x\r\n\r\n"); // two on one connection
    const std::string r = c.read("'use strict'", 5.0);
    CHECK(r.rfind("HTTP/1.1 200 OK", 0) == 0);
    CHECK(r.find("Content-Type: text/html") != std::string::npos);
    CHECK(r.find("<script src=\"view.js\"></script>") != std::string::npos);
    CHECK(r.find("Content-Type: text/javascript") != std::string::npos);
    CHECK(r.find("Content-Security-Policy: default-src 'self'") != std::string::npos);
  }
  {
    Conn c(port);
    c.send("GET /api/run HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const std::string r = c.read("", 5.0);
    const Json d = Json::parse(r.substr(r.find("\r\n\r\n") + 4));
    CHECK(d["scenario"] == "unit");
    CHECK(d["run_id"] == "0000000000000009");
  }
  auto status = [&](const std::string& req) {
    Conn c(port);
    c.send(req);
    const std::string r = c.read("\r\n", 5.0);
    return r.substr(0, r.find("\r\n"));
  };
  CHECK(status("GET /etc/passwd HTTP/1.1\r\n\r\n") == "HTTP/1.1 404 Not Found");
  CHECK(status("GET /../../view.js HTTP/1.1\r\n\r\n") == "HTTP/1.1 404 Not Found");
  CHECK(status("DELETE / HTTP/1.1\r\n\r\n") == "HTTP/1.1 405 Method Not Allowed");
  CHECK(status("GET / HTTP/1.1\r\nX: " + std::string(20000, 'x') + "\r\n\r\n") == "HTTP/1.1 431 Request Header Fields Too Large");
  CHECK(status("POST / HTTP/1.1\r\nContent-Length: 100000\r\n\r\n") == "HTTP/1.1 413 Payload Too Large");
  CHECK(status("\x01\x02garbage\r\n\r\n").rfind("HTTP/1.1 400 Bad Request", 0) == 0);
  // A request never finished is closed after the timeout; the server still answers others.
  Conn slow(port);
  slow.send("GET / HTTP/1.1\r\n");
  slow.read("", 2.0);
  CHECK(slow.closed());
  CHECK(status("GET / HTTP/1.1\r\n\r\n") == "HTTP/1.1 200 OK");
}

TEST_CASE("the stream: deltas as events, a client that does not read is closed, the others go on", "[view][http]") {
  RunView v;
  v.setMission(twoUavs(), 9);
  ServerOptions o = quick();
  o.io_timeout = std::chrono::milliseconds(1000);
  Served s(std::move(v), o);
  const auto port = s.server.port();
  Conn good(port);
  good.send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
  const std::string first = good.read("\"reset\":true", 5.0);
  CHECK(first.find("Content-Type: text/event-stream") != std::string::npos);
  CHECK(first.find("data: {") != std::string::npos);
  // The good client reads all the time, on a thread of its own, looking for the last frame's tick.
  std::atomic<bool> stop{false}, seen{false};
  std::thread reader([&] {
    std::string carry;
    while (!stop && !good.closed()) {
      const std::string window = carry + good.read("", 0.05);
      if (window.find("\"tick\":100000") != std::string::npos) {
        seen = true;
      }
      carry = window.substr(window.size() > 32 ? window.size() - 32 : 0);
    }
  });
  // A client that never reads, and a big stream of frames: its socket fills, and it is reset.
  Conn stalled(port);
  int rcv = 4096;
  ::setsockopt(stalled.fd(), SOL_SOCKET, SO_RCVBUF, &rcv, sizeof rcv);
  stalled.send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
  // Frames until the server gives it up (a reset, seen without reading: reading would unblock
  // it); the deadline only bounds a server that never does (then the CHECK below fails).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::uint64_t tick = 0;
  while (std::chrono::steady_clock::now() < until && !stalled.peerGone()) {
    s.state.update([&](RunView& rv) {
      for (std::uint32_t k = 0; k < 2000; ++k) {
        rv.addHit(HitMark{HitKind::Collision, 1, 2, 0.1 * static_cast<double>(tick), 0, 0, 0}); // ~90 B each
      }
      rv.addFix(tick, 0.1 * static_cast<double>(tick), UavFix{1, 0.1 * static_cast<double>(tick), 0, 1, 0, UavMark::Active, {}});
      rv.addFix(tick, 0.1 * static_cast<double>(tick), UavFix{2, 0, 0, 1, 0, UavMark::Active, {}});
      return rv.flushFrame(true);
    });
    s.server.notify();
    ++tick;
    std::this_thread::sleep_for(std::chrono::milliseconds(10)); // the pace of a fast run: 100 ticks a second
  }
  // The stalled one: the server gave up on it (reading now gets what was in flight, then the reset).
  for (int i = 0; i < 200 && !stalled.closed(); ++i) {
    stalled.read("", 0.05);
  }
  CHECK(stalled.closed());
  // The good one still gets the newest frame.
  s.state.update([&](RunView& rv) {
    rv.addFix(100000, 1e4, UavFix{1, 42.5, 0, 1, 0, UavMark::Active, {}});
    rv.addFix(100000, 1e4, UavFix{2, 0, 0, 1, 0, UavMark::Active, {}});
    return rv.flushFrame(true);
  });
  s.server.notify();
  for (int i = 0; i < 400 && !seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  stop = true;
  reader.join();
  CHECK_FALSE(good.closed());
  CHECK(seen);
}
