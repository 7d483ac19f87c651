// Bad samples on the wire during a real mission (issue 3): the test joins the mission's DDS domain
// with its own rogue writers, with the same QoS as the real ones, and for a few seconds publishes
// agent states, steering commands and world states that are wrong in one way each (NaN or infinite
// fields, an unknown UAV id, a speed or acceleration far beyond the limits, a tick from the past).
// They carry the right run id and, for the valid ids, the right agent nonce (learnt from the real
// agents' states), so they can only be dropped for what is wrong in them. The mission must succeed
// untouched, the drops be counted (report.json) and warned about at a limited rate (the logs).
#include "harness.hpp"

#include "swarmnet/interest.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

using namespace swarmnet;
using namespace swarmnet::test;

namespace {

using Clock = std::chrono::steady_clock;

const std::string kPaper = "scenarios/paper2012.yaml";
constexpr std::uint32_t kUavs = 10;
constexpr double kMaxSpeed = 20.0;  // [m/s] the scenario's behavior.max_speed
constexpr double kDt = 0.05;        // [s] the scenario's world.dt
constexpr double kRogueSeconds = 4.0;
constexpr auto kRoguePeriod = std::chrono::milliseconds(50); // ~20 Hz

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// Lines of `text` that contain `needle`.
std::size_t countLines(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    n += line.find(needle) != std::string::npos ? 1 : 0;
  }
  return n;
}

/// The largest "N in all" of the drop warnings of a log (the process's drop counter when it last warned).
std::uint64_t lastDropTotal(const std::string& text) {
  std::uint64_t best = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find("dropped a bad sample") == std::string::npos) {
      continue;
    }
    const auto end = line.rfind(" in all)");
    const auto start = line.rfind(", ", end);
    if (end != std::string::npos && start != std::string::npos) {
      best = std::max<std::uint64_t>(best, std::stoull(line.substr(start + 2, end - start - 2)));
    }
  }
  return best;
}

/// The DDS side of the test: readers to learn the run, writers for the rogue samples.
struct Rogue {
  explicit Rogue(int domain)
      : pp(dds::DomainOptions{static_cast<std::uint32_t>(domain), ""}),
        t_status(pp, qos::status()),
        t_state(pp, qos::state()),
        t_cmd(pp, qos::command()),
        t_world(pp, qos::state()),
        t_picture(pp, qos::picture()),
        // Where the real agents' states go (one partition), and the world's states (batched, filtered by id): a
        // rogue on the domain can find both (discovery tells every partition; issue 11 is the cure).
        s_state(pp, dds::Qos().partition({interest::kOnePartition})),
        p_state(pp, dds::Qos().partition({interest::kOnePartition})),
        p_world(pp, dds::Qos().partition({interest::kWorldPartition})),
        r_status(pp, t_status, qos::status()),
        r_state(s_state, t_state, qos::neighbourState()),
        w_state(p_state, t_state, qos::neighbourState()),
        w_cmd(pp, t_cmd, qos::command()),
        w_world(p_world, t_world, qos::state()),
        w_picture(pp, t_picture, qos::picture()) {
    ws.attach(c_status.get(), 1);
    ws.attach(c_state.get(), 2);
  }

  dds::Participant pp;
  dds::Topic<swarmnet_msg_SwarmStatus> t_status;
  dds::Topic<swarmnet_msg_UavState> t_state;
  dds::Topic<swarmnet_msg_SteeringCommand> t_cmd;
  dds::Topic<swarmnet_msg_WorldUavState> t_world;
  dds::Topic<swarmnet_msg_ThreatPicture> t_picture;
  dds::Subscriber s_state;
  dds::Publisher p_state;
  dds::Publisher p_world;
  dds::Reader<swarmnet_msg_SwarmStatus> r_status;
  dds::Reader<swarmnet_msg_UavState> r_state;
  dds::Writer<swarmnet_msg_UavState> w_state;
  dds::Writer<swarmnet_msg_SteeringCommand> w_cmd;
  dds::Writer<swarmnet_msg_WorldUavState> w_world;
  dds::Writer<swarmnet_msg_ThreatPicture> w_picture;

  dds::WaitSet ws{pp};
  dds::ReadCondition c_status{r_status.get()};
  dds::ReadCondition c_state{r_state.get()};
  std::optional<swarmnet_msg_SwarmStatus> status; ///< newest status (active_ids not kept)
  std::map<std::uint32_t, swarmnet_msg_UavState> real; ///< newest flying state of each real agent

  dds_instance_handle_t ownStateWriter() const {
    dds_instance_handle_t h = 0;
    dds::check(dds_get_instance_handle(w_state.get(), &h), "dds_get_instance_handle");
    return h;
  }

  /// Waits until the run is RUNNING and every real agent's flying state is in; returns the run id.
  std::uint64_t join(Process& swarm, const std::string& launcher_log) {
    const auto start_deadline = Clock::now() + std::chrono::seconds(60);
    while (!(status && status->phase == swarmnet_msg_RUN_RUNNING)) {
      if (Clock::now() > start_deadline || !swarm.running()) {
        INFO(readFile(launcher_log));
        FAIL("the run did not reach RUNNING");
      }
      ws.wait(DDS_MSECS(100));
      poll();
    }
    // Every real agent's state: its nonce, route version and newest tick.
    const auto learn_deadline = Clock::now() + std::chrono::seconds(5);
    while (real.size() < kUavs) {
      REQUIRE(Clock::now() < learn_deadline);
      ws.wait(DDS_MSECS(100));
      poll();
    }
    for (const auto& [id, s] : real) {
      REQUIRE(s.agent_nonce != 0);
    }
    return status->run_id;
  }

  /// A copy of UAV `id`'s newest real state: right id, run, nonce and route version, current values.
  swarmnet_msg_UavState stateOf(std::uint32_t id) const {
    swarmnet_msg_UavState s = real.at(id);
    s.tick = std::max<std::uint64_t>(s.tick, status->tick);
    return s;
  }

  /// The same state, tick 100 ticks in the past (the values stay current: harmless if it got through).
  swarmnet_msg_UavState pastStateOf(std::uint32_t id) const {
    swarmnet_msg_UavState s = stateOf(id);
    s.tick = s.tick > 100 ? s.tick - 100 : 0;
    s.t = static_cast<double>(s.tick) * kDt;
    return s;
  }

  void poll() {
    r_status.take([&](const swarmnet_msg_SwarmStatus& m, const dds_sample_info_t& info) {
      if (info.valid_data) {
        status = m;
        status->active_ids = {0, 0, nullptr, false};
      }
    });
    r_state.take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
      // Only the real agents' states of this run (this process's own rogue samples come back too).
      if (info.valid_data && status && m.run_id == status->run_id && m.phase == swarmnet_msg_AGENT_FLYING &&
          m.id >= 1 && m.id <= kUavs && std::isfinite(m.x) && std::isfinite(m.vy) && m.tick > 0 &&
          info.publication_handle != ownStateWriter() &&
          (real.count(m.id) == 0 || m.tick >= real[m.id].tick)) {
        real[m.id] = m;
      }
    });
  }
};

/// How many rogue samples of each kind were written.
struct Sent {
  std::map<std::string, std::uint64_t> n;
  std::uint64_t world_droppable = 0; ///< samples the world must drop (commands: it reads no agent state)
  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const auto& [k, v] : n) {
      t += v;
    }
    return t;
  }
};

/// scripts/run_swarm.sh in realtime mode in the background; its output goes to `launcher_log`.
/// `comms`: direct (the default here: the agents read the world's states and each other's, which
/// is what most rogues below write) or radio (they read only their radio frames).
std::unique_ptr<Process> startSwarm(int domain, const std::string& out, const std::string& launcher_log,
                                    const std::string& comms = "direct") {
  std::filesystem::remove(launcher_log);
  return std::make_unique<Process>(
      std::vector<std::string>{"/bin/bash", SWARMNET_SOURCE_DIR "/scripts/run_swarm.sh", SWARMNET_SOURCE_DIR "/" + kPaper,
                               "--mode", "realtime", "--comms", comms, "--no-build", "--build-dir", SWARMNET_BUILD_DIR,
                               "--domain", std::to_string(domain), "--out", out},
      launcher_log);
}

/// The worst lag (wall time beyond simulated time) between two progress lines of the world's log:
/// how long the host stalled the realtime clock. After a stall the world runs the missed ticks
/// back to back without reading a command, so a long one can make UAVs collide on its own.
double worstClockLag(const std::string& world_log) {
  double worst = 0.0;
  std::optional<std::pair<double, double>> prev; // (wall, simulated) seconds
  std::istringstream in(world_log);
  for (std::string line; std::getline(in, line);) {
    // The world says so when it lets the simulated clock slip after a stall.
    if (const auto slip = line.find("realtime clock slipped "); slip != std::string::npos) {
      worst = std::max(worst, std::stod(line.substr(slip + 23)));
      continue;
    }
    const auto at = line.find("[info] t = ");
    if (line.size() < 14 || line[0] != '[' || at == std::string::npos) {
      continue;
    }
    const double wall = std::stod(line.substr(1, 2)) * 3600.0 + std::stod(line.substr(4, 2)) * 60.0 + std::stod(line.substr(7, 6));
    const double t = std::stod(line.substr(at + 11));
    if (prev) {
      worst = std::max(worst, (wall - prev->first) - (t - prev->second));
    }
    prev = std::make_pair(wall, t);
  }
  return worst;
}

/// One realtime mission with the rogue writers publishing during its first seconds.
struct RogueRun {
  std::string out;
  int rc = -1;
  std::string launcher;
  Sent sent;
  std::uint32_t cycles = 0;
  double rogue_s = 0.0;   ///< [s] length of the rogue phase
  double total_s = 0.0;   ///< [s] the whole run, launch to exit
  bool world_state_warned = false; ///< agent 1's first drop warning was about the rogue world state
};

RogueRun flyWithRogue(int domain, const std::string& name) {
  RogueRun run;
  run.out = freshDir(name);
  const auto t_start = Clock::now();
  const auto launcher_log = run.out + ".launcher.log";
  const auto swarm = startSwarm(domain, run.out, launcher_log);
  Rogue rogue(domain);
  const std::uint64_t run_id = rogue.join(*swarm, launcher_log);
  Sent& sent = run.sent;

  // The world's state of UAV 1 with a NaN position: agent 1 (the only one that reads UAV 1's world
  // state) must drop it. Sent alone first, so that agent 1's first drop warning is about it.
  auto writeWorld = [&](std::uint64_t tick) {
    swarmnet_msg_WorldUavState w{};
    w.id = 1;
    w.run_id = run_id;
    w.tick = tick + 1;
    w.t = static_cast<double>(tick + 1) * kDt;
    w.x = kNaN;
    w.y = kNaN;
    w.vx = 0.0;
    w.vy = 0.0;
    w.status = swarmnet_msg_UAV_ACTIVE;
    rogue.w_world.write(w);
    ++sent.n["world state NaN"];
  };
  // Written again until agent 1 says so (3 s at most): its reader keeps the newest state of UAV 1,
  // and the world's real one of the next tick may replace the rogue's before the agent takes it.
  const auto warn_deadline = Clock::now() + std::chrono::seconds(3);
  do {
    writeWorld(rogue.status->tick);
    run.world_state_warned =
        waitForText(run.out + "/logs/agent-1.log", "dropped a bad sample: world state: non-finite field from UAV 1", 0.2);
  } while (!run.world_state_warned && Clock::now() < warn_deadline);
  const auto rogue_start = Clock::now();

  // The rogue phase: ~20 Hz for a few seconds. Each kind of bad sample goes to its own UAV instance in
  // a cycle (ids rotate), so a keep-last-1 reader does not lose one rogue sample to the next.
  auto next = Clock::now();
  auto idFor = [&](std::uint32_t k) { return (run.cycles + k) % kUavs + 1; };
  auto writeState = [&](const std::string& kind, const swarmnet_msg_UavState& s, bool world_drops) {
    rogue.w_state.write(s);
    ++sent.n[kind];
    sent.world_droppable += world_drops ? 1 : 0;
  };
  auto writeCommand = [&](const std::string& kind, const swarmnet_msg_SteeringCommand& c) {
    rogue.w_cmd.write(c);
    ++sent.n[kind];
    ++sent.world_droppable;
  };
  while (Clock::now() - rogue_start < std::chrono::duration<double>(kRogueSeconds)) {
    rogue.poll();
    if (rogue.status->phase != swarmnet_msg_RUN_RUNNING) {
      break; // the run ended early (it must not: checked by the caller)
    }
    const std::uint64_t tick = rogue.status->tick;
    {
      auto s = rogue.stateOf(idFor(0));
      s.x = kNaN;
      writeState("state NaN x", s, false);
    }
    {
      auto s = rogue.stateOf(idFor(1));
      s.vy = kInf;
      writeState("state +inf vy", s, false);
    }
    {
      auto s = rogue.stateOf(idFor(2));
      s.id = 99;
      writeState("state id 99", s, false);
    }
    {
      auto s = rogue.stateOf(idFor(3));
      s.vx = 1000.0;
      s.vy = 0.0;
      writeState("state 1000 m/s", s, false);
    }
    // A tick from the past, with the UAV's real, current values otherwise. Neither the world nor the
    // agents drop it today (see the hidden "known bug" test case), so no count here relies on it.
    writeState("state past tick", rogue.pastStateOf(idFor(4)), false);
    // Commands of real UAVs with their holder's nonce, for the current tick, but for what they carry.
    auto command = [&](std::uint32_t id) {
      swarmnet_msg_SteeringCommand c{};
      c.id = id;
      c.run_id = run_id;
      c.tick = tick;
      c.ax = 0.0;
      c.ay = 0.0;
      c.agent_nonce = rogue.real.at(id).agent_nonce;
      return c;
    };
    {
      auto c = command(idFor(5));
      c.ax = kNaN;
      writeCommand("command NaN ax", c);
    }
    {
      auto c = command(idFor(6));
      c.id = 99;
      c.ax = 1.0;
      writeCommand("command id 99", c);
    }
    {
      auto c = command(idFor(7));
      c.ax = 600.0;
      c.ay = -800.0; // |a| = 1000 m/s^2
      writeCommand("command |a| 1000", c);
    }
    {
      auto c = command(idFor(8));
      c.tick = 0; // the past: every UAV has been commanded for later ticks
      writeCommand("command tick 0", c);
    }
    writeWorld(tick);
    {
      // A threat picture newer than any real one, with a NaN centre: the agents and the planner
      // drop it (and keep flying the real picture they hold).
      swarmnet_msg_ThreatTrack k{1, {kNaN, 0.0}, 0.0, 10.0, {0.0, 0.0}};
      swarmnet_msg_ThreatPicture p{};
      p.run_id = run_id;
      p.version = 1000 + run.cycles;
      p.tick = tick;
      p.t = static_cast<double>(tick) * kDt;
      p.reason = const_cast<char*>("rogue");
      p.threats = {1, 1, &k, false};
      rogue.w_picture.write(p);
      ++sent.n["picture NaN"];
    }
    ++run.cycles;
    next += kRoguePeriod;
    std::this_thread::sleep_until(next); // the rogue's own publishing rate, not a stand-in for sync
  }
  run.rogue_s = std::chrono::duration<double>(Clock::now() - rogue_start).count();

  // The run ends by itself. The rogue writers stay until then: what is under test is the samples, not
  // their writer leaving (which unregisters, and disposes, the instances it wrote).
  run.rc = swarm->wait(90.0);
  run.total_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  run.launcher = readFile(launcher_log);
  return run;
}

} // namespace

TEST_CASE("rogue samples on the wire are dropped, counted and warned about at a limited rate, the mission untouched",
          "[integration][fault][rogue]") {
  DomainLease domain;
  RogueRun run = flyWithRogue(domain.id(), "rogue");
  if (run.rc != 0) {
    // A host that stalls the realtime clock (a loaded CI machine) can fail a realtime mission on its
    // own (see worstClockLag): one more try then, and only then.
    const double lag = worstClockLag(readFile(run.out + "/logs/world.log"));
    if (lag > 0.5) {
      WARN("the host stalled the realtime clock by " << lag << " s and the mission failed (exit " << run.rc
                                                     << "): flying it again\n" << run.launcher);
      run = flyWithRogue(domain.id(), "rogue-again");
    }
  }
  const auto& out = run.out;
  const Sent& sent = run.sent;
  INFO(run.launcher);
  REQUIRE(run.rc == 0); // mission succeeded
  CHECK(run.cycles >= 0.8 * kRogueSeconds / 0.05);
  CHECK(run.world_state_warned);

  const auto report = readJson(out + "/report.json");
  CHECK(report["mode"] == "realtime");
  CHECK(report["uav_count"] == kUavs);
  CHECK(report["arrived_count"] == kUavs);
  CHECK(report["threat_entries_total"] == 0);
  CHECK(report["collisions"] == 0);
  CHECK(report["success"] == true);
  CHECK(report["end_reason"] == "all arrived");
  REQUIRE(report["min_separation"].is_number()); // a NaN would be written as null
  CHECK(std::isfinite(report["min_separation"].get<double>()));
  CHECK(report["min_separation"].get<double>() >= 1.0);
  REQUIRE(report["min_threat_clearance"].is_number());
  CHECK(report["min_threat_clearance"].get<double>() >= 0.0);
  for (const auto& u : report["uavs"]) {
    CHECK(u["arrived"] == true);
    REQUIRE(u["path_length"].is_number());
    CHECK(u["path_length"].get<double>() < 400.0);
  }
  // Dropped and counted: at most what was sent that the world reads (it does not drop the past-tick
  // states yet) and most of what it must drop (a keep-last-1 reader may lose a rogue sample to the
  // real agent's next one of the same UAV). A clean run drops nothing.
  const auto dropped = report["dropped_samples"].get<std::uint64_t>();
  CHECK(dropped > 0);
  CHECK(dropped <= sent.world_droppable);
  CHECK(dropped >= sent.world_droppable / 2);

  // The trajectories: every number finite, every position in a sane box, no jump between ticks.
  {
    std::ifstream csv(out + "/trajectories.csv");
    std::string line;
    REQUIRE(std::getline(csv, line));
    CHECK(line == "t,id,x,y,vx,vy,safety_change,safety_relaxed");
    std::map<int, std::pair<double, double>> last;
    std::size_t rows = 0, bad = 0, jumps = 0;
    double max_abs = 0.0, max_speed = 0.0;
    while (std::getline(csv, line)) {
      ++rows;
      std::istringstream in(line);
      std::vector<double> v;
      for (std::string cell; std::getline(in, cell, ',');) {
        v.push_back(std::strtod(cell.c_str(), nullptr));
      }
      if (v.size() != 8 || !std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); })) {
        ++bad;
        continue;
      }
      const int id = static_cast<int>(v[1]);
      max_abs = std::max({max_abs, std::abs(v[2]), std::abs(v[3])});
      max_speed = std::max(max_speed, std::hypot(v[4], v[5]));
      if (const auto it = last.find(id); it != last.end() &&
          std::hypot(v[2] - it->second.first, v[3] - it->second.second) > kMaxSpeed * kDt * 1.05) {
        ++jumps;
      }
      last[id] = {v[2], v[3]};
    }
    INFO("rows " << rows << ", max |x|,|y| " << max_abs << " m, max speed " << max_speed << " m/s");
    CHECK(rows > 100 * kUavs);
    CHECK(bad == 0);
    CHECK(jumps == 0);
    CHECK(max_abs < 500.0);
    CHECK(max_speed <= kMaxSpeed * 1.001);
    CHECK(last.size() == kUavs);
  }

  // Warned about, at a limited rate: the limiter allows one warning a second, and drops happen only
  // in the rogue phase.
  const std::string warn = "dropped a bad sample";
  const double max_lines = run.rogue_s + 2.0;
  const auto world_log = readFile(out + "/logs/world.log");
  const auto world_lines = countLines(world_log, warn);
  CHECK(world_lines >= 1);
  CHECK(world_lines <= max_lines);
  CHECK(world_lines <= run.total_s + 3.0);
  CHECK(lastDropTotal(world_log) <= dropped);
  std::ostringstream summary;
  summary << "rogue: " << run.cycles << " cycles in " << run.rogue_s << " s, " << sent.total() << " samples sent ("
          << sent.world_droppable << " for the world to drop); world dropped " << dropped << ", " << world_lines
          << " warning lines";
  for (std::uint32_t id = 1; id <= kUavs; ++id) {
    INFO("agent " << id);
    const auto log = readFile(out + "/logs/agent-" + std::to_string(id) + ".log");
    const auto lines = countLines(log, warn);
    CHECK(lines >= 1);
    CHECK(lines <= max_lines);
    CHECK(countLines(log, warn + ": neighbour state: ") + countLines(log, warn + ": world state: ") +
              countLines(log, warn + ": threat picture: ") ==
          lines);
    CHECK(countLines(log, "the world is gone") == 0);
    CHECK(countLines(log, "run finished") == 1);
    summary << "; agent " << id << ": " << lines << " lines, >= " << lastDropTotal(log) << " dropped";
  }
  for (const auto& [kind, n] : sent.n) {
    summary << "; sent " << n << " x " << kind;
  }
  // The planner dropped the rogue pictures (it reads no other topic a rogue wrote), at a limited rate.
  const auto planner_log = readFile(out + "/logs/planner.log");
  CHECK(countLines(planner_log, "dropped a bad threat picture: threat 1 of picture ") >= 1);
  CHECK(countLines(planner_log, "dropped a bad") <= max_lines);
  CHECK(countLines(planner_log, "(rogue)") == 0); // never planned on it
  std::cout << summary.str() << std::endl;

  CHECK(processesOnDomain(domain.id()).empty());
}

// Two bugs this test file found, fixed, and kept fixed.

TEST_CASE("an agent state with a tick from the past is dropped by the agents",
          "[integration][fault][rogue]") {
  // Once, a neighbour state 100 ticks old replaced the newest one and fed the next command.
  DomainLease domain;
  const auto out = freshDir("rogue-past-tick");
  const auto launcher_log = out + ".launcher.log";
  const auto swarm = startSwarm(domain.id(), out, launcher_log);
  Rogue rogue(domain.id());
  rogue.join(*swarm, launcher_log);
  // Only past-tick states, for 1.5 s: the first drop of a process is always warned about.
  const auto start = Clock::now();
  auto next = start;
  for (std::uint32_t cycle = 0; Clock::now() - start < std::chrono::milliseconds(1500); ++cycle) {
    rogue.poll();
    rogue.w_state.write(rogue.pastStateOf(cycle % kUavs + 1));
    next += kRoguePeriod;
    std::this_thread::sleep_until(next); // the rogue's own publishing rate
  }
  // Every agent with a neighbour near enough to hear drops them, with a warning: waited for in each
  // agent's log (the last samples may still be on their way). UAV 1 starts alone inside T1, far from
  // the others: its content filter (interest::filterRadius) keeps their states, the rogue's copies
  // included, out before they reach it, so it has nothing to drop.
  for (std::uint32_t id = 2; id <= kUavs; ++id) {
    INFO("agent " << id);
    CHECK(waitForText(out + "/logs/agent-" + std::to_string(id) + ".log", "dropped a bad sample", 30.0));
  }
  // The world reads no agent state (it has the truth): nothing to drop there.
  CHECK(countLines(readFile(out + "/logs/world.log"), "dropped a bad sample") == 0);
  CHECK(swarm->wait(90.0) == 0);
}

TEST_CASE("a rogue dispose of UAV 1's world state does not ground its agent",
          "[integration][fault][rogue]") {
  // Once, any not-alive instance state of its own id was taken for "the world is gone".
  DomainLease domain;
  const auto out = freshDir("rogue-dispose");
  const auto launcher_log = out + ".launcher.log";
  const auto swarm = startSwarm(domain.id(), out, launcher_log);
  Rogue rogue(domain.id());
  rogue.join(*swarm, launcher_log);
  swarmnet_msg_WorldUavState key{};
  key.id = 1;
  rogue.w_world.dispose(key);
  CHECK_FALSE(waitForText(out + "/logs/agent-1.log", "the world is gone", 3.0));
  const int rc = swarm->wait(90.0);
  INFO(readFile(launcher_log));
  CHECK(rc == 0);
}

TEST_CASE("comms radio: rogue radio frames are dropped by the agents with a warning, the mission untouched",
          "[integration][fault][rogue][radio]") {
  // Under comms radio an agent reads one topic of the world's per UAV: its radio frames, in its
  // process's partition. A rogue that writes frames into every such partition (a wildcard) with a
  // NaN fix, heard ids out of order, a neighbour heard from the future or with a NaN position, and
  // disposes of frames, must not reach a command, ground an agent, or put a NaN in a position.
  DomainLease domain;
  const auto out = freshDir("rogue-radio");
  const auto launcher_log = out + ".launcher.log";
  const auto swarm = startSwarm(domain.id(), out, launcher_log, "radio");
  Rogue rogue(domain.id());
  const std::uint64_t run_id = rogue.join(*swarm, launcher_log);
  dds::Topic<swarmnet_msg_RadioFrame> t_frame(rogue.pp, qos::state());
  dds::Publisher p_frame(rogue.pp, dds::Qos().partition({"swarmnet.process.*"}));
  dds::Writer<swarmnet_msg_RadioFrame> w_frame(p_frame, t_frame, qos::state());
  const auto start = Clock::now();
  auto next = start;
  std::uint64_t sent = 0;
  for (std::uint32_t cycle = 0; Clock::now() - start < std::chrono::milliseconds(2000); ++cycle) {
    rogue.poll();
    const std::uint32_t id = cycle % kUavs + 1;
    const std::uint32_t other = id % kUavs + 1;
    const std::uint64_t tick = rogue.status->tick + 1;
    swarmnet_msg_HeardState h[2] = {{other, tick, 0.0, 0.0, 0.0, 0.0, false}, {other, tick, 1.0, 1.0, 0.0, 0.0, false}};
    swarmnet_msg_RadioFrame f{};
    f.id = id;
    f.run_id = run_id;
    f.tick = tick;
    f.t = static_cast<double>(tick) * kDt;
    f.status = swarmnet_msg_UAV_ACTIVE;
    switch (cycle % 4) {
      case 0: // a NaN fix
        f.x = kNaN;
        break;
      case 1: // the same neighbour twice (ids not ascending)
        f.heard = {2, 2, h, false};
        break;
      case 2: // a neighbour heard from the future
        h[0].tick = tick + 5;
        f.heard = {1, 1, h, false};
        break;
      default: // a neighbour heard at a NaN position
        h[0].y = kNaN;
        f.heard = {1, 1, h, false};
        break;
    }
    w_frame.write(f);
    ++sent;
    if (cycle % 10 == 0) {
      w_frame.dispose(f); // not the world's writer: no agent may take it for the world gone
    }
    next += kRoguePeriod;
    std::this_thread::sleep_until(next); // the rogue's own publishing rate, not a stand-in for sync
  }
  const int rc = swarm->wait(90.0);
  INFO(readFile(launcher_log));
  REQUIRE(rc == 0);
  REQUIRE(sent > 20);
  const auto report = readJson(out + "/report.json");
  CHECK(report["success"] == true);
  CHECK(report["collisions"] == 0);
  CHECK(report["threat_entries_total"] == 0);
  REQUIRE(report["min_separation"].is_number()); // a NaN would be written as null
  for (std::uint32_t id = 1; id <= kUavs; ++id) {
    INFO("agent " << id);
    const auto log = readFile(out + "/logs/agent-" + std::to_string(id) + ".log");
    CHECK(countLines(log, "dropped a bad sample: radio frame: ") >= 1);
    CHECK(countLines(log, "the world is gone") == 0);
    CHECK(countLines(log, "run finished") == 1);
  }
  CHECK(processesOnDomain(domain.id()).empty());
}
