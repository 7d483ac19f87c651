#include "swarmnet/agent/agent_app.hpp"

#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/convert.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <chrono>
#include <map>
#include <optional>

namespace swarmnet::agent {

namespace {
using Clock = std::chrono::steady_clock;
constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;
} // namespace

struct AgentApp::Impl {
  struct Peer {
    std::uint64_t tick = 0;
    Vec2 position = Vec2::Zero();
    Vec2 velocity = Vec2::Zero();
  };
  struct Status {
    std::uint64_t tick = 0;
    swarmnet_msg_RunPhase phase = swarmnet_msg_RUN_WAITING;
    std::vector<std::uint32_t> active;
  };

  Impl(AgentOptions o, std::shared_ptr<spdlog::logger> l)
      : opt(o),
        log(std::move(l)),
        lease(static_cast<dds_duration_t>(opt.lease_s * 1e9)),
        pp(opt.dds),
        t_mission(pp, qos::mission()),
        t_route(pp, qos::route()),
        t_agent(pp, qos::state(lease)),
        t_cmd(pp, qos::command(lease)),
        t_world(pp, qos::state(lease)),
        t_status(pp, qos::status()),
        w_state(pp, t_agent, qos::state(lease)),
        w_cmd(pp, t_cmd, qos::command(lease)),
        r_mission(pp, t_mission, qos::mission()),
        r_route(pp, t_route, qos::route()),
        r_peer(pp, t_agent, qos::state(lease)),
        r_world(pp, t_world, qos::state(lease)),
        r_status(pp, t_status, qos::status()),
        c_mission(r_mission.get()),
        c_route(r_route.get()),
        c_peer(r_peer.get()),
        c_world(r_world.get()),
        c_status(r_status.get()),
        g_stop(pp),
        ws(pp) {
    ws.attach(g_stop.get(), kStop);
    for (auto e : {c_mission.get(), c_route.get(), c_peer.get(), c_world.get(), c_status.get()}) {
      ws.attach(e, kData);
    }
  }

  AgentOptions opt;
  std::shared_ptr<spdlog::logger> log;
  dds_duration_t lease;
  dds::Participant pp;
  dds::Topic<swarmnet_msg_Mission> t_mission;
  dds::Topic<swarmnet_msg_Route> t_route;
  dds::Topic<swarmnet_msg_UavState> t_agent;
  dds::Topic<swarmnet_msg_SteeringCommand> t_cmd;
  dds::Topic<swarmnet_msg_WorldUavState> t_world;
  dds::Topic<swarmnet_msg_SwarmStatus> t_status;
  dds::Writer<swarmnet_msg_UavState> w_state;
  dds::Writer<swarmnet_msg_SteeringCommand> w_cmd;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_UavState> r_peer;
  dds::Reader<swarmnet_msg_WorldUavState> r_world;
  dds::Reader<swarmnet_msg_SwarmStatus> r_status;
  dds::ReadCondition c_mission, c_route, c_peer, c_world, c_status;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;

  // Mission state
  std::optional<Scenario> mission;
  std::uint64_t run_id = 0;
  SwarmBehavior behavior;
  std::uint32_t route_version = 0;
  std::optional<RouteData> pending_route; // a route seen before its mission
  // Flight state
  bool flying = false;
  std::optional<std::uint64_t> own_tick; // tick of the newest own world state not yet answered
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double t = 0.0;
  std::int64_t last_commanded = -1;
  std::map<std::uint32_t, Peer> peers;
  std::optional<Status> status;
  bool finished = false;
  RateLimiter bad_limiter;
  std::uint64_t dropped = 0;

  void dropSample(const std::string& why) {
    ++dropped;
    std::uint64_t held = 0;
    if (bad_limiter.allow(held)) {
      log->warn("dropped a bad sample: {} ({} more since the last warning, {} in all)", why, held, dropped);
    }
  }

  std::uint32_t uavCount() const { return mission ? static_cast<std::uint32_t>(mission->uavs.size()) : 0; }

  void applyRoute(const RouteData& r) {
    behavior.setRoute(r.waypoints);
    if (route_version != r.version) {
      log->info("route {:#010x}: {} waypoints, {:.1f} m", r.version, r.waypoints.size(), r.length);
    }
    route_version = r.version;
  }

  void startMission(const swarmnet_msg_Mission& m) {
    Scenario s = scenarioFromMission(m); // throws ScenarioError on a bad mission: caller drops it
    if (opt.id > s.uavs.size()) {
      throw std::runtime_error("UAV id " + std::to_string(opt.id) + " is not in the mission (it has UAVs 1.." +
                               std::to_string(s.uavs.size()) + ")");
    }
    mission = std::move(s);
    run_id = m.run_id;
    behavior = SwarmBehavior();
    behavior.setParams(mission->behavior);
    behavior.setThreats(mission->threats);
    behavior.setTarget(mission->target);
    route_version = 0;
    flying = false;
    finished = false;
    own_tick.reset();
    last_commanded = -1;
    peers.clear();
    status.reset();
    position = mission->uavs[opt.id - 1];
    velocity = Vec2::Zero();
    t = 0.0;
    log->info("mission '{}' (run {:#018x}): UAV {} of {}, start ({:.1f}, {:.1f})", mission->name, run_id, opt.id,
              mission->uavs.size(), position.x(), position.y());
    if (pending_route && pending_route->run_id == run_id) {
      applyRoute(*pending_route);
    }
    pending_route.reset();
  }

  void poll() {
    r_mission.take([&](const swarmnet_msg_Mission& m, const dds_sample_info_t& info) {
      if (!info.valid_data || m.run_id == run_id) {
        return;
      }
      try {
        startMission(m);
      } catch (const ScenarioError& e) {
        dropSample(std::string("mission: ") + e.what());
      }
    });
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
      if (!info.valid_data || !mission || m.run_id != run_id) {
        return;
      }
      Status s;
      s.tick = m.tick;
      s.phase = m.phase;
      s.active.assign(m.active_ids._buffer, m.active_ids._buffer + m.active_ids._length);
      if (s.phase == swarmnet_msg_RUN_FINISHED) {
        finished = true;
      }
      status = std::move(s);
    });
    r_world.take([&](const swarmnet_msg_WorldUavState& m, const dds_sample_info_t& info) {
      if (!info.valid_data || !mission || m.id != opt.id) {
        return;
      }
      std::string why;
      if (!checkWorldState(m, uavCount(), mission->behavior.max_speed, &why)) {
        dropSample("world state: " + why);
        return;
      }
      if (m.run_id != run_id) {
        return;
      }
      if (static_cast<std::int64_t>(m.tick) <= last_commanded) {
        dropSample("world state for tick " + std::to_string(m.tick) + " already answered");
        return;
      }
      position = {m.x, m.y};
      velocity = {m.vx, m.vy};
      t = m.t;
      own_tick = m.tick;
      if (!flying) {
        log->info("flying from tick {}", m.tick);
      }
      flying = true;
      publishState();
    });
    r_peer.take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
      if (!mission || m.id == opt.id) {
        return;
      }
      if (!info.valid_data) {
        if (info.instance_state != DDS_IST_ALIVE) {
          peers.erase(m.id); // its agent is gone: its state is no longer used
        }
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
      peers[m.id] = Peer{m.tick, {m.x, m.y}, {m.vx, m.vy}};
    });
  }

  void publishState() {
    swarmnet_msg_UavState s{};
    s.id = opt.id;
    s.run_id = run_id;
    s.tick = own_tick.value_or(0);
    s.t = t;
    s.x = position.x();
    s.y = position.y();
    s.vx = velocity.x();
    s.vy = velocity.y();
    s.phase = flying ? swarmnet_msg_AGENT_FLYING : swarmnet_msg_AGENT_WAITING;
    s.route_version = route_version;
    w_state.write(s);
  }

  /// Computes and sends the command for own_tick when its inputs are complete.
  void maybeCommand() {
    if (!flying || !own_tick || !status || finished) {
      return;
    }
    const std::uint64_t k = *own_tick;
    const bool lockstep = mission->clock == ClockMode::Lockstep;
    std::vector<Neighbour> others;
    if (lockstep && status->tick != k) {
      return;
    }
    for (std::uint32_t id : status->active) {
      if (id == opt.id) {
        continue;
      }
      const auto it = peers.find(id);
      if (lockstep) {
        if (it == peers.end() || it->second.tick != k) {
          return; // not every neighbour's state of tick k is in yet
        }
      } else if (it == peers.end()) {
        continue;
      }
      others.push_back(Neighbour{id, it->second.position, it->second.velocity});
    }
    const BehaviorTerms terms = behavior.update(opt.id, Kinematics{position, velocity}, others);
    swarmnet_msg_SteeringCommand c{};
    c.id = opt.id;
    c.run_id = run_id;
    c.tick = k;
    c.ax = terms.acceleration.x();
    c.ay = terms.acceleration.y();
    w_cmd.write(c);
    last_commanded = static_cast<std::int64_t>(k);
    own_tick.reset();
  }

  int run(ShutdownSignal& shutdown) {
    shutdown.onSignal([this](int) {
      try {
        g_stop.set(true);
      } catch (...) {
      }
    });
    log->info("UAV {} agent up on domain {}", opt.id, opt.dds.domain_id);
    auto next_hello = Clock::now();
    while (!shutdown.requested()) {
      ws.wait(DDS_MSECS(100));
      poll();
      maybeCommand();
      if (finished) {
        log->info("run finished");
        if (!opt.persist) {
          return 0;
        }
        mission.reset();
        run_id = 0;
        flying = false;
        finished = false;
      }
      // While waiting, say so a few times a second: the world counts agents that are up and hold the route.
      if (!flying && Clock::now() >= next_hello) {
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
