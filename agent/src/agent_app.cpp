#include "swarmnet/agent/agent_app.hpp"

#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/agent/heard_table.hpp"
#include "swarmnet/agent/tick_barrier.hpp"
#include "swarmnet/convert.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <spdlog/fmt/fmt.h>

#include <cctype>
#include <chrono>
#include <stdexcept>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <algorithm>
#include <atomic>
#include <random>

namespace swarmnet::agent {

namespace {
using Clock = std::chrono::steady_clock;
constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;

std::uint64_t newNonce() {
  std::random_device rd;
  std::uint64_t n = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                    static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
  return n == 0 ? 1 : n;
}

/// The world's state of this UAV, out of its (loaned) sample.
struct WorldState {
  std::uint32_t id = 0;
  std::uint64_t run_id = 0;
  std::uint64_t tick = 0;
  double t = 0.0;
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  swarmnet_msg_UavStatus status = swarmnet_msg_UAV_WAITING;
  std::vector<std::uint32_t> reach;
  std::uint32_t picture_version = 0; ///< the threat picture to fly this tick on (0: the newest held)
  std::uint32_t route_version = 0;   ///< the route to fly this tick on (0: the newest held)
  bool run_finished = false;         ///< radio frames: the world's last frame of the run
};

WorldState fromMsg(const swarmnet_msg_RadioFrame& m) {
  WorldState w;
  w.id = m.id;
  w.run_id = m.run_id;
  w.tick = m.tick;
  w.t = m.t;
  w.position = {m.x, m.y};
  w.velocity = {m.vx, m.vy};
  w.status = m.status;
  w.picture_version = m.picture_version;
  w.route_version = m.route_version;
  w.run_finished = m.run_finished;
  return w;
}

std::vector<HeardTable::Heard> heardOf(const swarmnet_msg_RadioFrame& m) {
  std::vector<HeardTable::Heard> out;
  out.reserve(m.heard._length);
  for (std::uint32_t i = 0; i < m.heard._length; ++i) {
    const swarmnet_msg_HeardState& h = m.heard._buffer[i];
    out.push_back(HeardTable::Heard{h.id, h.tick, {h.x, h.y}, {h.vx, h.vy}, h.obstacle});
  }
  return out;
}

WorldState fromMsg(const swarmnet_msg_WorldUavState& m) {
  WorldState w;
  w.id = m.id;
  w.run_id = m.run_id;
  w.tick = m.tick;
  w.t = m.t;
  w.position = {m.x, m.y};
  w.velocity = {m.vx, m.vy};
  w.status = m.status;
  w.reach.assign(m.reach_ids._buffer, m.reach_ids._buffer + m.reach_ids._length);
  w.picture_version = m.picture_version;
  w.route_version = m.route_version;
  return w;
}
} // namespace

struct Pilot;

/// The content filter of a UAV's neighbour reader: lets through only the states that can matter
/// to it (interest::mayMatter around its newest own position), and every sample it cannot judge
/// (no own position yet, a non-finite field: the glue checks and drops those, with a warning).
/// Runs on Cyclone's receive thread, hence the atomics.
struct NearFilter {
  std::atomic<double> x{0.0}, y{0.0};
  std::atomic<bool> known{false};
  double radius = 0.0; ///< [m] interest::filterRadius
  void set(const Vec2& p) {
    x.store(p.x(), std::memory_order_relaxed);
    y.store(p.y(), std::memory_order_relaxed);
    known.store(true, std::memory_order_release);
  }
  static bool accept(const void* sample, void* arg) {
    const auto& m = *static_cast<const swarmnet_msg_UavState*>(sample);
    const auto& f = *static_cast<const NearFilter*>(arg);
    if (!f.known.load(std::memory_order_acquire) || m.phase != swarmnet_msg_AGENT_FLYING) {
      return true;
    }
    return interest::mayMatter(Vec2(f.x.load(std::memory_order_relaxed), f.y.load(std::memory_order_relaxed)),
                               Vec2(m.x, m.y), f.radius);
  }
};

/// What all the UAVs of this process share: the participant, the topics, the shared writers and
/// readers (mission, route, status, grants), the waitset.
struct Shared {
  Shared(const AgentOptions& opt, std::shared_ptr<spdlog::logger> l)
      : log(std::move(l)),
        lease(dds::leaseFromSeconds(opt.lease_s)),
        batched(opt.ids.size() > 1 && !opt.cells),
        pp(batched ? dds::withWriteBatch(opt.dds) : opt.dds),
        topics(pp, lease),
        w_cmd(pp, topics.command(), qos::commandWriter(lease)),
        w_req(pp, topics.slot_request(), qos::claimWriter(lease)),
        g_stop(pp),
        ws(pp),
        cells(opt.cells),
        filter(opt.filter),
        process_nonce(newNonce()),
        own(pp, dds::Qos().partition({interest::processPartition(process_nonce)})) {}
  /// Several UAVs in one partition: they share one state writer and one neighbours' reader, and
  /// the process's writes go out in batches (Cyclone's Internal/WriteBatch), flushed once a round:
  /// K states of a tick in one packet instead of K.
  std::shared_ptr<spdlog::logger> log;
  dds_duration_t lease;
  bool batched;
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Writer<swarmnet_msg_SteeringCommand> w_cmd;
  dds::Writer<swarmnet_msg_SlotRequest> w_req;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;
  bool cells;  ///< states in per-cell partitions (else all in one)
  bool filter; ///< neighbour states through a content filter around the UAV
  /// This process (one for all its UAVs): the world writes its slot grants and its UAVs' radio
  /// frames (comms radio) in the partition named after it, so no other process receives them.
  std::uint64_t process_nonce;
  dds::Subscriber own; ///< in this process's partition (interest::processPartition)
  /// How the mission says the UAVs hear each other; the readers follow it (setComms).
  std::optional<CommsMode> comms;
  DroppedSamples dropped{log};
  std::uint64_t frame_samples = 0; ///< radio frames taken
  std::uint64_t peer_samples = 0;  ///< neighbour states taken (all UAVs of the process)
  /// Neighbour states that did not come: a gap of one or two ticks in a neighbour's states heard
  /// on (a longer one is a neighbour out of range, whom the content filter keeps out).
  std::uint64_t peer_missed = 0;
  std::uint64_t peer_heard = 0;
  std::uint64_t world_samples = 0; ///< world states taken
  std::uint64_t status_samples = 0;
  /// The world's states of this process's UAVs: one reader, a content filter on the id range
  /// (Cyclone drops the others' states before they are stored: they wake nothing).
  struct IdRange {
    std::atomic<std::uint32_t> lo{0}, hi{UINT32_MAX};
    static bool accept(const void* sample, void* arg) {
      const auto& m = *static_cast<const swarmnet_msg_WorldUavState*>(sample);
      const auto& r = *static_cast<const IdRange*>(arg);
      return m.id >= r.lo.load(std::memory_order_relaxed) && m.id <= r.hi.load(std::memory_order_relaxed);
    }
  };
  IdRange world_ids;
  struct WorldIn {
    explicit WorldIn(Shared& s)
        : sub(s.pp, dds::Qos().partition({interest::kWorldPartition})),
          topic(filtered(s)),
          r(sub, topic, qos::state(s.lease)),
          c(r.get()) {}
    static dds::Topic<swarmnet_msg_WorldUavState> filtered(Shared& s) {
      dds::Topic<swarmnet_msg_WorldUavState> t(s.pp, qos::state(s.lease));
      t.setFilter(&IdRange::accept, &s.world_ids);
      return t;
    }
    dds::Subscriber sub;
    dds::Topic<swarmnet_msg_WorldUavState> topic;
    dds::Reader<swarmnet_msg_WorldUavState> r;
    dds::ReadCondition c;
  };
  std::unique_ptr<WorldIn> world; ///< comms direct only: the world's states of this process's UAVs
  /// The radio frames of this process's UAVs (comms radio): its own partition, no filter needed.
  /// No read condition: its samples are taken by a listener (AgentApp::Impl::on_frames).
  struct RadioIn {
    explicit RadioIn(Shared& s) : r(s.own, s.topics.radio_frame(), qos::state(s.lease)) {}
    dds::Reader<swarmnet_msg_RadioFrame> r;
  };
  std::unique_ptr<RadioIn> radio;
  /// The swarm status: comms direct only (the tick barrier reads each tick's active ids, and the
  /// end of the run). Under comms radio the frames say all an agent needs, so no status packet, nor
  /// its acknowledgement, costs an agent process anything.
  struct StatusIn {
    explicit StatusIn(Shared& s) : r(s.pp, s.topics.status(), qos::status()), c(r.get()) {}
    dds::Reader<swarmnet_msg_SwarmStatus> r;
    dds::ReadCondition c;
  };
  std::unique_ptr<StatusIn> status_in;
  /// Frames that came before their UAV's grant was taken (kept, as `unclaimed`, with their list).
  std::map<std::uint32_t, std::pair<WorldState, std::vector<HeardTable::Heard>>> unclaimed_frames;
  /// The newest world state of each id not (yet) held here, with its info: the first state of a
  /// UAV can come before its grant.
  std::map<std::uint32_t, std::pair<swarmnet_msg_WorldUavState, dds_sample_info_t>> unclaimed;
  std::function<void(Pilot&)> on_granted;
  void onGranted(Pilot& p) {
    if (on_granted) {
      on_granted(p);
    }
  }
  /// batched: the state writer and neighbours' reader of all the UAVs of the process.
  /// `read` false (comms radio): the writer only; the states are for monitors, and with no reader
  /// of them in the agents no agent process receives them.
  struct SharedIo {
    SharedIo(Shared& s, bool read)
        : pub(s.pp, dds::Qos().partition({interest::kOnePartition})),
          w(pub, s.topics.uav_state(), qos::neighbourState()) {
      if (read) {
        sub.emplace(s.pp, dds::Qos().partition({interest::kOnePartition}));
        r.emplace(*sub, s.topics.uav_state(), qos::neighbourState());
        c.emplace(r->get());
      }
    }
    dds::Publisher pub;
    dds::Writer<swarmnet_msg_UavState> w;
    std::optional<dds::Subscriber> sub;
    std::optional<dds::Reader<swarmnet_msg_UavState>> r;
    std::optional<dds::ReadCondition> c;
  };
  std::unique_ptr<SharedIo> io;

  /// The mission's comms: direct reads the world's states and (batched) the neighbours' states;
  /// radio reads neither (the frames carry both). Changes only between runs.
  void setComms(CommsMode m) {
    if (comms == m) {
      return;
    }
    comms = m;
    const bool direct = m == CommsMode::Direct;
    if (io && io->c) {
      ws.detach(io->c->get());
    }
    io.reset();
    if (batched) {
      io = std::make_unique<SharedIo>(*this, direct);
      if (io->c) {
        ws.attach(io->c->get(), 2);
      }
    }
    follow(world, direct);
    follow(status_in, direct);
  }
  /// A reader that only some comms modes read: made and attached to the waitset when `wanted`,
  /// detached and gone when not.
  template <typename In>
  void follow(std::unique_ptr<In>& in, bool wanted) {
    if (wanted && !in) {
      in = std::make_unique<In>(*this);
      ws.attach(in->c.get(), 2);
    } else if (!wanted && in) {
      ws.detach(in->c.get());
      in.reset();
    }
  }
  /// Sends what the batch holds (batched only).
  void flush() {
    if (!batched) {
      return;
    }
    if (io) {
      io->w.flush();
    }
    w_cmd.flush();
    w_req.flush();
  }
};

/// One UAV of the process: its slot, its readers and writers of per-UAV data, its behaviour.
struct Pilot {
  Pilot(Shared& sh, std::uint32_t wanted) : s(sh), nonce(newNonce()), requested_id(wanted) {}
  ~Pilot() {
    if (cell) {
      detachCell(*cell);
      cell.reset(); // its reader's filter reads `near`: the reader goes first
    }
  }

  /// The state writer in the UAV's cell and the neighbours' reader of the 3 x 3 cells around it
  /// (or both in the one partition), the reader behind a content filter of the UAV's own.
  struct CellIo {
    /// `read_in` empty (comms radio): the writer only.
    CellIo(Shared& s, const std::string& write_in, const std::vector<std::string>& read_in, NearFilter* near)
        : pub(s.pp, dds::Qos().partition({write_in})),
          // No dispose when this writer goes for the next cell's: the UAV is not gone.
          w(pub, s.topics.uav_state(), qos::neighbourState()) {
      if (!read_in.empty()) {
        sub.emplace(s.pp, dds::Qos().partition(read_in));
        topic.emplace(filtered(s, near));
        r.emplace(*sub, *topic, qos::neighbourState());
        c.emplace(r->get());
      }
    }
    static dds::Topic<swarmnet_msg_UavState> filtered(Shared& s, NearFilter* near) {
      dds::Topic<swarmnet_msg_UavState> t(s.pp, qos::state(s.lease));
      if (near != nullptr) {
        t.setFilter(&NearFilter::accept, near);
      }
      return t;
    }
    dds::Publisher pub;
    dds::Writer<swarmnet_msg_UavState> w;
    std::optional<dds::Subscriber> sub;
    std::optional<dds::Topic<swarmnet_msg_UavState>> topic;
    std::optional<dds::Reader<swarmnet_msg_UavState>> r;
    std::optional<dds::ReadCondition> c;
  };
  /// Attaches (or detaches) the cell reader's condition, if it has one.
  void attachCell(CellIo& io) {
    if (io.c) {
      s.ws.attach(io.c->get(), kData);
    }
  }
  void detachCell(CellIo& io) {
    if (io.c) {
      s.ws.detach(io.c->get());
    }
  }

  Shared& s;
  // Slot
  std::uint64_t nonce = 0;           ///< this UAV's agent (one per UAV, also several in a process)
  std::uint32_t requested_id = 0;    ///< 0: any free slot
  std::uint32_t attempt = 0;
  std::uint32_t id = 0;              ///< granted UAV id (0: none yet)
  std::uint64_t grant_run_id = 0;    ///< run of the world that granted it
  std::optional<Clock::time_point> first_refusal;
  std::string refusal;               ///< set when the agent must give up
  bool world_gone_logged = false;
  dds_instance_handle_t world_writer = 0; ///< the writer of this UAV's world states (the world's)
  std::unique_ptr<CellIo> cell;
  NearFilter near; ///< the filter of cell's reader (~Pilot deletes that reader first)
  std::optional<interest::CellTracker> cells;
  // Mission state
  std::shared_ptr<const Scenario> offered; ///< newest mission seen, not yet flown
  std::uint64_t offered_run_id = 0;
  std::shared_ptr<const Scenario> mission;
  std::uint64_t run_id = 0;
  SwarmBehavior behavior;
  std::uint32_t route_version = 0;        ///< the route the behaviour flies
  std::optional<RouteData> pending_route; // a route seen before its mission
  /// The routes of this run held, by version (the newest few): in lock-step the world names the one
  /// to fly each tick (a replan: every UAV switches at the same tick).
  std::vector<RouteData> routes;
  std::optional<SwarmPicture> picture;   ///< the newest threat picture (of any run: only this run's is used)
  std::uint32_t named_picture = 0;       ///< what the pending own state names (WorldState)
  std::uint32_t named_route = 0;
  // Flight state
  bool flying = false;
  /// Lock-step: when the command of a tick may be computed (status, neighbours' states, own state).
  TickBarrier barrier;
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double t = 0.0;
  std::int64_t last_commanded = -1;
  std::uint64_t state_tick = 0; ///< tick of the newest own world state
  std::vector<std::uint64_t> peer_tick; ///< [id - 1] newest tick heard of each neighbour (0: none)
  std::uint64_t waiting_tick = UINT64_MAX;
  Clock::time_point waiting_since{};
  swarmnet_msg_SteeringCommand last_cmd{};
  Clock::time_point last_cmd_time{};
  std::optional<WorldState> early_world; ///< the world state seen before the start
  // Comms radio
  bool radio = false;            ///< the mission's comms is radio: the frames carry the neighbours
  HeardTable heard;              ///< what the radio frames said of the neighbours
  bool frame_pending = false;    ///< the newest frame's tick waits for its command
  dds_instance_handle_t frame_writer = 0; ///< the world's writer of this UAV's frames
  bool finished = false;
  std::uint64_t commands = 0;

  void dropSample(const std::string& why) { s.dropped.drop(why); }

  std::uint32_t uavCount() const { return mission ? static_cast<std::uint32_t>(mission->uavs.size()) : 0; }

  /// The UAV is at `p`: moves its state writer and neighbours' reader when its cell changes.
  void moveTo(const Vec2& p) {
    if (s.io) {
      return; // the process's shared writer and reader
    }
    if (!s.cells || radio) {
      if (!cell) {
        cell = std::make_unique<CellIo>(s, interest::kOnePartition,
                                        radio ? std::vector<std::string>{} : std::vector<std::string>{interest::kOnePartition},
                                        s.filter ? &near : nullptr);
        attachCell(*cell);
      }
      return;
    }
    if (!cells || !cells->update(p)) {
      return;
    }
    // The new cell's first, then the old one goes.
    auto next = std::make_unique<CellIo>(s, interest::cellPartition(*cells->cell()), cells->neighbourhood(),
                                         s.filter ? &near : nullptr);
    attachCell(*next);
    if (cell) {
      detachCell(*cell);
    }
    cell = std::move(next);
  }

  void applyRoute(const RouteData& r) {
    if (route_version == r.version) {
      return; // the same route again (a restarted planner): keep the progress along it
    }
    if (flying) {
      behavior.switchRoute(r.waypoints, position); // mid-flight (no planner at the start, or a replan)
    } else {
      behavior.setRoute(r.waypoints);
    }
    s.log->info("route {:#010x}: {} waypoints, {:.1f} m", r.version, r.waypoints.size(), r.length);
    route_version = r.version;
    if (id != 0) {
      sendRequest(); // the world starts once every agent holds the route: say so now
    }
  }

  void onRoute(const RouteData& r) {
    if (!mission || r.run_id != run_id) {
      pending_route = r;
      return;
    }
    holdRoute(r);
    if (!flying || mission->clock != ClockMode::Lockstep) {
      applyRoute(r); // before the start (the world starts once every agent holds it), or realtime: at once
    }
    // Lock-step in flight: the world names the route each tick's command is flown on (syncInputs).
  }

  void holdRoute(const RouteData& r) {
    for (auto& h : routes) {
      if (h.version == r.version) {
        h = r;
        return;
      }
    }
    routes.push_back(r);
    constexpr std::size_t kRoutesHeld = 8;
    if (routes.size() > kRoutesHeld) {
      routes.erase(routes.begin());
    }
  }

  const RouteData* heldRoute(std::uint32_t version) const {
    for (const auto& h : routes) {
      if (h.version == version) {
        return &h;
      }
    }
    return nullptr;
  }

  void onPicture(const SwarmPicture& p) {
    if (replaces(p, picture)) {
      picture = p;
    }
  }

  /// Lock-step: what the pending tick still waits for besides the barrier (the named threat
  /// picture and route), or empty.
  std::string missingInputs() const {
    if (mission->clock != ClockMode::Lockstep) {
      return {};
    }
    if (named_picture != 0 && !(picture && picture->run_id == run_id && picture->version >= named_picture)) {
      return "threat picture " + std::to_string(named_picture);
    }
    if (named_route != 0 && named_route != route_version && heldRoute(named_route) == nullptr) {
      return fmt::format("route {:#010x}", named_route);
    }
    return {};
  }

  /// The behaviour's threats and route for the command of time `at`: the newest picture of this run
  /// (its threats where they are at `at`), and in lock-step the route the world named.
  void syncInputs(double at) {
    if (picture && picture->run_id == run_id && behavior.setPicture(*picture, at)) {
      s.log->info("UAV {}: threat picture {} ({}), {} threats", id, picture->version, picture->reason,
                  picture->threats.size());
    }
    if (mission->clock == ClockMode::Lockstep && named_route != 0 && named_route != route_version) {
      if (const RouteData* r = heldRoute(named_route)) {
        applyRoute(*r);
      }
    }
  }

  void sendRequest() {
    swarmnet_msg_SlotRequest q{};
    q.agent_nonce = nonce;
    q.requested_id = id != 0 ? id : requested_id;
    q.attempt = attempt;
    q.route_version = mission ? route_version : 0;
    q.process_nonce = s.process_nonce;
    s.w_req.write(q);
  }

  void onMission(const std::shared_ptr<const Scenario>& m, std::uint64_t mission_run_id) {
    if (mission_run_id == run_id) {
      return;
    }
    offered = m;
    offered_run_id = mission_run_id;
  }

  void onGrant(const swarmnet_msg_SlotGrant& g, double lease_s) {
    if (g.granted) {
      if (id != g.id || grant_run_id != g.run_id) {
        s.log->info("UAV {} granted by the world (run {:#018x}) to agent {:#018x}", g.id, g.run_id, nonce);
      }
      id = g.id;
      grant_run_id = g.run_id;
      first_refusal.reset();
      s.onGranted(*this);
      return;
    }
    const std::string reason = g.reason != nullptr ? g.reason : "refused";
    const bool held = g.refusal == swarmnet_msg_SLOT_HELD; // the code decides, not the text
    if (held && requested_id != 0) {
      // The holder may be a killed agent whose lease has not run out yet: ask again for a while.
      const auto now = Clock::now();
      if (!first_refusal) {
        first_refusal = now;
        s.log->warn("{}; asking again until the holder's lease runs out", reason);
      }
      const auto patience = std::chrono::duration<double>(2.0 * lease_s + 2.0);
      if (now - *first_refusal > patience) {
        refusal = reason;
      }
      return;
    }
    refusal = reason;
  }

  /// Flies the offered mission once the world that published it has granted a slot.
  void maybeStart() {
    if (!offered || id == 0 || grant_run_id != offered_run_id || offered_run_id == run_id) {
      return;
    }
    if (id > offered->uavs.size()) {
      // A grant checked before its mission came (checkSlotGrant with the count unknown), for a UAV
      // the mission does not have: not this agent's to fly; it asks again.
      s.dropped.drop("slot grant of UAV " + std::to_string(id) + ", which the mission (UAVs 1.." +
                     std::to_string(offered->uavs.size()) + ") does not have");
      id = 0;
      grant_run_id = 0;
      return;
    }
    mission = std::move(offered);
    offered.reset();
    run_id = offered_run_id;
    radio = mission->comms == CommsMode::Radio;
    s.setComms(mission->comms);
    heard.start(id, mission->radio.hold_ticks, mission->world.dt);
    frame_pending = false;
    behavior = SwarmBehavior();
    behavior.setParams(mission->behavior);
    behavior.setThreats(mission->threats);
    behavior.setTarget(mission->target);
    behavior.setArrival(mission->world.target_radius, mission->uavs.size());
    route_version = 0;
    routes.clear();
    named_picture = 0;
    named_route = 0;
    flying = false;
    finished = false;
    barrier.start(run_id, id, mission->clock); // no own state, no neighbours' states (the status is kept)
    state_tick = 0;
    peer_tick.assign(mission->uavs.size(), 0);
    last_commanded = -1;
    position = mission->uavs[id - 1];
    velocity = Vec2::Zero();
    t = 0.0;
    world_gone_logged = false;
    cells.emplace(interest::reach(mission->behavior, mission->world.dt));
    near.radius = interest::filterRadius(mission->behavior, mission->world.dt);
    near.set(position);
    if (cell) {
      detachCell(*cell);
      cell.reset();
    }
    moveTo(position);
    s.log->info("mission '{}' (run {:#018x}): UAV {} of {}, start ({:.1f}, {:.1f})", mission->name, run_id, id,
                mission->uavs.size(), position.x(), position.y());
    if (pending_route && pending_route->run_id == run_id) {
      onRoute(*pending_route);
    }
    pending_route.reset();
    if (early_world && early_world->id == id) {
      onWorldState(*early_world);
    }
    early_world.reset();
  }

  void onStatus(const swarmnet_msg_SwarmStatus& m, const std::vector<std::uint32_t>& active) {
    // Kept even before the start (it may come before the grant); used only for its own run.
    if (mission && m.run_id == run_id && m.phase == swarmnet_msg_RUN_FINISHED) {
      finished = true;
    }
    if (m.phase != swarmnet_msg_RUN_RUNNING) {
      // Only a running world's status says who flies a tick: one from before the start has tick 0
      // and no UAV active, and taken for tick 0's it would let a UAV answer tick 0 alone.
      return;
    }
    barrier.onStatus(m.run_id, m.tick, active);
  }

  void onStatusGone() {
    if (mission && flying && !finished) {
      worldGone();
    }
  }

  /// An instance of UAV `uav` of a world topic is no longer alive. Only the world's own writer
  /// (`world`, of the newest valid sample) can say the world is gone (its liveliness lost, or it
  /// left); a dispose from any other writer is a rogue sample.
  void onInstanceChange(std::uint32_t uav, const dds_sample_info_t& info, dds_instance_handle_t world, const char* what) {
    if (info.instance_state == DDS_IST_ALIVE || !mission || !flying || finished || uav != id) {
      return;
    }
    if (info.publication_handle != 0 && world != 0 && info.publication_handle != world) {
      dropSample(std::string(what) + ": a dispose of UAV " + std::to_string(uav) + " from a writer that is not the world's");
    } else {
      worldGone();
    }
  }

  /// A sample of one of the world's per-UAV topics (its state, or its radio frame), handed over by
  /// id: an instance change may say the world is gone; a valid one is checked by `check(m, why)`
  /// (a drop with the reason otherwise), its writer noted as the world's, then given to `take(m)`.
  template <typename M, typename Check, typename Take>
  void onWorldTopic(const M& m, const dds_sample_info_t& info, dds_instance_handle_t& writer, const char* what,
                    Check check, Take take) {
    if (!info.valid_data) {
      onInstanceChange(m.id, info, writer, what);
      return;
    }
    std::string why;
    if (!check(m, mission ? uavCount() : UINT32_MAX, mission ? mission->behavior.max_speed : 1e300, &why)) {
      dropSample(std::string(what) + ": " + why);
      return;
    }
    writer = info.publication_handle;
    take(m);
  }

  /// The world's state of this UAV (comms direct).
  void onWorldSample(const swarmnet_msg_WorldUavState& m, const dds_sample_info_t& info) {
    onWorldTopic(m, info, world_writer, "world state", checkWorldState, [this](const auto& s) { onWorldState(fromMsg(s)); });
  }

  /// A radio frame of this UAV (comms radio): its fix and what it heard.
  void onFrameSample(const swarmnet_msg_RadioFrame& m, const dds_sample_info_t& info) {
    onWorldTopic(m, info, frame_writer, "radio frame", checkRadioFrame,
                 [this](const auto& f) { onFrame(fromMsg(f), heardOf(f)); });
  }

  /// A (checked) frame: the own fix as a world state, the heard states into the table.
  void onFrame(const WorldState& w, const std::vector<HeardTable::Heard>& h) {
    if (!mission || !radio) {
      return; // before the start: the world offers the tick again until answered
    }
    if (w.id != id || w.run_id != run_id) {
      return;
    }
    if (w.run_finished) {
      finished = true; // the world's last frame: under comms radio no status says so
      return;
    }
    if (w.status != swarmnet_msg_UAV_ACTIVE && w.status != swarmnet_msg_UAV_ARRIVED) {
      return;
    }
    if (static_cast<std::int64_t>(w.tick) > last_commanded && !heard.onFrame(w.tick, h)) {
      dropSample("radio frame for tick " + std::to_string(w.tick) + " not after the newest (" + std::to_string(heard.tick()) + ")");
      return;
    }
    onWorldState(w);
  }

  void poll() {
    if (cell && cell->r) {
      s.peer_samples += cell->r->take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          if (info.instance_state != DDS_IST_ALIVE) {
            barrier.onPeerGone(m.id); // its agent is gone (or left these cells): its state is no longer used
          }
          return;
        }
        onPeerState(m);
      });
    }
  }

  void onWorldState(const WorldState& m) {
    if (!mission) {
      early_world = m; // the first state can come before the mission: kept for the start
      return;
    }
    if (m.id != id || (m.status != swarmnet_msg_UAV_ACTIVE && m.status != swarmnet_msg_UAV_ARRIVED)) {
      return; // not (or no longer) flying: e.g. the last state of a UAV that was lost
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
    position = m.position;
    velocity = m.velocity;
    t = m.t;
    named_picture = m.picture_version;
    named_route = m.route_version;
    if (radio) {
      frame_pending = true; // the frame brought the neighbours: the command can be computed now
    } else {
      barrier.onOwnState({m.tick, position, velocity}, m.reach);
    }
    state_tick = m.tick;
    worldBack();
    if (!flying) {
      s.log->info("flying from tick {}", m.tick);
    }
    flying = true;
    near.set(position);
    moveTo(position);
    publishState();
  }

  /// A neighbour's state from the process's shared reader, checked there (`bad`: why it is not
  /// sound, or empty): what this UAV's own filter would take.
  void onSharedPeerState(const swarmnet_msg_UavState& m, const std::string& bad) {
    if (mission && (!s.filter || NearFilter::accept(&m, &near))) {
      onPeerState(m, &bad);
    }
  }

  /// `bad`: the check's verdict when the caller made it already.
  void onPeerState(const swarmnet_msg_UavState& m, const std::string* bad = nullptr) {
    if (m.id == id || !mission) {
      return;
    }
    std::string why;
    if (bad != nullptr ? !bad->empty() : !checkUavState(m, uavCount(), mission->behavior.max_speed, &why)) {
      dropSample("neighbour state: " + (bad != nullptr ? *bad : why));
      return;
    }
    if (m.run_id != run_id || m.phase != swarmnet_msg_AGENT_FLYING) {
      return;
    }
    if (m.id >= 1 && m.id <= peer_tick.size()) {
      std::uint64_t& last = peer_tick[m.id - 1];
      if (m.tick > last) {
        if (last != 0 && m.tick - last - 1 <= 2) {
          s.peer_missed += m.tick - last - 1;
        }
        last = m.tick;
        ++s.peer_heard;
      }
    }
    if (const auto older = barrier.onPeerState(m.id, {m.tick, {m.x, m.y}, {m.vx, m.vy}})) {
      dropSample("neighbour state: " + *older);
    }
  }

  void publishState() {
    if (!cell && !s.io) {
      return;
    }
    swarmnet_msg_UavState st{};
    st.id = id;
    st.agent_nonce = nonce;
    st.run_id = run_id;
    st.tick = state_tick;
    st.t = t;
    st.x = position.x();
    st.y = position.y();
    st.vx = velocity.x();
    st.vy = velocity.y();
    st.phase = flying ? swarmnet_msg_AGENT_FLYING : swarmnet_msg_AGENT_WAITING;
    st.route_version = route_version;
    (s.io ? s.io->w : cell->w).write(st);
  }

  /// Computes and sends the command for the pending own state's tick when the barrier says its
  /// inputs are complete.
  void maybeCommand() {
    if (!flying || finished) {
      return;
    }
    if (radio) {
      if (!frame_pending) {
        return;
      }
      const std::uint64_t k = state_tick;
      if (const std::string missing = missingInputs(); !missing.empty()) {
        noteWaiting(k, missing);
        return;
      }
      sendCommand(k, heard.neighbours());
      frame_pending = false;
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
    if (const std::string missing = missingInputs(); !missing.empty()) {
      noteWaiting(k, missing);
      return;
    }
    sendCommand(k, a.neighbours);
    barrier.clearOwnState();
  }

  /// The behaviour's command for tick k from these neighbours, sent.
  void sendCommand(std::uint64_t k, const std::vector<Neighbour>& neighbours) {
    syncInputs(t);
    const BehaviorTerms terms = behavior.update(id, Kinematics{position, velocity}, neighbours);
    swarmnet_msg_SteeringCommand c{};
    c.id = id;
    c.agent_nonce = nonce;
    c.run_id = run_id;
    c.tick = k;
    c.ax = terms.acceleration.x();
    c.ay = terms.acceleration.y();
    c.picture_version = behavior.pictureVersion();
    c.route_version = route_version;
    s.w_cmd.write(c);
    ++commands;
    last_cmd = c;
    last_cmd_time = Clock::now();
    last_commanded = static_cast<std::int64_t>(k);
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
      s.log->warn("UAV {}: tick {} has waited {:.1f} s for {}", id, k,
                  std::chrono::duration<double>(now - waiting_since).count(), what);
      waiting_since = now;
    }
  }

  /// Lock-step watchdog: if the world has not moved on for a while, send the last command again
  /// (harmless when the world had it). Only the command: it goes to the world alone, while this
  /// UAV's state goes to every neighbour, who all have it (reliable, transient-local); with
  /// hundreds of agents stalled behind one slow neighbour, re-sent states were a storm that kept
  /// the slow one slow. The world asks for a state again itself (it re-offers a stalled tick).
  void resendIfStalled() {
    if (!flying || finished || last_commanded < 0 || barrier.pendingTick() || frame_pending ||
        mission->clock != ClockMode::Lockstep) {
      return;
    }
    const auto now = Clock::now();
    if (now - last_cmd_time > std::chrono::seconds(2)) {
      s.w_cmd.write(last_cmd);
      last_cmd_time = now;
    }
  }

  /// The last command and this UAV's state, again.
  void resendLast() {
    s.w_cmd.write(last_cmd);
    publishState();
  }

  /// A sample of the world's arrived: if it had been taken for gone, say it is back.
  void worldBack() {
    if (world_gone_logged) {
      s.log->info("the world is back (run {:#018x})", run_id);
      world_gone_logged = false;
    }
  }

  /// The world is gone mid-run (its writers lost their liveliness): hold still (no command: the
  /// airframe is the world's), say so once, and fly on when it comes back (a healed partition:
  /// the same run) or when a new world publishes a new mission (a new run).
  void worldGone() {
    if (!world_gone_logged) {
      s.log->warn("the world is gone (run {:#018x}): holding still until it is back or a world starts a new run", run_id);
      world_gone_logged = true;
    }
    flying = false;
    barrier.clearOwnState();
    frame_pending = false;
  }
};

struct AgentApp::Impl {
  Impl(AgentOptions o, std::shared_ptr<spdlog::logger> l)
      : opt(std::move(o)),
        sh(opt, std::move(l)),
        r_mission(sh.pp, sh.topics.mission(), qos::mission()),
        r_route(sh.pp, sh.topics.route(), qos::route()),
        r_grant(sh.own, sh.topics.slot_grant(), qos::grant()), // this process's grants only
        r_picture(sh.pp, sh.topics.picture(), qos::picture()),
        c_mission(r_mission.get()),
        c_route(r_route.get()),
        c_grant(r_grant.get()),
        c_picture(r_picture.get()) {
    sh.ws.attach(sh.g_stop.get(), kStop);
    for (auto e : {c_mission.get(), c_route.get(), c_grant.get(), c_picture.get()}) {
      sh.ws.attach(e, kData);
    }
    const std::vector<std::uint32_t> wanted = opt.ids.empty() ? std::vector<std::uint32_t>{opt.id} : opt.ids;
    for (const std::uint32_t w : wanted) {
      pilots.push_back(std::make_unique<Pilot>(sh, w));
    }
    if (wanted.front() != 0) {
      sh.world_ids.lo = *std::min_element(wanted.begin(), wanted.end());
      sh.world_ids.hi = *std::max_element(wanted.begin(), wanted.end());
    }
    // The radio frames' reader from the start (its partition is this process's): matched before the
    // first grant. The world's states and the neighbours' are read only under comms direct
    // (Shared::setComms, once the mission says so).
    sh.radio = std::make_unique<Shared::RadioIn>(sh); // its samples come through on_frames (run)
    sh.on_granted = [this](Pilot& p) { granted(p); };
  }

  /// A slot granted: its UAV's world state may have come already.
  void granted(Pilot& p) {
    if (pilots.size() == 1) {
      sh.world_ids.lo = p.id; // an auto slot: now the one id is known
      sh.world_ids.hi = p.id;
    }
    by_id.clear();
    for (const auto& q : pilots) {
      if (q->id != 0) {
        by_id[q->id] = q.get();
      }
    }
    if (const auto it = sh.unclaimed.find(p.id); it != sh.unclaimed.end()) {
      const auto [m, info] = it->second;
      sh.unclaimed.erase(it);
      p.onWorldSample(m, info);
    }
    if (const auto it = sh.unclaimed_frames.find(p.id); it != sh.unclaimed_frames.end()) {
      const auto kept = std::move(it->second);
      sh.unclaimed_frames.erase(it);
      p.onFrame(kept.first, kept.second);
    }
  }
  std::map<std::uint32_t, Pilot*> by_id;
  ~Impl() {
    on_frames.reset(); // first: it reads the pilots
    pilots.clear(); // their readers first (filters read the pilots)
    if (sh.io && sh.io->c) {
      sh.ws.detach(sh.io->c->get());
    }
    if (sh.world) {
      sh.ws.detach(sh.world->c.get());
    }
    if (sh.status_in) {
      sh.ws.detach(sh.status_in->c.get());
    }
  }

  AgentOptions opt;
  Shared sh;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_SlotGrant> r_grant;
  dds::Reader<swarmnet_msg_ThreatPicture> r_picture;
  dds::ReadCondition c_mission, c_route, c_grant, c_picture;
  std::vector<std::unique_ptr<Pilot>> pilots;

  void poll() {
    r_mission.take([&](const swarmnet_msg_Mission& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      bool wanted = false;
      for (const auto& p : pilots) {
        wanted = wanted || m.run_id != p->run_id;
      }
      if (!wanted) {
        return;
      }
      try {
        auto sc = std::make_shared<const Scenario>(scenarioFromMission(m));
        for (const auto& p : pilots) {
          p->onMission(sc, m.run_id);
        }
      } catch (const ScenarioError& e) {
        sh.dropped.drop(std::string("mission: ") + e.what());
      }
    });
    r_grant.take([&](const swarmnet_msg_SlotGrant& g, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      for (const auto& p : pilots) {
        if (g.agent_nonce != p->nonce) {
          continue;
        }
        // A grant is checked against the mission of its run when this agent has it (else any id >= 1:
        // maybeStart checks the id against the mission before it flies it).
        const std::uint32_t n = p->offered && p->offered_run_id == g.run_id ? static_cast<std::uint32_t>(p->offered->uavs.size())
                                : p->mission && p->run_id == g.run_id    ? static_cast<std::uint32_t>(p->mission->uavs.size())
                                                                         : UINT32_MAX;
        if (std::string why; !checkSlotGrant(g, n, &why)) {
          sh.dropped.drop(why);
          continue;
        }
        p->onGrant(g, opt.lease_s);
      }
    });
    for (const auto& p : pilots) {
      p->maybeStart(); // before the states: the world may grant and send the first state together
    }
    r_route.take([&](const swarmnet_msg_Route& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      std::string why;
      auto r = routeFromMsg(m, &why);
      if (!r) {
        sh.dropped.drop("route: " + why);
        return;
      }
      for (const auto& p : pilots) {
        p->onRoute(*r);
      }
    });
    r_picture.take([&](const swarmnet_msg_ThreatPicture& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      std::string why;
      auto pic = pictureFromMsg(m, kMaxPictureThreats, &why);
      if (!pic) {
        sh.dropped.drop("threat picture: " + why);
        return;
      }
      for (const auto& p : pilots) {
        p->onPicture(*pic);
      }
    });
    if (sh.status_in) {
      sh.status_samples += sh.status_in->r.take([&](const swarmnet_msg_SwarmStatus& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          if (info.instance_state != DDS_IST_ALIVE) {
            for (const auto& p : pilots) {
              p->onStatusGone();
            }
          }
          return;
        }
        const std::vector<std::uint32_t> active(m.active_ids._buffer, m.active_ids._buffer + m.active_ids._length);
        for (const auto& p : pilots) {
          p->onStatus(m, active);
        }
      });
    }
    if (sh.world) {
      sh.world_samples += sh.world->r.take([&](const swarmnet_msg_WorldUavState& m, const dds_sample_info_t& info) {
        if (const auto it = by_id.find(m.id); it != by_id.end()) {
          it->second->onWorldSample(m, info);
        } else if (info.valid_data) {
          swarmnet_msg_WorldUavState kept = m;
          kept.reach_ids = {0, 0, nullptr, false}; // the sample is a loan: the list is not kept
          sh.unclaimed[m.id] = {kept, info};
        }
      });
    }
    takeFrames();
    for (const auto& p : pilots) {
      p->poll();
    }
    if (sh.io && sh.io->r) {
      std::string bad;
      sh.peer_samples += sh.io->r->take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
        bad.clear();
        const Scenario* ms = nullptr; // one mission for all: the process's
        for (const auto& p : pilots) {
          if (p->mission) {
            ms = p->mission.get();
            break;
          }
        }
        if (info.valid_data && ms != nullptr &&
            !checkUavState(m, static_cast<std::uint32_t>(ms->uavs.size()), ms->behavior.max_speed, &bad) && bad.empty()) {
          bad = "not sound";
        }
        for (const auto& p : pilots) {
          if (!info.valid_data) {
            if (info.instance_state != DDS_IST_ALIVE) {
              p->barrier.onPeerGone(m.id);
            }
          } else {
            p->onSharedPeerState(m, bad);
          }
        }
      });
    }
  }

  /// The radio frames (comms radio). Runs on Cyclone's receive thread as they come (on_frames,
  /// under `mu`), and in poll: a lock-step tick's command leaves from the thread that received the
  /// frame, with no wake-up of the agent's thread between (dds::OnDataAvailable).
  void takeFrames() {
    sh.frame_samples += sh.radio->r.take([&](const swarmnet_msg_RadioFrame& m, const dds_sample_info_t& info) {
      if (const auto it = by_id.find(m.id); it != by_id.end()) {
        it->second->onFrameSample(m, info);
      } else if (info.valid_data) {
        std::string why;
        if (checkRadioFrame(m, UINT32_MAX, 1e300, &why)) {
          sh.unclaimed_frames[m.id] = {fromMsg(m), heardOf(m)}; // copied: the sample is a loan
        } else {
          sh.dropped.drop("radio frame: " + why);
        }
      }
    });
  }

  /// on_frames: the frames, then the commands they complete. Sent now, or (K UAVs in the process,
  /// whose commands go out in batches) once every flying UAV of the process has answered the newest
  /// tick: Cyclone calls this for each frame, and a batch a frame would be K packets, not a few.
  void onFrames() {
    takeFrames();
    std::uint64_t newest = 0;
    for (const auto& p : pilots) {
      p->maybeCommand();
      newest = std::max(newest, p->state_tick);
    }
    for (const auto& p : pilots) {
      if (p->flying && !p->finished && p->last_commanded < static_cast<std::int64_t>(newest)) {
        return; // the main loop flushes too, should a frame never come
      }
    }
    sh.flush();
  }

  std::string describe() const {
    if (pilots.size() == 1) {
      const auto& p = *pilots.front();
      return p.requested_id != 0 ? "UAV " + std::to_string(p.requested_id) : "any free UAV slot";
    }
    return std::to_string(pilots.size()) + " UAVs";
  }

  int run(ShutdownSignal& shutdown) {
    const auto hook = shutdown.onSignal([this](int) {
      try {
        sh.g_stop.set(true);
      } catch (...) {
      }
    });
    std::unique_lock<std::mutex> lock(mu); // released only while the agent waits
    on_frames.emplace(sh.radio->r.get(), mu, [this] { onFrames(); },
                      [this](const std::exception& e) { sh.log->error("taking the radio frames: {}", e.what()); });
    sh.log->info("agent up on domain {}, asking the world for {}", opt.dds.domain_id, describe());
    auto next_request = Clock::now();
    auto next_assert = Clock::now();
    auto next_wait_log = Clock::now() + std::chrono::seconds(5);
    const auto t_start = Clock::now();
    int rc = 0;
    while (!shutdown.requested()) {
      sh.ws.wait(DDS_MSECS(100), lock);
      poll();
      bool refused = false;
      for (const auto& p : pilots) {
        if (!p->refusal.empty()) {
          sh.log->error("the world refused a UAV slot: {}", p->refusal);
          refused = true;
        }
      }
      if (refused) {
        rc = kRefused;
        break;
      }
      bool all_finished = true;
      bool any_waiting_mission = false;
      bool any_without_slot = false;
      const auto now = Clock::now();
      const bool request_now = now >= next_request;
      bool any_refused_once = false;
      for (const auto& p : pilots) {
        p->maybeStart();
        p->maybeCommand();
        p->resendIfStalled();
        if (request_now) {
          // A heartbeat, and how a world that (re)starts or a healed partition learns of this agent.
          if (p->first_refusal) {
            ++p->attempt;
            any_refused_once = true;
          }
          p->sendRequest();
        }
        all_finished = all_finished && p->finished;
        any_waiting_mission = any_waiting_mission || !p->mission;
        any_without_slot = any_without_slot || p->id == 0;
      }
      sh.flush();
      if (now >= next_assert) {
        // MANUAL_BY_TOPIC liveliness (qos::commandWriter): the world takes a silent agent for gone.
        sh.w_cmd.assertLiveliness();
        sh.w_req.assertLiveliness();
        next_assert = now + std::chrono::nanoseconds(qos::livelinessAssertPeriod(sh.lease));
      }
      if (request_now) {
        next_request = now + (any_refused_once ? std::chrono::milliseconds(500) : std::chrono::seconds(1));
      }
      if (any_waiting_mission && now >= next_wait_log) {
        sh.log->info("waiting for {}", any_without_slot ? "a world to grant a UAV slot" : "the world's mission");
        next_wait_log = now + std::chrono::seconds(5);
      }
      if (all_finished) {
        sh.log->info("run finished");
        logSamples(t_start);
        if (!opt.persist) {
          return 0;
        }
        for (const auto& p : pilots) {
          p->mission.reset();
          p->flying = false;
          p->finished = false;
        }
      }
    }
    if (rc == 0) {
      sh.log->info("stopping on signal {}", shutdown.signal());
    }
    logSamples(t_start);
    return rc;
  }

  /// The lock of the agent's state: the agent's thread holds it except while it waits, and the
  /// frames' listener takes it.
  std::mutex mu;
  std::optional<dds::OnDataAvailable> on_frames; ///< removed first (~Impl), before what it touches

  /// What this process took from DDS, for bench/scale.sh.
  void logSamples(Clock::time_point since) {
    std::uint64_t ticks = 0;
    for (const auto& p : pilots) {
      ticks = std::max(ticks, p->commands);
    }
    sh.log->info("samples taken: peers {}, world {}, radio frames {}, status {} over {} ticks ({} UAVs, {:.2f} s)",
                 sh.peer_samples, sh.world_samples, sh.frame_samples, sh.status_samples, ticks, pilots.size(),
                 std::chrono::duration<double>(Clock::now() - since).count());
    sh.log->info("neighbour states missed: {} of {} (gaps of one or two ticks)", sh.peer_missed,
                 sh.peer_missed + sh.peer_heard);
  }
};

AgentApp::AgentApp(AgentOptions options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(log))) {}
AgentApp::~AgentApp() = default;
int AgentApp::run(ShutdownSignal& shutdown) { return impl_->run(shutdown); }

} // namespace swarmnet::agent
