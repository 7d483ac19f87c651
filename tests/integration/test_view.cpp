// swarm-view in a real browser (headless Chromium): the live page of a realtime paper run, the
// replay of finished runs with the time slider, and requests that must not harm the view or the run.
// The tests are reported skipped where Chromium is absent (scripts/setup.sh --tests installs it).
#include "browser.hpp"
#include "harness.hpp"
#include "loopback_client.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

using namespace swarmnet::test;

namespace {

const std::string kBin = SWARMNET_BUILD_DIR "/bin/";

/// Chromium's path; the test is reported skipped where there is none.
std::string chromiumOrSkip() {
  const std::string chromium = Browser::find();
  if (chromium.empty()) {
    skipTest("no Chromium (scripts/setup.sh --tests installs the chromium package; or set SWARMNET_CHROMIUM)");
  }
  return chromium;
}

/// Positions of the UAVs drawn on the page: id -> (x, y) from their data-x / data-y marks.
std::map<int, std::pair<double, double>> drawnUavs(Browser& b) {
  const auto list = b.eval(
      "[...document.querySelectorAll('#uavs [data-uav]')].filter(e => e.getAttribute('display') !== 'none')"
      ".map(e => [+e.dataset.uav, +e.dataset.x, +e.dataset.y])");
  std::map<int, std::pair<double, double>> out;
  for (const auto& u : list) {
    out[u[0].get<int>()] = {u[1].get<double>(), u[2].get<double>()};
  }
  return out;
}

/// trajectories.csv: time (rounded to 1 ms) -> id -> (x, y).
std::map<long, std::map<int, std::pair<double, double>>> trajectories(const std::string& path) {
  std::map<long, std::map<int, std::pair<double, double>>> out;
  std::istringstream in(readFile(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    double t, id, x, y;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &id, &x, &y) == 4) {
      out[std::lround(t * 1000.0)][static_cast<int>(id)] = {x, y};
    }
  }
  return out;
}

/// trajectories.csv's safety filter columns: time (rounded to 1 ms) -> the ids whose command the
/// filter changed on the step to that time (safety_change > 0 or safety_relaxed != 0).
std::map<long, std::set<int>> filtered(const std::string& path) {
  std::map<long, std::set<int>> out;
  std::istringstream in(readFile(path));
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "t,id,x,y,vx,vy,safety_change,safety_relaxed");
  while (std::getline(in, line)) {
    double t, id, x, y, vx, vy, change;
    int relaxed;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d", &t, &id, &x, &y, &vx, &vy, &change, &relaxed) == 8);
    auto& ids = out[std::lround(t * 1000.0)];
    if (change > 0.0 || relaxed != 0) {
      ids.insert(static_cast<int>(id));
    }
  }
  return out;
}

/// What the page shows of the safety filter, in one evaluation (one frame): its clock, the ids of
/// the UAVs it marks, the header's count, and whether each UAV's ring is drawn (CSS display) exactly
/// when it is marked.
struct SafetyShown {
  double t = 0.0;
  std::set<int> marked;
  std::string count;
  bool rings_match = false;
};
SafetyShown safetyShown(Browser& b) {
  const auto r = b.eval(
      "(() => { const us = [...document.querySelectorAll('#uavs [data-uav]')].filter(e => e.getAttribute('display') !== 'none');"
      " const ring = (e) => getComputedStyle(e.querySelector('.safety-ring')).display !== 'none';"
      " return [+document.getElementById('clock').textContent, us.filter(e => e.dataset.safety).map(e => +e.dataset.uav),"
      " document.getElementById('filtered').textContent, us.every(e => ring(e) === !!e.dataset.safety)]; })()");
  SafetyShown s;
  s.t = r[0].get<double>();
  for (const auto& id : r[1]) {
    s.marked.insert(id.get<int>());
  }
  s.count = r[2].get<std::string>();
  s.rings_match = r[3].get<bool>();
  return s;
}

/// The page's positions at its clock equal the run's trajectories at that time (the page writes
/// 2 decimals: 0.005 m).
void checkAgainstTrajectories(const std::map<int, std::pair<double, double>>& drawn, double t,
                              const std::map<long, std::map<int, std::pair<double, double>>>& traj) {
  const auto it = traj.find(std::lround(t * 1000.0));
  REQUIRE(it != traj.end());
  REQUIRE(drawn.size() == it->second.size());
  for (const auto& [id, p] : drawn) {
    INFO("UAV " << id << " at t = " << t);
    REQUIRE(it->second.count(id) == 1);
    CHECK(std::abs(p.first - it->second.at(id).first) <= 0.0051);
    CHECK(std::abs(p.second - it->second.at(id).second) <= 0.0051);
  }
}

int portOf(const std::string& url) {
  std::smatch m;
  REQUIRE(std::regex_search(url, m, std::regex(":([0-9]+)/")));
  return std::stoi(m[1]);
}

std::string urlIn(const std::string& log) {
  std::smatch m;
  const std::string text = readFile(log);
  REQUIRE(std::regex_search(text, m, std::regex("http://127\\.0\\.0\\.1:[0-9]+/")));
  return m[0];
}

using Client = LoopbackClient;

std::string statusLine(int port, const std::string& request) {
  Client c(port);
  c.send(request);
  const std::string r = c.read("", 5.0);
  return r.substr(0, r.find("\r\n"));
}

} // namespace

TEST_CASE("the live view draws the realtime paper run as it flies, and bad clients do not harm it", "[view]") {
  const std::string chromium = chromiumOrSkip();
  DomainLease domain;
  const std::string out = freshDir("view_live");
  const std::string log = out + "/run_swarm.log";
  Process run({SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml", "--mode", "realtime", "--view", "0", "--out", out,
               "--build-dir", SWARMNET_BUILD_DIR, "--no-build", "--domain", std::to_string(domain.id())},
              log);
  REQUIRE(waitForText(log, "swarm: live view at http://", 60.0));
  const std::string url = urlIn(log);
  const int port = portOf(url);

  // Bad requests first, while the swarm flies: each refused, none harms what follows.
  CHECK(statusLine(port, "GET /no/such/page HTTP/1.1\r\nHost: x\r\n\r\n") == "HTTP/1.1 404 Not Found");
  CHECK(statusLine(port, "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(64 * 1024, 'a') + "\r\n\r\n") ==
        "HTTP/1.1 431 Request Header Fields Too Large");
  CHECK(statusLine(port, "POST /api/run HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n\r\nabc") == "HTTP/1.1 405 Method Not Allowed");
  CHECK(statusLine(port, "BREW / HTCPCP/1.0\r\n\r\n").rfind("HTTP/1.1 400", 0) == 0);
  // Clients that never read: on the stream (it fills their socket buffer) and one that never
  // finishes its request. They stay connected through the whole check below.
  std::vector<std::unique_ptr<Client>> stalled;
  for (int i = 0; i < 3; ++i) {
    stalled.push_back(std::make_unique<Client>(port));
    stalled.back()->send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n");
  }
  stalled.push_back(std::make_unique<Client>(port));
  stalled.back()->send("GET / HTTP/1.1\r\nHost: x\r\n");

  Browser browser(chromium, out + "/chromium-profile");
  browser.open(url);
  REQUIRE(browser.waitFor("document.querySelectorAll('#uavs [data-uav]').length === 10 && document.body.dataset.mode === 'live'", 60.0));
  const double t1 = std::stod(browser.eval("document.getElementById('clock').textContent").get<std::string>());
  const auto p1 = drawnUavs(browser);
  REQUIRE(p1.size() == 10);
  // One simulated second later (the page's own clock), every UAV has moved.
  REQUIRE(browser.waitFor("+document.getElementById('clock').textContent >= " + std::to_string(t1 + 1.0), 30.0));
  const auto p2 = drawnUavs(browser);
  REQUIRE(p2.size() == 10);
  int moved = 0;
  for (const auto& [id, p] : p1) {
    moved += std::hypot(p2.at(id).first - p.first, p2.at(id).second - p.second) > 1.0 ? 1 : 0;
  }
  CHECK(moved == 10);
  CHECK(browser.eval("document.querySelectorAll('#threats [data-threat]').length").get<int>() == 10);
  CHECK(browser.eval("document.querySelectorAll('#routes polyline.route').length").get<int>() >= 1);
  CHECK(browser.eval("document.querySelectorAll('#voronoi line').length").get<int>() > 10);
  // The metrics the world sends with the status, drawn over time.
  REQUIRE(browser.waitFor("+document.getElementById('plot-order').dataset.points > 20", 10.0));
  for (const char* plot : {"order", "safety", "union", "connectivity", "min_separation", "min_clearance", "arrived"}) {
    INFO(plot);
    CHECK(browser.eval(std::string("document.querySelectorAll('#plot-") + plot + " path.line').length").get<int>() == 1);
  }
  browser.screenshot(out + "/live.png");

  // The same positions as the run's own record, at the tick the page showed: freeze a frame in the
  // page and read it with its clock.
  const auto snap = browser.eval(
      "(() => { const c = +document.getElementById('clock').textContent;"
      " const u = [...document.querySelectorAll('#uavs [data-uav]')].map(e => [+e.dataset.uav, +e.dataset.x, +e.dataset.y]);"
      " return [c, u]; })()");
  const SafetyShown shown = safetyShown(browser);

  // The run finishes as it would without the view and its bad clients.
  REQUIRE(run.wait(120.0) == 0);
  const auto report = readJson(out + "/report.json");
  CHECK(report["success"] == true);
  CHECK(report["arrived_count"] == 10);
  std::map<int, std::pair<double, double>> frozen;
  for (const auto& u : snap[1]) {
    frozen[u[0].get<int>()] = {u[1].get<double>(), u[2].get<double>()};
  }
  checkAgainstTrajectories(frozen, snap[0].get<double>(), trajectories(out + "/trajectories.csv"));
  // The paper's field never needs the safety filter: no UAV marked, as the record says.
  CHECK(shown.marked.empty());
  CHECK(shown.count == "0");
  CHECK(shown.rings_match);
  CHECK(report["safety_filter"]["ticks_changed"] == 0);
  // The page saw the run's end, and the whole arrivals curve.
  REQUIRE(browser.waitFor("document.getElementById('phase').textContent.startsWith('finished')", 30.0));
  CHECK(browser.eval("document.getElementById('arrived').textContent").get<std::string>() == "10 / 10");
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("the view marks the UAVs whose command the safety filter changed, live and in the replay", "[view][safety]") {
  const std::string chromium = chromiumOrSkip();
  // tests/unit/test_safe_flight.cpp's head-on pair: two UAVs fly at each other to a target between
  // them, the neighbour and separation behaviours off; only the filter keeps them apart, and from
  // about 3 s to the end (12 s) it changes both commands on every tick.
  DomainLease domain;
  const std::string out = freshDir("view_safety");
  const std::string dir = out + "/run";
  const std::string log = out + "/run_swarm.log";
  std::ofstream(out + "/head-on.yaml") << "world: {dt: 0.05, duration: 12, collision_radius: 1, target_radius: 0.5}\n"
                                          "threats: []\ntarget: [50, 0.5]\nuavs:\n  - [0, 0]\n  - [100, 0]\n"
                                          "behavior: {avoid_horizon: 0, weights: {neighbour: 0, separation: 0}}\n";
  Process run({SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", out + "/head-on.yaml", "--mode", "realtime", "--view", "0", "--out", dir,
               "--build-dir", SWARMNET_BUILD_DIR, "--no-build", "--domain", std::to_string(domain.id())},
              log);
  REQUIRE(waitForText(log, "swarm: live view at http://", 60.0));
  Browser browser(chromium, out + "/chromium-profile");
  browser.open(urlIn(log));
  REQUIRE(browser.waitFor("document.querySelectorAll('#uavs [data-uav]').length === 2 && document.body.dataset.mode === 'live'", 60.0));
  REQUIRE(browser.waitFor("document.querySelectorAll('#uavs [data-safety]').length === 2", 30.0));
  const SafetyShown live = safetyShown(browser);
  browser.screenshot(out + "/live.png");
  run.wait(60.0);
  const auto report = readJson(dir + "/report.json");
  CHECK(report["collisions"] == 0);
  CHECK(report["safety_filter"]["uavs_changed"] == 2);
  // The marks of the frame the page showed are the record's for that tick.
  const auto record = filtered(dir + "/trajectories.csv");
  const auto at = record.find(std::lround(live.t * 1000.0));
  REQUIRE(at != record.end());
  CHECK(live.marked == at->second);
  CHECK(live.marked == std::set<int>{1, 2});
  CHECK(live.count == "2");
  CHECK(live.rings_match);
  CHECK(browser.eval("document.querySelectorAll('#legend .safety-ring').length").get<int>() == 2);

  // The replay of the same folder: the end (both pressed against each other), then the start (none).
  Process view({kBin + "swarm-view", "--replay", dir, "--port", "0"}, out + "/view.log");
  REQUIRE(waitForText(out + "/view.log", "swarm-view: serving http://", 30.0));
  browser.open(urlIn(out + "/view.log"));
  REQUIRE(browser.waitFor("document.body.dataset.mode === 'replay' && document.querySelectorAll('#uavs [data-uav]').length === 2", 60.0));
  const SafetyShown end = safetyShown(browser);
  REQUIRE(record.count(std::lround(end.t * 1000.0)) == 1);
  CHECK(end.marked == record.at(std::lround(end.t * 1000.0)));
  CHECK(end.marked == std::set<int>{1, 2});
  CHECK(end.rings_match);
  browser.screenshot(out + "/replay-end.png");
  browser.eval("(() => { const s = document.getElementById('slider'); s.value = 0; s.dispatchEvent(new Event('input')); return 0; })()");
  REQUIRE(browser.waitFor("document.getElementById('clock').textContent === '0.00'", 10.0));
  const SafetyShown start = safetyShown(browser);
  CHECK(start.marked.empty());
  CHECK(start.count == "0");
  CHECK(start.rings_match);
  view.signal(SIGTERM);
  CHECK(view.wait(10.0) == 0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("the live view marks a UAV whose agent was killed as lost, where it was last", "[view][fault]") {
  const std::string chromium = chromiumOrSkip();
  DomainLease domain;
  const std::string out = freshDir("view_lost");
  const std::string log = out + "/run_swarm.log";
  Process run({SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml", "--mode", "realtime",
               "--view", "0", "--kill", "3@4", "--out", out, "--build-dir", SWARMNET_BUILD_DIR, "--no-build", "--domain",
               std::to_string(domain.id())},
              log);
  REQUIRE(waitForText(log, "swarm: live view at http://", 60.0));
  Browser browser(chromium, out + "/chromium-profile");
  browser.open(urlIn(log));
  // UAV 3 is drawn lost once the world has given up on it; the other nine fly on.
  REQUIRE(browser.waitFor("(document.querySelector('#uavs [data-uav=\"3\"]') || {dataset: {}}).dataset.status === 'lost'", 60.0));
  const double t_lost = std::stod(browser.eval("document.getElementById('clock').textContent").get<std::string>());
  CHECK(t_lost >= 4.0);
  const auto x3 = browser.eval("+document.querySelector('#uavs [data-uav=\"3\"]').dataset.x").get<double>();
  REQUIRE(browser.waitFor("+document.getElementById('clock').textContent >= " + std::to_string(t_lost + 1.0), 30.0));
  CHECK(browser.eval("+document.querySelector('#uavs [data-uav=\"3\"]').dataset.x").get<double>() == x3); // it stays put
  CHECK(browser.eval("document.querySelectorAll('#uavs [data-status=\"active\"], #uavs [data-status=\"arrived\"]').length").get<int>() == 9);
  CHECK(browser.eval("document.getElementById('lost-count').textContent") == "1");
  CHECK(browser.eval("[...document.querySelectorAll('#event-list li.fault')].map(e => e.textContent).join('|')").get<std::string>().find("kill U3") != std::string::npos);
  run.wait(120.0);
  const auto report = readJson(out + "/report.json");
  CHECK(report["uavs"][2]["status"] == "lost");
}

TEST_CASE("under DDS Security the view reads the run with the monitor's identity, a plain view reads nothing", "[view][security]") {
  DomainLease domain;
  const std::string out = freshDir("view_secure");
  const std::string log = out + "/run_swarm.log";
  Process run({SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml", "--mode", "realtime",
               "--secure", "--view", "0", "--out", out, "--build-dir", SWARMNET_BUILD_DIR, "--no-build", "--domain",
               std::to_string(domain.id())},
              log);
  REQUIRE(waitForText(log, "swarm: live view at http://", 60.0));
  const int port = portOf(urlIn(log));
  // A view without credentials on the same domain.
  Process plain({kBin + "swarm-view", "--port", "0", "--domain", std::to_string(domain.id())}, out + "/plain-view.log",
                {"CYCLONEDDS_URI=file://" SWARMNET_SOURCE_DIR "/config/cyclonedds-loopback.xml"});
  REQUIRE(waitForText(out + "/plain-view.log", "swarm-view: serving http://", 30.0));
  const int plain_port = portOf(urlIn(out + "/plain-view.log"));
  auto runDoc = [](int p) {
    Client c(p);
    c.send("GET /api/run HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const std::string r = c.read("", 5.0);
    return nlohmann::json::parse(r.substr(r.find("\r\n\r\n") + 4));
  };
  // The monitor's view: the mission, the route and all ten UAVs flying.
  nlohmann::json d;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    d = runDoc(port);
    if (d.is_object() && d["frame"].is_object() && d["frame"]["t"].get<double>() > 2.0) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  REQUIRE(d.is_object());
  CHECK(d["scenario"] == "paper2012");
  CHECK(d["frame"]["uavs"].size() == 10);
  CHECK(d["routes"].size() >= 1);
  CHECK(d["threats"].size() == 10);
  // The plain one, at the same moment of the flight: nothing at all.
  CHECK(runDoc(plain_port).is_null());
  REQUIRE(run.wait(120.0) == 0);
  CHECK(runDoc(plain_port).is_null());
  CHECK(readJson(out + "/report.json")["success"] == true);
}

TEST_CASE("the replay serves a finished run with a time slider, pop-up threat included", "[view]") {
  const std::string chromium = chromiumOrSkip();
  DomainLease domain;
  const std::string out = freshDir("view_replay");
  const std::string dir = out + "/run";
  const auto flown = runSwarm("scenarios/paper2012-popup.yaml", dir, domain.id(), "--mode lockstep");
  INFO(flown.output);
  REQUIRE(flown.exit_code == 0);
  const auto traj = trajectories(dir + "/trajectories.csv");

  Process view({kBin + "swarm-view", "--replay", dir, "--port", "0"}, out + "/view.log");
  REQUIRE(waitForText(out + "/view.log", "swarm-view: serving http://", 30.0));
  const std::string url = urlIn(out + "/view.log");
  // A replay has no live stream.
  CHECK(statusLine(portOf(url), "GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n") == "HTTP/1.1 404 Not Found");

  Browser browser(chromium, out + "/chromium-profile");
  browser.open(url);
  REQUIRE(browser.waitFor("document.body.dataset.mode === 'replay' && document.querySelectorAll('#uavs [data-uav]').length === 10", 60.0));
  // The slider starts at the run's end: the UAVs where the trajectories end.
  const double t_end = std::stod(browser.eval("document.getElementById('clock').textContent").get<std::string>());
  CHECK(t_end == Approx(traj.rbegin()->first / 1000.0).margin(0.006));
  const auto at_end = drawnUavs(browser);
  checkAgainstTrajectories(at_end, traj.rbegin()->first / 1000.0, traj);
  CHECK(browser.eval("document.querySelector('[data-threat=\"11\"]').getAttribute('display')") == nullptr);
  browser.screenshot(out + "/replay-end.png");

  // To the start: everything at the start slots, the pop-up threat not there yet.
  browser.eval("(() => { const s = document.getElementById('slider'); s.value = 0; s.dispatchEvent(new Event('input')); return 0; })()");
  REQUIRE(browser.waitFor("document.getElementById('clock').textContent === '0.00'", 10.0));
  const auto at_start = drawnUavs(browser);
  checkAgainstTrajectories(at_start, 0.0, traj);
  CHECK(browser.eval("document.querySelector('[data-threat=\"11\"]').getAttribute('display')") == "none");
  for (const auto& [id, p] : at_start) {
    CHECK(std::hypot(at_end.at(id).first - p.first, at_end.at(id).second - p.second) > 100.0);
  }
  // The route versions: the start's and the one planned round the pop-up.
  browser.eval("(() => { const s = document.getElementById('slider'); s.value = s.max; s.dispatchEvent(new Event('input')); return 0; })()");
  REQUIRE(browser.waitFor("document.getElementById('route-version').dataset.count === '2'", 10.0));

  view.signal(SIGTERM);
  CHECK(view.wait(10.0) == 0);
}

TEST_CASE("swarm-view refuses bad options and a folder that is not a run", "[view]") {
  const std::string out = freshDir("view_bad");
  auto r = run(kBin + "swarm-view --port 70000");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("option '--port' must be 0..65535, got 70000") != std::string::npos);
  r = run(kBin + "swarm-view --replay '" + out + "/none'");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("is not a folder") != std::string::npos);
  r = run(kBin + "swarm-view --replay '" + out + "' --port 0");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find(out + "/report.json: cannot read") != std::string::npos);
  {
    std::ofstream(out + "/report.json") << "{\"scene\": {\"target\": [1, 2]}}";
    std::ofstream(out + "/trajectories.csv") << "t,id,x,y,vx,vy\n0,1,0,0,0,0\n0.05,1,zz,0,0,0\n";
  }
  r = run(kBin + "swarm-view --replay '" + out + "' --port 0");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find(out + "/trajectories.csv: line 3: expected 6 numbers") != std::string::npos);
  r = run("scripts/run_swarm.sh scenarios/paper2012.yaml --no-build --view 99999");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--view: PORT must be 0..65535") != std::string::npos);
}
