// libFuzzer target for the scenario loader (swarmnet::parseScenario).
//
// Every input must end in one of two ways:
//   - a ScenarioError whose message names the file ("fuzz.yaml: ..." or "fuzz.yaml:LINE: ..."), or
//   - a Scenario that satisfies every invariant validateScenario promises: all numbers finite,
//     radii > 0, at least one UAV, no duplicate start point, the target outside every threat, ...
// Anything else (another exception type, a crash, a sanitizer report, a broken invariant) aborts.
//
// Built with clang only (-fsanitize=fuzzer,address,undefined) by tests/fuzz/run_fuzz.sh; see
// tests/fuzz/CMakeLists.txt. Reproduce a crash with: fuzz_scenario CRASH_FILE
#include "swarmnet/params.hpp"
#include "swarmnet/scenario.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace {

const char* const kSource = "fuzz.yaml";

[[noreturn]] void broken(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz_scenario: invariant broken: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

void finite(double v, const char* key) {
  if (!std::isfinite(v)) {
    broken("a number in the accepted scenario is not finite", key);
  }
}

void finite(const swarmnet::Vec2& p, const char* key) {
  finite(p.x(), key);
  finite(p.y(), key);
}

void checkAccepted(const swarmnet::Scenario& s) {
  if (s.source != kSource) {
    broken("source is not the name given", s.source);
  }
  const auto& w = s.world;
  finite(w.dt, "world.dt");
  finite(w.duration, "world.duration");
  finite(w.collision_radius, "world.collision_radius");
  finite(w.target_radius, "world.target_radius");
  if (!(w.dt > 0.0) || !(w.duration > 0.0) || w.dt > w.duration) {
    broken("world.dt / world.duration out of range");
  }
  if (!(w.collision_radius >= 0.0) || !(w.target_radius > 0.0)) {
    broken("world radii out of range");
  }
  finite(s.target, "target");
  for (const auto& t : s.threats) {
    finite(t.center, "threats[].centre");
    finite(t.radius, "threats[].radius");
    if (!(t.radius > 0.0)) {
      broken("a threat radius is not > 0");
    }
    if (!((s.target - t.center).norm() > t.radius)) {
      broken("the target lies inside a threat");
    }
  }
  if (s.uavs.empty()) {
    broken("no UAVs");
  }
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    finite(s.uavs[i], "uavs[]");
    for (std::size_t j = 0; j < i; ++j) {
      if (s.uavs[i] == s.uavs[j]) {
        broken("duplicate start points");
      }
    }
  }
  const auto& p = s.planner;
  finite(p.k, "planner.k");
  finite(p.clearance, "planner.clearance");
  finite(p.replan_motion, "planner.replan_motion");
  if (!(p.k >= 0.0 && p.k <= 1.0) || !(p.clearance >= 0.0) || !(p.replan_motion > 0.0 && p.replan_motion <= 10.0)) {
    broken("planner parameters out of range");
  }
  // Every behaviour parameter, from the table (swarmnet/params.hpp) that behavior_params.def
  // generates: a parameter added there is checked here without an edit. The table's rows are the
  // struct's members (a static_assert in scenario.cpp and the table test in test_scenario.cpp),
  // all double: as many rows as doubles in the struct.
  const auto& b = s.behavior;
  const auto& table = swarmnet::behaviorParamTable();
  if (table.size() != sizeof(swarmnet::BehaviorParams) / sizeof(double)) {
    broken("the behaviour parameter table does not cover struct BehaviorParams");
  }
  for (const auto& row : table) {
    const double v = b.*row.member;
    finite(v, row.yaml_key);
    switch (row.bound) {
      case swarmnet::Bound::Positive:
        if (!(v > 0.0)) {
          broken("a behavior parameter that must be > 0 is not", row.yaml_key);
        }
        break;
      case swarmnet::Bound::NonNegative:
        if (!(v >= 0.0)) {
          broken("a behavior parameter that must be >= 0 is negative", row.yaml_key);
        }
        break;
      case swarmnet::Bound::Fraction:
        if (!(v > 0.0 && v <= 1.0)) {
          broken("a behavior parameter that must lie in (0, 1] does not", row.yaml_key);
        }
        break;
      case swarmnet::Bound::Flag:
        if (v != 0.0 && v != 1.0) {
          broken("a behavior switch that is neither 0 nor 1", row.yaml_key);
        }
        break;
    }
  }
  if (!(b.sense_radius > b.desired_distance)) {
    broken("behavior.r is not larger than behavior.d");
  }
  // Validation is idempotent: what parseScenario accepted, validateScenario accepts again.
  swarmnet::Scenario copy = s;
  copy.warnings.clear();
  try {
    swarmnet::validateScenario(copy);
  } catch (const swarmnet::ScenarioError& e) {
    broken("validateScenario rejects what parseScenario accepted", e.what());
  }
}

/// A rejection names the file first: "fuzz.yaml: ..." or "fuzz.yaml:LINE: ..." with LINE >= 1.
void checkRejected(const char* what) {
  const std::size_t n = std::strlen(kSource);
  if (std::strncmp(what, kSource, n) != 0 || (what[n] != ':')) {
    broken("the error does not start with the file name", what);
  }
  const char* rest = what + n + 1;
  if (*rest >= '0' && *rest <= '9') {
    char* end = nullptr;
    const long line = std::strtol(rest, &end, 10);
    if (line < 1 || *end != ':') {
      broken("the error has a bad line number", what);
    }
    rest = end + 1;
  }
  if (*rest != ' ' || rest[1] == '\0') {
    broken("the error has no problem after the file name", what);
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const swarmnet::Scenario s = swarmnet::parseScenario(text, kSource);
    checkAccepted(s);
  } catch (const swarmnet::ScenarioError& e) {
    checkRejected(e.what()); // the one clean rejection
  } catch (const std::exception& e) {
    broken("an exception other than ScenarioError escaped parseScenario", e.what());
  } catch (...) {
    broken("a non-std exception escaped parseScenario");
  }
  return 0;
}
