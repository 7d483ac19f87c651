// libFuzzer target for the checks every process runs on a received sample before it uses it
// (common/src/convert.cpp): checkUavState, checkWorldState, checkRadioFrame, checkCommand,
// checkSlotRequest and checkSlotGrant, pictureFromMsg (the threat picture) and routeFromMsg (the
// route). (The slot protocol's decisions: fuzz_slots.cpp.)
//
// The input is read as a sample of one of those types, field by field (FuzzedDataProvider): any
// double (NaN, infinities, huge and tiny values included), any id, sequences of any length up to a
// bound, any string. Each check must return, never crash, and when it accepts a sample, every
// promise the code that uses it relies on must hold ("no NaN ever reaches a position"):
//   - kinematics finite, id in 1..N, speed (acceleration) within twice the limit;
//   - reach ids and heard ids ascending, in 1..N, never the UAV's own; nothing heard from the future;
//   - a picture: version > 0, ids ascending, radii > 0, every number finite, at most max threats,
//     each threat's centre finite at the picture's time;
//   - a route: at least one waypoint, every number finite.
// Anything else (a crash, a sanitizer report, a broken promise) aborts.
//
// Built with clang only (-fsanitize=fuzzer,address,undefined) by tests/fuzz/run_fuzz.sh; see
// tests/fuzz/CMakeLists.txt. Reproduce a finding with: fuzz_wire CRASH_FILE
#include "swarmnet/convert.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

[[noreturn]] void broken(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz_wire: promise broken: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

void expect(bool ok, const char* what, const std::string& detail = "") {
  if (!ok) {
    broken(what, detail);
  }
}

/// A double as a sender could put on the wire: now and then a special value, else any bits.
double anyDouble(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: return std::nan("");
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return in.ConsumeFloatingPointInRange<double>(-100.0, 100.0); // plausible
    default: return in.ConsumeFloatingPoint<double>();                    // anything finite
  }
}

/// An id near the range 1..N most of the time (the checks' edges), else any.
std::uint32_t anyId(FuzzedDataProvider& in, std::uint32_t n) {
  return in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint32_t>(0, n + 1) : in.ConsumeIntegral<std::uint32_t>();
}

bool finite(double v) { return std::isfinite(v); }

void fuzzKinematics(FuzzedDataProvider& in, std::uint32_t n, double max_speed) {
  swarmnet_msg_UavState s{};
  s.id = anyId(in, n);
  s.tick = in.ConsumeIntegral<std::uint64_t>();
  s.t = anyDouble(in);
  s.x = anyDouble(in);
  s.y = anyDouble(in);
  s.vx = anyDouble(in);
  s.vy = anyDouble(in);
  std::string why;
  if (swarmnet::checkUavState(s, n, max_speed, &why)) {
    expect(s.id >= 1 && s.id <= n, "UavState accepted with an unknown id", std::to_string(s.id));
    expect(finite(s.t) && finite(s.x) && finite(s.y) && finite(s.vx) && finite(s.vy), "UavState accepted with a non-finite field");
    expect(std::hypot(s.vx, s.vy) <= 2.0 * max_speed, "UavState accepted beyond twice the speed limit");
  } else {
    expect(!why.empty(), "UavState refused without a reason");
  }
}

void fuzzWorldState(FuzzedDataProvider& in, std::uint32_t n, double max_speed) {
  swarmnet_msg_WorldUavState s{};
  s.id = anyId(in, n);
  s.t = anyDouble(in);
  s.x = anyDouble(in);
  s.y = anyDouble(in);
  s.vx = anyDouble(in);
  s.vy = anyDouble(in);
  std::vector<std::uint32_t> reach(in.ConsumeIntegralInRange<std::size_t>(0, 40));
  for (auto& r : reach) {
    r = anyId(in, n);
  }
  s.reach_ids = {static_cast<std::uint32_t>(reach.size()), static_cast<std::uint32_t>(reach.size()), reach.data(), false};
  std::string why;
  if (swarmnet::checkWorldState(s, n, max_speed, &why)) {
    expect(s.id >= 1 && s.id <= n && finite(s.x) && finite(s.y) && finite(s.vx) && finite(s.vy) && finite(s.t),
           "WorldUavState accepted with a bad id or a non-finite field");
    expect(std::hypot(s.vx, s.vy) <= 2.0 * max_speed, "WorldUavState accepted beyond twice the speed limit");
    for (std::size_t i = 0; i < reach.size(); ++i) {
      expect(reach[i] >= 1 && reach[i] <= n && reach[i] != s.id && (i == 0 || reach[i] > reach[i - 1]),
             "WorldUavState accepted with reach ids not ascending in 1..N without its own");
    }
  } else {
    expect(!why.empty(), "WorldUavState refused without a reason");
  }
}

void fuzzRadioFrame(FuzzedDataProvider& in, std::uint32_t n, double max_speed) {
  swarmnet_msg_RadioFrame f{};
  f.id = anyId(in, n);
  f.tick = in.ConsumeIntegralInRange<std::uint64_t>(0, 1000);
  f.t = anyDouble(in);
  f.x = anyDouble(in);
  f.y = anyDouble(in);
  f.vx = anyDouble(in);
  f.vy = anyDouble(in);
  std::vector<swarmnet_msg_HeardState> heard(in.ConsumeIntegralInRange<std::size_t>(0, 40));
  for (auto& h : heard) {
    h.id = anyId(in, n);
    h.tick = in.ConsumeIntegralInRange<std::uint64_t>(0, 1001);
    h.x = anyDouble(in);
    h.y = anyDouble(in);
    h.vx = anyDouble(in);
    h.vy = anyDouble(in);
    h.obstacle = in.ConsumeBool();
  }
  f.heard = {static_cast<std::uint32_t>(heard.size()), static_cast<std::uint32_t>(heard.size()), heard.data(), false};
  std::string why;
  if (swarmnet::checkRadioFrame(f, n, max_speed, &why)) {
    expect(f.id >= 1 && f.id <= n && finite(f.x) && finite(f.y) && finite(f.vx) && finite(f.vy) && finite(f.t),
           "RadioFrame accepted with a bad id or a non-finite fix");
    for (std::size_t i = 0; i < heard.size(); ++i) {
      const auto& h = heard[i];
      expect(h.id >= 1 && h.id <= n && h.id != f.id && (i == 0 || h.id > heard[i - 1].id),
             "RadioFrame accepted with heard ids not ascending in 1..N without its own");
      expect(h.tick <= f.tick, "RadioFrame accepted with a state heard from the future");
      expect(finite(h.x) && finite(h.y) && finite(h.vx) && finite(h.vy), "RadioFrame accepted with a non-finite heard state");
      expect(std::hypot(h.vx, h.vy) <= 2.0 * max_speed, "RadioFrame accepted with a heard speed beyond twice the limit");
    }
  } else {
    expect(!why.empty(), "RadioFrame refused without a reason");
  }
}

void fuzzCommand(FuzzedDataProvider& in, std::uint32_t n, double max_accel) {
  swarmnet_msg_SteeringCommand c{};
  c.id = anyId(in, n);
  c.tick = in.ConsumeIntegral<std::uint64_t>();
  c.ax = anyDouble(in);
  c.ay = anyDouble(in);
  c.safety_change = anyDouble(in);
  c.safety_relaxed = in.ConsumeIntegral<std::uint8_t>();
  std::string why;
  if (swarmnet::checkCommand(c, n, max_accel, &why)) {
    expect(c.id >= 1 && c.id <= n && finite(c.ax) && finite(c.ay), "command accepted with a bad id or a non-finite demand");
    expect(std::hypot(c.ax, c.ay) <= 2.0 * max_accel, "command accepted beyond twice the acceleration limit");
    // The safety note, as the world hands it on to the view (checkSafetyNote).
    expect(finite(c.safety_change) && c.safety_change >= 0.0 && c.safety_change <= 2.0 * max_accel * (1.0 + 1e-9),
           "command accepted with a safety change outside [0, 2 max_accel]");
    expect(c.safety_relaxed <= 2, "command accepted with an unknown safety relaxation code");
  } else {
    expect(!why.empty(), "command refused without a reason");
  }
}

void fuzzPicture(FuzzedDataProvider& in) {
  const std::size_t max_threats = in.ConsumeIntegralInRange<std::size_t>(0, 20);
  swarmnet_msg_ThreatPicture p{};
  p.run_id = in.ConsumeIntegral<std::uint64_t>();
  p.version = in.ConsumeIntegralInRange<std::uint32_t>(0, 5);
  p.tick = in.ConsumeIntegral<std::uint64_t>();
  p.t = anyDouble(in);
  p.replan_from = {anyDouble(in), anyDouble(in)};
  std::string reason = in.ConsumeRandomLengthString(80);
  p.reason = reason.data();
  std::vector<swarmnet_msg_ThreatTrack> tracks(in.ConsumeIntegralInRange<std::size_t>(0, 24));
  for (auto& tr : tracks) {
    tr.id = in.ConsumeIntegralInRange<std::uint32_t>(0, 30);
    tr.base = {anyDouble(in), anyDouble(in)};
    tr.base_t = anyDouble(in);
    tr.radius = anyDouble(in);
    tr.velocity = {anyDouble(in), anyDouble(in)};
  }
  p.threats = {static_cast<std::uint32_t>(tracks.size()), static_cast<std::uint32_t>(tracks.size()), tracks.data(), false};
  std::string why;
  const auto pic = swarmnet::pictureFromMsg(p, max_threats, &why);
  if (!pic) {
    expect(!why.empty(), "picture refused without a reason");
    return;
  }
  expect(pic->version > 0, "picture accepted with version 0");
  expect(pic->threats.size() <= max_threats, "picture accepted with more threats than allowed");
  expect(pic->threats.size() == tracks.size(), "picture accepted with threats lost or added");
  expect(finite(pic->t), "picture accepted with a non-finite time");
  for (std::size_t i = 0; i < pic->threats.size(); ++i) {
    const auto& tr = pic->threats[i];
    expect(i == 0 || tr.id > pic->threats[i - 1].id, "picture accepted with ids not ascending");
    expect(finite(tr.radius) && tr.radius > 0.0, "picture accepted with a radius not > 0", std::to_string(tr.radius));
    expect(finite(tr.base.x()) && finite(tr.base.y()) && finite(tr.base_t) && finite(tr.velocity.x()) &&
               finite(tr.velocity.y()),
           "picture accepted with a non-finite track");
    const swarmnet::Vec2 c = tr.centerAt(pic->t); // where the agents draw it at the picture's time
    expect(finite(c.x()) && finite(c.y()), "picture accepted whose threat centre is not finite at its time");
  }
}

void fuzzRoute(FuzzedDataProvider& in) {
  swarmnet_msg_Route r{};
  r.run_id = in.ConsumeIntegral<std::uint64_t>();
  r.version = in.ConsumeIntegral<std::uint32_t>();
  r.cost = anyDouble(in);
  r.length = anyDouble(in);
  r.threat_cost = anyDouble(in);
  r.k = anyDouble(in);
  r.length_scale = anyDouble(in);
  std::string mode = in.ConsumeRandomLengthString(16);
  std::string reason = in.ConsumeRandomLengthString(40);
  r.mode = mode.data();
  r.reason = reason.data();
  std::vector<swarmnet_msg_Vec2> wps(in.ConsumeIntegralInRange<std::size_t>(0, 30));
  for (auto& w : wps) {
    w = {anyDouble(in), anyDouble(in)};
  }
  r.waypoints = {static_cast<std::uint32_t>(wps.size()), static_cast<std::uint32_t>(wps.size()), wps.data(), false};
  std::vector<swarmnet_msg_Segment2> edges(in.ConsumeIntegralInRange<std::size_t>(0, 10));
  for (auto& e : edges) {
    e.a = {anyDouble(in), anyDouble(in)};
    e.b = {anyDouble(in), anyDouble(in)};
  }
  r.voronoi_edges = {static_cast<std::uint32_t>(edges.size()), static_cast<std::uint32_t>(edges.size()), edges.data(), false};
  std::string why;
  const auto route = swarmnet::routeFromMsg(r, &why);
  if (!route) {
    expect(!why.empty(), "route refused without a reason");
    return;
  }
  expect(!route->waypoints.empty(), "route accepted without a waypoint");
  for (const auto& w : route->waypoints) {
    expect(finite(w.x()) && finite(w.y()), "route accepted with a non-finite waypoint");
  }
}

} // namespace

/// Slot requests (the world's check) and grants (the agent's): an accepted request has an agent;
/// an accepted grant is for an id in 1..N with no refusal code, an accepted refusal names no id and
/// has one of the refusal codes.
void fuzzSlot(FuzzedDataProvider& in, std::uint32_t n) {
  std::string why;
  if (in.ConsumeBool()) {
    swarmnet_msg_SlotRequest r{};
    r.agent_nonce = in.ConsumeBool() ? 0 : in.ConsumeIntegral<std::uint64_t>();
    r.requested_id = anyId(in, n);
    r.attempt = in.ConsumeIntegral<std::uint32_t>();
    r.route_version = in.ConsumeIntegral<std::uint32_t>();
    r.process_nonce = in.ConsumeIntegral<std::uint64_t>();
    if (swarmnet::checkSlotRequest(r, &why)) {
      expect(r.agent_nonce != 0, "slot request accepted with nonce 0");
    } else {
      expect(!why.empty(), "slot request dropped without a reason");
    }
    return;
  }
  swarmnet_msg_SlotGrant g{};
  g.agent_nonce = in.ConsumeIntegral<std::uint64_t>();
  g.run_id = in.ConsumeBool() ? 0 : in.ConsumeIntegral<std::uint64_t>();
  g.id = anyId(in, n);
  g.granted = in.ConsumeBool();
  // 0..7: the values the C enum can hold in C++ (its range is that of 3 bits); Cyclone drops a
  // sample whose enum is beyond the type's last value before it reaches a reader.
  g.refusal = static_cast<swarmnet_msg_SlotRefusal>(in.ConsumeIntegralInRange<int>(0, 7));
  std::string reason = in.ConsumeRandomLengthString(64);
  g.reason = in.ConsumeBool() ? nullptr : reason.data();
  const std::uint32_t count = in.ConsumeBool() ? n : UINT32_MAX;
  if (!swarmnet::checkSlotGrant(g, count, &why)) {
    expect(!why.empty(), "slot grant dropped without a reason");
    return;
  }
  expect(g.run_id != 0, "slot grant accepted of run 0");
  if (g.granted) {
    expect(g.id >= 1 && g.id <= count, "slot grant accepted for an id outside 1..N", std::to_string(g.id));
    expect(g.refusal == swarmnet_msg_SLOT_GRANTED, "slot grant accepted with a refusal code");
  } else {
    expect(g.id == 0, "slot refusal accepted naming an id");
    expect(g.refusal >= swarmnet_msg_SLOT_UNKNOWN_ID && g.refusal <= swarmnet_msg_SLOT_NONE_FREE,
           "slot refusal accepted with a code that is no refusal");
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const std::uint32_t n = in.ConsumeIntegralInRange<std::uint32_t>(1, 64);
  const double limit = in.ConsumeFloatingPointInRange<double>(0.1, 50.0);
  switch (in.ConsumeIntegralInRange<int>(0, 6)) {
    case 0: fuzzKinematics(in, n, limit); break;
    case 1: fuzzWorldState(in, n, limit); break;
    case 2: fuzzRadioFrame(in, n, limit); break;
    case 3: fuzzCommand(in, n, limit); break;
    case 4: fuzzPicture(in); break;
    case 5: fuzzSlot(in, n); break;
    default: fuzzRoute(in); break;
  }
  return 0;
}
