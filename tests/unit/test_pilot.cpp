// The pilot's protocol (agent/include/swarmnet/agent/pilot.hpp) and its crew's (crew.hpp) without DDS: a port that records
// what the pilot sends, and time passed in.
#include "swarmnet/agent/crew.hpp"
#include "swarmnet/agent/pilot.hpp"

#include <catch2/catch.hpp>
#include <spdlog/sinks/null_sink.h>

#include <memory>
#include <string>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::agent;

namespace {

constexpr std::uint64_t kRun = 0x5151;
constexpr std::uint64_t kNonce = 0xa9e7;
constexpr std::uint64_t kWorldWriter = 77;

struct Recorder final : Pilot::Port {
  std::vector<SlotRequestOut> requests;
  std::vector<CommandOut> commands;
  std::vector<StateOut> states;
  std::vector<Vec2> starts, moves;
  int grants = 0;
  void sendRequest(const SlotRequestOut& r) override { requests.push_back(r); }
  void sendCommand(const CommandOut& c) override { commands.push_back(c); }
  void publishState(const StateOut& s) override { states.push_back(s); }
  void startMission(const Scenario&, const Vec2& start) override { starts.push_back(start); }
  void moveTo(const Vec2& p) override { moves.push_back(p); }
  void granted() override { ++grants; }
};

std::shared_ptr<spdlog::logger> quiet() {
  return std::make_shared<spdlog::logger>("pilot-test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

std::shared_ptr<const Scenario> paper(ClockMode clock = ClockMode::Lockstep, CommsMode comms = CommsMode::Radio) {
  Scenario s = loadScenarioFile(std::string(SWARMNET_SOURCE_DIR) + "/scenarios/paper2012.yaml");
  s.clock = clock;
  s.comms = comms;
  return std::make_shared<const Scenario>(std::move(s));
}

RouteData route(std::uint32_t version, std::uint64_t run = kRun) {
  RouteData r;
  r.run_id = run;
  r.version = version;
  r.waypoints = {Vec2(0, 0), Vec2(100, 20), Vec2(200, 40)};
  r.length = 100.0 * std::sqrt(1.04) * 2;
  return r;
}

Grant granted(std::uint32_t id, std::uint64_t run = kRun) { return Grant{true, id, run, false, ""}; }

WorldFix fix(std::uint32_t id, std::uint64_t tick, Vec2 p, Vec2 v = Vec2::Zero()) {
  WorldFix w;
  w.id = id;
  w.run_id = kRun;
  w.tick = tick;
  w.t = 0.05 * static_cast<double>(tick);
  w.position = p;
  w.velocity = v;
  w.in_flight = true;
  return w;
}

/// A pilot of UAV `id` flying `mission` (granted, started, on route 7) with its recorder.
struct Flying {
  explicit Flying(std::shared_ptr<const Scenario> m, std::uint32_t id = 3)
      : log(quiet()), dropped(log), pilot(port, dropped, log, kNonce, id), mission(std::move(m)) {
    pilot.onGrant(granted(id), 1.0, t0);
    pilot.onMission(mission, kRun);
    pilot.maybeStart();
    pilot.onRoute(route(7));
  }
  /// The behaviour's command for UAV id at `p`, `v` on route 7 with these neighbours, computed apart.
  Vec2 expected(std::uint32_t id, Vec2 p, Vec2 v, const std::vector<Neighbour>& ns = {}) const {
    SwarmBehavior b;
    b.setParams(mission->behavior);
    b.setThreats(mission->threats);
    b.setTarget(mission->target);
    b.setArrival(mission->world.target_radius, mission->uavs.size());
    b.setRoute(route(7).waypoints);
    return b.update(id, Kinematics{p, v}, ns).acceleration;
  }
  std::shared_ptr<spdlog::logger> log;
  DroppedSamples dropped;
  Recorder port;
  Pilot pilot;
  std::shared_ptr<const Scenario> mission;
  Clock::time_point t0 = Clock::time_point{} + std::chrono::hours(1);
};

} // namespace

TEST_CASE("pilot: the slot, then the mission of the world that granted it", "[pilot]") {
  auto log = quiet();
  DroppedSamples dropped(log);
  Recorder port;
  Pilot p(port, dropped, log, kNonce, 3);
  const auto t0 = Clock::time_point{};
  p.sendRequest();
  REQUIRE(port.requests.size() == 1);
  CHECK(port.requests[0].agent_nonce == kNonce);
  CHECK(port.requests[0].requested_id == 3);
  CHECK(port.requests[0].route_version == 0);

  const auto m = paper();
  p.onMission(m, kRun + 1); // another world's mission: not this grant's
  p.onGrant(granted(3), 1.0, t0);
  CHECK(port.grants == 1);
  p.maybeStart();
  CHECK(p.mission() == nullptr);
  CHECK(port.starts.empty());

  p.onMission(m, kRun);
  p.maybeStart();
  REQUIRE(p.mission() != nullptr);
  CHECK(p.runId() == kRun);
  REQUIRE(port.starts.size() == 1);
  CHECK(port.starts[0] == m->uavs[2]); // UAV 3 starts where the mission puts it
  CHECK(p.grantCheckCount(kRun) == 10);
  CHECK(p.grantCheckCount(kRun + 9) == UINT32_MAX);

  // Holding the route is said at once (the world starts once every agent holds it).
  p.onRoute(route(7));
  REQUIRE(port.requests.size() == 2);
  CHECK(port.requests[1].requested_id == 3);
  CHECK(port.requests[1].route_version == 7);
  p.onRoute(route(7)); // the same route again (a restarted planner): nothing new to say
  CHECK(port.requests.size() == 2);
}

TEST_CASE("pilot: a route before its mission is flown from the start", "[pilot]") {
  auto log = quiet();
  DroppedSamples dropped(log);
  Recorder port;
  Pilot p(port, dropped, log, kNonce, 0); // any free slot
  p.onRoute(route(9));
  p.onGrant(granted(5), 1.0, Clock::time_point{});
  p.onMission(paper(), kRun);
  p.maybeStart();
  REQUIRE(port.requests.size() == 1); // the route applied at the start, said to the world
  CHECK(port.requests[0].requested_id == 5);
  CHECK(port.requests[0].route_version == 9);
}

TEST_CASE("pilot: a grant of a UAV the mission does not have is dropped, and asked again", "[pilot]") {
  auto log = quiet();
  DroppedSamples dropped(log);
  Recorder port;
  Pilot p(port, dropped, log, kNonce, 0);
  p.onGrant(granted(11), 1.0, Clock::time_point{}); // checked before its 10-UAV mission came
  p.onMission(paper(), kRun);
  p.maybeStart();
  CHECK(p.mission() == nullptr);
  CHECK(p.id() == 0);
  CHECK(dropped.count() == 1);
  CHECK(port.starts.empty());
}

TEST_CASE("pilot: a held slot is asked for again until the holder's lease can have run out", "[pilot]") {
  auto log = quiet();
  DroppedSamples dropped(log);
  Recorder port;
  Pilot p(port, dropped, log, kNonce, 4);
  const auto t0 = Clock::time_point{} + std::chrono::hours(1);
  const Grant held{false, 4, kRun, true, "UAV 4 is held by a live agent"};
  CHECK_FALSE(p.heartbeat()); // not refused yet: attempt 0
  p.onGrant(held, 1.0, t0);
  CHECK(p.refusal().empty());
  CHECK(p.heartbeat()); // refused once: each heartbeat is a new attempt
  CHECK(port.requests.back().attempt == 1);
  p.onGrant(held, 1.0, t0 + std::chrono::milliseconds(3900)); // patience 2 x 1 s lease + 2 s
  CHECK(p.refusal().empty());
  p.onGrant(held, 1.0, t0 + std::chrono::milliseconds(4100));
  CHECK(p.refusal() == "UAV 4 is held by a live agent");

  Pilot q(port, dropped, log, kNonce + 1, 4);
  q.onGrant(Grant{false, 0, kRun, false, "no free slot"}, 1.0, t0); // any other refusal: give up at once
  CHECK(q.refusal() == "no free slot");
}

TEST_CASE("pilot: comms radio, lock-step: one frame, one command, answered again when re-offered", "[pilot]") {
  Flying f(paper());
  const Vec2 p(12.0, -3.0), v(4.0, 1.0);
  const std::vector<HeardTable::Heard> heard{{2, 0, Vec2(14.0, -2.0), Vec2(4.0, 0.5), false}};
  f.pilot.onFrame(fix(3, 0, p, v), heard);
  CHECK(f.port.moves.back() == p);
  REQUIRE(f.port.states.size() == 1);
  CHECK(f.port.states[0].position == p);
  CHECK(f.port.states[0].flying);
  CHECK(f.port.commands.empty()); // computed by maybeCommand, on the thread that took the frame
  f.pilot.maybeCommand(f.t0);
  REQUIRE(f.port.commands.size() == 1);
  const CommandOut c = f.port.commands[0];
  CHECK(c.id == 3);
  CHECK(c.tick == 0);
  CHECK(c.run_id == kRun);
  CHECK(c.agent_nonce == kNonce);
  CHECK(c.route_version == 7);
  const Vec2 want = f.expected(3, p, v, {Neighbour{2, Vec2(14.0, -2.0), Vec2(4.0, 0.5)}});
  CHECK(c.acceleration.x() == Approx(want.x()).margin(1e-12));
  CHECK(c.acceleration.y() == Approx(want.y()).margin(1e-12));
  CHECK(want.norm() > 0.1); // the neighbour 2.2 m away is in it: not the lone UAV's command
  CHECK((want - f.expected(3, p, v)).norm() > 1e-6);

  f.pilot.maybeCommand(f.t0); // nothing new: no second command
  CHECK(f.port.commands.size() == 1);
  f.pilot.onFrame(fix(3, 0, p, v), heard); // the world offers tick 0 again: the same answer
  REQUIRE(f.port.commands.size() == 2);
  CHECK(f.port.commands[1].acceleration == c.acceleration);
  CHECK(f.port.states.size() == 2);
  CHECK(f.dropped.count() == 0);
}

TEST_CASE("pilot: lock-step waits for the threat picture and the route the world names", "[pilot]") {
  Flying f(paper());
  WorldFix w = fix(3, 0, Vec2(1, 1));
  w.picture_version = 2;
  w.route_version = 8;
  f.pilot.onFrame(w, {});
  f.pilot.maybeCommand(f.t0);
  CHECK(f.port.commands.empty()); // picture 2 not in

  SwarmPicture pic;
  pic.run_id = kRun;
  pic.version = 2;
  f.pilot.onPicture(pic);
  f.pilot.maybeCommand(f.t0);
  CHECK(f.port.commands.empty()); // route 8 not in

  const std::size_t asked = f.port.requests.size();
  f.pilot.onRoute(route(8)); // in flight, lock-step: held, flown when named
  CHECK(f.port.requests.size() == asked);
  f.pilot.maybeCommand(f.t0);
  REQUIRE(f.port.commands.size() == 1);
  CHECK(f.port.commands[0].route_version == 8);
  CHECK(f.port.commands[0].picture_version == 2);
}

TEST_CASE("pilot: the world gone, a rogue dispose, the world back", "[pilot]") {
  Flying f(paper());
  f.pilot.onFrame(fix(3, 0, Vec2(0, 0)), {});
  f.pilot.frameWriter() = kWorldWriter;
  f.pilot.maybeCommand(f.t0);
  REQUIRE(f.port.commands.size() == 1);

  f.pilot.onInstanceChange(3, SampleMeta{false, false, kWorldWriter + 1}, kWorldWriter, "radio frame");
  CHECK(f.dropped.count() == 1); // not the world's writer: a rogue sample
  CHECK(f.pilot.flying());
  f.pilot.onInstanceChange(4, SampleMeta{false, false, kWorldWriter}, kWorldWriter, "radio frame");
  CHECK(f.pilot.flying()); // another UAV's instance
  f.pilot.onInstanceChange(3, SampleMeta{false, false, kWorldWriter}, kWorldWriter, "radio frame");
  CHECK_FALSE(f.pilot.flying()); // held still: the airframe is the world's

  f.pilot.onFrame(fix(3, 1, Vec2(0.2, 0)), {}); // a frame of the next tick: it is back
  CHECK(f.pilot.flying());
  f.pilot.maybeCommand(f.t0);
  REQUIRE(f.port.commands.size() == 2);
  CHECK(f.port.commands[1].tick == 1);

  f.pilot.onFrame(fix(3, 0, Vec2(0.2, 0)), {}); // older than the newest answered
  CHECK(f.dropped.count() == 2);
  CHECK(f.port.commands.size() == 2);
}

TEST_CASE("pilot: a stalled lock-step resends the last command after 2 s", "[pilot]") {
  Flying f(paper());
  f.pilot.onFrame(fix(3, 0, Vec2(0, 0)), {});
  f.pilot.maybeCommand(f.t0);
  REQUIRE(f.port.commands.size() == 1);
  f.pilot.resendIfStalled(f.t0 + std::chrono::milliseconds(1900));
  CHECK(f.port.commands.size() == 1);
  f.pilot.resendIfStalled(f.t0 + std::chrono::milliseconds(2100));
  REQUIRE(f.port.commands.size() == 2);
  CHECK(f.port.commands[1].tick == 0);
  f.pilot.resendIfStalled(f.t0 + std::chrono::milliseconds(2200)); // the next one 2 s after that
  CHECK(f.port.commands.size() == 2);
  CHECK(f.port.states.size() == 1); // only the command: the state went to every neighbour already

  Flying r(paper(ClockMode::Realtime));
  r.pilot.onFrame(fix(3, 0, Vec2(0, 0)), {});
  r.pilot.maybeCommand(r.t0);
  r.pilot.resendIfStalled(r.t0 + std::chrono::seconds(5)); // realtime: the world never waits
  CHECK(r.port.commands.size() == 1);
}

TEST_CASE("pilot: the world's last frame ends the flight", "[pilot]") {
  Flying f(paper());
  WorldFix last = fix(3, 40, Vec2(0, 0));
  last.run_finished = true;
  f.pilot.onFrame(last, {});
  CHECK(f.pilot.finished());
  f.pilot.onFrame(fix(3, 41, Vec2(0, 0)), {});
  f.pilot.maybeCommand(f.t0);
  CHECK(f.port.commands.empty());
  f.pilot.endRun();
  CHECK(f.pilot.mission() == nullptr);
  CHECK_FALSE(f.pilot.finished());
}

TEST_CASE("pilot: comms direct waits for the neighbours within reach, and counts their gaps", "[pilot]") {
  Flying f(paper(ClockMode::Lockstep, CommsMode::Direct));
  f.pilot.onStatus(StatusUpdate{kRun, 0, StatusUpdate::Phase::Running, {1, 2, 3, 4}});
  WorldFix w = fix(3, 0, Vec2(10, 0));
  w.reach = {2, 4};
  f.pilot.onWorldState(w);
  f.pilot.maybeCommand(f.t0);
  CHECK(f.port.commands.empty()); // UAVs 2 and 4 within reach: their states of tick 0 first

  PeerState two{2, kRun, 0, Vec2(12, 0), Vec2::Zero(), true};
  f.pilot.onPeerState(two);
  f.pilot.onPeerState(PeerState{4, kRun, 0, Vec2(90, 0), Vec2::Zero(), true}, "non-finite field from UAV 4");
  CHECK(f.dropped.count() == 1); // a bad state is dropped, not taken
  f.pilot.maybeCommand(f.t0);
  CHECK(f.port.commands.empty());
  f.pilot.onPeerState(PeerState{4, kRun, 0, Vec2(90, 0), Vec2::Zero(), true});
  f.pilot.maybeCommand(f.t0);
  REQUIRE(f.port.commands.size() == 1);
  const Vec2 want = f.expected(3, Vec2(10, 0), Vec2::Zero(),
                               {Neighbour{2, Vec2(12, 0), Vec2::Zero()}, Neighbour{4, Vec2(90, 0), Vec2::Zero()}});
  CHECK(f.port.commands[0].acceleration.x() == Approx(want.x()).margin(1e-12));
  CHECK(f.port.commands[0].acceleration.y() == Approx(want.y()).margin(1e-12));

  // Tick 0's states are not counted (0: none heard yet). UAV 2 then at ticks 1, 3 and 7: one tick
  // missed (2); the gap of 3 after 3 is a neighbour out of range, not a loss.
  for (const std::uint64_t k : {1, 3, 7}) {
    two.tick = k;
    f.pilot.onPeerState(two);
  }
  CHECK(f.pilot.peerMissed() == 1);
  CHECK(f.pilot.peerHeard() == 3);
}

TEST_CASE("crew: K UAVs of one process start, command and send their batch together", "[pilot][crew]") {
  auto log = quiet();
  DroppedSamples dropped(log);
  Recorder port_a, port_b;
  Pilot a(port_a, dropped, log, kNonce, 2), b(port_b, dropped, log, kNonce + 1, 3);
  Crew crew({&a, &b});
  const auto t0 = Clock::time_point{} + std::chrono::hours(1);
  CHECK(crew.wants(kRun)); // no pilot flies run kRun yet

  Crew::Round r = crew.round(t0, true);
  CHECK(r.any_without_slot);
  CHECK(r.any_waiting_mission);
  CHECK_FALSE(r.all_finished);
  CHECK(port_a.requests.size() == 1); // the heartbeat: each pilot asks for its own slot
  CHECK(port_b.requests.size() == 1);
  CHECK(port_b.requests[0].requested_id == 3);
  r = crew.round(t0, false);
  CHECK(port_a.requests.size() == 1); // no heartbeat this turn

  const auto m = paper();
  a.onGrant(granted(2), 1.0, t0);
  b.onGrant(granted(3), 1.0, t0);
  a.onMission(m, kRun);
  b.onMission(m, kRun);
  r = crew.round(t0, false); // the round starts both
  CHECK_FALSE(r.any_without_slot);
  CHECK_FALSE(r.any_waiting_mission);
  CHECK_FALSE(crew.wants(kRun));
  CHECK(crew.wants(kRun + 1));

  a.onFrame(fix(2, 0, Vec2(0, 0)), {});
  CHECK(crew.commandAll(t0)); // B has no fix yet (not flying): nothing to wait for
  b.onFrame(fix(3, 0, Vec2(5, 0)), {});
  CHECK(crew.commandAll(t0));
  a.onFrame(fix(2, 1, Vec2(0.1, 0)), {});
  CHECK_FALSE(crew.commandAll(t0)); // A answered tick 1, B still owes it: the batch waits
  CHECK(port_a.commands.size() == 2);
  CHECK(port_b.commands.size() == 1);
  b.onFrame(fix(3, 1, Vec2(5.1, 0)), {});
  CHECK(crew.commandAll(t0));
  CHECK(crew.ticks() == 2);

  WorldFix last = fix(2, 2, Vec2(0, 0));
  last.run_finished = true;
  a.onFrame(last, {});
  CHECK_FALSE(crew.round(t0, false).all_finished);
  last.id = 3;
  b.onFrame(last, {});
  CHECK(crew.round(t0, false).all_finished);
  crew.endRun();
  CHECK(a.mission() == nullptr);
  CHECK(b.mission() == nullptr);
}

TEST_CASE("crew: a refusal for good ends the agent, a held slot only hastens the heartbeat", "[pilot][crew]") {
  auto log = quiet();
  DroppedSamples dropped(log);
  Recorder port;
  Pilot a(port, dropped, log, kNonce, 2), b(port, dropped, log, kNonce + 1, 3);
  Crew crew({&a, &b});
  const auto t0 = Clock::time_point{} + std::chrono::hours(1);
  a.onGrant(Grant{false, 2, kRun, true, "UAV 2 is held"}, 1.0, t0);
  CHECK(crew.refusals().empty());
  CHECK(crew.round(t0, true).any_refused_once);
  b.onGrant(Grant{false, 3, kRun, false, "UAV 3 is not in the mission"}, 1.0, t0);
  CHECK(crew.refusals() == std::vector<std::string>{"UAV 3 is not in the mission"});
}
