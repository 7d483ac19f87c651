// Scripted faults on the real processes: agents killed (kill -9) and restarted, a duplicate agent,
// the planner killed and restarted or missing at the start, the world killed, a lossy network.
// Each asserts from the report (and the logs where the report cannot say it) what must hold.
#include "harness.hpp"

#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <regex>

using namespace swarmnet;
using namespace swarmnet::test;

namespace {

const std::string kPaper = "scenarios/paper2012.yaml";
/// Detection bound of a killed agent: the liveliness lease (1 s) plus the world's poll period and
/// Cyclone's lease-check granularity. docs/faults.md states the same number.
constexpr double kDetectionBound = 1.5;

const nlohmann::json& uav(const nlohmann::json& report, int id) { return report["uavs"].at(id - 1); }

/// The faults of the report of `kind` for `id`.
std::vector<nlohmann::json> faultsOf(const nlohmann::json& report, const std::string& kind, int id) {
  std::vector<nlohmann::json> out;
  for (const auto& f : report["faults"]) {
    if (f["kind"] == kind && f["uav_id"] == id) {
      out.push_back(f);
    }
  }
  return out;
}

/// All ten UAVs arrived, with no threat entry and no collision.
void checkAllArrivedSafely(const nlohmann::json& r) {
  CHECK(r["arrived_count"] == 10);
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["collisions"] == 0);
}

/// Every UAV not in `lost` arrived, those in `lost` are reported lost at about `at` (seconds), and
/// each kill was detected within the bound; no threat entry, no collision.
void checkLost(const nlohmann::json& r, const std::map<int, double>& lost) {
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["collisions"] == 0);
  CHECK(r["arrived_count"] == 10 - static_cast<int>(lost.size()));
  CHECK(r["success"] == true);
  for (int id = 1; id <= 10; ++id) {
    INFO("UAV " << id);
    const auto& u = uav(r, id);
    if (lost.count(id) != 0) {
      CHECK(u["status"] == "lost");
      CHECK(u["arrived"] == false);
      REQUIRE(u["lost_time_s"].is_number());
      // Lost at the kill time, give or take the few ticks between the status and the kill landing
      // (lock-step runs ~16x real time) — and never before the kill.
      CHECK(u["lost_time_s"].get<double>() >= lost.at(id));
      CHECK(u["lost_time_s"].get<double>() <= lost.at(id) + 1.0);
      const auto f = faultsOf(r, "kill", id);
      REQUIRE(f.size() == 1);
      CHECK(f[0]["t_injected"].get<double>() >= lost.at(id));
      REQUIRE(f[0]["detection_delay_s"].is_number());
      CHECK(f[0]["detection_delay_s"].get<double>() > 0.5); // detected by the lease, not by chance
      CHECK(f[0]["detection_delay_s"].get<double>() <= kDetectionBound);
    } else {
      CHECK(u["status"] == "arrived");
      CHECK(u["arrived"] == true);
      CHECK(u["threat_entries"] == 0);
    }
  }
}

} // namespace

TEST_CASE("kill -9 of one agent: lost within the bound, the rest arrive", "[fault][kill]") {
  DomainLease domain;
  const auto out = freshDir("fault-kill-1");
  const auto res = runSwarm(kPaper, out, domain.id(), "--kill 3@4");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  checkLost(r, {{3, 4.0}});
  CHECK(uav(r, 3)["loss_reason"] == "agent is gone (left, or its lease ran out)");
  // The end of the flight is the run core's rule (world::Run), in swarm-world as in swarm-sim: with
  // UAV 3 lost and the others in, both say so (swarm-sim said "all arrived" before they shared it).
  CHECK(r["end_reason"] == "every UAV still flying arrived");
  const auto sim_out = out + "/sim";
  const auto rs = run(SWARMNET_BUILD_DIR "/bin/swarm-sim --scenario " + std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper +
                      " --lose 3@4 --out " + sim_out);
  INFO(rs.output);
  REQUIRE(rs.exit_code == 0);
  const auto rsim = readJson(sim_out + "/report.json");
  CHECK(rsim["end_reason"] == r["end_reason"]);
  CHECK(rsim["success"] == r["success"]);
  CHECK(rsim["arrived_count"] == r["arrived_count"]);
  CHECK(uav(rsim, 3)["status"] == "lost");
  CHECK(uav(rsim, 3)["lost_time_s"].get<double>() == Approx(4.0).margin(1e-9));
  CHECK(uav(rsim, 3)["loss_reason"] == "agent gone at t = 4.00 s (swarm-sim --lose)");
  // The launcher says how each process ended: UAV 3's agent killed, every other one exited 0.
  const auto procs = readJson(out + "/processes.json");
  REQUIRE(procs.size() == 12); // world, planner, 10 agents
  for (const auto& p : procs) {
    INFO(p.dump());
    if (p["name"] == "agent-3") {
      CHECK(p["how"] == "killed (SIGKILL)");
      CHECK(p["signal"] == "SIGKILL");
    } else {
      CHECK(p["how"] == "exited 0");
    }
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("an agent that crashes (kill -SEGV, told to nobody) is reported lost with the crash as its reason",
          "[fault][crash]") {
  DomainLease domain;
  const auto out = freshDir("fault-crash");
  // Realtime: the crash is seen by the launcher as it reaps the agent, which tells the world; in
  // realtime the run goes on long enough after the loss for any order of the two words.
  const auto res = runSwarm(kPaper, out, domain.id(), "--crash 3@4 --mode realtime");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  CHECK(r["arrived_count"] == 9);
  CHECK(r["collisions"] == 0);
  CHECK(r["threat_entries_total"] == 0);
  const auto& u3 = uav(r, 3);
  CHECK(u3["status"] == "lost");
  CHECK(u3["loss_reason"] == "agent crashed (SIGSEGV)");
  REQUIRE(u3["lost_time_s"].is_number());
  CHECK(u3["lost_time_s"].get<double>() >= 4.0);
  const auto crash = faultsOf(r, "crash", 3);
  REQUIRE(crash.size() == 1); // seen, not injected: no other fault is listed
  CHECK(r["faults"].size() == 1);
  CHECK(crash[0]["t_detected"].get<double>() == u3["lost_time_s"].get<double>());
  CHECK(crash[0]["outcome"].get<std::string>().find("crash") != std::string::npos);
  for (int id = 1; id <= 10; ++id) {
    if (id != 3) {
      CHECK(uav(r, id)["loss_reason"].is_null());
    }
  }
  CHECK(readFile(out + "/report.html").find("agent crashed (SIGSEGV)") != std::string::npos);
  const auto procs = readJson(out + "/processes.json");
  REQUIRE(procs.size() == 12);
  int crashed = 0;
  for (const auto& p : procs) {
    if (p["how"] != "exited 0") {
      INFO(p.dump());
      CHECK(p["name"] == "agent-3");
      CHECK(p["how"] == "crashed (SIGSEGV)");
      CHECK(p["exit_code"].is_null());
      CHECK(p["uavs"] == nlohmann::json::array({3}));
      ++crashed;
    }
  }
  CHECK(crashed == 1);
  CHECK(res.output.find("swarm: CRASHED: agent-3: crashed (SIGSEGV)") != std::string::npos);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("kill -9 of agents 3 and 7 (the issue's example)", "[fault][kill]") {
  DomainLease domain;
  const auto out = freshDir("fault-kill-3-7");
  const auto res = runSwarm(kPaper, out, domain.id(), "--kill 3@4 --kill 7@6");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  checkLost(readJson(out + "/report.json"), {{3, 4.0}, {7, 6.0}});
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("kill -9 of three agents", "[fault][kill]") {
  DomainLease domain;
  const auto out = freshDir("fault-kill-three");
  const auto res = runSwarm(kPaper, out, domain.id(), "--kill 2@3 --kill 5@5 --kill 9@7");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  checkLost(readJson(out + "/report.json"), {{2, 3.0}, {5, 5.0}, {9, 7.0}});
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("an agent restarted within the grace period takes its UAV back", "[fault][restart]") {
  DomainLease domain;
  const auto out = freshDir("fault-restart");
  // In realtime, as a UAV flies: the grace period is simulated seconds, and lock-step flies the
  // rest of the paper's mission (13 s) in about 0.15 s of wall time, less than a process start
  // (see docs/faults.md). 10 s of grace leave a loaded host room for the restart.
  const auto res = runSwarm(kPaper, out, domain.id(), "--kill 4@4 --restart 4@4.5 --grace 10 --mode realtime");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  checkAllArrivedSafely(r);
  CHECK(uav(r, 4)["status"] == "arrived");
  CHECK(uav(r, 4)["lost_time_s"].get<double>() >= 4.0); // it was lost, then came back
  const auto kill = faultsOf(r, "kill", 4);
  REQUIRE(kill.size() == 1);
  CHECK(kill[0]["detection_delay_s"].get<double>() <= kDetectionBound);
  const auto restart = faultsOf(r, "restart", 4);
  REQUIRE(restart.size() == 1);
  CHECK(restart[0]["outcome"] == "the restarted agent took its UAV back");
  CHECK(restart[0]["t_detected"].get<double>() >= restart[0]["t_injected"].get<double>());
  // Two agent processes flew UAV 4: the second says it flew on from a later tick.
  const auto log = readFile(out + "/logs/agent-4.log");
  CHECK(log.find("flying from tick 0") != std::string::npos);
  const auto second = log.rfind("flying from tick ");
  REQUIRE(second != std::string::npos);
  CHECK(std::stoi(log.substr(second + 17)) > 80); // after t = 4 s
  // Both of UAV 4's agents are in the launcher's record: the killed one and the restarted one.
  int agent4 = 0;
  for (const auto& p : readJson(out + "/processes.json")) {
    if (p["name"] == "agent-4") {
      ++agent4;
      CHECK((p["how"] == "killed (SIGKILL)" || p["how"] == "exited 0"));
    }
  }
  CHECK(agent4 == 2);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("a second agent for an id a live agent holds refuses to start", "[fault][duplicate]") {
  DomainLease domain;
  const auto out = freshDir("fault-duplicate");
  Process swarm({SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", SWARMNET_SOURCE_DIR "/" + kPaper, "--mode", "realtime",
                 "--no-build", "--build-dir", SWARMNET_BUILD_DIR, "--domain", std::to_string(domain.id()), "--out", out},
                out + ".launcher.log");
  REQUIRE(waitForText(out + "/logs/world.log", "starting", 60.0));
  Process dup({SWARMNET_BUILD_DIR "/bin/swarm-agent", "--id", "3", "--domain", std::to_string(domain.id())},
              out + ".duplicate.log", {"CYCLONEDDS_URI=file://" SWARMNET_SOURCE_DIR "/config/cyclonedds-loopback.xml"});
  const int dup_rc = dup.wait(15.0);
  CHECK(dup_rc == 3);
  const auto dup_log = readFile(out + ".duplicate.log");
  CHECK(dup_log.find("UAV id 3 is held by a live agent") != std::string::npos);
  CHECK(swarm.wait(120.0) == 0); // the mission is not disturbed
  const auto r = readJson(out + "/report.json");
  CHECK(r["arrived_count"] == 10);
  CHECK(r["collisions"] == 0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("planner killed and restarted: the swarm keeps its route, the same version comes back", "[fault][planner]") {
  DomainLease domain;
  const auto out = freshDir("fault-planner");
  const auto res = runSwarm(kPaper, out, domain.id(), "--mode realtime --kill planner@2 --restart planner@4");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  checkAllArrivedSafely(r);
  CHECK(faultsOf(r, "kill-planner", 0).size() == 1);
  CHECK(faultsOf(r, "restart-planner", 0).size() == 1);
  // Both planner processes published the same route version (same inputs).
  const auto log = readFile(out + "/logs/planner.log");
  const auto version = r["route"]["version"].get<std::uint32_t>();
  char hex[16];
  std::snprintf(hex, sizeof hex, "%#010x", version);
  std::size_t count = 0;
  for (auto pos = log.find(std::string("route ") + hex); pos != std::string::npos; pos = log.find(std::string("route ") + hex, pos + 1)) {
    ++count;
  }
  CHECK(count == 2);
  // No agent took a new route: each logged the route once.
  for (int id = 1; id <= 10; ++id) {
    const auto a = readFile(out + "/logs/agent-" + std::to_string(id) + ".log");
    CHECK(a.find(std::string("route ") + hex) == a.rfind(std::string("route ") + hex));
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("a pop-up while the planner is down: the replan comes when it is back", "[fault][planner][replan]") {
  // Realtime (the world does not hold its clock): the planner is killed at t = 1 s, T11 pops up at
  // t = 3 s (scenarios/paper2012-popup.yaml), the planner comes back at t = 3.5 s, reads the
  // mission and the newest threat picture (both transient-local) and plans on it.
  DomainLease domain;
  const auto out = freshDir("fault-planner-replan");
  const std::string popup = "scenarios/paper2012-popup.yaml";
  const auto res = runSwarm(popup, out, domain.id(), "--mode realtime --kill planner@1 --restart planner@3.5");
  INFO(res.output);
  const auto r = readJson(out + "/report.json");
  CHECK(r["arrived_count"] == 10);
  CHECK(r["collisions"] == 0);
  for (const auto& h : r["hits"]) {
    CHECK(h["other_id"] == 11); // if the late replan let a UAV in, only into the pop-up
  }
  REQUIRE(r["replans"].size() == 1);
  const auto& p = r["replans"][0];
  INFO(p.dump());
  CHECK(p["picture_version"] == 2);
  REQUIRE(p["route_version"].is_number());
  REQUIRE(p["t_flown"].is_number());
  CHECK(p["t_flown"].get<double>() >= 3.5); // not before the planner was back
  CHECK(p["latency_ticks"].get<int>() > 0);
  bool replanned = false;
  for (const auto& v : r["routes"]) {
    replanned = replanned || (v["version"] == p["route_version"] && v["picture_version"] == 2 && v["t"].get<double>() >= 3.5);
  }
  CHECK(replanned);
  CHECK(r["route"]["version"] == p["route_version"]);
  // The second planner process planned on picture 2 only (never on the mission's threats again).
  const auto log = readFile(out + "/logs/planner.log");
  CHECK(log.find("(T11 added)") != std::string::npos);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("an agent restarted after a pop-up gets the newest threat picture and route", "[fault][restart][replan]") {
  DomainLease domain;
  const auto out = freshDir("fault-restart-replan");
  // Killed after the replan (at t = 3 s the swarm turns back south): its airframe, held at a hover
  // and invisible to the others while its agent is gone, is then behind the swarm, not in its way.
  const auto res = runSwarm("scenarios/paper2012-popup.yaml", out, domain.id(), "--kill 4@6 --restart 4@6.5 --grace 100");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  checkAllArrivedSafely(r);
  CHECK(uav(r, 4)["lost_time_s"].get<double>() >= 6.0);
  REQUIRE(r["routes"].size() == 2);
  char hex[16];
  std::snprintf(hex, sizeof hex, "%#010x", r["routes"][1]["version"].get<std::uint32_t>());
  // The second agent process of UAV 4 took the replanned route and picture 2 at its start.
  const auto log = readFile(out + "/logs/agent-4.log");
  const auto second = log.rfind("mission '");
  REQUIRE(second != std::string::npos);
  REQUIRE(second != log.find("mission '"));
  const auto tail = log.substr(second);
  CHECK(tail.find(std::string("route ") + hex) != std::string::npos);
  CHECK(tail.find("threat picture 2 (T11 added)") != std::string::npos);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("no planner at the start: agents migrate, then pick the route up", "[fault][planner]") {
  DomainLease domain;
  const auto out = freshDir("fault-no-planner");
  const auto res = runSwarm(kPaper, out, domain.id(), "--mode realtime --no-planner --start-timeout 2 --restart planner@2");
  INFO(res.output);
  REQUIRE(res.exit_code <= 1); // the report says how it went
  const auto r = readJson(out + "/report.json");
  CHECK(r["arrived_count"] == 10);
  CHECK(r["collisions"] == 0);
  REQUIRE(r["route"].is_object());
  for (int id = 1; id <= 10; ++id) {
    const auto a = readFile(out + "/logs/agent-" + std::to_string(id) + ".log");
    const auto fly = a.find("flying from tick 0");
    const auto route = a.find("route 0x");
    REQUIRE(fly != std::string::npos);
    REQUIRE(route != std::string::npos);
    CHECK(route > fly); // flew first, got the route later
  }
  // Migration alone does not plan around threats, but the threat behaviour keeps any graze shallow.
  for (const auto& h : r["hits"]) {
    CHECK(h["kind"] == "threat_entry");
    CHECK(h["depth"].get<double>() < 2.0);
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("world killed: agents hold, say so, and fly the next world's run", "[fault][world]") {
  DomainLease domain;
  const auto out = freshDir("fault-world");
  const std::string d = std::to_string(domain.id());
  const std::vector<std::string> env{"CYCLONEDDS_URI=file://" SWARMNET_SOURCE_DIR "/config/cyclonedds-loopback.xml"};
  const std::string bin = SWARMNET_BUILD_DIR "/bin/";
  const std::string scenario = SWARMNET_SOURCE_DIR "/" + kPaper;
  Process planner({bin + "swarm-planner", "--domain", d}, out + "/planner.log", env);
  std::vector<std::unique_ptr<Process>> agents;
  for (int id = 1; id <= 10; ++id) {
    agents.push_back(std::make_unique<Process>(
        std::vector<std::string>{bin + "swarm-agent", "--id", std::to_string(id), "--domain", d},
        out + "/agent-" + std::to_string(id) + ".log", env));
  }
  {
    Process world({bin + "swarm-world", "--scenario", scenario, "--mode", "realtime", "--domain", d, "--out", out + "/first"},
                  out + "/world-1.log", env);
    Process fault({bin + "swarm-fault", "--at", "3", "--kind", "kill-world", "--pid", std::to_string(world.pid()),
                   "--domain", d},
                  out + "/fault.log", env);
    REQUIRE(fault.wait(60.0) == 0);
    CHECK(world.wait(10.0) == 128 + SIGKILL);
  }
  // Every agent notices, once, and stays up.
  for (int id = 1; id <= 10; ++id) {
    const auto log = out + "/agent-" + std::to_string(id) + ".log";
    CHECK(waitForText(log, "the world is gone", 10.0));
    CHECK(agents[id - 1]->running());
  }
  CHECK(planner.running());
  // A new world: the agents and the planner join its run and fly it to the end.
  Process world2({bin + "swarm-world", "--scenario", scenario, "--domain", d, "--out", out + "/second"}, out + "/world-2.log",
                 env);
  CHECK(world2.wait(120.0) == 0);
  const auto r = readJson(out + "/second/report.json");
  checkAllArrivedSafely(r);
  for (int id = 1; id <= 10; ++id) {
    INFO("agent " << id);
    CHECK(agents[id - 1]->wait(20.0) == 0); // a clean exit at the end of the run: no core dump
    const auto log = readFile(out + "/agent-" + std::to_string(id) + ".log");
    CHECK(log.find("the world is gone") == log.rfind("the world is gone")); // logged once
  }
  CHECK(planner.wait(20.0) == 0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("10% transmit loss: the realtime mission still completes without threat entries", "[fault][loss]") {
  DomainLease domain;
  const auto out = freshDir("fault-loss");
  // Comms direct: the agents hear each other's own (best-effort) states on the bus, and lose some.
  const auto res = runSwarm(kPaper, out, domain.id(), "--mode realtime --loss 100 --comms direct");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  checkAllArrivedSafely(r);
  CHECK(readFile(out + "/cyclonedds-lossy.xml").find("<XmitLossiness>100</XmitLossiness>") != std::string::npos);
  // Packets were lost: the agents missed neighbour states (best-effort: not sent again), one or
  // two ticks at a time. Each agent logs how many; on a plain loopback run it is about 0.5 %.
  std::uint64_t missed = 0, all = 0;
  const std::regex line(R"(neighbour states missed: ([0-9]+) of ([0-9]+))");
  for (int id = 1; id <= 10; ++id) {
    const auto log = readFile(out + "/logs/agent-" + std::to_string(id) + ".log");
    std::smatch m;
    REQUIRE(std::regex_search(log, m, line));
    missed += std::stoull(m[1]);
    all += std::stoull(m[2]);
  }
  INFO("missed " << missed << " of " << all);
  REQUIRE(all > 1000);
  CHECK(static_cast<double>(missed) / static_cast<double>(all) > 0.05); // 10 % of packets dropped
  // Comms radio (the default): the frames are reliable, so a lost packet is sent again; what the
  // loss costs is time, which the world measures as the applied commands' age.
  const auto radio_out = freshDir("fault-loss-radio");
  const auto rr = runSwarm(kPaper, radio_out, domain.id(), "--mode realtime --loss 100");
  INFO(rr.output);
  REQUIRE(rr.exit_code == 0);
  const auto rj = readJson(radio_out + "/report.json");
  checkAllArrivedSafely(rj);
  CHECK(rj["radio"]["comms"] == "radio");
  CHECK(rj["commands"]["applied"].get<std::uint64_t>() > 1000);
  CHECK(rj["commands"]["age_ticks"]["median"] == 0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("an agent paused like a partition is lost, then taken back when it heals", "[fault][partition]") {
  DomainLease domain;
  const auto out = freshDir("fault-pause");
  // SIGSTOP silences the agent as a network partition would (its lease runs out); SIGCONT heals it.
  const auto res = runSwarm(kPaper, out, domain.id(), "--mode realtime --pause 5@4 --resume 5@7");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(out + "/report.json");
  checkAllArrivedSafely(r);
  CHECK(uav(r, 5)["status"] == "arrived");
  REQUIRE(uav(r, 5)["lost_time_s"].is_number());
  CHECK(uav(r, 5)["lost_time_s"].get<double>() >= 4.0);
  CHECK(uav(r, 5)["lost_time_s"].get<double>() <= 4.0 + kDetectionBound + 0.1);
  const auto pause = faultsOf(r, "pause", 5);
  REQUIRE(pause.size() == 1);
  CHECK(pause[0]["detection_delay_s"].get<double>() <= kDetectionBound);
  const auto resume = faultsOf(r, "resume", 5);
  REQUIRE(resume.size() == 1);
  CHECK(resume[0]["outcome"] == "the agent took its UAV back");
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("the status topic tells a monitor of the loss as it happens", "[fault][status]") {
  DomainLease domain;
  const auto out = freshDir("fault-status");
  // A monitor on the bus, as a user's would be: the swarm status, read while the run goes on.
  dds::Participant pp(dds::DomainOptions{static_cast<std::uint32_t>(domain.id()), ""});
  dds::SwarmTopics topics(pp, qos::kDefaultLease);
  dds::Reader<swarmnet_msg_SwarmStatus> status(pp, topics.status(), qos::status());
  dds::ReadCondition cond(status.get());
  dds::WaitSet ws(pp);
  ws.attach(cond.get(), 1);
  Process swarm({SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", SWARMNET_SOURCE_DIR "/" + kPaper, "--mode", "realtime",
                 "--kill", "3@4", "--no-build", "--build-dir", SWARMNET_BUILD_DIR, "--domain", std::to_string(domain.id()),
                 "--out", out},
                out + ".launcher.log");
  bool saw_all_ten = false;
  bool saw_loss = false;
  double t_loss = -1.0;
  bool finished = false;
  bool success = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!finished && std::chrono::steady_clock::now() < deadline) {
    ws.wait(DDS_MSECS(200));
    status.take([&](const swarmnet_msg_SwarmStatus& s, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      const std::vector<std::uint32_t> ids(s.active_ids._buffer, s.active_ids._buffer + s.active_ids._length);
      if (s.phase == swarmnet_msg_RUN_RUNNING && s.active_count == 10 && ids.size() == 10) {
        saw_all_ten = true;
      }
      if (s.phase == swarmnet_msg_RUN_RUNNING && s.lost_count == 1 && !saw_loss) {
        saw_loss = true;
        t_loss = s.t;
        CHECK(s.active_count == 9);
        CHECK(std::find(ids.begin(), ids.end(), 3u) == ids.end());
      }
      if (s.phase == swarmnet_msg_RUN_FINISHED) {
        finished = true;
        success = s.success;
        CHECK(s.lost_count == 1);
        CHECK(s.threat_entries == 0);
        CHECK(s.collisions == 0);
      }
    });
  }
  CHECK(saw_all_ten);
  REQUIRE(saw_loss);
  CHECK(t_loss >= 4.0);
  CHECK(t_loss <= 4.0 + kDetectionBound + 0.2); // realtime: simulated time is wall time
  CHECK(finished);
  CHECK(success);
  CHECK(swarm.wait(30.0) == 0);
  CHECK(processesOnDomain(domain.id()).empty());
}
