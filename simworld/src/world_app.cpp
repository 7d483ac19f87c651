// WorldApp::Impl (world_impl.hpp): its entities, and the run's thread: the waits, the lock-step and
// realtime flights, the report.
#include "world_impl.hpp"

#include "swarmnet/qos.hpp"

#include <spdlog/fmt/ranges.h>

#include <algorithm>
#include <random>

namespace swarmnet::world {

namespace {

constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;
constexpr dds_attach_t kCommands = 3; ///< lock-step: the tick's commands are all in

std::uint64_t newRunId() {
  std::random_device rd;
  const auto now = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ now;
  return id == 0 ? 1 : id;
}

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

} // namespace

WorldApp::Impl::Impl(WorldOptions o, Scenario s, std::shared_ptr<spdlog::logger> l)
    : opt(std::move(o)),
      scenario(std::move(s)),
      log(std::move(l)),
      lease(dds::leaseFromSeconds(opt.lease_s)),
      pp(dds::withWriteBatch(opt.dds)), // flushed after each burst and before each wait
      topics(pp, lease),
      run_id(newRunId()),
      out(pp, topics, lease, scenario.comms == CommsMode::Radio, run_id),
      r_route(pp, topics.route(), qos::route()),
      r_cmd(pp, topics.command(), qos::command(lease)),
      r_req(pp, topics.slot_request(), qos::claim(lease)),
      r_fault(pp, topics.fault(), qos::event()),
      c_route(r_route.get()),
      c_req(r_req.get()),
      c_fault(r_fault.get()),
      g_stop(pp),
      g_commands(pp),
      ws(pp),
      core(scenario),
      sim(core.sim()),
      slots(sim),
      commands(sim),
      roster(slots, core, faults, commands) {
  ws.attach(g_stop.get(), kStop);
  ws.attach(c_route.get(), kData);
  ws.attach(g_commands.get(), kCommands); // the commands come through on_commands (run)
  ws.attach(c_req.get(), kData);
  ws.attach(c_fault.get(), kData);
  sim.setGracePeriod(opt.grace_s);
}

bool WorldApp::Impl::waitAndPoll(dds_duration_t timeout, ShutdownSignal& shutdown) {
  out.flush(); // nothing written stays in a batch while the world waits
  const std::vector<dds_attach_t> woken = ws.wait(timeout, *held);
  if (std::find(woken.begin(), woken.end(), kCommands) != woken.end()) {
    g_commands.set(false);
  }
  poll();
  if (wall_deadline && Clock::now() >= *wall_deadline) {
    wall_limit_hit = true;
    return false;
  }
  return !shutdown.requested();
}

bool WorldApp::Impl::waitForReplan(ShutdownSignal& shutdown) {
  if (!scenario.planner.replan || !route) {
    return true;
  }
  const auto deadline = Clock::now() + seconds(opt.replan_timeout_s);
  while (!core.routeCurrent()) {
    if (Clock::now() >= deadline) {
      log->warn("no route on threat picture {} within {:g} s (is the planner down?): flying on with route {:#010x}; "
                "the replan follows when the planner is back", core.told(), opt.replan_timeout_s, route->version);
      return true;
    }
    if (!waitAndPoll(DDS_MSECS(20), shutdown)) {
      return false;
    }
  }
  return true;
}

bool WorldApp::Impl::waitForAgents(ShutdownSignal& shutdown) {
  const double deadline = upSeconds() + opt.start_timeout_s;
  auto next_status = Clock::now();
  auto next_log = Clock::now() + std::chrono::seconds(2);
  for (;;) {
    if (!waitAndPoll(DDS_MSECS(50), shutdown)) {
      return false;
    }
    const Roster::Start s = roster.start(upSeconds(), deadline);
    const auto now = Clock::now();
    if (s.verdict == Roster::Start::Verdict::Go) {
      log->info("all {} agents are up with route {:#010x}: starting", s.ready, route->version);
      break;
    }
    if (s.verdict == Roster::Start::Verdict::Timeout) {
      log->warn("start timeout ({:.1f} s): {} of {} agents up, {} with the route{}", opt.start_timeout_s, s.up,
                sim.uavCount(), s.ready, route ? "" : " (no route was published)");
      break;
    }
    if (now >= next_status) {
      publishStatus(swarmnet_msg_RUN_WAITING, false);
      next_status = now + std::chrono::milliseconds(500);
    }
    if (now >= next_log) {
      log->info("waiting: {} of {} agents up, {} with the route, route {}", s.up, sim.uavCount(), s.ready,
                route ? "published" : "not yet published");
      next_log = now + std::chrono::seconds(2);
    }
  }
  for (const std::uint32_t id : roster.startFlight()) {
    log->warn("UAV {}: {}; reported absent", id, core.lossReason(id));
  }
  return true;
}

bool WorldApp::Impl::flyLockstep(ShutdownSignal& shutdown) {
  applyJoins();
  replan_due = publishPicture();
  for (;;) {
    if (replan_due) {
      replan_due = false;
      if (!waitForReplan(shutdown)) {
        return false;
      }
    }
    publishTick();
    commands.recount();
    auto_advance = true;
    const bool going = collectCommands(shutdown);
    auto_advance = false;
    if (!going) {
      return false;
    }
    if (!end_reason.empty()) {
      return true;
    }
  }
}

bool WorldApp::Impl::collectCommands(ShutdownSignal& shutdown) {
  auto tick = static_cast<std::int64_t>(sim.tick());
  auto next_report = Clock::now() + std::chrono::seconds(2);
  auto next_offer = Clock::now() + std::chrono::seconds(1);
  for (;;) {
    if (!auto_advance) {
      return true;
    }
    if (static_cast<std::int64_t>(sim.tick()) != tick) {
      tick = static_cast<std::int64_t>(sim.tick());
      next_report = Clock::now() + std::chrono::seconds(2);
      next_offer = Clock::now() + std::chrono::seconds(1);
    }
    commands.recount(); // a UAV lost meanwhile is no longer waited for
    if (commands.complete()) {
      advanceChain();
      continue;
    }
    if (Clock::now() >= next_report) {
      log->warn("tick {} waits for the commands of UAVs {}", tick, fmt::join(commands.awaitedIds(), ", "));
      next_report = Clock::now() + std::chrono::seconds(2);
    }
    if (Clock::now() >= next_offer) {
      // A stalled tick is offered again to the UAVs whose command is missing: an agent that took
      // a starved host's lapsed lease for the world's death holds still until the world's next
      // sample, and one whose command was lost answers again. Without this, both wait forever.
      publishStates(); // to every UAV: one that answered resends its state, which a neighbour may have lost
      next_offer = Clock::now() + std::chrono::seconds(1);
    }
    if (!waitAndPoll(DDS_MSECS(100), shutdown)) {
      return false;
    }
    if (status_dirty) {
      publishStatus(swarmnet_msg_RUN_RUNNING, false); // the set of UAVs to wait for changed
    }
  }
}

bool WorldApp::Impl::flyRealtime(ShutdownSignal& shutdown) {
  auto next_tick_time = Clock::now();
  const auto period = seconds(scenario.world.dt);
  while (end_reason.empty()) {
    applyJoins();
    publishPicture();
    publishTick();
    next_tick_time += period;
    const auto now = Clock::now();
    if (now > next_tick_time + period) {
      // The host stalled: do not run the missed ticks back to back on stale commands; the
      // simulated clock slips instead, and says so.
      log->warn("realtime clock slipped {:.3f} s behind the wall clock (the host stalled)",
                std::chrono::duration<double>(now - next_tick_time).count());
      next_tick_time = now;
    }
    bool going = waitAndPoll(0, shutdown); // always read the newest commands before a step
    for (auto t = Clock::now(); t < next_tick_time && going; t = Clock::now()) {
      going = waitAndPoll(std::chrono::duration_cast<std::chrono::nanoseconds>(next_tick_time - t).count(), shutdown);
    }
    if (!going) {
      return false;
    }
    noteFlown();
    end_reason = stepTick();
  }
  return true;
}

RunReport WorldApp::Impl::report(double wall_time_s) const {
  RunReport report = core.report(end_reason, wall_time_s);
  report.faults = faults.records(route);
  report.dropped_samples = dropped.count();
  report.slots = slots.tenures();
  CommsRecord& c = report.comms;
  c.mode = toString(scenario.comms);
  c.radio = scenario.radio;
  if (radioComms()) {
    core.radio().record(c);
  }
  commands.record(c);
  if (CommandBook::tooLate(c)) {
    log->warn("commands were late: age p99 {} ticks (bound {}), up to {} ticks without a fresh command (bound {}): "
              "the agents did not keep up with the clock", c.age_p99, CommandTiming::kAgeP99Bound, c.stale_max,
              CommandTiming::kStaleBound);
  }
  if (radioComms()) {
    const Radio::Stats& st = core.radio().stats();
    log->info("radio ({}): {} links tried, {} heard, {} lost ({:.2f} %), {} late, {} obstacle sightings",
              toString(scenario.radio.model), st.offered, st.heard, st.lost, 100.0 * st.lossRate(), st.late_dropped,
              st.obstacles);
  }
  return report;
}

int WorldApp::Impl::run(ShutdownSignal& shutdown) {
  std::unique_lock<std::mutex> lock(mu); // released only while the world waits (waitAndPoll)
  held = &lock;
  on_commands.emplace(r_cmd.get(), mu, [this] { takeCommands(); },
                      [this](const std::exception& e) { log->error("taking the commands: {}", e.what()); });
  const auto hook = shutdown.onSignal([this](int) {
    try {
      g_stop.set(true);
    } catch (...) {
    }
  });
  const auto wall_start = Clock::now();
  if (opt.wall_limit_s > 0.0) {
    wall_deadline = wall_start + seconds(opt.wall_limit_s);
  }
  for (const auto& w : scenario.warnings) {
    log->warn("{}: {}", scenario.source, w);
  }
  out.mission(scenario);
  log->info("mission '{}' published: run {:#018x}, {} UAVs, {} threats, clock {}", scenario.name, run_id,
            scenario.uavs.size(), scenario.threats.size(), toString(scenario.clock));
  publishPicture(); // version 1: the threats at the start
  bool interrupted = !waitForAgents(shutdown);
  const auto flight_start = Clock::now();
  if (!interrupted && sim.flyingIds().empty()) {
    end_reason = "no agent came";
  }
  running = true;
  slots.setRunning(true);
  next_progress = 0.0;
  if (!interrupted && end_reason.empty()) {
    interrupted = scenario.clock == ClockMode::Lockstep ? !flyLockstep(shutdown) : !flyRealtime(shutdown);
  }
  if (wall_limit_hit) {
    end_reason = fmt::format("wall time limit ({:g} s)", opt.wall_limit_s);
    log->warn("the wall time limit ({:g} s) is up at t = {:.2f} s: ending the run", opt.wall_limit_s, sim.time());
    interrupted = false;
  } else if (interrupted) {
    end_reason = "interrupted";
  }
  run_finished = true;
  publishStates();
  sim.measure(); // the last step's metrics, if its frames went out first
  const RunReport report = this->report(std::chrono::duration<double>(Clock::now() - flight_start).count());
  publishStatus(swarmnet_msg_RUN_FINISHED, report.success);
  out.flush();
  out.logRetransmitted(*log);
  log->info("mission {} ({}): {}/{} arrived, {} lost, {} threat entries, {} collisions, {:.2f} s simulated in {:.2f} s wall "
            "({:.2f} s in all)",
            report.success ? "SUCCEEDED" : "FAILED", end_reason, report.arrived_count, report.uav_count, sim.lostCount(),
            report.threat_entries_total, report.collisions, report.mission_time_s, report.wall_time_s,
            std::chrono::duration<double>(Clock::now() - wall_start).count());
  if (!opt.out_dir.empty()) {
    const SceneGeometry g = core.scene(report.mission_time_s);
    writeRunOutputs(opt.out_dir, report, g, sim.samples(), defaultSnapshotTimes(report.mission_time_s));
    log->info("report, trajectories and pictures written to {}", opt.out_dir);
  }
  if (interrupted) {
    return kInterrupted;
  }
  return report.success ? kMissionSucceeded : kMissionFailed;
}

namespace {
/// The scenario with the command line's overrides: the clock, --no-replan.
Scenario withOverrides(Scenario s, const WorldOptions& o) {
  if (o.clock) {
    s.clock = *o.clock;
  }
  if (o.no_replan) {
    s.planner.replan = false;
  }
  s.comms = o.comms;
  return s;
}
} // namespace

WorldApp::WorldApp(WorldOptions options, Scenario scenario, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(options, withOverrides(std::move(scenario), options), std::move(log))) {}
WorldApp::~WorldApp() = default;
int WorldApp::run(ShutdownSignal& shutdown) { return impl_->run(shutdown); }

} // namespace swarmnet::world
