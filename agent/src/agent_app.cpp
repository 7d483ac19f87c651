#include "swarmnet/agent/agent_app.hpp"

#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/agent/tick_barrier.hpp"
#include "swarmnet/convert.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <chrono>
#include <map>
#include <optional>
#include <random>

namespace swarmnet::agent {

namespace {
using Clock = std::chrono::steady_clock;
constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;
} // namespace

struct AgentApp::Impl {
  Impl(AgentOptions o, std::shared_ptr<spdlog::logger> l)
      : opt(o),
        log(std::move(l)),
        lease(dds::leaseFromSeconds(opt.lease_s)),
        pp(opt.dds),
        topics(pp, lease),
        w_state(pp, topics.uav_state, qos::state(lease)),
        w_cmd(pp, topics.command, qos::command(lease)),
        w_req(pp, topics.slot_request, qos::claim(lease)),
        r_mission(pp, topics.mission, qos::mission()),
        r_route(pp, topics.route, qos::route()),
        r_peer(pp, topics.uav_state, qos::state(lease)),
        r_world(pp, topics.world_state, qos::state(lease)),
        r_status(pp, topics.status, qos::status()),
        r_grant(pp, topics.slot_grant, qos::grant()),
        c_mission(r_mission.get()),
        c_route(r_route.get()),
        c_peer(r_peer.get()),
        c_world(r_world.get()),
        c_status(r_status.get()),
        c_grant(r_grant.get()),
        g_stop(pp),
        ws(pp) {
    ws.attach(g_stop.get(), kStop);
    std::random_device rd;
    nonce = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
            static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    nonce = nonce == 0 ? 1 : nonce;
    requested_id = opt.id;
    for (auto e : {c_mission.get(), c_route.get(), c_peer.get(), c_world.get(), c_status.get(), c_grant.get()}) {
      ws.attach(e, kData);
    }
  }

  AgentOptions opt;
  std::shared_ptr<spdlog::logger> log;
  dds_duration_t lease;
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Writer<swarmnet_msg_UavState> w_state;
  dds::Writer<swarmnet_msg_SteeringCommand> w_cmd;
  dds::Writer<swarmnet_msg_SlotRequest> w_req;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_UavState> r_peer;
  dds::Reader<swarmnet_msg_WorldUavState> r_world;
  dds::Reader<swarmnet_msg_SwarmStatus> r_status;
  dds::Reader<swarmnet_msg_SlotGrant> r_grant;
  dds::ReadCondition c_mission, c_route, c_peer, c_world, c_status, c_grant;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;

  // Slot
  std::uint64_t nonce = 0;           ///< this agent process
  std::uint32_t requested_id = 0;    ///< 0: any free slot
  std::uint32_t attempt = 0;
  std::uint32_t id = 0;              ///< granted UAV id (0: none yet)
  std::uint64_t grant_run_id = 0;    ///< run of the world that granted it
  std::optional<Clock::time_point> first_refusal;
  std::string refusal;               ///< set when the agent must give up
  bool world_gone_logged = false;
  dds_instance_handle_t world_writer = 0; ///< the writer of this UAV's world states (the world's)
  // Mission state
  std::optional<Scenario> offered;   ///< newest mission seen, not yet flown
  std::uint64_t offered_run_id = 0;
  std::optional<Scenario> mission;
  std::uint64_t run_id = 0;
  SwarmBehavior behavior;
  std::uint32_t route_version = 0;
  std::optional<RouteData> pending_route; // a route seen before its mission
  // Flight state
  bool flying = false;
  /// Lock-step: when the command of a tick may be computed (status, neighbours' states, own state).
  TickBarrier barrier;
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double t = 0.0;
  std::int64_t last_commanded = -1;
  std::uint64_t state_tick = 0; ///< tick of the newest own world state
  std::uint64_t waiting_tick = UINT64_MAX;
  Clock::time_point waiting_since{};
  swarmnet_msg_SteeringCommand last_cmd{};
  Clock::time_point last_cmd_time{};
  std::map<std::uint32_t, swarmnet_msg_WorldUavState> early_world; ///< world states seen before the start
  std::map<std::uint32_t, swarmnet_msg_UavState> early_peers;      ///< neighbour states seen before the start
  bool finished = false;
  DroppedSamples dropped{log};

  void dropSample(const std::string& why) { dropped.drop(why); }

  std::uint32_t uavCount() const { return mission ? static_cast<std::uint32_t>(mission->uavs.size()) : 0; }

  void applyRoute(const RouteData& r) {
    if (route_version == r.version) {
      return; // the same route again (a restarted planner): keep the progress along it
    }
    behavior.setRoute(r.waypoints);
    if (flying) {
      // A route that arrives mid-flight (no planner at the start, or a replan): start from where the UAV is.
      behavior.setProgress(Polyline(r.waypoints).project(position).s);
    }
    log->info("route {:#010x}: {} waypoints, {:.1f} m", r.version, r.waypoints.size(), r.length);
    route_version = r.version;
  }

  void sendRequest() {
    swarmnet_msg_SlotRequest q{};
    q.agent_nonce = nonce;
    q.requested_id = id != 0 ? id : requested_id;
    q.attempt = attempt;
    w_req.write(q);
  }

  /// Flies the offered mission once the world that published it has granted a slot.
  void maybeStart() {
    if (!offered || id == 0 || grant_run_id != offered_run_id || offered_run_id == run_id) {
      return;
    }
    mission = std::move(*offered);
    offered.reset();
    run_id = offered_run_id;
    behavior = SwarmBehavior();
    behavior.setParams(mission->behavior);
    behavior.setThreats(mission->threats);
    behavior.setTarget(mission->target);
    behavior.setArrival(mission->world.target_radius, mission->uavs.size());
    route_version = 0;
    flying = false;
    finished = false;
    barrier.start(run_id, id, mission->clock); // no own state, no neighbours' states (the status is kept)
    state_tick = 0;
    last_commanded = -1;
    position = mission->uavs[id - 1];
    velocity = Vec2::Zero();
    t = 0.0;
    world_gone_logged = false;
    log->info("mission '{}' (run {:#018x}): UAV {} of {}, start ({:.1f}, {:.1f})", mission->name, run_id, id,
              mission->uavs.size(), position.x(), position.y());
    if (pending_route && pending_route->run_id == run_id) {
      applyRoute(*pending_route);
    }
    pending_route.reset();
    // What came before the start, in order: neighbours first, then this UAV's first state.
    for (const auto& [other, m] : early_peers) {
      onPeerState(m);
    }
    early_peers.clear();
    if (const auto it = early_world.find(id); it != early_world.end()) {
      onWorldState(it->second);
    }
    early_world.clear();
  }

  void poll() {
    r_mission.take([&](const swarmnet_msg_Mission& m, const dds_sample_info_t& info) {
      if (!info.valid_data || m.run_id == run_id) {
        return;
      }
      try {
        offered = scenarioFromMission(m);
        offered_run_id = m.run_id;
      } catch (const ScenarioError& e) {
        dropSample(std::string("mission: ") + e.what());
      }
    });
    r_grant.take([&](const swarmnet_msg_SlotGrant& g, const dds_sample_info_t& info) {
      if (!info.valid_data || g.agent_nonce != nonce) {
        return;
      }
      if (g.granted) {
        if (id != g.id || grant_run_id != g.run_id) {
          log->info("UAV {} granted by the world (run {:#018x})", g.id, g.run_id);
        }
        id = g.id;
        grant_run_id = g.run_id;
        first_refusal.reset();
        return;
      }
      const std::string reason = g.reason != nullptr ? g.reason : "refused";
      const bool held = reason.find("held by a live agent") != std::string::npos;
      if (held && requested_id != 0) {
        // The holder may be a killed agent whose lease has not run out yet: ask again for a while.
        const auto now = Clock::now();
        if (!first_refusal) {
          first_refusal = now;
          log->warn("{}; asking again until the holder's lease runs out", reason);
        }
        const auto patience = std::chrono::duration<double>(2.0 * opt.lease_s + 2.0);
        if (now - *first_refusal > patience) {
          refusal = reason;
        }
        return;
      }
      refusal = reason;
    });
    maybeStart(); // before the states: the world may grant and send the first state together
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
      if (mission && r->run_id == run_id) {
        applyRoute(*r);
      } else {
        pending_route = std::move(r);
      }
    });
    r_status.take([&](const swarmnet_msg_SwarmStatus& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        if (info.instance_state != DDS_IST_ALIVE && mission && flying && !finished) {
          worldGone();
        }
        return;
      }
      // Kept even before the start (it may come before the grant); used only for its own run.
      if (mission && m.run_id == run_id && m.phase == swarmnet_msg_RUN_FINISHED) {
        finished = true;
      }
      barrier.onStatus(m.run_id, m.tick,
                       std::vector<std::uint32_t>(m.active_ids._buffer, m.active_ids._buffer + m.active_ids._length));
    });
    r_world.take([&](const swarmnet_msg_WorldUavState& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        if (info.instance_state != DDS_IST_ALIVE && mission && flying && !finished && m.id == id) {
          // Only the world's own writer can say the world is gone (its liveliness lost, or it
          // left); a dispose from any other writer is a rogue sample.
          if (info.publication_handle != 0 && world_writer != 0 && info.publication_handle != world_writer) {
            dropSample("world state: a dispose of UAV " + std::to_string(m.id) + " from a writer that is not the world's");
          } else {
            worldGone();
          }
        }
        return;
      }
      if (m.id == id) {
        world_writer = info.publication_handle;
      }
      if (!mission) {
        early_world[m.id] = m; // the first state can come before the grant: keep it for the start
        return;
      }
      onWorldState(m);
    });
    r_peer.take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        if (info.instance_state != DDS_IST_ALIVE) {
          barrier.onPeerGone(m.id); // its agent is gone: its state is no longer used
          early_peers.erase(m.id);
        }
        return;
      }
      if (!mission) {
        early_peers[m.id] = m; // neighbours' states from before the start (transient-local history)
        return;
      }
      onPeerState(m);
    });
  }

  void onWorldState(const swarmnet_msg_WorldUavState& m) {
      if (m.id != id || (m.status != swarmnet_msg_UAV_ACTIVE && m.status != swarmnet_msg_UAV_ARRIVED)) {
        return; // not (or no longer) flying: e.g. the last state of a UAV that was lost
      }
      std::string why;
      if (!checkWorldState(m, uavCount(), mission->behavior.max_speed, &why)) {
        dropSample("world state: " + why);
        return;
      }
      if (m.run_id != run_id) {
        return;
      }
      if (static_cast<std::int64_t>(m.tick) == last_commanded) {
        // The world offers the tick again: it did not get the command (or this agent took a
        // lapsed lease for the world's death). Answer again; the world is there.
        worldBack();
        flying = true;
        resendLast();
        return;
      }
      if (static_cast<std::int64_t>(m.tick) <= last_commanded) {
        dropSample("world state for tick " + std::to_string(m.tick) + " already answered");
        return;
      }
      position = {m.x, m.y};
      velocity = {m.vx, m.vy};
      t = m.t;
      barrier.onOwnState({m.tick, position, velocity});
      state_tick = m.tick;
      worldBack();
      if (!flying) {
        log->info("flying from tick {}", m.tick);
      }
      flying = true;
      publishState();
  }

  void onPeerState(const swarmnet_msg_UavState& m) {
      if (m.id == id) {
        return;
      }
      std::string why;
      if (!checkUavState(m, uavCount(), mission->behavior.max_speed, &why)) {
        dropSample("neighbour state: " + why);
        return;
      }
      if (m.run_id != run_id || m.phase != swarmnet_msg_AGENT_FLYING) {
        return;
      }
      if (const auto older = barrier.onPeerState(m.id, {m.tick, {m.x, m.y}, {m.vx, m.vy}})) {
        dropSample("neighbour state: " + *older);
      }
  }

  void publishState() {
    swarmnet_msg_UavState s{};
    s.id = id;
    s.agent_nonce = nonce;
    s.run_id = run_id;
    s.tick = state_tick;
    s.t = t;
    s.x = position.x();
    s.y = position.y();
    s.vx = velocity.x();
    s.vy = velocity.y();
    s.phase = flying ? swarmnet_msg_AGENT_FLYING : swarmnet_msg_AGENT_WAITING;
    s.route_version = route_version;
    w_state.write(s);
  }

  /// Computes and sends the command for the pending own state's tick when the barrier says its
  /// inputs are complete.
  void maybeCommand() {
    if (!flying || finished) {
      return;
    }
    const TickBarrier::Answer a = barrier.check();
    if (a.kind == TickBarrier::Answer::Kind::Idle) {
      return;
    }
    if (a.kind == TickBarrier::Answer::Kind::Waiting) {
      noteWaiting(a.tick, a.waiting_for);
      return;
    }
    const std::uint64_t k = a.tick;
    const BehaviorTerms terms = behavior.update(id, Kinematics{position, velocity}, a.neighbours);
    swarmnet_msg_SteeringCommand c{};
    c.id = id;
    c.agent_nonce = nonce;
    c.run_id = run_id;
    c.tick = k;
    c.ax = terms.acceleration.x();
    c.ay = terms.acceleration.y();
    w_cmd.write(c);
    last_cmd = c;
    last_cmd_time = Clock::now();
    last_commanded = static_cast<std::int64_t>(k);
    barrier.clearOwnState();
  }

  /// Says (at most every 2 s) what a lock-step tick has been waiting for.
  void noteWaiting(std::uint64_t k, const std::string& what) {
    const auto now = Clock::now();
    if (waiting_tick != k) {
      waiting_tick = k;
      waiting_since = now;
      return;
    }
    if (now - waiting_since > std::chrono::seconds(2)) {
      log->warn("tick {} has waited {:.1f} s for {}", k, std::chrono::duration<double>(now - waiting_since).count(), what);
      waiting_since = now;
    }
  }

  /// Lock-step watchdog: if the world has not moved on for a while, send the last command again
  /// (harmless when it had it; a cure when a sample was lost to a peer that matched late).
  void resendIfStalled() {
    if (!flying || finished || last_commanded < 0 || barrier.pendingTick() || mission->clock != ClockMode::Lockstep) {
      return;
    }
    const auto now = Clock::now();
    if (now - last_cmd_time > std::chrono::milliseconds(500)) {
      resendLast();
      last_cmd_time = now;
    }
  }

  /// The last command and this UAV's state, again.
  void resendLast() {
    w_cmd.write(last_cmd);
    publishState();
  }

  /// A sample of the world's arrived: if it had been taken for gone, say it is back.
  void worldBack() {
    if (world_gone_logged) {
      log->info("the world is back (run {:#018x})", run_id);
      world_gone_logged = false;
    }
  }

  /// The world is gone mid-run (its writers lost their liveliness): hold still (no command: the
  /// airframe is the world's), say so once, and fly on when it comes back (a healed partition:
  /// the same run) or when a new world publishes a new mission (a new run).
  void worldGone() {
    if (!world_gone_logged) {
      log->warn("the world is gone (run {:#018x}): holding still until it is back or a world starts a new run", run_id);
      world_gone_logged = true;
    }
    flying = false;
    barrier.clearOwnState();
  }

  int run(ShutdownSignal& shutdown) {
    shutdown.onSignal([this](int) {
      try {
        g_stop.set(true);
      } catch (...) {
      }
    });
    if (requested_id != 0) {
      log->info("agent up on domain {}, asking the world for UAV {}", opt.dds.domain_id, requested_id);
    } else {
      log->info("agent up on domain {}, asking the world for any free UAV slot", opt.dds.domain_id);
    }
    auto next_hello = Clock::now();
    auto next_request = Clock::now();
    auto next_wait_log = Clock::now() + std::chrono::seconds(5);
    while (!shutdown.requested()) {
      ws.wait(DDS_MSECS(100));
      poll();
      if (!refusal.empty()) {
        log->error("the world refused a UAV slot: {}", refusal);
        return kRefused;
      }
      maybeStart();
      maybeCommand();
      resendIfStalled();
      const auto now = Clock::now();
      if (now >= next_request) {
        // A heartbeat, and how a world that (re)starts or a healed partition learns of this agent.
        if (first_refusal) {
          ++attempt;
        }
        sendRequest();
        next_request = now + (first_refusal ? std::chrono::milliseconds(500) : std::chrono::seconds(1));
      }
      if (!mission && now >= next_wait_log) {
        log->info("waiting for {}", id == 0 ? "a world to grant a UAV slot" : "the world's mission");
        next_wait_log = now + std::chrono::seconds(5);
      }
      if (finished) {
        log->info("run finished");
        if (!opt.persist) {
          return 0;
        }
        mission.reset();
        flying = false;
        finished = false;
      }
      // While waiting, say so a few times a second: the world counts agents that are up and hold the route.
      if (mission && !flying && Clock::now() >= next_hello) {
        publishState();
        next_hello = Clock::now() + std::chrono::milliseconds(200);
      }
    }
    log->info("stopping on signal {}", shutdown.signal());
    return 0;
  }
};

AgentApp::AgentApp(AgentOptions options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(options, std::move(log))) {}
AgentApp::~AgentApp() = default;
int AgentApp::run(ShutdownSignal& shutdown) { return impl_->run(shutdown); }

} // namespace swarmnet::agent
