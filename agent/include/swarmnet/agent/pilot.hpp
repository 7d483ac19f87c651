#pragma once
// Pilot: the protocol of one UAV's agent, without DDS. The glue (AgentApp) converts each sample
// it takes into the plain structs below, checked (convert.hpp) where the wire can lie, and hands
// it over; the pilot answers through its Port: slot requests, steering commands, its UAV's state,
// and where the UAV now is (the glue moves its cell partitions and content filter).
//
// What it decides:
//   - the slot: ask (with a heartbeat), take a grant, keep asking while a killed agent's lease
//     holds the wanted slot, give up on any other refusal;
//   - the mission: fly the newest one offered once the world that published it granted a slot;
//   - the route and the threat picture: hold the newest few routes by version; in lock-step fly
//     each tick on the picture and route the world names for it (so a replan switches every UAV
//     at the same tick), and wait for them if they have not come;
//   - the tick: when the command of a tick may be computed (TickBarrier under comms direct, the
//     radio frame under comms radio), and the command;
//   - the world: gone (its instance disposed or its liveliness lost: hold still), back (a sample of
//     it again), re-offering a tick (answer it again), a stalled lock-step (resend the command).
//
// Time comes in as `now`: the unit tests drive it without sleeps.
#include "swarmnet/agent/behaviors.hpp"
#include "swarmnet/agent/heard_table.hpp"
#include "swarmnet/agent/steering.hpp"
#include "swarmnet/agent/tick_barrier.hpp"
#include "swarmnet/geometry.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/route_data.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::agent {

using Clock = std::chrono::steady_clock;

/// The world's fix of one UAV for a tick: a WorldUavState (comms direct) or a RadioFrame's own part
/// (comms radio).
struct WorldFix {
  std::uint32_t id = 0;
  std::uint64_t run_id = 0;
  std::uint64_t tick = 0;
  double t = 0.0;                    ///< [s] simulated time of the tick
  Vec2 position = Vec2::Zero();      ///< [m]
  Vec2 velocity = Vec2::Zero();      ///< [m/s]
  bool in_flight = false;            ///< the world flies it (active or arrived), not waiting or lost
  std::vector<std::uint32_t> reach;  ///< comms direct: the UAVs within reach whose states the tick waits for
  std::uint32_t picture_version = 0; ///< the threat picture to fly this tick on (0: the newest held)
  std::uint32_t route_version = 0;   ///< the route to fly this tick on (0: the newest held)
  bool run_finished = false;         ///< radio frames: the world's last frame of the run
};

/// What DDS says of a sample besides its data.
struct SampleMeta {
  bool valid = true;        ///< it carries data (else: an instance change)
  bool alive = true;        ///< its instance is alive (else: disposed, or no writer left)
  std::uint64_t writer = 0; ///< the writer's instance handle (0: unknown)
};

/// The world's answer to a slot request of this agent (checked: checkSlotGrant).
struct Grant {
  bool granted = false;
  std::uint32_t id = 0;
  std::uint64_t run_id = 0;
  bool held = false;  ///< refused because a live agent holds the slot (the code decides, not the text)
  std::string reason; ///< a refusal's reason (the world's, or "refused" when it gave none)
};

/// A neighbour's own state (comms direct), checked (checkUavState).
struct PeerState {
  std::uint32_t id = 0;
  std::uint64_t run_id = 0;
  std::uint64_t tick = 0;
  Vec2 position = Vec2::Zero(); ///< [m]
  Vec2 velocity = Vec2::Zero(); ///< [m/s]
  bool flying = false;          ///< its agent flies it (phase AGENT_FLYING)
};

/// The world's swarm status (comms direct).
struct StatusUpdate {
  enum class Phase { Waiting, Running, Finished };
  std::uint64_t run_id = 0;
  std::uint64_t tick = 0;
  Phase phase = Phase::Waiting;
  std::vector<std::uint32_t> active; ///< the UAVs flying this tick
};

struct SlotRequestOut {
  std::uint64_t agent_nonce = 0;
  std::uint32_t requested_id = 0; ///< 0: any free slot
  std::uint32_t attempt = 0;
  std::uint32_t route_version = 0; ///< the route held (0: none, or no mission yet)
};

struct CommandOut {
  std::uint32_t id = 0;
  std::uint64_t agent_nonce = 0;
  std::uint64_t run_id = 0;
  std::uint64_t tick = 0;
  Vec2 acceleration = Vec2::Zero(); ///< [m/s^2]
  std::uint32_t picture_version = 0;
  std::uint32_t route_version = 0;
  SafetyNote safety; ///< what the safety filter did to it
};

struct StateOut {
  std::uint32_t id = 0;
  std::uint64_t agent_nonce = 0;
  std::uint64_t run_id = 0;
  std::uint64_t tick = 0;
  double t = 0.0;               ///< [s]
  Vec2 position = Vec2::Zero(); ///< [m]
  Vec2 velocity = Vec2::Zero(); ///< [m/s]
  bool flying = false;
  std::uint32_t route_version = 0;
};

class Pilot {
 public:
  /// What the pilot asks of its glue.
  class Port {
   public:
    virtual ~Port() = default;
    virtual void sendRequest(const SlotRequestOut& r) = 0;
    virtual void sendCommand(const CommandOut& c) = 0;
    virtual void publishState(const StateOut& s) = 0;
    /// A mission starts, its UAV at `start`: the readers and the filter follow its comms and reach.
    virtual void startMission(const Scenario& mission, const Vec2& start) = 0;
    /// The UAV is at `p` (a new fix).
    virtual void moveTo(const Vec2& p) = 0;
    /// A slot was granted (the glue may hold samples of its UAV that came first).
    virtual void granted() = 0;
  };

  Pilot(Port& port, DroppedSamples& dropped, std::shared_ptr<spdlog::logger> log, std::uint64_t nonce,
        std::uint32_t requested_id);

  // Slot
  /// The slot request, now (the heartbeat: how a world that (re)starts learns of this agent).
  void sendRequest();
  /// The heartbeat's round: a refused agent counts its attempts. True when it was refused once.
  bool heartbeat();
  void onGrant(const Grant& g, double lease_s, Clock::time_point now);

  // Mission, route, picture
  void onMission(const std::shared_ptr<const Scenario>& m, std::uint64_t mission_run_id);
  /// Flies the offered mission once the world that published it has granted a slot.
  void maybeStart();
  void onRoute(const RouteData& r);
  void onPicture(const SwarmPicture& p);

  // The world
  void onStatus(const StatusUpdate& s);
  /// The status's instance is gone (the world's writer left or lost its liveliness).
  void onStatusGone();
  /// A per-UAV sample of the world (its state, or its radio frame) that is not data: the world may
  /// be gone. `writer`: the world's writer of the topic (of the newest valid sample).
  void onInstanceChange(std::uint32_t uav, const SampleMeta& meta, std::uint64_t writer, const char* what);
  /// The world's state of this UAV (comms direct), checked.
  void onWorldState(const WorldFix& w);
  /// A radio frame of this UAV (comms radio), checked: its fix and what its radio heard.
  void onFrame(const WorldFix& w, const std::vector<HeardTable::Heard>& heard);
  /// A neighbour's state (comms direct), checked; `problem`: the check's verdict when not sound.
  void onPeerState(const PeerState& m, const std::string& problem = {});
  void onPeerGone(std::uint32_t id) { barrier_.onPeerGone(id); }

  // The tick
  /// Computes and sends the command of the pending tick when its inputs are complete.
  void maybeCommand(Clock::time_point now);
  /// Lock-step watchdog: the last command again when the world has not moved on for 2 s.
  void resendIfStalled(Clock::time_point now);
  /// After a run (persist): ready for the next mission.
  void endRun();

  // What the glue reads
  std::uint64_t nonce() const { return nonce_; }
  std::uint32_t requestedId() const { return requested_id_; }
  std::uint32_t id() const { return id_; }
  std::uint64_t runId() const { return run_id_; }
  const Scenario* mission() const { return mission_.get(); }
  /// The UAV count to check a grant of run `run_id` against (UINT32_MAX: no mission of that run held).
  std::uint32_t grantCheckCount(std::uint64_t run_id) const;
  /// The UAV count and speed limit to check the world's samples against (no mission: no limit).
  std::uint32_t uavCount() const;
  double maxSpeed() const;
  bool flying() const { return flying_; }
  bool finished() const { return finished_; }
  bool radio() const { return radio_; }
  const std::string& refusal() const { return refusal_; }
  std::uint64_t stateTick() const { return state_tick_; }
  std::int64_t lastCommanded() const { return last_commanded_; }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t peerMissed() const { return peer_missed_; }
  std::uint64_t peerHeard() const { return peer_heard_; }
  std::uint64_t& worldWriter() { return world_writer_; }
  std::uint64_t& frameWriter() { return frame_writer_; }

 private:
  std::string missingInputs() const;
  void syncInputs(double at);
  void applyRoute(const RouteData& r);
  void holdRoute(const RouteData& r);
  const RouteData* heldRoute(std::uint32_t version) const;
  void command(std::uint64_t k, const std::vector<Neighbour>& neighbours, Clock::time_point now);
  void noteWaiting(std::uint64_t k, const std::string& what, Clock::time_point now);
  void publishState();
  void resendLast();
  void worldBack();
  void worldGone();

  Port& port_;
  DroppedSamples& dropped_;
  std::shared_ptr<spdlog::logger> log_;
  // Slot
  std::uint64_t nonce_ = 0;        ///< this UAV's agent (one per UAV, also several in a process)
  std::uint32_t requested_id_ = 0; ///< 0: any free slot
  std::uint32_t attempt_ = 0;
  std::uint32_t id_ = 0;           ///< granted UAV id (0: none yet)
  std::uint64_t grant_run_id_ = 0; ///< run of the world that granted it
  std::optional<Clock::time_point> first_refusal_;
  std::string refusal_;            ///< set when the agent must give up
  bool world_gone_logged_ = false;
  std::uint64_t world_writer_ = 0; ///< the writer of this UAV's world states (the world's)
  std::uint64_t frame_writer_ = 0; ///< the world's writer of this UAV's frames
  // Mission
  std::shared_ptr<const Scenario> offered_; ///< newest mission seen, not yet flown
  std::uint64_t offered_run_id_ = 0;
  std::shared_ptr<const Scenario> mission_;
  std::uint64_t run_id_ = 0;
  Steering steering_; ///< the behaviours, then the safety filter
  std::uint32_t route_version_ = 0;        ///< the route the behaviour flies
  std::optional<RouteData> pending_route_; ///< a route seen before its mission
  /// The routes of this run held, by version (the newest few): in lock-step the world names the one
  /// to fly each tick (a replan: every UAV switches at the same tick).
  std::vector<RouteData> routes_;
  std::optional<SwarmPicture> picture_; ///< the newest threat picture (of any run: only this run's is used)
  std::uint32_t named_picture_ = 0;     ///< what the pending own state names (WorldFix)
  std::uint32_t named_route_ = 0;
  // Flight
  bool flying_ = false;
  /// Lock-step: when the command of a tick may be computed (status, neighbours' states, own state).
  TickBarrier barrier_;
  Vec2 position_ = Vec2::Zero();
  Vec2 velocity_ = Vec2::Zero();
  double t_ = 0.0;
  std::int64_t last_commanded_ = -1;
  std::uint64_t state_tick_ = 0;          ///< tick of the newest own world state
  std::vector<std::uint64_t> peer_tick_;  ///< [id - 1] newest tick heard of each neighbour (0: none)
  std::uint64_t waiting_tick_ = UINT64_MAX;
  Clock::time_point waiting_since_{};
  CommandOut last_cmd_{};
  Clock::time_point last_cmd_time_{};
  std::optional<WorldFix> early_world_; ///< the world state seen before the start
  // Comms radio
  bool radio_ = false;         ///< the mission's comms is radio: the frames carry the neighbours
  HeardTable heard_;           ///< what the radio frames said of the neighbours
  bool frame_pending_ = false; ///< the newest frame's tick waits for its command
  bool finished_ = false;
  std::uint64_t commands_ = 0;
  /// Neighbour states that did not come: a gap of one or two ticks in a neighbour's states heard
  /// on (a longer one is a neighbour out of range, whom the content filter keeps out).
  std::uint64_t peer_missed_ = 0;
  std::uint64_t peer_heard_ = 0;
};

} // namespace swarmnet::agent
