// WorldApp::Impl (world_impl.hpp): the samples in, and the ticks, under `mu`.
#include "world_impl.hpp"

#include "swarmnet/convert.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace swarmnet::world {

namespace {

std::int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

} // namespace

void WorldApp::Impl::agentGone(std::uint64_t nonce, const char* how) {
  const auto g = roster.gone(nonce, how, upSeconds(), wallNowNs());
  if (g && g->was_flying) {
    publishState(g->id);
    log->warn("UAV {} lost at t = {:.2f} s: its agent {}; the airframe holds for {:.1f} s", g->id, sim.time(), how,
              sim.gracePeriod());
    if (g->fault != nullptr) {
      log->info("fault {} of UAV {} detected after {:.3f} s (wall)", toString(g->fault->record.kind), g->id,
                g->fault->record.detection_delay_s);
    }
    status_dirty = true;
  } else if (g && !running) {
    log->info("agent of UAV {} left before the start ({})", g->id, how);
  }
}

std::uint32_t WorldApp::Impl::handleRequest(const SlotAuthority::Request& r, std::uint64_t process) {
  const SlotAuthority::Decision d = slots.request(r, upSeconds());
  // A repeat (the holder's once-a-second heartbeat) is not answered again: the grant it holds is
  // still the newest sample of its key (reliable, transient-local). Answering every heartbeat was
  // N grants a second to every agent process (the grant topic has every agent as a reader).
  if (!(d.granted && d.repeat)) {
    out.grant(d, process);
    if (!d.granted) {
      log->warn("slot request of agent {:#018x} refused: {}", d.nonce, d.reason);
    }
  }
  if (d.granted && !d.repeat) {
    log->info("UAV {} granted to agent {:#018x}{}", d.id, d.nonce, d.automatic ? " (auto)" : "");
  }
  return d.granted ? d.id : 0;
}

void WorldApp::Impl::applyJoins() {
  for (const Roster::Join& j : roster.joins(wallNowNs())) {
    if (j.reclaimed) {
      log->info("UAV {} taken back by its agent (restarted, or back from a partition) at t = {:.2f} s", j.id, sim.time());
    } else if (j.late) {
      log->info("UAV {} joins late at t = {:.2f} s", j.id, sim.time());
    }
    status_dirty = true;
  }
}

void WorldApp::Impl::poll() {
  r_route.take([&](const swarmnet_msg_Route& m, const dds_sample_info_t& info) {
    if (!info.valid_data) {
      return;
    }
    std::string why;
    auto r = routeFromMsg(m, &why);
    if (!r) {
      dropSample("route: " + why);
      return;
    }
    if (r->run_id != run_id) {
      return; // planned for another run of the world
    }
    onRoute(std::move(*r));
  });
  r_req.take([&](const swarmnet_msg_SlotRequest& m, const dds_sample_info_t& info) {
    if (!info.valid_data) {
      if (info.instance_state != DDS_IST_ALIVE) {
        agentGone(m.agent_nonce, info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? "is gone (left, or its lease ran out)"
                                                                                  : "lost its liveliness");
      }
      return;
    }
    if (std::string why; !checkSlotRequest(m, &why)) {
      dropSample("slot request: " + why);
      return;
    }
    const std::uint64_t process = m.process_nonce != 0 ? m.process_nonce : m.agent_nonce;
    const std::uint32_t id = handleRequest(SlotAuthority::Request{m.agent_nonce, m.requested_id, m.attempt}, process);
    // Its process's writers were made for the answer: discovery is done before tick 0.
    if (id != 0 && slots.holder(id) == m.agent_nonce && roster.heard(id, m.agent_nonce, m.route_version, process) &&
        !running) {
      log->info("agent of UAV {} is up", id);
    }
  });
  r_fault.take([&](const swarmnet_msg_FaultEvent& m, const dds_sample_info_t& info) {
    if (!info.valid_data || !std::isfinite(m.t)) {
      return;
    }
    const std::optional<FaultKind> kind = fromMsg(m.kind);
    if (!kind) {
      dropSample("fault event: unknown kind " + std::to_string(static_cast<long long>(m.kind)));
      return;
    }
    FaultBook::Fault f;
    f.record.kind = *kind;
    f.record.uav_id = m.uav_id;
    f.record.t_injected = m.t;
    f.record.outcome = "not detected";
    f.wall_time_ns = m.wall_time_ns;
    f.detail = m.detail != nullptr ? std::string(m.detail).substr(0, 64) : "";
    if (f.record.kind == FaultKind::Crash) {
      log->warn("UAV {}: its agent crashed ({}), the launcher says", m.uav_id, f.detail);
    } else {
      log->info("fault injected: {} UAV {} at t = {:.2f} s", toString(f.record.kind), m.uav_id, m.t);
    }
    faults.add(std::move(f), core);
  });
  takeCommands();
}

void WorldApp::Impl::takeCommands() {
  const auto n = sim.uavCount();
  const bool lockstep = scenario.clock == ClockMode::Lockstep;
  bool got_command = false;
  r_cmd.take([&](const swarmnet_msg_SteeringCommand& c, const dds_sample_info_t& info) {
    if (c.id < 1 || c.id > n) {
      if (info.valid_data) {
        dropSample("command for unknown UAV id " + std::to_string(c.id));
      }
      return;
    }
    if (!info.valid_data) {
      return;
    }
    std::string why;
    if (!checkCommand(c, n, scenario.behavior.max_accel, &why)) {
      dropSample(why);
      return;
    }
    if (c.run_id != run_id || !running || !sim.flying(c.id) || c.agent_nonce != slots.holder(c.id)) {
      return;
    }
    switch (commands.offer({c.id, c.tick, c.picture_version, c.route_version}, lockstep)) {
      case CommandBook::Verdict::Early: // no agent can answer a frame not yet sent
        dropSample("command of UAV " + std::to_string(c.id) + " for tick " + std::to_string(c.tick) + " at tick " +
                     std::to_string(sim.tick()));
        return;
      case CommandBook::Verdict::Late: // a repeat answering a re-offered frame, or overtaken
        return;
      case CommandBook::Verdict::Taken:
        sim.setCommand(c.id, {c.ax, c.ay}, SafetyNote{c.safety_change, c.safety_relaxed});
        got_command = true;
        return;
    }
  });
  if (got_command && running && !lockstep && !core.replans().empty() && core.replans().back().tick_flown < 0) {
    noteFlown(); // realtime: the latency ends with the command that completes the set, not at the next step
  }
  if (got_command && running && lockstep && commands.complete() && auto_advance) {
    advanceChain();
  }
}

void WorldApp::Impl::advanceChain() {
  while (auto_advance && commands.complete()) {
    if (!advanceTick()) {
      auto_advance = false;
      g_commands.set(true);
      break;
    }
    commands.recount();
  }
  out.flush();
}

bool WorldApp::Impl::advanceTick() {
  noteFlown();
  end_reason = stepTick();
  if (!end_reason.empty()) {
    return false;
  }
  applyJoins();
  if (publishPicture()) {
    replan_due = true;
    return false;
  }
  publishTick();
  return true;
}

std::string WorldApp::Impl::stepTick() {
  commands.onStep();
  // Radio comms: the tick's frames go out before its metrics are taken (publishTick), so that the
  // agents compute while the world measures.
  const std::vector<Hazard> hits = sim.step(radioComms() ? SimWorld::Measure::Later : SimWorld::Measure::Now);
  out.hits(sim, hits);
  for (const auto& h : hits) {
    if (h.kind == Hazard::Kind::ThreatEntry) {
      log->warn("UAV {} entered threat T{} at t = {:.2f} s ({:.2f} m deep)", h.uav_id, h.other_id, sim.time(), h.depth);
    } else {
      log->warn("UAVs {} and {} collided at t = {:.2f} s", h.uav_id, h.other_id, sim.time());
    }
  }
  if (sim.time() + 1e-9 >= next_progress) {
    log->info("t = {:5.1f} s | arrived {}/{} | lost {} | threat entries {} | collisions {}", sim.time(),
              sim.arrivedCount(), sim.uavCount(), sim.lostCount(), sim.threatEntries(), sim.collisions());
    next_progress += opt.progress_interval_s;
  }
  return core.endReason();
}

void WorldApp::Impl::publishStatus(swarmnet_msg_RunPhase phase, bool success) {
  sim.measure(); // the status tells the tick's metrics
  out.status(sim, phase, success);
  status_dirty = false;
}

void WorldApp::Impl::publishTick() {
  if (radioComms()) {
    publishStates();
    publishStatus(swarmnet_msg_RUN_RUNNING, false);
  } else {
    publishStatus(swarmnet_msg_RUN_RUNNING, false);
    publishStates();
  }
}

void WorldApp::Impl::publishStates() {
  if (radioComms()) {
    core.hearTick(); // the radio decides this tick's links once
    // Each process's frames are sent as soon as its last one is written: its agents compute
    // while the world writes the others' (K UAVs of a process: one batch, a few packets).
    std::uint64_t batch = 0;
    for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
      // The last frames go to every agent that holds a slot, a lost UAV's too: they end its run
      // (to the newest process that held the slot).
      const std::uint64_t process = roster.process(id);
      if ((sim.flying(id) || run_finished) && process != 0 && (roster.up(id) || run_finished)) {
        out.frame(sim, id, versions(), core.radio().heard(id), run_finished, process);
        if (batch != 0 && process != batch) {
          out.flushFrames(batch);
        }
        batch = process;
      }
    }
    if (batch != 0) {
      out.flushFrames(batch);
    }
  } else {
    core.reachTick();
  }
  for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
    if (sim.flying(id)) {
      publishState(id);
    }
  }
}

void WorldApp::Impl::onRoute(RouteData r) {
  const bool is_new = !route || route->version != r.version;
  if (core.onRoute(std::move(r)) && is_new) { // taken: route is it now
    log->info("route version {:#010x} ({}): {} waypoints, length {:.1f} m, cost {:.6g} ({})", route->version,
              route->reason, route->waypoints.size(), route->length, route->cost, route->mode);
  }
}

bool WorldApp::Impl::publishPicture() {
  auto p = sim.takePicture();
  if (!p) {
    return false;
  }
  p->run_id = run_id;
  out.picture(*p);
  if (p->version > 1) {
    log->info("threat picture {} at t = {:.2f} s: {}{}", p->version, p->t, p->reason,
              scenario.planner.replan ? "" : " (no replanning)");
    core.addReplan(*p);
    replan_published.push_back(Clock::now());
  }
  core.setTold(p->version);
  return true;
}

void WorldApp::Impl::noteFlown() {
  for (const std::size_t i : commands.noteFlown(core)) {
    ReplanRecord& p = core.replans()[i];
    p.latency_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - replan_published[i]).count();
    log->info("threat picture {} flown by every UAV at tick {} ({} ticks, {:.1f} ms after it)", p.picture_version,
              p.tick_flown, p.latency_ticks, p.latency_wall_ms);
  }
}

} // namespace swarmnet::world
