// swarm-scenario's generator: determinism, validity of the file, and the layout's guarantees.
#include "swarmnet/params.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/tools/offline.hpp"
#include "swarmnet/tools/scenario_gen.hpp"

#include "read_text.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>
#include <utility>
#include <unistd.h>

using swarmnet::Scenario;
using swarmnet::Vec2;
namespace tools = swarmnet::tools;

using swarmnet::test::readText;

namespace {

tools::GeneratorOptions options(std::uint64_t seed, int uavs, int threats, int popups = 0) {
  tools::GeneratorOptions o;
  o.seed = seed;
  o.uavs = uavs;
  o.threats = threats;
  o.popups = popups;
  return o;
}


/// Arc length along the polyline of the point nearest p, and that distance.
std::pair<double, double> projectOnto(const std::vector<Vec2>& line, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity(), best_arc = 0.0, arc = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vec2 a = line[i - 1], b = line[i];
    const double len = (b - a).norm();
    const double u = len > 0.0 ? std::clamp((p - a).dot(b - a) / (len * len), 0.0, 1.0) : 0.0;
    const double dist = (a + u * (b - a) - p).norm();
    if (dist < best) {
      best = dist;
      best_arc = arc + u * len;
    }
    arc += len;
  }
  return {best_arc, best};
}

std::string yamlOf(const tools::GeneratorOptions& o, const Scenario& base) {
  tools::GeneratorInfo info;
  const Scenario s = tools::generateScenario(o, base, &info);
  return tools::toYaml(s, tools::generatorHeader(o, "", info, s));
}

/// Writes `text` to a fresh file under the temp folder and loads it the way swarm-world does.
Scenario loadViaFile(const std::string& text, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("swarmnet-test-scenario-gen-" + std::to_string(::getpid()) + "-" + name + ".yaml");
  {
    std::ofstream out(path);
    out << text;
  }
  Scenario s = swarmnet::loadScenarioFile(path.string());
  std::filesystem::remove(path);
  return s;
}

/// The same threats, start block, target and duration (the events aside).
void checkSameField(const Scenario& s, const Scenario& plain) {
  REQUIRE(s.threats.size() == plain.threats.size());
  for (std::size_t i = 0; i < s.threats.size(); ++i) {
    CHECK(s.threats[i].center == plain.threats[i].center);
    CHECK(s.threats[i].radius == plain.threats[i].radius);
  }
  CHECK(s.target == plain.target);
  CHECK(s.uavs == plain.uavs);
  CHECK(s.world.duration == plain.world.duration);
}

bool sameBehavior(const swarmnet::BehaviorParams& a, const swarmnet::BehaviorParams& b) {
  static_assert(sizeof(swarmnet::BehaviorParams) % sizeof(double) == 0, "BehaviorParams: doubles only");
  return std::memcmp(&a, &b, sizeof a) == 0; // every field, also those added later
}

} // namespace

TEST_CASE("the built-in base is scenarios/paper2012.yaml", "[scenario_gen]") {
  const Scenario paper = swarmnet::loadScenarioFile(SWARMNET_SOURCE_DIR "/scenarios/paper2012.yaml");
  const Scenario base = tools::defaultBase();
  CHECK(base.world.dt == paper.world.dt);
  CHECK(base.world.collision_radius == paper.world.collision_radius);
  CHECK(base.world.target_radius == paper.world.target_radius);
  CHECK(base.planner.k == paper.planner.k);
  CHECK(base.planner.clearance == paper.planner.clearance);
  CHECK(base.planner.mode == paper.planner.mode);
  CHECK(sameBehavior(base.behavior, paper.behavior));
}

TEST_CASE("same seed, same bytes, another seed, another field", "[scenario_gen]") {
  const Scenario base = tools::defaultBase();
  for (const int n : {1, 5, 30}) {
    const std::string a = yamlOf(options(42, n, 10), base);
    const std::string b = yamlOf(options(42, n, 10), base);
    CHECK(a == b);
    const std::string c = yamlOf(options(43, n, 10), base);
    CHECK(a != c);
    const Scenario sa = tools::generateScenario(options(42, n, 10), base);
    const Scenario sc = tools::generateScenario(options(43, n, 10), base);
    bool differ = false;
    for (std::size_t i = 0; i < sa.threats.size(); ++i) {
      differ = differ || sa.threats[i].center != sc.threats[i].center || sa.threats[i].radius != sc.threats[i].radius;
    }
    CHECK(differ);
  }
  CHECK(tools::generatedName(options(42, 5, 10)) == "gen-s42-n5-m10");
}

TEST_CASE("the YAML loads, validates and reads back the generated values exactly", "[scenario_gen]") {
  const Scenario base = tools::defaultBase();
  for (const std::uint64_t seed : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{18446744073709551615ULL}}) {
    for (const int n : {1, 7, 30}) {
      for (const int m : {0, 3, 10}) {
        const auto o = options(seed, n, m);
        const Scenario s = tools::generateScenario(o, base);
        const std::string text = yamlOf(o, base);
        INFO("seed " << seed << " n " << n << " m " << m);
        CHECK(text.rfind("# Generated by: swarm-scenario --seed " + std::to_string(seed), 0) == 0);
        const Scenario back = loadViaFile(text, std::to_string(n) + "-" + std::to_string(m));
        CHECK(back.name == tools::generatedName(o));
        CHECK(back.warnings.empty());
        CHECK(back.clock == base.clock);
        REQUIRE(back.uavs.size() == static_cast<std::size_t>(n));
        REQUIRE(back.threats.size() == static_cast<std::size_t>(m));
        for (int i = 0; i < n; ++i) {
          CHECK(back.uavs[i] == s.uavs[i]);
        }
        for (int i = 0; i < m; ++i) {
          CHECK(back.threats[i].center == s.threats[i].center);
          CHECK(back.threats[i].radius == s.threats[i].radius);
        }
        CHECK(back.target == s.target);
        CHECK(back.world.dt == base.world.dt);
        CHECK(back.world.duration == s.world.duration);
        CHECK(back.world.collision_radius == base.world.collision_radius);
        CHECK(back.world.target_radius == base.world.target_radius);
        CHECK(back.planner.k == base.planner.k);
        CHECK(back.planner.mode == base.planner.mode);
        CHECK(back.planner.clearance == base.planner.clearance);
        CHECK(sameBehavior(back.behavior, base.behavior));
      }
    }
  }
}

TEST_CASE("layout: start block, clearances, a clear route, duration growing with N", "[scenario_gen]") {
  const Scenario base = tools::defaultBase();
  const double l = base.behavior.safety_margin;
  const double d = base.behavior.desired_distance;
  for (const std::uint64_t seed : {1, 2, 3}) {
    double last_duration = 0.0;
    double last_distance = 0.0;
    for (const int n : {1, 5, 30, 100, 300}) {
      INFO("seed " << seed << " n " << n);
      tools::GeneratorInfo info;
      const Scenario s = tools::generateScenario(options(seed, n, 10), base, &info);
      REQUIRE(s.uavs.size() == static_cast<std::size_t>(n));
      REQUIRE(s.threats.size() == 10);
      // Near-square grid, ids along the rows.
      CHECK(info.cols == static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
      CHECK(info.rows * info.cols >= n);
      CHECK((info.rows - 1) * info.cols < n);
      CHECK(info.cols - info.rows <= 1);
      CHECK(s.uavs[0] == Vec2(0.0, 0.0));
      for (int i = 1; i < n; ++i) {
        const bool same_row = i / info.cols == (i - 1) / info.cols;
        if (same_row) {
          CHECK(s.uavs[i].x() - s.uavs[i - 1].x() == d);
          CHECK(s.uavs[i].y() == s.uavs[i - 1].y());
        } else {
          CHECK(s.uavs[i].y() - s.uavs[i - 1].y() == d);
        }
      }
      // Start spacing == d: every UAV's nearest neighbour is exactly d away.
      if (n > 1) {
        for (int i = 0; i < n; ++i) {
          double nearest = std::numeric_limits<double>::infinity();
          for (int j = 0; j < n; ++j) {
            if (j != i) {
              nearest = std::min(nearest, (s.uavs[i] - s.uavs[j]).norm());
            }
          }
          CHECK(nearest == Approx(d).epsilon(1e-12));
        }
      }
      // Clear of the threats.
      for (const auto& t : s.threats) {
        CHECK(t.radius >= 8.0);
        CHECK(t.radius <= 15.0);
        CHECK((s.target - t.center).norm() >= t.radius + l + base.world.target_radius);
        for (const auto& u : s.uavs) {
          CHECK((u - t.center).norm() - t.radius >= l + d); // the block keeps l + d
        }
      }
      for (std::size_t i = 0; i < s.threats.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          const double gap = (s.threats[i].center - s.threats[j].center).norm() - s.threats[i].radius - s.threats[j].radius;
          CHECK(gap >= 2.0 * l + d);
        }
      }
      // The planner (safe mode) finds a route clear by the planner's clearance.
      auto config = swarmnet::planner::PlannerConfig::from(s.planner);
      config.mode = swarmnet::CostMode::Safe;
      const auto route = swarmnet::planner::plan(s.threats, swarmnet::swarmStart(s), s.target, config);
      REQUIRE(route.found);
      CHECK(route.min_clearance >= base.planner.clearance);
      CHECK(route.intrusion == 0.0);
      CHECK(route.length == info.route_length);
      CHECK(route.length <= tools::kMaxDetour * info.distance);
      // Generous duration: 3 x route / v + 30 s at least, growing with N.
      CHECK(s.world.duration >= 3.0 * route.length / s.behavior.migration_speed + 30.0);
      CHECK(s.world.duration > last_duration);
      CHECK(info.distance > last_distance);
      last_duration = s.world.duration;
      last_distance = info.distance;
      // Exact 0.01 m coordinates.
      for (const auto& t : s.threats) {
        CHECK(t.center.x() == std::round(t.center.x() * 100.0) / 100.0);
        CHECK(t.center.y() == std::round(t.center.y() * 100.0) / 100.0);
      }
    }
  }
}

TEST_CASE("the options spacing and clearance, and the settings of another base", "[scenario_gen]") {
  const std::string base_text = R"(
name: other
clock: realtime
world: {dt: 0.02, duration: 10, collision_radius: 0.5, target_radius: 10}
threats: []
target: [1, 1]
uavs: [[0, 0]]
planner: {k: 0.3, cost: paper, clearance: 6}
behavior: {d: 10, r: 14, l: 8, v: 12, max_speed: 18, path_radius: 9, weights: {neighbour: 3, path: 0.7}}
)";
  const Scenario base = swarmnet::parseScenario(base_text, "other.yaml");
  auto o = options(5, 9, 8);
  o.spacing = 7.5;
  o.clearance = 12.0;
  tools::GeneratorInfo info;
  const Scenario s = tools::generateScenario(o, base, &info);
  const Scenario back = swarmnet::parseScenario(tools::toYaml(s, "h"), "back.yaml");
  CHECK(back.clock == swarmnet::ClockMode::Realtime);
  CHECK(back.world.dt == 0.02);
  CHECK(back.world.collision_radius == 0.5);
  CHECK(back.world.target_radius == 10.0);
  CHECK(back.planner.k == 0.3);
  CHECK(back.planner.mode == swarmnet::CostMode::Paper);
  CHECK(back.planner.clearance == 6.0);
  CHECK(sameBehavior(back.behavior, base.behavior));
  CHECK(back.uavs[1] - back.uavs[0] == Vec2(7.5, 0.0));
  CHECK(back.uavs[3] - back.uavs[0] == Vec2(0.0, 7.5));
  CHECK(info.route_clearance >= 12.0);
  CHECK(info.required_clearance == 12.0);
  for (const auto& t : s.threats) {
    CHECK((s.target - t.center).norm() >= t.radius + 8.0 + 10.0);
  }
}

TEST_CASE("bad generator options are rejected with the option's name", "[scenario_gen]") {
  const Scenario base = tools::defaultBase();
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(tools::generateScenario(options(1, 0, 10), base), Contains("--uavs"));
  CHECK_THROWS_WITH(tools::generateScenario(options(1, tools::kMaxUavs + 1, 10), base), Contains("--uavs"));
  CHECK_THROWS_WITH(tools::generateScenario(options(1, 5, -1), base), Contains("--threats"));
  CHECK_THROWS_WITH(tools::validate(options(1, 5, 10, -1), base), Contains("option '--popups' must be 0..10"));
  CHECK_THROWS_WITH(tools::validate(options(1, 5, 10, tools::kMaxPopups + 1), base), Contains("--popups"));
  CHECK_THROWS_WITH(tools::generateScenario(options(1, 5, 10, tools::kMaxPopups + 1), base), Contains("--popups"));
  CHECK_NOTHROW(tools::validate(options(1, 5, 10, tools::kMaxPopups), base));
  auto o = options(1, 5, 10);
  o.spacing = 1.0; // == the collision radius
  CHECK_THROWS_WITH(tools::generateScenario(o, base), Contains("--spacing"));
  o.spacing = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(tools::validate(o, base), Contains("--spacing"));
  o = options(1, 5, 10);
  o.clearance = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(tools::validate(o, base), Contains("--clearance"));
  // A field that cannot be drawn: a GeneratorError, not a hang.
  o = options(1, 5, 10);
  o.clearance = 900.0;
  o.max_fields = 3;
  CHECK_THROWS_AS(tools::generateScenario(o, base), tools::GeneratorError);
}

TEST_CASE("many threats still give a valid field", "[scenario_gen]") {
  const Scenario base = tools::defaultBase();
  tools::GeneratorInfo info;
  const Scenario s = tools::generateScenario(options(9, 20, 60), base, &info);
  CHECK(s.threats.size() == 60);
  CHECK(info.route_clearance >= base.planner.clearance);
  CHECK_NOTHROW(swarmnet::parseScenario(tools::toYaml(s, ""), "many.yaml"));
}

// ---------------------------------------------------------------------------------------------
// Pop-ups (--popups P)

TEST_CASE("without pop-ups the files are byte for byte those of before --popups existed", "[scenario_gen][popups]") {
  // tests/data/generated/: swarm-scenario's output before --popups was added (same options, no --base).
  // Since the parameter tables (2026-12-20) the writer gives every planner key (replan and
  // replan_motion were left out) and each world and planner key's unit; the fields, starts and
  // values are those of before, line for line.
  struct Golden {
    const char* file;
    tools::GeneratorOptions options;
  };
  auto with = [](tools::GeneratorOptions o, double spacing, double clearance) {
    o.spacing = spacing;
    o.clearance = clearance;
    return o;
  };
  const std::vector<Golden> golden = {
      {"s0-n1-m0.yaml", options(0, 1, 0)},
      {"s1-n10-m3.yaml", options(1, 10, 3)},
      {"s42-n30-m10.yaml", options(42, 30, 10)},
      {"s18446744073709551615-n5-m10.yaml", options(18446744073709551615ULL, 5, 10)},
      {"s5-n9-m8-spacing7.5-clearance12.yaml", with(options(5, 9, 8), 7.5, 12.0)},
  };
  const Scenario base = tools::defaultBase();
  for (const auto& g : golden) {
    INFO(g.file);
    const std::string expected = readText(std::string(SWARMNET_SOURCE_DIR "/tests/data/generated/") + g.file);
    CHECK(yamlOf(g.options, base) == expected);
    tools::GeneratorInfo info;
    const Scenario s = tools::generateScenario(g.options, base, &info);
    CHECK(s.events.empty());
    CHECK(info.popups.empty());
    CHECK(info.popup_free_time == 0.0); // not flown
  }
}

TEST_CASE("pop-ups: add_threat events on the route ahead of the swarm, clear of every UAV", "[scenario_gen][popups]") {
  const Scenario base = tools::defaultBase();
  const double l = base.behavior.safety_margin;
  const double v = base.behavior.migration_speed;
  const double rt = base.world.target_radius;
  struct Case {
    std::uint64_t seed;
    int uavs, threats;
  };
  for (const Case c : {Case{1, 10, 8}, Case{2, 10, 8}, Case{3, 30, 8}, Case{4, 5, 10}, Case{5, 1, 0}, Case{6, 100, 10}}) {
    INFO("seed " << c.seed << " n " << c.uavs << " m " << c.threats);
    const auto o = options(c.seed, c.uavs, c.threats, 2);
    tools::GeneratorInfo info;
    const Scenario gen = tools::generateScenario(o, base, &info);
    const std::string text = yamlOf(o, base);
    CHECK(text.rfind("# Generated by: swarm-scenario --seed " + std::to_string(c.seed) + " --uavs " +
                         std::to_string(c.uavs) + " --threats " + std::to_string(c.threats) + " --popups 2\n",
                     0) == 0);
    CHECK(text.find("\nevents:") != std::string::npos);
    const Scenario s = loadViaFile(text, "popups-" + std::to_string(c.seed));
    CHECK(s.name == tools::generatedName(o));
    CHECK(s.name == "gen-s" + std::to_string(c.seed) + "-n" + std::to_string(c.uavs) + "-m" +
                        std::to_string(c.threats) + "-p2");

    // The field is the one without pop-ups.
    const Scenario plain = tools::generateScenario(options(c.seed, c.uavs, c.threats), base);
    checkSameField(s, plain);

    // Two add_threat events in time order, ids M+1 and M+2, read back exactly.
    REQUIRE(s.events.size() == 2);
    REQUIRE(gen.events.size() == 2);
    REQUIRE(info.popups.size() == 2);
    CHECK(s.events[0].t <= s.events[1].t);
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(s.events[k].kind == swarmnet::ThreatEvent::Kind::Add);
      CHECK(s.events[k].id == static_cast<std::uint32_t>(c.threats + 1 + static_cast<int>(k)));
      CHECK(s.events[k].t == gen.events[k].t);
      CHECK(s.events[k].threat.center == gen.events[k].threat.center);
      CHECK(s.events[k].threat.radius == gen.events[k].threat.radius);
    }

    // The flight without pop-ups, and the route it flies (planned here independently).
    const auto flight = tools::flyOffline(plain);
    const auto route = swarmnet::planner::plan(plain.threats, swarmnet::swarmStart(plain), plain.target,
                                               swarmnet::planner::PlannerConfig::from(plain.planner));
    REQUIRE(route.found);
    CHECK(route.waypoints == info.popup_route);
    double first_arrival = std::numeric_limits<double>::infinity();
    for (const auto& u : flight.report.uavs) {
      if (u.arrived) {
        first_arrival = std::min(first_arrival, u.arrival_time_s);
      }
    }
    CHECK(info.popup_free_time == first_arrival);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& e = s.events[k];
      const double r = e.threat.radius;
      INFO("pop-up " << k + 1 << " at t = " << e.t << ", centre (" << e.threat.center.x() << ", "
                     << e.threat.center.y() << "), r = " << r);
      CHECK(r >= o.radius_min);
      CHECK(r <= o.radius_max);
      CHECK(e.t >= 0.2 * first_arrival - 0.05);
      CHECK(e.t <= 0.6 * first_arrival + 0.05);
      // The reference flight: with the pop-ups before this one (it replans around them); the first
      // one's is the flight without pop-ups, and its route the one planned above.
      Scenario earlier = plain;
      earlier.events.assign(s.events.begin(), s.events.begin() + static_cast<std::ptrdiff_t>(k));
      const auto ref = k == 0 ? flight : tools::flyOffline(earlier);
      std::vector<Vec2> flown = ref.report.routes.front().waypoints;
      for (const auto& v : ref.report.routes) {
        if (v.t <= e.t + 1e-9) {
          flown = v.waypoints;
        }
      }
      if (k == 0) {
        CHECK(flown == route.waypoints);
      }
      // On the route the swarm flies then (the centre is rounded to 0.01 m).
      const auto [centre_arc, off_route] = projectOnto(flown, e.threat.center);
      CHECK(off_route < 1.0);
      CHECK((s.target - e.threat.center).norm() >= r + rt);
      // The UAVs of the flight at the first tick at or after t.
      double tick = -1.0;
      for (const auto& smp : ref.samples) {
        if (smp.t >= e.t - 1e-9) {
          tick = smp.t;
          break;
        }
      }
      REQUIRE(tick >= 0.0);
      CHECK(tick == info.popups[k].tick_time);
      Vec2 centroid = Vec2::Zero();
      int count = 0;
      double front_arc = -std::numeric_limits<double>::infinity();
      for (const auto& smp : ref.samples) {
        if (smp.t != tick) {
          continue;
        }
        centroid += smp.position;
        ++count;
        // Not on top of a UAV: every one a second of flight beyond the safety margin.
        CHECK((smp.position - e.threat.center).norm() >= r + l + tools::kPopupClear * v);
        front_arc = std::max(front_arc, projectOnto(flown, smp.position).first);
      }
      REQUIRE(count > 0);
      centroid /= count;
      const double centroid_arc = projectOnto(flown, centroid).first;
      CHECK(centroid_arc == Approx(info.popups[k].centroid_arc).margin(1e-6));
      // Ahead of the centroid and of the whole swarm along the route: r + l + 2 s x v beyond its front.
      CHECK(centre_arc > centroid_arc);
      CHECK(centre_arc - front_arc >= r + l + tools::kPopupLead * v - 0.05);
      // In the way: a UAV of that flight (a swarm that does not react to this pop-up) is inside
      // the disc after it appeared.
      bool entered = false;
      for (const auto& smp : ref.samples) {
        entered = entered || (smp.t >= e.t && (smp.position - e.threat.center).norm() < e.threat.radius);
      }
      CHECK(entered);
    }
    // At least min(3 s, window / 4) apart, in time order.
    CHECK(s.events[1].t - s.events[0].t >= info.popup_separation - 1e-9);
    CHECK(info.popup_separation ==
          Approx(std::min(tools::kPopupSeparation, (info.popup_window_end - 0.2 * first_arrival) / 4.0)));
  }
}

TEST_CASE("pop-ups keep the gap to the other threats when they can", "[scenario_gen][popups]") {
  const Scenario base = tools::defaultBase();
  const double gap = 2.0 * base.behavior.safety_margin + base.behavior.desired_distance;
  int kept = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    tools::GeneratorInfo info;
    const Scenario s = tools::generateScenario(options(seed, 10, 8, 2), base, &info);
    for (std::size_t k = 0; k < s.events.size(); ++k) {
      const auto& t = s.events[k].threat;
      double nearest = std::numeric_limits<double>::infinity(); // edge to edge
      for (const auto& other : s.threats) {
        nearest = std::min(nearest, (t.center - other.center).norm() - t.radius - other.radius);
      }
      for (std::size_t j = 0; j < k; ++j) {
        const auto& other = s.events[j].threat;
        nearest = std::min(nearest, (t.center - other.center).norm() - t.radius - other.radius);
      }
      INFO("seed " << seed << " pop-up " << k + 1 << ": pass " << info.popups[k].pass << ", nearest " << nearest);
      if (info.popups[k].pass == 0) {
        CHECK(nearest >= gap);
        ++kept;
      } else if (info.popups[k].pass == 1) {
        CHECK(nearest >= 0.0);
      }
    }
  }
  CHECK(kept > 0);
}

TEST_CASE("pop-ups: same seed, same text, another seed, other pop-ups", "[scenario_gen][popups]") {
  const Scenario base = tools::defaultBase();
  const std::string a = yamlOf(options(7, 10, 8, 2), base);
  CHECK(a == yamlOf(options(7, 10, 8, 2), base));
  const std::string b = yamlOf(options(8, 10, 8, 2), base);
  CHECK(a != b);
  const std::string three = yamlOf(options(7, 10, 8, 3), base);
  CHECK(three != a);
  CHECK(swarmnet::parseScenario(three, "three.yaml").events.size() == 3);
}

TEST_CASE("pop-ups without room on the route: a GeneratorError", "[scenario_gen][popups]") {
  const Scenario base = tools::defaultBase();
  auto o = options(1, 1, 0, 1);
  o.base_distance = 20.0; // a 32 m route: no room ahead of the UAV before the target region
  CHECK_THROWS_AS(tools::generateScenario(o, base), tools::GeneratorError);
  CHECK_THROWS_WITH(tools::generateScenario(o, base), Catch::Matchers::Contains("no room for pop-ups"));
  o.popups = 0;
  CHECK_NOTHROW(tools::generateScenario(o, base));
}

TEST_CASE("toYaml writes every kind of event so that it reads back", "[scenario_gen][popups]") {
  Scenario s = tools::generateScenario(options(3, 4, 2), tools::defaultBase());
  swarmnet::ThreatEvent move;
  move.t = 0.0;
  move.kind = swarmnet::ThreatEvent::Kind::Move;
  move.id = 2;
  move.velocity = Vec2(0.0, -1.5);
  swarmnet::ThreatEvent add;
  add.t = 5.25;
  add.kind = swarmnet::ThreatEvent::Kind::Add;
  add.id = 3;
  add.threat.center = Vec2(120.5, 80.0);
  add.threat.radius = 10.0;
  swarmnet::ThreatEvent remove;
  remove.t = 9.0;
  remove.kind = swarmnet::ThreatEvent::Kind::Remove;
  remove.id = 1;
  s.events = {move, add, remove};
  const std::string text = tools::toYaml(s, "");
  CHECK(text.find("  - {t: 0, move_threat: {id: 2, velocity: [0, -1.5]}}") != std::string::npos);
  CHECK(text.find("  - {t: 5.25, add_threat: [120.5, 80, 10]}") != std::string::npos);
  CHECK(text.find("  - {t: 9, remove_threat: 1}") != std::string::npos);
  const Scenario back = swarmnet::parseScenario(text, "events.yaml");
  REQUIRE(back.events.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(back.events[i].kind == s.events[i].kind);
    CHECK(back.events[i].t == s.events[i].t);
    CHECK(back.events[i].id == s.events[i].id);
    CHECK(back.events[i].threat.center == s.events[i].threat.center);
    CHECK(back.events[i].threat.radius == s.events[i].threat.radius);
    CHECK(back.events[i].velocity == s.events[i].velocity);
  }
}

TEST_CASE("toYaml writes the radio so that it reads back exactly", "[scenario_gen][radio]") {
  Scenario base = tools::generateScenario(options(4, 5, 3), tools::defaultBase());
  // The default perfect radio: no block (files without a radio stay as they were).
  CHECK(tools::toYaml(base, "").find("radio:") == std::string::npos);
  auto same = [](const swarmnet::RadioParams& a, const swarmnet::RadioParams& b) {
    return a.model == b.model && a.range == b.range && a.loss == b.loss && a.latency_ticks == b.latency_ticks &&
           a.seed == b.seed && a.path_loss_exponent == b.path_loss_exponent && a.shadowing_db == b.shadowing_db &&
           a.hold_ticks == b.hold_ticks;
  };
  std::vector<swarmnet::RadioParams> radios;
  swarmnet::RadioParams disc;
  disc.model = swarmnet::RadioModel::Disc;
  disc.range = 0.1 + 0.2; // not short in decimal: the writer must give all the digits
  disc.loss = 1.0 / 3.0;
  disc.latency_ticks = 7;
  disc.seed = 18446744073709551557ULL; // beyond 2^53
  disc.hold_ticks = 0;                 // not the disc's default (3): written, read back
  radios.push_back(disc);
  swarmnet::RadioParams ld;
  ld.model = swarmnet::RadioModel::LogDistance;
  ld.range = 37.123456789012345;
  ld.loss = 1e-7;
  ld.path_loss_exponent = 2.0 / 3.0 + 2.0;
  ld.shadowing_db = 5.5;
  ld.hold_ticks = 12;
  radios.push_back(ld);
  swarmnet::RadioParams perfect; // the perfect radio with a non-default key: written, and valid
  perfect.hold_ticks = 4;
  radios.push_back(perfect);
  for (const auto& r : radios) {
    CAPTURE(swarmnet::toString(r.model));
    Scenario s = base;
    s.radio = r;
    const std::string text = tools::toYaml(s, "radio");
    CHECK(text.find("radio:") != std::string::npos);
    const Scenario back = swarmnet::parseScenario(text, "radio.yaml");
    CHECK(same(back.radio, r));
    CHECK(tools::toYaml(back, "radio") == text);
  }
}

// ---------------------------------------------------------------------------------------------
// Field density (--density RHO) and moving threats (--moving K)

namespace {

tools::GeneratorOptions dense(std::uint64_t seed, int uavs, double density, int moving = 0, int popups = 0) {
  tools::GeneratorOptions o = options(seed, uavs, 10, popups);
  o.density = density;
  o.moving = moving;
  return o;
}

/// [m^2] The threat box of a generated file: its UAVs' and target's bounding box grown by the margin.
double fileBoxArea(const Scenario& s, double margin) {
  Vec2 lo = s.target, hi = s.target;
  for (const Vec2& u : s.uavs) {
    lo = lo.cwiseMin(u);
    hi = hi.cwiseMax(u);
  }
  return ((hi.array() + margin) - (lo.array() - margin)).prod();
}

/// Distance from p to the rectangle [lo, hi] (0 inside).
double toRect(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  const Vec2 out = (lo - p).cwiseMax(p - hi).cwiseMax(Vec2::Zero());
  return out.norm();
}

} // namespace

TEST_CASE("density: M = round(RHO x threat box) on the file's own box, the smallest such M", "[scenario_gen][density]") {
  const Scenario base = tools::defaultBase();
  int grew = 0;
  for (const int n : {1, 10, 30, 100, 300}) {
    for (const double rho : {0.0, 0.3, 1.0, 1.6}) {
      const std::uint64_t seed = 7000 + static_cast<std::uint64_t>(n);
      const auto o = dense(seed, n, rho);
      INFO("n " << n << " density " << rho);
      tools::GeneratorInfo info;
      const std::string text = yamlOf(o, base);
      const Scenario s = loadViaFile(text, "density");
      const int m = static_cast<int>(s.threats.size());
      CHECK(m == tools::fieldThreats(o, base));
      // The definition, on the file: |M - RHO x A / 1 ha| <= 0.5, A the file's threat box.
      const double area = fileBoxArea(s, o.field_margin);
      CHECK(area == tools::threatBoxArea(o, base, m));
      CHECK(std::abs(m - rho * area / 1e4) <= 0.5);
      // The smallest: one threat fewer would be short of its own box's density.
      if (m > 0) {
        CHECK(m - 1 < std::round(rho * tools::threatBoxArea(o, base, m - 1) / 1e4));
        grew += tools::threatBoxArea(o, base, m) > tools::threatBoxArea(o, base, 0) ? 1 : 0;
      } else {
        CHECK(rho * area / 1e4 < 0.5);
      }
      // The field is the one --threats M draws with that seed; header and name say so.
      const std::string plain = yamlOf(options(seed, n, m), base);
      const auto field_start = [](const std::string& t) { return t.substr(t.find("\nname:")); };
      CHECK(field_start(text) == field_start(plain));
      CHECK(text.rfind("# Generated by: swarm-scenario --seed " + std::to_string(seed) + " --uavs " + std::to_string(n) +
                           " --density " + swarmnet::shortestNumber(rho) + "\n",
                       0) == 0);
      CHECK_THAT(text, Catch::Matchers::Contains("# Density " + swarmnet::shortestNumber(rho) + " threats per hectare"));
      CHECK(s.name == "gen-s" + std::to_string(seed) + "-n" + std::to_string(n) + "-m" + std::to_string(m));
      // Same seed and density, same bytes.
      CHECK(yamlOf(o, base) == text);
    }
  }
  CHECK(grew > 0); // some densities needed a larger box than the smallest one: the fixed point was at work
  // A larger swarm's field is larger: at one density it has more threats.
  CHECK(tools::fieldThreats(dense(1, 300, 1.0), base) > tools::fieldThreats(dense(1, 10, 1.0), base));
}

TEST_CASE("moving threats: K move_threat events at t = 0, speeds in range, off the block and the target", "[scenario_gen][moving]") {
  const Scenario base = tools::defaultBase();
  const double l = base.behavior.safety_margin;
  const double d = base.behavior.desired_distance;
  const double v = base.behavior.migration_speed;
  const double rt = base.world.target_radius;
  const double s_hi = std::min(tools::kMoveSpeedMax, tools::kMoveSpeedFraction * v);
  const double s_lo = s_hi / 4.0;
  CHECK(s_hi == 4.0);
  CHECK(s_lo == 1.0);
  double lowest = 1e9, highest = 0.0;
  for (const int n : {1, 30, 100, 300}) {
    for (const std::uint64_t seed : {11, 12, 13}) {
      for (const int k : {1, 3, 10}) {
        INFO("n " << n << " seed " << seed << " K " << k);
        auto o = options(seed, n, 10);
        o.moving = k;
        tools::GeneratorInfo info;
        const Scenario gen = tools::generateScenario(o, base, &info);
        const std::string text = yamlOf(o, base);
        CHECK(text == yamlOf(o, base)); // same seed, same bytes
        CHECK(text.rfind("# Generated by: swarm-scenario --seed " + std::to_string(seed) + " --uavs " +
                             std::to_string(n) + " --threats 10 --moving " + std::to_string(k) + "\n",
                         0) == 0);
        const Scenario s = loadViaFile(text, "moving");
        CHECK(s.name == tools::generatedName(o));
        CHECK(s.name == "gen-s" + std::to_string(seed) + "-n" + std::to_string(n) + "-m10-k" + std::to_string(k));
        CHECK(s.warnings.empty());
        // The field, block, target and duration are those without --moving.
        checkSameField(s, tools::generateScenario(options(seed, n, 10), base));
        // K events, move_threat at t = 0, distinct ids in increasing order, read back exactly.
        REQUIRE(s.events.size() == static_cast<std::size_t>(k));
        REQUIRE(info.movers.size() == static_cast<std::size_t>(k));
        Vec2 lo = s.uavs.front(), hi = s.uavs.front();
        for (const Vec2& u : s.uavs) {
          lo = lo.cwiseMin(u);
          hi = hi.cwiseMax(u);
        }
        const double block_time = tools::kMoveBlockTime + (hi - lo).norm() / v;
        CHECK(info.block_time == Approx(block_time));
        for (std::size_t e = 0; e < s.events.size(); ++e) {
          const auto& ev = s.events[e];
          CHECK(ev.kind == swarmnet::ThreatEvent::Kind::Move);
          CHECK(ev.t == 0.0);
          CHECK(ev.id >= 1);
          CHECK(ev.id <= 10);
          if (e > 0) {
            CHECK(ev.id > s.events[e - 1].id);
          }
          CHECK(ev.velocity == gen.events[e].velocity);
          CHECK(ev.velocity == info.movers[e].velocity);
          // 0.01 m/s components, the speed in [s_lo, s_hi].
          CHECK(ev.velocity.x() == std::round(ev.velocity.x() * 100.0) / 100.0);
          CHECK(ev.velocity.y() == std::round(ev.velocity.y() * 100.0) / 100.0);
          const double speed = ev.velocity.norm();
          CHECK(speed >= s_lo);
          CHECK(speed <= s_hi);
          lowest = std::min(lowest, speed);
          highest = std::max(highest, speed);
          // Off the block (r + l + d) for its first tau_b seconds, off the target region
          // (r + l + target_radius) for the whole mission: sampled every 0.01 s.
          const auto& th = s.threats[ev.id - 1];
          for (double t = 0.0; t <= block_time; t += 0.01) {
            CHECK(toRect(th.center + ev.velocity * t, lo, hi) >= th.radius + l + d - 1e-9);
          }
          for (double t = 0.0; t <= s.world.duration; t += 0.01) {
            CHECK((th.center + ev.velocity * t - s.target).norm() >= th.radius + l + rt - 1e-9);
          }
        }
        CHECK_THAT(text, Catch::Matchers::Contains("# " + std::to_string(k) + " moving (move_threat at t = 0): T"));
        CHECK_THAT(text, Catch::Matchers::Contains("move_threat velocity in m/s"));
      }
    }
  }
  // The draws cover the range.
  CHECK(lowest < s_lo + 0.5);
  CHECK(highest > s_hi - 0.5);
}

TEST_CASE("moving threats: the speed range follows a slower migration speed", "[scenario_gen][moving]") {
  Scenario base = tools::defaultBase();
  base.behavior.migration_speed = 8.0; // s_hi = 0.3 x 8 = 2.4 m/s, s_lo = 0.6 m/s
  auto o = options(21, 10, 10);
  o.moving = 10;
  tools::GeneratorInfo info;
  const Scenario s = tools::generateScenario(o, base, &info);
  CHECK(info.speed_max == Approx(2.4));
  CHECK(info.speed_min == Approx(0.6));
  REQUIRE(s.events.size() == 10);
  for (const auto& ev : s.events) {
    CHECK(ev.velocity.norm() >= info.speed_min);
    CHECK(ev.velocity.norm() <= info.speed_max);
  }
}

TEST_CASE("moving threats with pop-ups: moves first, pop-ups after, placed against the moving field", "[scenario_gen][moving][popups]") {
  const Scenario base = tools::defaultBase();
  const double gap = 2.0 * base.behavior.safety_margin + base.behavior.desired_distance;
  for (const std::uint64_t seed : {31, 32}) {
    INFO("seed " << seed);
    auto o = options(seed, 30, 10, 1);
    o.moving = 2;
    tools::GeneratorInfo info;
    const std::string text = yamlOf(o, base);
    CHECK(text == yamlOf(o, base));
    const Scenario s = loadViaFile(text, "moving-popups");
    tools::generateScenario(o, base, &info);
    REQUIRE(s.events.size() == 3);
    CHECK(s.events[0].kind == swarmnet::ThreatEvent::Kind::Move);
    CHECK(s.events[1].kind == swarmnet::ThreatEvent::Kind::Move);
    CHECK(s.events[2].kind == swarmnet::ThreatEvent::Kind::Add);
    CHECK(s.events[2].id == 11);
    CHECK(s.events[2].t > 0.0);
    // The movers are those without pop-ups (drawn before them).
    auto moving_only = options(seed, 30, 10);
    moving_only.moving = 2;
    const Scenario m = tools::generateScenario(moving_only, base);
    REQUIRE(m.events.size() == 2);
    CHECK(m.events[0].velocity == s.events[0].velocity);
    CHECK(m.events[1].velocity == s.events[1].velocity);
    // The pop-up's gap is kept to where each threat is at its t.
    const auto& p = s.events[2];
    if (info.popups.at(0).pass == 0) {
      for (std::size_t i = 0; i < s.threats.size(); ++i) {
        Vec2 c = s.threats[i].center;
        for (std::size_t e = 0; e < 2; ++e) {
          if (s.events[e].id == i + 1) {
            c += s.events[e].velocity * p.t;
          }
        }
        CHECK((p.threat.center - c).norm() - p.threat.radius - s.threats[i].radius >= gap);
      }
    }
    // The reference flight the pop-up was placed against is the moving field's.
    CHECK(info.popup_free_time > 0.0);
  }
}

TEST_CASE("density and moving threats: bad values are rejected with the option's name", "[scenario_gen][density][moving]") {
  const Scenario base = tools::defaultBase();
  using Catch::Matchers::Contains;
  auto o = dense(1, 10, std::numeric_limits<double>::quiet_NaN());
  CHECK_THROWS_WITH(tools::validate(o, base), Contains("option '--density'"));
  o.density = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(tools::generateScenario(o, base), Contains("option '--density'"));
  o.density = 50.0; // no field is that dense: the box grows with its threats
  CHECK_THROWS_WITH(tools::validate(o, base), Contains("option '--density'"));
  CHECK_THROWS_WITH(tools::generateScenario(o, base), Contains("denser than any field"));
  o = options(1, 10, 3);
  o.moving = 4;
  CHECK_THROWS_WITH(tools::validate(o, base), Contains("option '--moving' must be 0..3"));
  o.moving = -1;
  CHECK_THROWS_WITH(tools::generateScenario(o, base), Contains("option '--moving'"));
  o = dense(1, 10, 0.0, 1); // density 0: no threats, so none can move
  CHECK_THROWS_WITH(tools::validate(o, base), Contains("option '--moving' must be 0..0"));
  o.moving = 0;
  CHECK(tools::generateScenario(o, base).threats.empty());
}

TEST_CASE("without --density and --moving the generator draws nothing more", "[scenario_gen][density][moving]") {
  const Scenario base = tools::defaultBase();
  auto o = options(42, 30, 10);
  tools::GeneratorInfo info;
  const Scenario s = tools::generateScenario(o, base, &info);
  CHECK(s.events.empty());
  CHECK(info.movers.empty());
  CHECK(info.speed_max == 0.0);
  CHECK(yamlOf(o, base).find("Density") == std::string::npos);
  o.moving = 0;
  o.density = -1.0;
  CHECK(yamlOf(o, base) == yamlOf(options(42, 30, 10), base));
}
