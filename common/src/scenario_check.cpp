// The scenario's checks: every value against its table row's bound or range, and the rules that
// tie values together (the target outside every threat, distinct starts, the radio model's keys,
// the events in time order on threats that exist). Apart from the YAML reader (scenario.cpp), so
// that a mission received over DDS (convert.cpp) is checked by the same code as a file.
#include "swarmnet/scenario.hpp"

#include "swarmnet/params.hpp"

#include "choice_list.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace swarmnet {

namespace {

using detail::choiceList;

/// Every row's range (numbers and whole numbers) and every enumeration's value, naming
/// group + "." + yaml_key. An unset row may also be 0.
template <class S, class Fail>
void validateSettings(const std::string& group, const std::vector<SettingSpec<S>>& table, const S& values,
                      const Fail& fail) {
  for (const auto& row : table) {
    const std::string key = group + "." + row.yaml_key;
    std::visit(
        [&](auto member) {
          const auto& v = values.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            if (const std::string problem = numberProblem(row.range, row.presence, row.unit, v); !problem.empty()) {
              fail(key, problem + ", got " + std::to_string(v));
            }
          } else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
            if (!row.range.contains(static_cast<double>(v))) {
              const bool at_most = row.range.lo <= 0.0 && !row.range.lo_open;
              const std::string u = std::string(row.unit) == "-" ? "" : std::string(" [") + row.unit + "]";
              fail(key, (at_most ? "must be at most " + shortestNumber(row.range.hi) + u : row.range.must(row.unit)) +
                            ", got " + std::to_string(v));
            }
          } else if constexpr (std::is_enum_v<T>) {
            bool known = false;
            for (const auto& c : param::choices(T{})) {
              known = known || c.value == v;
            }
            if (!known) {
              fail(key, "unknown value " + std::to_string(static_cast<int>(v)) + " (expected " + choiceList<T>() + ")");
            }
          }
        },
        row.member);
  }
}

// The events in time order; each removes or moves a threat that exists by then; added threats get
// the next ids in list order; a threat that the target or its own start would lie in is refused as
// the scenario's own threats are.
template <class Fail>
void validateEvents(Scenario& s, const Fail& fail) {
  std::vector<bool> alive(s.threats.size(), true); // index = threat id - 1
  double last_t = 0.0;
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const ThreatEvent& e = s.events[i];
    const std::string key = "events[" + std::to_string(i) + "]";
    if (!std::isfinite(e.t) || e.t < 0.0) {
      fail(key + ".t", "must be a finite number >= 0, got " + std::to_string(e.t));
    }
    if (e.t < last_t) {
      fail(key + ".t", "events must be listed in time order: " + std::to_string(e.t) + " s comes after " +
                           std::to_string(last_t) + " s");
    }
    last_t = e.t;
    if (e.t > s.world.duration) {
      s.warnings.push_back(key + " at t = " + std::to_string(e.t) + " s lies after world.duration; it never happens");
    }
    const std::string what = key + "." + toString(e.kind);
    switch (e.kind) {
      case ThreatEvent::Kind::Add:
        if (e.id != alive.size() + 1) {
          fail(what, "added threat has id " + std::to_string(e.id) + ", expected " + std::to_string(alive.size() + 1) +
                         " (the scenario's threats, then the added ones in list order)");
        }
        if (!isFinite(e.threat.center)) {
          fail(what, "centre must be finite");
        }
        if (!std::isfinite(e.threat.radius) || !(e.threat.radius > 0.0)) {
          fail(what + "[2]", "must be a finite number > 0, got " + std::to_string(e.threat.radius));
        }
        if ((s.target - e.threat.center).norm() <= e.threat.radius) {
          fail(what, "the target lies inside the added threat " + std::to_string(e.id));
        }
        alive.push_back(true);
        break;
      case ThreatEvent::Kind::Remove:
      case ThreatEvent::Kind::Move:
        if (e.id < 1 || e.id > alive.size()) {
          fail(what, "no threat " + std::to_string(e.id) + " at t = " + std::to_string(e.t) + " s (threats 1.." +
                         std::to_string(alive.size()) + " exist by then)");
        }
        if (!alive[e.id - 1]) {
          fail(what, "threat " + std::to_string(e.id) + " was removed before t = " + std::to_string(e.t) + " s");
        }
        if (e.kind == ThreatEvent::Kind::Remove) {
          alive[e.id - 1] = false;
        } else if (!isFinite(e.velocity)) {
          fail(what + ".velocity", "must be finite");
        }
        break;
    }
  }
}

// What depends on the radio's model; the rows' ranges come after (validateSettings).
template <class Fail>
void validateRadioModel(const RadioParams& r, const Fail& fail) {
  switch (r.model) {
    case RadioModel::Perfect:
      // Its range is the behaviours' reach; a value here would be silently ignored.
      if (r.range != 0.0) {
        fail("radio.range", "the perfect radio has no range (use model: disc)");
      }
      if (r.loss != 0.0) {
        fail("radio.loss", "the perfect radio loses nothing (use model: disc)");
      }
      if (r.latency_ticks != 0) {
        fail("radio.latency_ticks", "the perfect radio has no latency (use model: disc)");
      }
      break;
    case RadioModel::Disc:
    case RadioModel::LogDistance:
      if (!std::isfinite(r.range) || !(r.range > 0.0)) {
        fail("radio.range", std::string("must be a finite number > 0 [m] (the ") + toString(r.model) +
                                " radio needs it), got " + std::to_string(r.range));
      }
      break;
    default:
      fail("radio.model", "unknown model " + std::to_string(static_cast<int>(r.model)));
  }
}

} // namespace

void validateScenario(Scenario& s) {
  const std::string& src = s.source.empty() ? std::string("scenario") : s.source;
  auto fail = [&](const std::string& key, const std::string& problem) {
    throw ScenarioError(src + ": key '" + key + "': " + problem);
  };
  auto positive = [&](double v, const std::string& key) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      fail(key, "must be a finite number > 0, got " + std::to_string(v));
    }
  };
  auto nonNegative = [&](double v, const std::string& key) {
    if (!std::isfinite(v) || v < 0.0) {
      fail(key, "must be a finite number >= 0, got " + std::to_string(v));
    }
  };
  validateSettings("world", worldParamTable(), s.world, fail);
  if (s.world.dt > s.world.duration) {
    fail("world.dt", "must not exceed world.duration");
  }
  if (!isFinite(s.target)) {
    fail("target", "must be finite");
  }
  for (std::size_t i = 0; i < s.threats.size(); ++i) {
    const auto& t = s.threats[i];
    const std::string key = "threats[" + std::to_string(i) + "]";
    if (!isFinite(t.center)) {
      fail(key, "centre must be finite");
    }
    positive(t.radius, key + "[2]");
    if ((s.target - t.center).norm() <= t.radius) {
      fail("target", "lies inside threat " + std::to_string(i + 1) + " (" + key + ")");
    }
  }
  if (s.uavs.empty()) {
    fail("uavs", "no UAVs: the list must hold at least one [x, y] start position");
  }
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    const std::string key = "uavs[" + std::to_string(i) + "]";
    if (!isFinite(s.uavs[i])) {
      fail(key, "must be finite");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.uavs[j] == s.uavs[i]) {
        fail(key, "duplicate start point: same as uavs[" + std::to_string(j) + "] (UAV " + std::to_string(j + 1) + ")");
      }
    }
    for (std::size_t t = 0; t < s.threats.size(); ++t) {
      if ((s.uavs[i] - s.threats[t].center).norm() < s.threats[t].radius) {
        s.warnings.push_back(key + " (UAV " + std::to_string(i + 1) + ") starts inside threat " + std::to_string(t + 1) +
                             " (threats[" + std::to_string(t) + "]); the start is not counted as a threat entry");
      }
    }
  }
  validateSettings("planner", plannerParamTable(), s.planner, fail);
  const auto& b = s.behavior;
  for (const auto& p : behaviorParamTable()) {
    const std::string key = std::string("behavior.") + p.yaml_key;
    switch (p.bound) {
      case Bound::Positive: positive(b.*p.member, key); break;
      case Bound::NonNegative: nonNegative(b.*p.member, key); break;
      case Bound::Fraction:
        if (!std::isfinite(b.*p.member) || !(b.*p.member > 0.0) || b.*p.member > 1.0) {
          fail(key, "must lie in (0, 1], got " + std::to_string(b.*p.member));
        }
        break;
      case Bound::Flag:
        if (b.*p.member != 0.0 && b.*p.member != 1.0) {
          fail(key, "must be true (1) or false (0), got " + std::to_string(b.*p.member));
        }
        break;
    }
  }
  // Relations between behaviour parameters, once each one is within its own bound.
  if (b.sense_radius <= b.desired_distance) {
    fail("behavior.r", "the sense radius must be larger than behavior.d");
  }
  validateRadioModel(s.radio, fail);
  validateSettings("radio", radioParamTable(), s.radio, fail);
  validateEvents(s, fail);
}

} // namespace swarmnet
