// The safety filter in flight (issue 24): swarm-sim's flyOffline (the planner, the behaviours and
// the filter through agent::Steering, the world core) on three fields made to test it. Each is
// flown with the filter on (the default) and off (behavior.safety false), and the outcome with it
// off shows that the field is a real test: the same behaviours enter the threat or collide.
#include "swarmnet/scenario.hpp"
#include "swarmnet/tools/offline.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <sstream>
#include <string>

using swarmnet::Scenario;
namespace tools = swarmnet::tools;

namespace {

struct Outcome {
  std::uint32_t entries = 0, collisions = 0, arrived = 0;
  double min_separation = 0.0, min_clearance = 0.0;
  std::uint64_t ticks_changed = 0;
  std::uint32_t intervening_max = 0; ///< the timeline's largest count
};

Outcome fly(const std::string& yaml, bool safety) {
  Scenario s = swarmnet::parseScenario(yaml, "test.yaml");
  s.behavior.safety = safety ? 1.0 : 0.0;
  const auto run = tools::flyOffline(s);
  Outcome o;
  o.entries = run.report.threat_entries_total;
  o.collisions = run.report.collisions;
  o.arrived = run.report.arrived_count;
  o.min_separation = run.report.min_separation;
  o.min_clearance = run.report.min_threat_clearance;
  o.ticks_changed = run.report.safety_filter.ticks_changed;
  for (const auto& t : run.report.timeline) {
    o.intervening_max = std::max(o.intervening_max, t.intervening);
  }
  return o;
}

/// `n` UAVs on a grid of spacing 12 m, lower-left at (x0, y0), `cols` a row.
std::string grid(int n, int cols, double x0, double y0) {
  std::ostringstream os;
  os << "uavs:\n";
  for (int i = 0; i < n; ++i) {
    os << "  - [" << x0 + 12.0 * (i % cols) << ", " << y0 + 12.0 * (i / cols) << "]\n";
  }
  return os.str();
}

/// Two UAVs fly at each other to a target between them, the neighbour and separation behaviours
/// off; arrival needs them within 0.5 m of one point, i.e. a collision.
const char* const kHeadOn = R"(
world: {dt: 0.05, duration: 12, collision_radius: 1, target_radius: 0.5}
threats: []
target: [50, 0.5]
uavs:
  - [0, 0]
  - [100, 0]
behavior: {avoid_horizon: 0, weights: {neighbour: 0, separation: 0}}
)";

} // namespace

TEST_CASE("safe flight: a head-on pair whose behaviours do not separate never collides", "[safety][mission]") {
  const std::string yaml = kHeadOn;
  const Outcome off = fly(yaml, false);
  CHECK(off.collisions >= 1); // the behaviours alone meet
  CHECK(off.min_separation < 0.1);
  const Outcome on = fly(yaml, true);
  CHECK(on.collisions == 0);
  // Held at the grown collision radius (1 + safety_uav_margin 0.5), not far beyond: each brakes its half.
  CHECK(on.min_separation >= 1.5 - 1e-6);
  CHECK(on.min_separation <= 1.6);
  CHECK(on.arrived == 0); // neither can reach the target without the collision
  CHECK(on.ticks_changed > 0);
  CHECK(on.intervening_max == 2); // both filters act on the same ticks
}

TEST_CASE("safe flight: each trajectory sample says whether the filter changed the command applied to reach it",
          "[safety][mission]") {
  // What the view marks (trajectories.csv's safety columns, the world states' fields): per UAV and
  // tick, the note of the command applied on the step there; the timeline's count and the report's
  // totals are the same interventions counted.
  const auto run = tools::flyOffline(swarmnet::parseScenario(kHeadOn, "head-on.yaml"));
  std::map<double, std::uint32_t> marked; // t -> UAVs marked
  std::map<std::uint32_t, std::uint64_t> per_uav;
  std::uint64_t rows = 0;
  double change_sum = 0.0;
  for (const auto& smp : run.samples) {
    marked[smp.t] += smp.safety.changed() ? 1 : 0;
    per_uav[smp.id] += smp.safety.changed() ? 1 : 0;
    rows += smp.safety.changed() ? 1 : 0;
    change_sum += smp.safety.change;
    CHECK(smp.safety.change >= 0.0);
  }
  CHECK(marked.at(0.0) == 0); // the start: no command applied
  REQUIRE(marked.size() == run.report.timeline.size());
  std::size_t k = 0;
  for (const auto& [t, n] : marked) {
    INFO("t = " << t);
    CHECK(run.report.timeline[k].t == t);
    CHECK(run.report.timeline[k].intervening == n);
    ++k;
  }
  CHECK(rows == run.report.safety_filter.ticks_changed);
  CHECK(rows > 0);
  CHECK(change_sum == Approx(run.report.safety_filter.change_sum));
  REQUIRE(run.report.uavs.size() == 2);
  CHECK(per_uav[1] == run.report.uavs[0].safety_filter.ticks_changed);
  CHECK(per_uav[2] == run.report.uavs[1].safety_filter.ticks_changed);
  // Pressed against each other at the end: both marked on the last tick.
  CHECK(marked.rbegin()->second == 2);
}

TEST_CASE("safe flight: a settling crowd pressing on a threat beside the target stays out of it", "[safety][mission]") {
  // 150 UAVs settle in the ring around the target, whose inner edge (21 m) passes a threat 18-34 m
  // out; the threat behaviour is off, so only the filter keeps the pressed crowd out of it.
  const std::string yaml = "world: {dt: 0.05, duration: 120, collision_radius: 1, target_radius: 15}\n"
                           "threats:\n  - [26, 0, 8]\ntarget: [0, 0]\n" +
                           grid(150, 13, -250, -60) + "behavior: {l: 3, weights: {threat: 0}}\n";
  const Outcome off = fly(yaml, false);
  CHECK(off.entries >= 1);
  const Outcome on = fly(yaml, true);
  CHECK(on.entries == 0);
  CHECK(on.collisions == 0);
  CHECK(on.arrived == 150);
  CHECK(on.min_clearance >= 1.0 - 1e-6); // safety_threat_margin, over every swept step
  CHECK(on.ticks_changed > 0);
}

TEST_CASE("safe flight: a pop-up threat just ahead, not replanned around, is not entered", "[safety][mission]") {
  // Five UAVs fly east at about 15 m/s; at 4 s a threat appears on their way, its edge 15 m ahead of
  // the front (beyond the filter's braking distance, about 11 m, so the filter can keep out; the
  // route is not replanned, and the behaviours alone fly into it).
  const std::string yaml = R"(
world: {dt: 0.05, duration: 40, collision_radius: 1, target_radius: 15}
threats:
  - [100, 60, 10]
  - [100, -60, 10]
target: [250, 0]
uavs:
  - [0, 0]
  - [0, 12]
  - [0, -12]
  - [-12, 6]
  - [-12, -6]
events:
  - {t: 4.0, add_threat: [72, 0, 10]}
planner: {replan: false}
)";
  const Outcome off = fly(yaml, false);
  CHECK(off.entries >= 1);
  CHECK(off.min_clearance < -1.0);
  const Outcome on = fly(yaml, true);
  CHECK(on.entries == 0);
  CHECK(on.collisions == 0);
  CHECK(on.min_clearance >= 1.0 - 1e-6);
  CHECK(on.ticks_changed > 0);
}
