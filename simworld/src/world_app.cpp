#include "swarmnet/world/world_app.hpp"

#include "swarmnet/convert.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"
#include "swarmnet/world/command_timing.hpp"
#include "swarmnet/world/hazards.hpp"
#include "swarmnet/world/radio.hpp"
#include "swarmnet/world/run.hpp"
#include "swarmnet/world/sim_world.hpp"
#include "swarmnet/world/slot_authority.hpp"

#include <spdlog/fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

namespace swarmnet::world {

namespace {

using Clock = std::chrono::steady_clock;

constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;
constexpr dds_attach_t kCommands = 3; ///< lock-step: the tick's commands are all in

std::uint64_t newRunId() {
  std::random_device rd;
  const auto now = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ now;
  return id == 0 ? 1 : id;
}

swarmnet_msg_UavStatus toMsg(UavStatus s) {
  switch (s) {
    case UavStatus::Waiting: return swarmnet_msg_UAV_WAITING;
    case UavStatus::Active: return swarmnet_msg_UAV_ACTIVE;
    case UavStatus::Arrived: return swarmnet_msg_UAV_ARRIVED;
    case UavStatus::Lost: return swarmnet_msg_UAV_LOST;
    case UavStatus::Absent: return swarmnet_msg_UAV_ABSENT;
  }
  return swarmnet_msg_UAV_LOST;
}

swarmnet_msg_SlotRefusal toMsg(SlotAuthority::Refusal r) {
  switch (r) {
    case SlotAuthority::Refusal::None: return swarmnet_msg_SLOT_GRANTED;
    case SlotAuthority::Refusal::UnknownId: return swarmnet_msg_SLOT_UNKNOWN_ID;
    case SlotAuthority::Refusal::Held: return swarmnet_msg_SLOT_HELD;
    case SlotAuthority::Refusal::OutOfMission: return swarmnet_msg_SLOT_OUT_OF_MISSION;
    case SlotAuthority::Refusal::NoneFree: return swarmnet_msg_SLOT_NONE_FREE;
  }
  return swarmnet_msg_SLOT_NONE_FREE;
}

} // namespace

struct WorldApp::Impl {
  /// What the slot requests say of a slot's holder.
  struct AgentView {
    std::uint64_t nonce = 0;         ///< the holder that sent it
    std::uint32_t route_version = 0; ///< route the holder has
    std::uint64_t process = 0;       ///< the holder's agent process: where its radio frames go
  };
  /// What the world writes to one agent process alone, in its partition (interest::processPartition):
  /// its slot grants, and under comms radio its UAVs' radio frames. Made at the process's first slot
  /// request, so that discovery is done before tick 0; the one remote reader of each makes both
  /// unicast. A grant reaches only the process that asked: with one grant writer for all, every grant
  /// went to every agent process (at 300 processes, with the grants again after each lapsed lease and
  /// their repairs, most of the start-up's traffic).
  struct ProcessOut {
    ProcessOut(Impl& w, std::uint64_t process)
        : pub(w.pp, dds::Qos().partition({interest::processPartition(process)})),
          grant(pub, w.topics.slot_grant(), qos::grant()) {
      if (w.radioComms()) {
        frames.emplace(pub, w.topics.radio_frame(), qos::state(w.lease));
      }
    }
    dds::Publisher pub;
    dds::Writer<swarmnet_msg_SlotGrant> grant;
    std::optional<dds::Writer<swarmnet_msg_RadioFrame>> frames; ///< comms radio only
    void flush() {
      grant.flush();
      if (frames) {
        frames->flush();
      }
    }
  };
  struct InjectedFault {
    FaultRecord record;
    std::int64_t wall_time_ns = 0;
    std::string detail; ///< a crash's signal name
  };

  Impl(WorldOptions o, Scenario s, std::shared_ptr<spdlog::logger> l)
      : opt(std::move(o)),
        scenario(std::move(s)),
        log(std::move(l)),
        lease(dds::leaseFromSeconds(opt.lease_s)),
        pp(dds::withWriteBatch(opt.dds)), // flushed after each burst and before each wait
        topics(pp, lease),
        w_mission(pp, topics.mission(), qos::mission()),
        pub_world(pp, dds::Qos().partition({interest::kWorldPartition})),
        w_world(pub_world, topics.world_state(), qos::state(lease)),
        w_hit(pp, topics.hit(), qos::event()),
        w_status(pp, topics.status(), qos::status()),
        pub_end(pp, dds::Qos().partition({interest::kRunEndPartition})),
        w_status_end(pub_end, topics.status(), qos::status()),
        w_picture(pp, topics.picture(), qos::picture()),
        r_route(pp, topics.route(), qos::route()),
        r_cmd(pp, topics.command(), qos::command(lease)),
        r_req(pp, topics.slot_request(), qos::claim(lease)),
        r_fault(pp, topics.fault(), qos::event()),
        c_route(r_route.get()),
        c_req(r_req.get()),
        c_fault(r_fault.get()),
        g_stop(pp),
        ws(pp),
        core(scenario),
        sim(core.sim()),
        slots(sim),
        run_id(newRunId()),
        agents(scenario.uavs.size()),
        cmd_tick(scenario.uavs.size(), -1),
        cmd_picture(scenario.uavs.size(), 0),
        cmd_route(scenario.uavs.size(), 0),
        timing(static_cast<std::uint32_t>(scenario.uavs.size())) {
    ws.attach(g_stop.get(), kStop);
    ws.attach(c_route.get(), kData);
    ws.attach(g_commands.get(), kCommands); // the commands come through on_commands (run)
    ws.attach(c_req.get(), kData);
    ws.attach(c_fault.get(), kData);
    sim.setGracePeriod(opt.grace_s);
  }

  WorldOptions opt;
  Scenario scenario;
  std::shared_ptr<spdlog::logger> log;
  dds_duration_t lease;
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Writer<swarmnet_msg_Mission> w_mission;
  dds::Publisher pub_world; ///< partition swarmnet.world
  dds::Writer<swarmnet_msg_WorldUavState> w_world;
  dds::Writer<swarmnet_msg_HitEvent> w_hit;
  dds::Writer<swarmnet_msg_SwarmStatus> w_status;
  dds::Publisher pub_end; ///< partition swarmnet.run_end: the status that ends the run, again
  dds::Writer<swarmnet_msg_SwarmStatus> w_status_end;
  dds::Writer<swarmnet_msg_ThreatPicture> w_picture;
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_SteeringCommand> r_cmd;
  dds::Reader<swarmnet_msg_SlotRequest> r_req;
  dds::Reader<swarmnet_msg_FaultEvent> r_fault;
  dds::ReadCondition c_route, c_req, c_fault;
  dds::GuardCondition g_stop;
  dds::GuardCondition g_commands{pp};
  dds::WaitSet ws;
  Run core;      ///< the run's core: the world, its routes and replans, its end, its report
  SimWorld& sim; ///< core.sim()
  SlotAuthority slots; ///< who flies which UAV (reads sim)
  std::uint64_t run_id;
  std::vector<AgentView> agents;
  std::vector<std::int64_t> cmd_tick;
  std::uint64_t late_commands = 0; ///< report.json commands.late
  std::vector<std::uint32_t> cmd_picture; ///< [id - 1] the picture of the UAV's newest command
  std::vector<std::uint32_t> cmd_route;   ///< [id - 1] the route of the UAV's newest command
  const Radio& radio = core.radio(); ///< comms radio: who hears whom each tick
  std::map<std::uint64_t, std::unique_ptr<ProcessOut>> process_out; ///< by agent process
  std::vector<swarmnet_msg_HeardState> heard_buf;
  CommandTiming timing;
  bool radioComms() const { return scenario.comms == CommsMode::Radio; }
  bool run_finished = false; ///< the run has ended: the last frames say so
  /// The route the agents are told to fly: the newest picture's (core.route()).
  const std::optional<RouteData>& route = core.route();
  std::optional<SwarmPicture> told;       ///< the newest threat picture published
  /// [i]: when the picture of core.replans()[i] was published (its latency's start).
  std::vector<Clock::time_point> replan_published;
  bool running = false;
  bool status_dirty = true;
  DroppedSamples dropped{log};
  std::vector<InjectedFault> faults;
  double reach_radius = interest::reach(scenario.behavior, scenario.world.dt); ///< [m]
  std::vector<std::vector<std::uint32_t>> reach; ///< [id - 1]: the UAVs within reach at reach_tick
  std::uint64_t reach_tick = UINT64_MAX;

  void dropSample(const std::string& why) { dropped.drop(why); }

  const Clock::time_point up_since = Clock::now(); ///< the world's start: the slot tenures' clock
  double upSeconds() const { return std::chrono::duration<double>(Clock::now() - up_since).count(); }

  static std::int64_t wallNowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  }

  /// The newest injected fault of `kind` for `id` not yet answered, or nullptr.
  InjectedFault* openFault(const std::string& kind, std::uint32_t id) {
    for (auto it = faults.rbegin(); it != faults.rend(); ++it) {
      if (it->record.kind == kind && it->record.uav_id == id && it->record.t_detected < 0.0) {
        return &*it;
      }
    }
    return nullptr;
  }

  /// A UAV's loss reason when its agent died of signal `signal` ("SIGSEGV").
  static std::string crashedReason(const std::string& signal) { return "agent crashed (" + signal + ")"; }

  /// The launcher saw the agent of f's UAV die of a signal of its own. Seen before its lease ran out,
  /// the loss (agentGone) names the crash; seen after, the loss is named again here.
  void noteCrash(InjectedFault& f) {
    const std::uint32_t id = f.record.uav_id;
    log->warn("UAV {}: its agent crashed ({}), the launcher says", id, f.detail);
    f.record.outcome = crashedReason(f.detail);
    if (id < 1 || id > sim.uavCount()) {
      return;
    }
    if (sim.status(id) == UavStatus::Lost && core.lossReason(id) != crashedReason(f.detail)) {
      core.setLossReason(id, crashedReason(f.detail));
      f.record.t_detected = sim.lostTime(id);
      f.record.outcome = "lost at t = " + fmt::format("{:.2f}", sim.lostTime(id)) + " s: its " + crashedReason(f.detail);
    }
  }

  /// UAV id's slot is held and its holder's agent has sent a state: the agent is up.
  bool agentUp(std::uint32_t id) const {
    const std::uint64_t holder = slots.holder(id);
    return holder != 0 && agents[id - 1].nonce == holder;
  }

  /// The agent holding `nonce` is gone (liveliness lost, or it left).
  void agentGone(std::uint64_t nonce, const char* how) {
    const auto loss = slots.holderLost(nonce, upSeconds());
    if (!loss) {
      return;
    }
    const std::uint32_t id = loss->id;
    if (loss->was_flying) {
      core.markLost(id, std::string("agent ") + how);
      publishState(id);
      log->warn("UAV {} lost at t = {:.2f} s: its agent {}; the airframe holds for {:.1f} s", id, sim.time(), how,
                sim.gracePeriod());
      InjectedFault* f = openFault("kill", id);
      if (f == nullptr) {
        f = openFault("pause", id);
      }
      if (f == nullptr) {
        if ((f = openFault("crash", id)) != nullptr) {
          core.setLossReason(id, crashedReason(f->detail));
        }
      }
      if (f != nullptr) {
        f->record.t_detected = sim.time();
        f->record.detection_delay_s = static_cast<double>(wallNowNs() - f->wall_time_ns) * 1e-9;
        f->record.outcome = "lost, detected " + fmt::format("{:.3f}", f->record.detection_delay_s) + " s after the " + f->record.kind;
        log->info("fault {} of UAV {} detected after {:.3f} s (wall)", f->record.kind, id, f->record.detection_delay_s);
      }
      status_dirty = true;
    } else if (!running) {
      log->info("agent of UAV {} left before the start ({})", id, how);
    }
  }

  /// Writes a slot decision as a SlotGrant sample to the agent process that asked (and says why
  /// when it is a refusal).
  void answer(const SlotAuthority::Decision& d, std::uint64_t process) {
    swarmnet_msg_SlotGrant g{};
    g.agent_nonce = d.nonce;
    g.run_id = run_id;
    g.id = d.granted ? d.id : 0;
    g.granted = d.granted;
    g.refusal = toMsg(d.refusal);
    std::string text = d.reason;
    g.reason = const_cast<char*>(text.c_str());
    processOut(process).grant.write(g);
    if (!d.granted) {
      log->warn("slot request of agent {:#018x} refused: {}", d.nonce, d.reason);
    }
  }

  /// Slot allocation: the world is the one authority on who flies which UAV (SlotAuthority
  /// decides). Returns the UAV granted (0: refused).
  std::uint32_t handleRequest(const SlotAuthority::Request& r, std::uint64_t process) {
    const SlotAuthority::Decision d = slots.request(r, upSeconds());
    // A repeat (the holder's once-a-second heartbeat) is not answered again: the grant it holds is
    // still the newest sample of its key (reliable, transient-local). Answering every heartbeat was
    // N grants a second to every agent process (the grant topic has every agent as a reader).
    if (!(d.granted && d.repeat)) {
      answer(d, process);
    }
    if (d.granted && !d.repeat) {
      log->info("UAV {} granted to agent {:#018x}{}", d.id, d.nonce, d.automatic ? " (auto)" : "");
    }
    return d.granted ? d.id : 0;
  }

  /// Grants made while running take effect at a tick boundary, so a tick's set of UAVs never changes mid-tick.
  void applyJoins() {
    for (const std::uint32_t id : slots.takeJoins()) {
      cmd_tick[id - 1] = -1;
      timing.reset(id);
      if (sim.reclaim(id)) {
        log->info("UAV {} taken back by its agent (restarted, or back from a partition) at t = {:.2f} s", id, sim.time());
        InjectedFault* f = openFault("restart", id);
        if (f == nullptr) {
          f = openFault("resume", id);
        }
        if (f != nullptr) {
          f->record.t_detected = sim.time();
          f->record.detection_delay_s = static_cast<double>(wallNowNs() - f->wall_time_ns) * 1e-9;
          f->record.outcome = f->record.kind == "restart" ? "the restarted agent took its UAV back"
                                                          : "the agent took its UAV back";
        }
      } else if (sim.status(id) == UavStatus::Waiting || sim.status(id) == UavStatus::Absent) {
        sim.activate(id);
        log->info("UAV {} joins late at t = {:.2f} s", id, sim.time());
      }
      status_dirty = true;
    }
  }

  void poll() {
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
      if (id != 0 && slots.holder(id) == m.agent_nonce) {
        auto& a = agents[id - 1];
        if (a.nonce != m.agent_nonce && !running) {
          log->info("agent of UAV {} is up", id);
        }
        a.nonce = m.agent_nonce;
        a.route_version = m.route_version;
        a.process = process; // its ProcessOut was made for the answer: discovery is done before tick 0
      }
    });
    r_fault.take([&](const swarmnet_msg_FaultEvent& m, const dds_sample_info_t& info) {
      if (!info.valid_data || !std::isfinite(m.t)) {
        return;
      }
      InjectedFault f;
      f.record.kind = m.kind != nullptr ? m.kind : "";
      f.record.uav_id = m.uav_id;
      f.record.t_injected = m.t;
      f.record.outcome = "not detected";
      f.wall_time_ns = m.wall_time_ns;
      f.detail = m.detail != nullptr ? std::string(m.detail).substr(0, 64) : "";
      if (f.record.kind == "crash") {
        noteCrash(f);
      } else {
        log->info("fault injected: {} UAV {} at t = {:.2f} s", f.record.kind, m.uav_id, m.t);
      }
      faults.push_back(std::move(f));
    });
    takeCommands();
  }

  /// The agents' commands, checked. Runs on Cyclone's receive thread as they come (on_commands,
  /// under `mu`), and in poll. In lock-step, the one that completes the tick's set advances the
  /// world there (advanceChain).
  void takeCommands() {
    const auto n = sim.uavCount();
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
      const auto tick = static_cast<std::int64_t>(c.tick);
      const bool lockstep = scenario.clock == ClockMode::Lockstep;
      if (tick > static_cast<std::int64_t>(sim.tick())) { // no agent can answer a frame not yet sent
        dropSample("command of UAV " + std::to_string(c.id) + " for tick " + std::to_string(c.tick) + " at tick " +
                   std::to_string(sim.tick()));
        return;
      }
      if ((lockstep && tick < static_cast<std::int64_t>(sim.tick())) || tick < cmd_tick[c.id - 1]) {
        ++late_commands; // a repeat answering a re-offered frame, or overtaken: well-formed, and too late
        return;
      }
      sim.setCommand(c.id, {c.ax, c.ay});
      if (cmd_tick[c.id - 1] != tick && tick == static_cast<std::int64_t>(sim.tick()) && commands_missing > 0) {
        --commands_missing;
      }
      cmd_tick[c.id - 1] = tick;
      cmd_picture[c.id - 1] = c.picture_version;
      cmd_route[c.id - 1] = c.route_version;
      got_command = true;
    });
    if (got_command && running && scenario.clock == ClockMode::Realtime && !core.replans().empty() &&
        core.replans().back().tick_flown < 0) {
      noteFlown(); // realtime: the latency ends with the command that completes the set, not at the next step
    }
    if (got_command && running && scenario.clock == ClockMode::Lockstep && commands_missing == 0 && auto_advance) {
      advanceChain();
    }
  }
  /// Lock-step: the flying UAVs whose command for the current tick is not in (countMissing counts
  /// them; takeCommands counts down).
  std::size_t commands_missing = SIZE_MAX;
  /// Lock-step: the ticks advance where their commands complete (advanceChain), which is most often
  /// on Cyclone's receive thread as the last command comes in. Off while the run's thread must act
  /// (a replan to wait for, the run's end, a signal) and outside the flight.
  bool auto_advance = false;
  bool replan_due = false; ///< lock-step: a new threat picture was published; the next tick waits for its route
  std::string end_reason;  ///< why the flight ended (empty while it goes on)
  double next_progress = 0.0; ///< [s] the next progress line's mission time

  /// Lock-step: UAV id flies and its command for the current tick is not in.
  bool awaited(std::uint32_t id) const {
    return sim.flying(id) && cmd_tick[id - 1] != static_cast<std::int64_t>(sim.tick());
  }
  /// Lock-step: how many flying UAVs' commands for the current tick are not in.
  std::size_t countMissing() const {
    std::size_t n = 0;
    for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
      n += awaited(id) ? 1 : 0;
    }
    return n;
  }

  /// Lock-step, under `mu`, on whichever thread found the tick's commands complete: steps and
  /// offers the next tick for as long as nothing needs the run's thread. When something does (the
  /// run ended, a replan is due), hands over to it (g_commands). Without this the receive thread
  /// woke the run's thread once a tick: a hand-off of about 20 us at 10 processes on this VM.
  void advanceChain() {
    while (auto_advance && commands_missing == 0) {
      if (!advanceTick()) {
        auto_advance = false;
        g_commands.set(true);
        break;
      }
      commands_missing = countMissing();
    }
    flush();
  }

  /// Lock-step: the tick whose commands are in is flown, and the next one offered. False when the
  /// run's thread must act: the run ended (end_reason), or a new picture waits for its route.
  bool advanceTick() {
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

  /// The current tick flown on the commands the world holds, logged, and the run's end checked:
  /// why the flight ends, or empty.
  std::string stepTick() {
    for (const std::uint32_t id : sim.flyingIds()) {
      timing.onApplied(sim.tick(), id, cmd_tick[id - 1]);
    }
    publishHits(sim.step());
    if (sim.time() + 1e-9 >= next_progress) {
      log->info("t = {:5.1f} s | arrived {}/{} | lost {} | threat entries {} | collisions {}", sim.time(),
                sim.arrivedCount(), sim.uavCount(), sim.lostCount(), sim.threatEntries(), sim.collisions());
      next_progress += opt.progress_interval_s;
    }
    return core.endReason();
  }

  /// False when the run must end: a signal, or the wall time limit (which says so).
  bool waitAndPoll(dds_duration_t timeout, ShutdownSignal& shutdown) {
    flush(); // nothing written stays in a batch while the world waits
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
  /// Write batching (dds::withWriteBatch): sends what every writer holds. The N states of a tick
  /// go out in a few packets instead of N.
  void flush() {
    w_mission.flush();
    w_world.flush();
    for (auto& [process, out] : process_out) {
      out->flush();
    }
    w_hit.flush();
    w_status.flush();
    w_status_end.flush();
    w_picture.flush();
  }
  std::optional<Clock::time_point> wall_deadline;
  bool wall_limit_hit = false;

  void publishMission() {
    MissionMessage m(scenario, run_id);
    w_mission.write(m.msg());
    log->info("mission '{}' published: run {:#018x}, {} UAVs, {} threats, clock {}", scenario.name, run_id,
              scenario.uavs.size(), scenario.threats.size(), toString(scenario.clock));
  }

  /// The status's metrics from the world's newest timeline sample, in the wire's conventions
  /// (idl/SwarmStatus.idl: no NaN or infinity; -1 or a flag for "not measured").
  static void setMetrics(swarmnet_msg_SwarmStatus& st, const TimelineSample* s) {
    st.metrics_valid = s != nullptr;
    st.order = s != nullptr ? s->order : 0.0;
    st.safety = s != nullptr ? s->safety : 0.0;
    st.union_metric = s != nullptr ? s->union_ : 0.0;
    st.connectivity = s != nullptr && std::isfinite(s->connectivity) ? s->connectivity : -1.0;
    st.min_separation = s != nullptr && std::isfinite(s->min_separation) ? s->min_separation : -1.0;
    st.clearance_valid = s != nullptr && std::isfinite(s->min_clearance);
    st.min_clearance = st.clearance_valid ? s->min_clearance : 0.0;
  }

  void publishStatus(swarmnet_msg_RunPhase phase, bool success) {
    std::vector<std::uint32_t> ids = sim.flyingIds();
    swarmnet_msg_SwarmStatus st{};
    st.run_id = run_id;
    st.phase = phase;
    st.tick = sim.tick();
    st.t = sim.time();
    st.uav_count = sim.uavCount();
    st.active_count = static_cast<std::uint32_t>(ids.size());
    st.arrived_count = sim.arrivedCount();
    st.lost_count = sim.lostCount();
    st.threat_entries = sim.threatEntries();
    st.collisions = sim.collisions();
    st.success = success;
    setMetrics(st, sim.latestSample());
    st.active_ids = {static_cast<uint32_t>(ids.size()), static_cast<uint32_t>(ids.size()), ids.data(), false};
    w_status.write(st);
    if (phase == swarmnet_msg_RUN_FINISHED) {
      w_status_end.write(st);
    }
    status_dirty = false;
  }

  /// A tick's samples. Under comms radio the frames go first, each sent as it is written: the
  /// agents compute while the world writes the rest. Under comms direct the status goes first (its
  /// active ids are the agents' tick barrier).
  void publishTick() {
    if (radioComms()) {
      publishStates();
      publishStatus(swarmnet_msg_RUN_RUNNING, false);
    } else {
      publishStatus(swarmnet_msg_RUN_RUNNING, false);
      publishStates();
    }
  }

  void publishStates() {
    if (radioComms()) {
      core.hearTick(); // the radio decides this tick's links once
      // Each process's frames are sent as soon as its last one is written: its agents compute
      // while the world writes the others' (K UAVs of a process: one batch, a few packets).
      ProcessOut* batch = nullptr;
      for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
        // The last frames go to every agent that holds a slot, a lost UAV's too: they end its run.
        if (sim.flying(id) || run_finished) {
          if (ProcessOut* out = publishFrame(id); out != nullptr) {
            if (batch != nullptr && out != batch) {
              batch->frames->flush();
            }
            batch = out;
          }
        }
      }
      if (batch != nullptr) {
        batch->frames->flush();
      }
    } else {
      updateReach();
    }
    for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
      if (sim.flying(id)) {
        publishState(id);
      }
    }
  }

  /// Comms radio: UAV id's frame of this tick (its fix and what it heard) to the process flying it,
  /// written into that process's writer (sent at its flush); the writer, or nullptr when none.
  ProcessOut* publishFrame(std::uint32_t id) {
    const std::uint64_t process = agents[id - 1].process;
    if (process == 0 || (!agentUp(id) && !run_finished)) {
      return nullptr; // (the last frame also goes to the newest process that held the slot)
    }
    ProcessOut& out = processOut(process);
    swarmnet_msg_RadioFrame f{};
    fillFix(f, id);
    heard_buf.clear();
    for (const Radio::Heard& h : radio.heard(id)) {
      heard_buf.push_back(swarmnet_msg_HeardState{h.id, h.tick, h.position.x(), h.position.y(), h.velocity.x(),
                                                  h.velocity.y(), h.obstacle});
    }
    f.heard = {static_cast<uint32_t>(heard_buf.size()), static_cast<uint32_t>(heard_buf.size()), heard_buf.data(), false};
    f.run_finished = run_finished;
    out.frames->write(f);
    return &out;

  }

  /// The fields a world state and a radio frame share: UAV id's fix of this tick, its status, and
  /// the picture and route to fly the tick on.
  template <typename M>
  void fillFix(M& m, std::uint32_t id) const {
    const auto& b = sim.body(id);
    m.id = id;
    m.run_id = run_id;
    m.tick = sim.tick();
    m.t = sim.time();
    m.x = b.position.x();
    m.y = b.position.y();
    m.vx = b.velocity.x();
    m.vy = b.velocity.y();
    m.status = toMsg(sim.status(id));
    m.picture_version = told ? told->version : 0;
    m.route_version = route ? route->version : 0;
  }

  /// The writers of an agent process's own partition, made on first use.
  ProcessOut& processOut(std::uint64_t process) {
    auto it = process_out.find(process);
    if (it == process_out.end()) {
      it = process_out.emplace(process, std::make_unique<ProcessOut>(*this, process)).first;
    }
    return *it->second;
  }

  /// For each flying UAV, the flying UAVs within reach of it at this tick (interest management:
  /// the world models who is in range; swarmnet/interest.hpp). Uniform grid: O(N) for a spread swarm.
  void updateReach() {
    const std::uint32_t n = sim.uavCount();
    std::vector<Vec2> p(n);
    std::vector<bool> present(n);
    for (std::uint32_t id = 1; id <= n; ++id) {
      p[id - 1] = sim.body(id).position;
      present[id - 1] = sim.flying(id);
    }
    reach.assign(n, {});
    for (const auto& pr : sweptPairsWithin(p, p, present, reach_radius)) {
      reach[pr.i].push_back(static_cast<std::uint32_t>(pr.j + 1));
      reach[pr.j].push_back(static_cast<std::uint32_t>(pr.i + 1));
    }
    for (auto& r : reach) {
      std::sort(r.begin(), r.end());
    }
    reach_tick = sim.tick();
  }

  /// The world's state of one UAV (also of a lost one: its status then says so, and the
  /// transient-local history an agent that joins later receives is not mistaken for a live tick).
  void publishState(std::uint32_t id) {
    swarmnet_msg_WorldUavState s{};
    fillFix(s, id);
    std::vector<std::uint32_t>* r = nullptr;
    if (reach_tick == sim.tick() && sim.flying(id) && id <= reach.size()) {
      r = &reach[id - 1];
    }
    if (r != nullptr && !radioComms()) {
      s.reach_ids = {static_cast<uint32_t>(r->size()), static_cast<uint32_t>(r->size()), r->data(), false};
    }
    w_world.write(s);
  }

  /// report.json `radio` and `commands`, with a warning when the commands were stale beyond the bounds.
  void fillComms(CommsRecord& c) const {
    c.mode = toString(scenario.comms);
    c.radio = scenario.radio;
    if (radioComms()) {
      radio.record(c);
    }
    const Radio::Stats& st = radio.stats();
    c.applied = timing.age().count();
    c.late = late_commands;
    c.age_median = timing.age().quantile(0.5);
    c.age_p99 = timing.age().quantile(0.99);
    c.age_max = timing.age().max();
    c.stale_median = timing.stale().quantile(0.5);
    c.stale_p99 = timing.stale().quantile(0.99);
    c.stale_max = timing.stale().max();
    if (c.age_p99 > CommandTiming::kAgeP99Bound || c.stale_max > CommandTiming::kStaleBound) {
      log->warn("commands were late: age p99 {} ticks (bound {}), up to {} ticks without a fresh command (bound {}): "
                "the agents did not keep up with the clock", c.age_p99, CommandTiming::kAgeP99Bound, c.stale_max,
                CommandTiming::kStaleBound);
    }
    if (radioComms()) {
      log->info("radio ({}): {} links tried, {} heard, {} lost ({:.2f} %), {} late, {} obstacle sightings",
                toString(scenario.radio.model), st.offered, st.heard, st.lost, 100.0 * st.lossRate(), st.late_dropped,
                st.obstacles);
    }
  }

  void publishHits(const std::vector<Hazard>& hits) {
    for (const auto& h : hits) {
      swarmnet_msg_HitEvent e{};
      e.run_id = run_id;
      e.kind = h.kind == Hazard::Kind::ThreatEntry ? swarmnet_msg_HIT_THREAT_ENTRY : swarmnet_msg_HIT_COLLISION;
      e.uav_id = h.uav_id;
      e.other_id = h.other_id;
      e.tick = sim.tick();
      e.t = sim.time();
      e.x = h.position.x();
      e.y = h.position.y();
      e.depth = h.depth;
      w_hit.write(e);
      if (h.kind == Hazard::Kind::ThreatEntry) {
        log->warn("UAV {} entered threat T{} at t = {:.2f} s ({:.2f} m deep)", h.uav_id, h.other_id, sim.time(), h.depth);
      } else {
        log->warn("UAVs {} and {} collided at t = {:.2f} s", h.uav_id, h.other_id, sim.time());
      }
    }
  }

  /// The route answers the newest picture (or nothing is replanned): the agents may be told to fly it.
  bool routeCurrent() const {
    return route && (!scenario.planner.replan || !told || route->picture_version >= told->version);
  }

  /// A route from the planner. The agents are told to fly the one planned on the newest picture: a
  /// route of an older picture than the one held (a restarted planner's plan of the mission, before
  /// it reads the picture) is not taken.
  void onRoute(RouteData r) {
    const bool is_new = !route || route->version != r.version;
    if (core.onRoute(std::move(r)) && is_new) { // taken: route is it now
      log->info("route version {:#010x} ({}): {} waypoints, length {:.1f} m, cost {:.6g} ({})", route->version,
                route->reason, route->waypoints.size(), route->length, route->cost, route->mode);
    }
  }

  /// Publishes the threat picture when one is due (SimWorld::takePicture). True when it did.
  bool publishPicture() {
    auto p = sim.takePicture();
    if (!p) {
      return false;
    }
    p->run_id = run_id;
    PictureMessage m(*p);
    w_picture.write(m.msg());
    if (p->version > 1) {
      log->info("threat picture {} at t = {:.2f} s: {}{}", p->version, p->t, p->reason,
                scenario.planner.replan ? "" : " (no replanning)");
      core.addReplan(*p);
      replan_published.push_back(Clock::now());
    }
    told = std::move(*p);
    return true;
  }

  /// Lock-step, after a new picture: holds the tick until the planner's route on it is in (the
  /// agents then fly it from this very tick), or the replan timeout (the planner is down: the
  /// swarm flies on with the route it has; the replan comes when the planner is back). Nothing
  /// to wait for when nothing is replanned, or when no planner ever sent a route. False when interrupted.
  bool waitForReplan(ShutdownSignal& shutdown) {
    if (!scenario.planner.replan || !route) {
      return true;
    }
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(opt.replan_timeout_s));
    while (!routeCurrent()) {
      if (Clock::now() >= deadline) {
        log->warn("no route on threat picture {} within {:g} s (is the planner down?): flying on with route {:#010x}; "
                  "the replan follows when the planner is back", told->version, opt.replan_timeout_s, route->version);
        return true;
      }
      if (!waitAndPoll(DDS_MSECS(20), shutdown)) {
        return false;
      }
    }
    return true;
  }

  /// The picture of the route `version` was planned on (0: unknown).
  std::uint32_t routePicture(std::uint32_t version) const {
    const RouteVersionRecord* v = core.knownRoute(version);
    return v != nullptr ? v->picture_version : 0;
  }

  /// After a tick's commands: a replan is flown once every flying UAV's command was computed on its
  /// picture (or a newer one) and on a route planned on it (when routes are replanned).
  void noteFlown() {
    const std::vector<std::uint32_t> ids = sim.flyingIds();
    for (std::size_t i = 0; i < core.replans().size(); ++i) {
      ReplanRecord& p = core.replans()[i];
      if (p.tick_flown >= 0 || ids.empty()) {
        continue;
      }
      if (scenario.planner.replan && p.route_version == 0) {
        continue; // no route on it yet
      }
      bool all = true;
      for (const std::uint32_t id : ids) {
        all = all && cmd_tick[id - 1] >= static_cast<std::int64_t>(p.tick) && cmd_picture[id - 1] >= p.picture_version &&
              (!scenario.planner.replan || routePicture(cmd_route[id - 1]) >= p.picture_version);
      }
      if (all) {
        p.tick_flown = static_cast<std::int64_t>(sim.tick());
        p.t_flown = sim.time();
        p.latency_ticks = p.tick_flown - static_cast<std::int64_t>(p.tick);
        p.latency_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - replan_published[i]).count();
        log->info("threat picture {} flown by every UAV at tick {} ({} ticks, {:.1f} ms after it)", p.picture_version,
                  p.tick_flown, p.latency_ticks, p.latency_wall_ms);
      }
    }
  }

  /// Waits for every agent (with the current route) or the start timeout. False when interrupted.
  bool waitForAgents(ShutdownSignal& shutdown) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(opt.start_timeout_s));
    auto next_status = Clock::now();
    auto next_log = Clock::now() + std::chrono::seconds(2);
    for (;;) {
      if (!waitAndPoll(DDS_MSECS(50), shutdown)) {
        return false;
      }
      std::uint32_t up = 0;
      std::uint32_t ready = 0;
      for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
        const bool holds = agentUp(id);
        up += holds ? 1 : 0;
        ready += (holds && routeCurrent() && agents[id - 1].route_version == route->version) ? 1 : 0;
      }
      const auto now = Clock::now();
      if (ready == agents.size()) {
        log->info("all {} agents are up with route {:#010x}: starting", ready, route->version);
        break;
      }
      if (now >= deadline) {
        log->warn("start timeout ({:.1f} s): {} of {} agents up, {} with the route{}", opt.start_timeout_s, up,
                  agents.size(), ready, route ? "" : " (no route was published)");
        break;
      }
      if (now >= next_status) {
        publishStatus(swarmnet_msg_RUN_WAITING, false);
        next_status = now + std::chrono::milliseconds(500);
      }
      if (now >= next_log) {
        log->info("waiting: {} of {} agents up, {} with the route, route {}", up, agents.size(), ready,
                  route ? "published" : "not yet published");
        next_log = now + std::chrono::seconds(2);
      }
    }
    for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
      if (agentUp(id)) {
        sim.activate(id);
      } else {
        const InjectedFault* crash = openFault("crash", id);
        core.markAbsent(id, crash != nullptr ? "its agent crashed (" + crash->detail + ") before the start"
                                            : "its agent never came");
        log->warn("UAV {}: {}; reported absent", id, core.lossReason(id));
      }
    }
    return true;
  }

  /// Lock-step: the flight. The ticks advance where their commands complete (advanceChain); this
  /// thread offers the first tick, watches over stalls, signals and the wall time, and waits for the
  /// route of each new threat picture. False when interrupted.
  bool flyLockstep(ShutdownSignal& shutdown) {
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
      commands_missing = countMissing();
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

  /// Lock-step: waits while the ticks advance, until the run's thread must act (auto_advance off:
  /// the run ended, or a replan is due). A tick that stalls is offered again each second. False when
  /// interrupted.
  bool collectCommands(ShutdownSignal& shutdown) {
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
      commands_missing = countMissing(); // a UAV lost meanwhile is no longer waited for
      if (commands_missing == 0) {
        advanceChain();
        continue;
      }
      if (Clock::now() >= next_report) {
        std::vector<std::uint32_t> missing;
        for (std::uint32_t id = 1; id <= sim.uavCount(); ++id) {
          if (awaited(id)) {
            missing.push_back(id);
          }
        }
        log->warn("tick {} waits for the commands of UAVs {}", tick, fmt::join(missing, ", "));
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

  int run(ShutdownSignal& shutdown) {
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
      wall_deadline = wall_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.wall_limit_s));
    }
    for (const auto& w : scenario.warnings) {
      log->warn("{}: {}", scenario.source, w);
    }
    publishMission();
    publishPicture(); // version 1: the threats at the start
    bool interrupted = !waitForAgents(shutdown);
    const auto flight_start = Clock::now();
    if (!interrupted && sim.flyingIds().empty()) {
      end_reason = "no agent came";
    }
    running = true;
    slots.setRunning(true);
    const bool lockstep = scenario.clock == ClockMode::Lockstep;
    next_progress = 0.0;
    auto next_tick_time = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(scenario.world.dt));
    if (lockstep && !interrupted && end_reason.empty()) {
      interrupted = !flyLockstep(shutdown);
    }
    while (!lockstep && !interrupted && end_reason.empty()) {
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
      interrupted = !waitAndPoll(0, shutdown); // always read the newest commands before a step
      for (auto t = Clock::now(); t < next_tick_time && !interrupted; t = Clock::now()) {
        interrupted = !waitAndPoll(std::chrono::duration_cast<std::chrono::nanoseconds>(next_tick_time - t).count(), shutdown);
      }
      if (interrupted) {
        break;
      }
      noteFlown();
      end_reason = stepTick();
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
    RunReport report = core.report(end_reason, std::chrono::duration<double>(Clock::now() - flight_start).count());
    for (const auto& f : faults) {
      FaultRecord rec = f.record;
      if (rec.t_detected < 0.0) {
        // Faults the world does not see directly: say what the swarm did.
        if (rec.kind == "kill-planner" || rec.kind == "restart-planner") {
          rec.outcome = route ? fmt::format("the swarm kept route {:#010x}", route->version) : "no route was ever published";
        } else if (rec.kind == "kill" || rec.kind == "pause") {
          rec.outcome = "not detected: the UAV was not flying (or the run ended first)";
        }
      }
      report.faults.push_back(rec);
    }
    report.dropped_samples = dropped.count();
    report.slots = slots.tenures();
    fillComms(report.comms);
    publishStatus(swarmnet_msg_RUN_FINISHED, report.success);
    flush();
    // What the reliable writers sent again because a reader missed it: a lossy network shows here.
    std::uint64_t grant_bytes = 0, frame_bytes = 0;
    for (const auto& [process, out] : process_out) {
      grant_bytes += out->grant.retransmittedBytes();
      frame_bytes += out->frames ? out->frames->retransmittedBytes() : 0;
    }
    log->info("retransmitted: world states {} bytes, swarm status {} bytes, slot grants {} bytes, radio frames {} bytes, "
              "mission {} bytes",
              w_world.retransmittedBytes(), w_status.retransmittedBytes(), grant_bytes, frame_bytes,
              w_mission.retransmittedBytes());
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

  /// The lock of the world's state: the world's thread holds it except while it waits, and the
  /// commands' listener takes it (dds::OnDataAvailable).
  std::mutex mu;
  std::unique_lock<std::mutex>* held = nullptr; ///< run's hold of `mu`
  std::optional<dds::OnDataAvailable> on_commands; ///< last: removed first, before what it touches
};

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
