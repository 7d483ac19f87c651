#pragma once
// WorldApp::Impl: swarm-world's glue (world_app.cpp: its entities and the run's thread;
// world_samples.cpp: the samples in and the ticks). It owns the DDS entities, converts the samples
// in and hands them to the cores (Run, SlotAuthority, Roster, CommandBook, FaultBook), writes
// through WorldOut, and waits. The cores hold every rule; what is left here is when to ask them.
// Threading: one lock, `mu`, over all of it: the run's thread holds it except while it waits
// (waitAndPoll), and the commands' listener takes it (dds::OnDataAvailable) on Cyclone's receive
// thread.
#include "world_out.hpp"

#include "swarmnet/dds.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/topics.hpp"
#include "swarmnet/world/command_book.hpp"
#include "swarmnet/world/fault_book.hpp"
#include "swarmnet/world/roster.hpp"
#include "swarmnet/world/run.hpp"
#include "swarmnet/world/sim_world.hpp"
#include "swarmnet/world/slot_authority.hpp"
#include "swarmnet/world/world_app.hpp"

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::world {

struct WorldApp::Impl {
  using Clock = std::chrono::steady_clock;

  Impl(WorldOptions o, Scenario s, std::shared_ptr<spdlog::logger> l);

  WorldOptions opt;
  Scenario scenario;
  std::shared_ptr<spdlog::logger> log;
  dds_duration_t lease;
  dds::Participant pp;
  dds::SwarmTopics topics;
  std::uint64_t run_id;
  WorldOut out; ///< the writers
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_SteeringCommand> r_cmd;
  dds::Reader<swarmnet_msg_SlotRequest> r_req;
  dds::Reader<swarmnet_msg_FaultEvent> r_fault;
  dds::ReadCondition c_route, c_req, c_fault;
  dds::GuardCondition g_stop;
  dds::GuardCondition g_commands;
  dds::WaitSet ws;
  Run core;      ///< the run's core: the world, its routes and replans, its end, its report
  SimWorld& sim; ///< core.sim()
  SlotAuthority slots; ///< who flies which UAV (reads sim)
  CommandBook commands; ///< the commands held; the lock-step tick rule; the replan rule
  FaultBook faults;     ///< the faults injected and what became of them
  Roster roster;        ///< the agents: what their holders said, the start rule, losses and joins
  bool radioComms() const { return scenario.comms == CommsMode::Radio; }
  bool run_finished = false; ///< the run has ended: the last frames say so
  /// The route the agents are told to fly: the newest picture's (core.route()).
  const std::optional<RouteData>& route = core.route();
  /// [i]: when the picture of core.replans()[i] was published (its latency's start).
  std::vector<Clock::time_point> replan_published;
  bool running = false;
  bool status_dirty = true;
  DroppedSamples dropped{log};
  void dropSample(const std::string& why) { dropped.drop(why); }
  /// Lock-step: the ticks advance where their commands complete (advanceChain), which is most often
  /// on Cyclone's receive thread as the last command comes in. Off while the run's thread must act
  /// (a replan to wait for, the run's end, a signal) and outside the flight.
  bool auto_advance = false;
  bool replan_due = false; ///< lock-step: a new threat picture was published; the next tick waits for its route
  std::string end_reason;  ///< why the flight ended (empty while it goes on)
  double next_progress = 0.0; ///< [s] the next progress line's mission time
  std::optional<Clock::time_point> wall_deadline;
  bool wall_limit_hit = false;

  const Clock::time_point up_since = Clock::now(); ///< the world's start: the slot tenures' clock
  double upSeconds() const { return std::chrono::duration<double>(Clock::now() - up_since).count(); }
  WorldOut::Versions versions() const { return {core.told(), route ? route->version : 0}; }


  // Samples in (world_samples.cpp), under `mu` on the run's thread (poll) or, the commands, on Cyclone's
  // receive thread (on_commands).
  /// The routes, slot requests and faults waiting, then the commands.
  void poll();
  /// The agents' commands, checked. Runs on Cyclone's receive thread as they come (on_commands,
  /// under `mu`), and in poll. In lock-step, the one that completes the tick's set advances the
  /// world there (advanceChain).
  void takeCommands();
  /// The agent holding `nonce` is gone (liveliness lost, or it left).
  void agentGone(std::uint64_t nonce, const char* how);
  /// Slot allocation: the world is the one authority on who flies which UAV (SlotAuthority
  /// decides). Returns the UAV granted (0: refused).
  std::uint32_t handleRequest(const SlotAuthority::Request& r, std::uint64_t process);
  /// A route from the planner. The agents are told to fly the one planned on the newest picture: a
  /// route of an older picture than the one held (a restarted planner's plan of the mission, before
  /// it reads the picture) is not taken.
  void onRoute(RouteData r);

  // The ticks (world_samples.cpp), under `mu`: in lock-step most often on the receive thread.
  /// Grants made while running take effect at a tick boundary, so a tick's set of UAVs never changes mid-tick.
  void applyJoins();
  /// Lock-step, under `mu`, on whichever thread found the tick's commands complete: steps and
  /// offers the next tick for as long as nothing needs the run's thread. When something does (the
  /// run ended, a replan is due), hands over to it (g_commands). Without this the receive thread
  /// woke the run's thread once a tick: a hand-off of about 20 us at 10 processes on this VM.
  void advanceChain();
  /// Lock-step: the tick whose commands are in is flown, and the next one offered. False when the
  /// run's thread must act: the run ended (end_reason), or a new picture waits for its route.
  bool advanceTick();
  /// The current tick flown on the commands the world holds, logged, and the run's end checked:
  /// why the flight ends, or empty.
  std::string stepTick();
  /// After a tick's commands: the replans flown now (CommandBook::noteFlown), with their wall latency.
  void noteFlown();
  /// Publishes the threat picture when one is due (SimWorld::takePicture). True when it did.
  bool publishPicture();
  /// A tick's samples. Under comms radio the frames go first, each sent as it is written: the
  /// agents compute while the world writes the rest. Under comms direct the status goes first (its
  /// active ids are the agents' tick barrier).
  void publishTick();
  /// The tick's radio frames (comms radio) and world states of the flying UAVs.
  void publishStates();
  void publishState(std::uint32_t id) { out.state(sim, id, versions(), radioComms() ? nullptr : core.reach(id)); }
  void publishStatus(swarmnet_msg_RunPhase phase, bool success);

  // The run's thread (world_app.cpp): its waits, the flights, the report.
  /// One mission, start to report: an ExitCode.
  int run(ShutdownSignal& shutdown);
  /// False when the run must end: a signal, or the wall time limit (which says so).
  bool waitAndPoll(dds_duration_t timeout, ShutdownSignal& shutdown);
  /// Waits for every agent (with the current route) or the start timeout (Roster::start). False
  /// when interrupted.
  bool waitForAgents(ShutdownSignal& shutdown);
  /// Lock-step: the flight. The ticks advance where their commands complete (advanceChain); this
  /// thread offers the first tick, watches over stalls, signals and the wall time, and waits for the
  /// route of each new threat picture. False when interrupted.
  bool flyLockstep(ShutdownSignal& shutdown);
  /// Lock-step: waits while the ticks advance, until the run's thread must act (auto_advance off:
  /// the run ended, or a replan is due). A tick that stalls is offered again each second. False when
  /// interrupted.
  bool collectCommands(ShutdownSignal& shutdown);
  /// Lock-step, after a new picture: holds the tick until the planner's route on it is in (the
  /// agents then fly it from this very tick), or the replan timeout (the planner is down: the
  /// swarm flies on with the route it has; the replan comes when the planner is back). Nothing
  /// to wait for when nothing is replanned, or when no planner ever sent a route. False when interrupted.
  bool waitForReplan(ShutdownSignal& shutdown);
  /// Realtime: the flight. Each period the world offers the tick, reads the newest commands and
  /// steps on them. False when interrupted.
  bool flyRealtime(ShutdownSignal& shutdown);
  /// The report: the run core's, with what only the world knows (faults, dropped samples, slots, comms).
  RunReport report(double wall_time_s) const;

  /// The lock of the world's state: the world's thread holds it except while it waits, and the
  /// commands' listener takes it (dds::OnDataAvailable).
  std::mutex mu;
  std::unique_lock<std::mutex>* held = nullptr; ///< run's hold of `mu`
  std::optional<dds::OnDataAvailable> on_commands; ///< last: removed first, before what it touches
};

} // namespace swarmnet::world
