#include "swarmnet/agent/pilot.hpp"

#include <spdlog/fmt/fmt.h>

namespace swarmnet::agent {

Pilot::Pilot(Port& port, DroppedSamples& dropped, std::shared_ptr<spdlog::logger> log, std::uint64_t nonce,
             std::uint32_t requested_id)
    : port_(port), dropped_(dropped), log_(std::move(log)), nonce_(nonce), requested_id_(requested_id) {}

std::uint32_t Pilot::uavCount() const {
  return mission_ ? static_cast<std::uint32_t>(mission_->uavs.size()) : UINT32_MAX;
}

double Pilot::maxSpeed() const { return mission_ ? mission_->behavior.max_speed : 1e300; }

std::uint32_t Pilot::grantCheckCount(std::uint64_t run_id) const {
  // A grant is checked against the mission of its run when this agent has it (else any id >= 1:
  // maybeStart checks the id against the mission before it flies it).
  if (offered_ && offered_run_id_ == run_id) {
    return static_cast<std::uint32_t>(offered_->uavs.size());
  }
  if (mission_ && run_id_ == run_id) {
    return static_cast<std::uint32_t>(mission_->uavs.size());
  }
  return UINT32_MAX;
}

// ---------------------------------------------------------------------------------------------
// Slot

void Pilot::sendRequest() {
  SlotRequestOut q;
  q.agent_nonce = nonce_;
  q.requested_id = id_ != 0 ? id_ : requested_id_;
  q.attempt = attempt_;
  q.route_version = mission_ ? route_version_ : 0;
  port_.sendRequest(q);
}

bool Pilot::heartbeat() {
  const bool refused_once = first_refusal_.has_value();
  if (refused_once) {
    ++attempt_;
  }
  sendRequest();
  return refused_once;
}

void Pilot::onGrant(const Grant& g, double lease_s, Clock::time_point now) {
  if (g.granted) {
    if (id_ != g.id || grant_run_id_ != g.run_id) {
      log_->info("UAV {} granted by the world (run {:#018x}) to agent {:#018x}", g.id, g.run_id, nonce_);
    }
    id_ = g.id;
    grant_run_id_ = g.run_id;
    first_refusal_.reset();
    port_.granted();
    return;
  }
  const std::string& reason = g.reason;
  if (g.held && requested_id_ != 0) {
    // The holder may be a killed agent whose lease has not run out yet: ask again for a while.
    if (!first_refusal_) {
      first_refusal_ = now;
      log_->warn("{}; asking again until the holder's lease runs out", reason);
    }
    const auto patience = std::chrono::duration<double>(2.0 * lease_s + 2.0);
    if (now - *first_refusal_ > patience) {
      refusal_ = reason;
    }
    return;
  }
  refusal_ = reason;
}

// ---------------------------------------------------------------------------------------------
// Mission, route, picture

void Pilot::onMission(const std::shared_ptr<const Scenario>& m, std::uint64_t mission_run_id) {
  if (mission_run_id == run_id_) {
    return;
  }
  offered_ = m;
  offered_run_id_ = mission_run_id;
}

void Pilot::maybeStart() {
  if (!offered_ || id_ == 0 || grant_run_id_ != offered_run_id_ || offered_run_id_ == run_id_) {
    return;
  }
  if (id_ > offered_->uavs.size()) {
    // A grant checked before its mission came (checkSlotGrant with the count unknown), for a UAV
    // the mission does not have: not this agent's to fly; it asks again.
    dropped_.drop("slot grant of UAV " + std::to_string(id_) + ", which the mission (UAVs 1.." +
                  std::to_string(offered_->uavs.size()) + ") does not have");
    id_ = 0;
    grant_run_id_ = 0;
    return;
  }
  mission_ = std::move(offered_);
  offered_.reset();
  run_id_ = offered_run_id_;
  radio_ = mission_->comms == CommsMode::Radio;
  heard_.start(id_, mission_->radio.hold_ticks, mission_->world.dt);
  frame_pending_ = false;
  steering_.start(*mission_);
  route_version_ = 0;
  routes_.clear();
  named_picture_ = 0;
  named_route_ = 0;
  flying_ = false;
  finished_ = false;
  barrier_.start(run_id_, id_, mission_->clock); // no own state, no neighbours' states (the status is kept)
  state_tick_ = 0;
  peer_tick_.assign(mission_->uavs.size(), 0);
  last_commanded_ = -1;
  position_ = mission_->uavs[id_ - 1];
  velocity_ = Vec2::Zero();
  t_ = 0.0;
  world_gone_logged_ = false;
  port_.startMission(*mission_, position_);
  log_->info("mission '{}' (run {:#018x}): UAV {} of {}, start ({:.1f}, {:.1f})", mission_->name, run_id_, id_,
             mission_->uavs.size(), position_.x(), position_.y());
  if (pending_route_ && pending_route_->run_id == run_id_) {
    onRoute(*pending_route_);
  }
  pending_route_.reset();
  if (early_world_ && early_world_->id == id_) {
    onWorldState(*early_world_);
  }
  early_world_.reset();
}

void Pilot::applyRoute(const RouteData& r) {
  if (route_version_ == r.version) {
    return; // the same route again (a restarted planner): keep the progress along it
  }
  if (flying_) {
    steering_.behavior().switchRoute(r.waypoints, position_); // mid-flight (no planner at the start, or a replan)
  } else {
    steering_.behavior().setRoute(r.waypoints);
  }
  log_->info("route {:#010x}: {} waypoints, {:.1f} m", r.version, r.waypoints.size(), r.length);
  route_version_ = r.version;
  if (id_ != 0) {
    sendRequest(); // the world starts once every agent holds the route: say so now
  }
}

void Pilot::onRoute(const RouteData& r) {
  if (!mission_ || r.run_id != run_id_) {
    pending_route_ = r;
    return;
  }
  holdRoute(r);
  if (!flying_ || mission_->clock != ClockMode::Lockstep) {
    applyRoute(r); // before the start (the world starts once every agent holds it), or realtime: at once
  }
  // Lock-step in flight: the world names the route each tick's command is flown on (syncInputs).
}

void Pilot::holdRoute(const RouteData& r) {
  for (auto& h : routes_) {
    if (h.version == r.version) {
      h = r;
      return;
    }
  }
  routes_.push_back(r);
  constexpr std::size_t kRoutesHeld = 8;
  if (routes_.size() > kRoutesHeld) {
    routes_.erase(routes_.begin());
  }
}

const RouteData* Pilot::heldRoute(std::uint32_t version) const {
  for (const auto& h : routes_) {
    if (h.version == version) {
      return &h;
    }
  }
  return nullptr;
}

void Pilot::onPicture(const SwarmPicture& p) {
  if (replaces(p, picture_)) {
    picture_ = p;
  }
}

/// Lock-step: what the pending tick still waits for besides the barrier (the named threat picture
/// and route), or empty.
std::string Pilot::missingInputs() const {
  if (mission_->clock != ClockMode::Lockstep) {
    return {};
  }
  if (named_picture_ != 0 && !(picture_ && picture_->run_id == run_id_ && picture_->version >= named_picture_)) {
    return "threat picture " + std::to_string(named_picture_);
  }
  if (named_route_ != 0 && named_route_ != route_version_ && heldRoute(named_route_) == nullptr) {
    return fmt::format("route {:#010x}", named_route_);
  }
  return {};
}

/// The behaviour's threats and route for the command of time `at`: the newest picture of this run
/// (its threats where they are at `at`), and in lock-step the route the world named.
void Pilot::syncInputs(double at) {
  if (picture_ && picture_->run_id == run_id_ && steering_.behavior().setPicture(*picture_, at)) {
    log_->info("UAV {}: threat picture {} ({}), {} threats", id_, picture_->version, picture_->reason,
               picture_->threats.size());
  }
  if (mission_->clock == ClockMode::Lockstep && named_route_ != 0 && named_route_ != route_version_) {
    if (const RouteData* r = heldRoute(named_route_)) {
      applyRoute(*r);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The world

void Pilot::onStatus(const StatusUpdate& s) {
  // Kept even before the start (it may come before the grant); used only for its own run.
  if (mission_ && s.run_id == run_id_ && s.phase == StatusUpdate::Phase::Finished) {
    finished_ = true;
  }
  if (s.phase != StatusUpdate::Phase::Running) {
    // Only a running world's status says who flies a tick: one from before the start has tick 0
    // and no UAV active, and taken for tick 0's it would let a UAV answer tick 0 alone.
    return;
  }
  barrier_.onStatus(s.run_id, s.tick, s.active);
}

void Pilot::onStatusGone() {
  if (mission_ && flying_ && !finished_) {
    worldGone();
  }
}

void Pilot::onInstanceChange(std::uint32_t uav, const SampleMeta& meta, std::uint64_t writer, const char* what) {
  if (meta.alive || !mission_ || !flying_ || finished_ || uav != id_) {
    return;
  }
  // Only the world's own writer (of the newest valid sample) can say the world is gone (its
  // liveliness lost, or it left); a dispose from any other writer is a rogue sample.
  if (meta.writer != 0 && writer != 0 && meta.writer != writer) {
    dropped_.drop(std::string(what) + ": a dispose of UAV " + std::to_string(uav) + " from a writer that is not the world's");
  } else {
    worldGone();
  }
}

void Pilot::onFrame(const WorldFix& w, const std::vector<HeardTable::Heard>& heard) {
  if (!mission_ || !radio_) {
    return; // before the start: the world offers the tick again until answered
  }
  if (w.id != id_ || w.run_id != run_id_) {
    return;
  }
  if (w.run_finished) {
    finished_ = true; // the world's last frame: under comms radio no status says so
    return;
  }
  if (!w.in_flight) {
    return;
  }
  if (static_cast<std::int64_t>(w.tick) > last_commanded_ && !heard_.onFrame(w.tick, heard)) {
    dropped_.drop("radio frame for tick " + std::to_string(w.tick) + " not after the newest (" +
                  std::to_string(heard_.tick()) + ")");
    return;
  }
  onWorldState(w);
}

void Pilot::onWorldState(const WorldFix& m) {
  if (!mission_) {
    early_world_ = m; // the first state can come before the mission: kept for the start
    return;
  }
  if (m.id != id_ || !m.in_flight) {
    return; // not (or no longer) flying: e.g. the last state of a UAV that was lost
  }
  if (m.run_id != run_id_) {
    return;
  }
  if (static_cast<std::int64_t>(m.tick) == last_commanded_) {
    // The world offers the tick again: it did not get the command (or this agent took a lapsed
    // lease for the world's death). Answer again; the world is there.
    worldBack();
    flying_ = true;
    resendLast();
    return;
  }
  if (static_cast<std::int64_t>(m.tick) <= last_commanded_) {
    dropped_.drop("world state for tick " + std::to_string(m.tick) + " already answered");
    return;
  }
  position_ = m.position;
  velocity_ = m.velocity;
  t_ = m.t;
  named_picture_ = m.picture_version;
  named_route_ = m.route_version;
  if (radio_) {
    frame_pending_ = true; // the frame brought the neighbours: the command can be computed now
  } else {
    barrier_.onOwnState({m.tick, position_, velocity_}, m.reach);
  }
  state_tick_ = m.tick;
  worldBack();
  if (!flying_) {
    log_->info("flying from tick {}", m.tick);
  }
  flying_ = true;
  port_.moveTo(position_);
  publishState();
}

void Pilot::onPeerState(const PeerState& m, const std::string& problem) {
  if (m.id == id_ || !mission_) {
    return;
  }
  if (!problem.empty()) {
    dropped_.drop("neighbour state: " + problem);
    return;
  }
  if (m.run_id != run_id_ || !m.flying) {
    return;
  }
  if (m.id >= 1 && m.id <= peer_tick_.size()) {
    std::uint64_t& last = peer_tick_[m.id - 1];
    if (m.tick > last) {
      if (last != 0 && m.tick - last - 1 <= 2) {
        peer_missed_ += m.tick - last - 1;
      }
      last = m.tick;
      ++peer_heard_;
    }
  }
  if (const auto older = barrier_.onPeerState(m.id, {m.tick, m.position, m.velocity})) {
    dropped_.drop("neighbour state: " + *older);
  }
}

void Pilot::publishState() {
  port_.publishState(StateOut{id_, nonce_, run_id_, state_tick_, t_, position_, velocity_, flying_, route_version_});
}

// ---------------------------------------------------------------------------------------------
// The tick

void Pilot::maybeCommand(Clock::time_point now) {
  if (!flying_ || finished_) {
    return;
  }
  if (radio_) {
    if (!frame_pending_) {
      return;
    }
    const std::uint64_t k = state_tick_;
    if (const std::string missing = missingInputs(); !missing.empty()) {
      noteWaiting(k, missing, now);
      return;
    }
    command(k, heard_.neighbours(), now);
    frame_pending_ = false;
    return;
  }
  const TickBarrier::Answer a = barrier_.check();
  if (a.kind == TickBarrier::Answer::Kind::Idle) {
    return;
  }
  if (a.kind == TickBarrier::Answer::Kind::Waiting) {
    noteWaiting(a.tick, a.waiting_for, now);
    return;
  }
  const std::uint64_t k = a.tick;
  if (const std::string missing = missingInputs(); !missing.empty()) {
    noteWaiting(k, missing, now);
    return;
  }
  command(k, a.neighbours, now);
  barrier_.clearOwnState();
}

/// The behaviour's command for tick k from these neighbours, sent.
void Pilot::command(std::uint64_t k, const std::vector<Neighbour>& neighbours, Clock::time_point now) {
  syncInputs(t_);
  const Steering::Command s = steering_.command(id_, Kinematics{position_, velocity_}, neighbours);
  const CommandOut c{id_, nonce_, run_id_, k, s.acceleration, steering_.behavior().pictureVersion(), route_version_, s.safety};
  port_.sendCommand(c);
  ++commands_;
  last_cmd_ = c;
  last_cmd_time_ = now;
  last_commanded_ = static_cast<std::int64_t>(k);
}

/// Says (at most every 2 s) what a lock-step tick has been waiting for.
void Pilot::noteWaiting(std::uint64_t k, const std::string& what, Clock::time_point now) {
  if (waiting_tick_ != k) {
    waiting_tick_ = k;
    waiting_since_ = now;
    return;
  }
  if (now - waiting_since_ > std::chrono::seconds(2)) {
    log_->warn("UAV {}: tick {} has waited {:.1f} s for {}", id_, k,
               std::chrono::duration<double>(now - waiting_since_).count(), what);
    waiting_since_ = now;
  }
}

// Only the command: it goes to the world alone, while this UAV's state goes to every neighbour, who
// all have it (reliable, transient-local); with hundreds of agents stalled behind one slow
// neighbour, re-sent states were a storm that kept the slow one slow. The world asks for a state
// again itself (it re-offers a stalled tick).
void Pilot::resendIfStalled(Clock::time_point now) {
  if (!flying_ || finished_ || last_commanded_ < 0 || barrier_.pendingTick() || frame_pending_ ||
      mission_->clock != ClockMode::Lockstep) {
    return;
  }
  if (now - last_cmd_time_ > std::chrono::seconds(2)) {
    port_.sendCommand(last_cmd_);
    last_cmd_time_ = now;
  }
}

/// The last command and this UAV's state, again.
void Pilot::resendLast() {
  port_.sendCommand(last_cmd_);
  publishState();
}

/// A sample of the world's arrived: if it had been taken for gone, say it is back.
void Pilot::worldBack() {
  if (world_gone_logged_) {
    log_->info("the world is back (run {:#018x})", run_id_);
    world_gone_logged_ = false;
  }
}

/// The world is gone mid-run (its writers lost their liveliness): hold still (no command: the
/// airframe is the world's), say so once, and fly on when it comes back (a healed partition: the
/// same run) or when a new world publishes a new mission (a new run).
void Pilot::worldGone() {
  if (!world_gone_logged_) {
    log_->warn("the world is gone (run {:#018x}): holding still until it is back or a world starts a new run", run_id_);
    world_gone_logged_ = true;
  }
  flying_ = false;
  barrier_.clearOwnState();
  frame_pending_ = false;
}

void Pilot::endRun() {
  mission_.reset();
  flying_ = false;
  finished_ = false;
}

} // namespace swarmnet::agent
