#include "swarmnet/params.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace swarmnet {

// ---- behaviour parameters -----------------------------------------------------------------------

const char* toString(Bound b) {
  switch (b) {
    case Bound::Positive: return "> 0";
    case Bound::NonNegative: return ">= 0";
    case Bound::Fraction: return "(0, 1]";
    case Bound::Flag: return "true, false";
  }
  return "?";
}

const std::vector<BehaviorParamSpec>& behaviorParamTable() {
  static const std::vector<BehaviorParamSpec> table = {
#define SWARMNET_BEHAVIOR_PARAM(member, yaml_key, bound, unit, doc) \
  {#member, yaml_key, &BehaviorParams::member, Bound::bound, unit, doc},
#include "swarmnet/behavior_params.def"
  };
  return table;
}

namespace {
// The list is in the order of the struct's members. (That every member has a row is a unit test
// in tests/unit/test_scenario.cpp: a member being added must not stop the build.)
constexpr std::size_t kBehaviorOffsets[] = {
#define SWARMNET_BEHAVIOR_PARAM(member, ...) offsetof(BehaviorParams, member),
#include "swarmnet/behavior_params.def"
};
constexpr bool behaviorRowsInStructOrder() {
  for (std::size_t i = 0; i < std::size(kBehaviorOffsets); ++i) {
    if (kBehaviorOffsets[i] != i * sizeof(double)) {
      return false;
    }
  }
  return true;
}
static_assert(behaviorRowsInStructOrder(),
              "behavior_params.def must list the members of struct BehaviorParams in their order, all double");
} // namespace

std::string describeBehaviorParams() {
  const BehaviorParams defaults;
  std::ostringstream os;
  os << "| key | unit | bound | default | meaning |\n";
  os << "|---|---|---|---|---|\n";
  for (const auto& p : behaviorParamTable()) {
    const double v = defaults.*p.member;
    os << "| `behavior." << p.yaml_key << "` | " << p.unit << " | " << toString(p.bound) << " | "
       << (p.bound == Bound::Flag ? (v != 0.0 ? "true" : "false") : shortestNumber(v)) << " | " << p.doc << " |\n";
  }
  return os.str();
}

// ---- the settings tables ------------------------------------------------------------------------

namespace {
// Every member of the three structs has its row, in member order: a struct built from the rows'
// member types must be the struct, member for member (a member without a row is neither read,
// checked, written nor sent, so it stops the build).
#define SWARMNET_MIRROR(S, member) decltype(S::member) member;
struct WorldMirror {
#define SWARMNET_WORLD_PARAM(member, ...) SWARMNET_MIRROR(WorldParams, member)
#include "swarmnet/world_params.def"
};
struct PlannerMirror {
#define SWARMNET_PLANNER_PARAM(member, ...) SWARMNET_MIRROR(PlannerParams, member)
#include "swarmnet/planner_params.def"
};
struct RadioMirror {
#define SWARMNET_RADIO_PARAM(member, ...) SWARMNET_MIRROR(RadioParams, member)
#include "swarmnet/radio_params.def"
};
#undef SWARMNET_MIRROR
static_assert(sizeof(WorldMirror) == sizeof(WorldParams), "struct WorldParams has a member world_params.def does not list");
static_assert(sizeof(PlannerMirror) == sizeof(PlannerParams), "struct PlannerParams has a member planner_params.def does not list");
static_assert(sizeof(RadioMirror) == sizeof(RadioParams), "struct RadioParams has a member radio_params.def does not list");
#define SWARMNET_WORLD_PARAM(member, ...) \
  static_assert(offsetof(WorldMirror, member) == offsetof(WorldParams, member), "world_params.def: " #member " out of order");
#include "swarmnet/world_params.def"
#define SWARMNET_PLANNER_PARAM(member, ...) \
  static_assert(offsetof(PlannerMirror, member) == offsetof(PlannerParams, member), "planner_params.def: " #member " out of order");
#include "swarmnet/planner_params.def"
#define SWARMNET_RADIO_PARAM(member, ...) \
  static_assert(offsetof(RadioMirror, member) == offsetof(RadioParams, member), "radio_params.def: " #member " out of order");
#include "swarmnet/radio_params.def"
} // namespace

namespace param {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) {
    return false;
  }
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::text() const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) {
    return "any";
  }
  if (hi_inf) {
    return std::string(lo_open ? "> " : ">= ") + shortestNumber(lo);
  }
  if (lo_inf) {
    return std::string(hi_open ? "< " : "<= ") + shortestNumber(hi);
  }
  return std::string(lo_open ? "(" : "[") + shortestNumber(lo) + ", " + shortestNumber(hi) + (hi_open ? ")" : "]");
}

std::string Range::must(const char* unit) const {
  if (std::isinf(lo) || std::isinf(hi)) {
    return "must be a finite number " + text();
  }
  const std::string u = unit != nullptr && std::strcmp(unit, "-") != 0 ? std::string(" [") + unit + "]" : "";
  return "must lie in " + text() + u;
}

} // namespace param

std::string numberProblem(const param::Range& range, const param::Presence& presence, const char* unit, double v) {
  const bool unset = presence.kind == param::Presence::Unset;
  if ((unset && v == 0.0) || range.contains(v)) {
    return {};
  }
  return range.must(unit) + (unset ? std::string(" (0: ") + presence.absent + ")" : "");
}

const char* toString(CostMode m) {
  for (const auto& c : param::kCostModes) {
    if (c.value == m) {
      return c.name;
    }
  }
  return "?";
}

const char* toString(RadioModel m) {
  for (const auto& c : param::kRadioModels) {
    if (c.value == m) {
      return c.name;
    }
  }
  return "?";
}

const std::vector<SettingSpec<WorldParams>>& worldParamTable() {
  static const std::vector<SettingSpec<WorldParams>> table = {
#define SWARMNET_WORLD_PARAM(member, yaml_key, range, presence, unit, doc) \
  {#member, yaml_key, &WorldParams::member, range, presence, unit, doc},
#include "swarmnet/world_params.def"
  };
  return table;
}

const std::vector<SettingSpec<PlannerParams>>& plannerParamTable() {
  static const std::vector<SettingSpec<PlannerParams>> table = {
#define SWARMNET_PLANNER_PARAM(member, yaml_key, range, presence, unit, doc) \
  {#member, yaml_key, &PlannerParams::member, range, presence, unit, doc},
#include "swarmnet/planner_params.def"
  };
  return table;
}

const std::vector<SettingSpec<RadioParams>>& radioParamTable() {
  static const std::vector<SettingSpec<RadioParams>> table = {
#define SWARMNET_RADIO_PARAM(member, yaml_key, range, presence, unit, doc) \
  {#member, yaml_key, &RadioParams::member, range, presence, unit, doc},
#include "swarmnet/radio_params.def"
  };
  return table;
}

template <class S>
const SettingSpec<S>& settingRow(const std::vector<SettingSpec<S>>& table, const std::string& yaml_key) {
  for (const auto& row : table) {
    if (yaml_key == row.yaml_key) {
      return row;
    }
  }
  throw std::logic_error("no parameter row '" + yaml_key + "'");
}

std::string shortestNumber(double v) {
  if (v == 0.0) {
    return "0";
  }
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

template <class S>
std::string settingText(const SettingSpec<S>& row, const S& values) {
  return std::visit(
      [&](auto member) -> std::string {
        const auto& v = values.*member;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return shortestNumber(v);
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_integral_v<T>) {
          return std::to_string(v);
        } else {
          return toString(v);
        }
      },
      row.member);
}

template <class S>
bool sameSetting(const SettingSpec<S>& row, const S& a, const S& b) {
  return std::visit(
      [&](auto member) {
        const auto& x = a.*member;
        const auto& y = b.*member;
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>) {
          return std::memcmp(&x, &y, sizeof x) == 0;
        } else {
          return x == y;
        }
      },
      row.member);
}

template <class S>
std::string describeSettings(const std::string& group, const std::vector<SettingSpec<S>>& table) {
  const S defaults;
  std::ostringstream os;
  os << "| key | unit | range | default | meaning |\n";
  os << "|---|---|---|---|---|\n";
  for (const auto& row : table) {
    std::string range = std::visit(
        [&](auto member) -> std::string {
          using T = std::decay_t<decltype(defaults.*member)>;
          if constexpr (std::is_same_v<T, bool>) {
            return "true, false";
          } else if constexpr (std::is_enum_v<T>) {
            std::string names;
            for (const auto& c : param::choices(T{})) {
              names += (names.empty() ? "" : ", ") + std::string(c.name);
            }
            return names;
          } else if constexpr (std::is_integral_v<T>) {
            return row.range.text() == "any" ? "whole >= 0" : "whole in " + row.range.text();
          } else {
            return row.range.text();
          }
        },
        row.member);
    std::string fallback = settingText(row, defaults);
    if (row.presence.kind == param::Presence::Required) {
      fallback = "required";
    } else if (row.presence.kind == param::Presence::Unset) {
      fallback = std::string("absent: ") + row.presence.absent;
    }
    os << "| `" << group << "." << row.yaml_key << "` | " << row.unit << " | " << range << " | " << fallback << " | "
       << row.doc << " |\n";
  }
  return os.str();
}

#define SWARMNET_SETTINGS_INSTANTIATE(S)                                                                \
  template const SettingSpec<S>& settingRow(const std::vector<SettingSpec<S>>&, const std::string&); \
  template std::string settingText(const SettingSpec<S>&, const S&);                                  \
  template bool sameSetting(const SettingSpec<S>&, const S&, const S&);                               \
  template std::string describeSettings(const std::string&, const std::vector<SettingSpec<S>>&);
SWARMNET_SETTINGS_INSTANTIATE(WorldParams)
SWARMNET_SETTINGS_INSTANTIATE(PlannerParams)
SWARMNET_SETTINGS_INSTANTIATE(RadioParams)
#undef SWARMNET_SETTINGS_INSTANTIATE

} // namespace swarmnet
