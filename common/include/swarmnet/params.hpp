#pragma once
// The parameter tables: one row per parameter of the scenario, read from the lists in
// swarmnet/behavior_params.def, world_params.def, planner_params.def and radio_params.def (the one
// place each parameter is listed for the C++ side).
//
// The tables drive:
//  - the scenario file (parseScenario): the keys allowed under `behavior:`, `world:`, `planner:`
//    and `radio:` (a behaviour row "weights.path" is `behavior: {weights: {path: ...}}`), the keys
//    required, and how each value is read;
//  - validateScenario: each row's bound or range, with the key ("behavior." + yaml_key, ...) in
//    the error (relations between parameters, such as r > d, are explicit code after the rows);
//  - the scenario writer (swarm-scenario's toYaml), through settingText();
//  - describeBehaviorParams() and describeSettings(): the docs tables.
// The mission's IDL structs cannot be walked at run time: common/src/convert.cpp expands the .def
// files itself (IDL field name == C++ member name) and static_asserts that the IDL structs have
// exactly the listed fields, in the listed order.
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace swarmnet {

// ---- behaviour parameters (all doubles) ---------------------------------------------------------

/// What a behaviour parameter's value must be; every value must also be finite.
enum class Bound {
  Positive,    ///< > 0
  NonNegative, ///< >= 0
  Fraction,    ///< in (0, 1]
  Flag,        ///< 1 (true) or 0 (false): the file writes true or false
};

/// "> 0", ">= 0", "(0, 1]", "true, false".
const char* toString(Bound b);

struct BehaviorParamSpec {
  const char* member_name;        ///< the C++ member and IDL field, e.g. "desired_distance"
  const char* yaml_key;           ///< under `behavior:`, a dot nests: "d", "weights.neighbour"
  double BehaviorParams::*member; ///< where the value lives
  Bound bound;
  const char* unit;               ///< "m", "m/s", ...; "-" when it has none
  const char* doc;                ///< one line
};

/// Every behaviour parameter, in the order of behavior_params.def (= struct and IDL order).
const std::vector<BehaviorParamSpec>& behaviorParamTable();

/// A Markdown table of every behaviour parameter: key (as in the scenario file and its errors),
/// unit, bound, default, meaning (docs/running.md holds it, tested).
std::string describeBehaviorParams();

// ---- the world's, the planner's and the radio's parameters (mixed types) -------------------------

namespace param {

/// Where a number must lie; every number must also be finite. An unbounded end is infinite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const;
  /// "> 0", ">= 0" (a half-line), "[0, 1]", "(0, 10]", "[0, 1)" (an interval), "any".
  std::string text() const;
  /// "must be a finite number > 0" or "must lie in [0, 1]" (+ " [unit]" for an interval with a unit).
  std::string must(const char* unit) const;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr Range any{};
inline constexpr Range positive{0.0, kInf, true, false};
inline constexpr Range nonNegative{0.0, kInf, false, false};
constexpr Range closed(double a, double b) { return {a, b, false, false}; }
constexpr Range leftOpen(double a, double b) { return {a, b, true, false}; }
constexpr Range rightOpen(double a, double b) { return {a, b, false, true}; }

/// Whether the file must give a key, and what its absence means.
struct Presence {
  enum Kind { Required, Optional, Unset } kind = Optional;
  const char* absent = ""; ///< Unset: what the value 0 (the key left out) means
};
inline constexpr Presence required{Presence::Required, ""};
inline constexpr Presence optional{Presence::Optional, ""};
constexpr Presence unset(const char* meaning) { return {Presence::Unset, meaning}; }

/// A named value of an enumerated parameter.
template <class E>
struct Choice {
  E value;
  const char* name;
};
inline constexpr Choice<CostMode> kCostModes[] = {{CostMode::Paper, "paper"}, {CostMode::Safe, "safe"}};
inline constexpr Choice<RadioModel> kRadioModels[] = {
    {RadioModel::Perfect, "perfect"}, {RadioModel::Disc, "disc"}, {RadioModel::LogDistance, "log_distance"}};
inline const auto& choices(CostMode) { return kCostModes; }
inline const auto& choices(RadioModel) { return kRadioModels; }

} // namespace param

/// Where a setting lives in its struct S: a number, a flag, a whole number or an enumeration.
template <class S>
using SettingMember = std::variant<double S::*, bool S::*, std::uint32_t S::*, std::uint64_t S::*, CostMode S::*,
                                   RadioModel S::*>;

template <class S>
struct SettingSpec {
  const char* member_name;  ///< the C++ member and IDL field, e.g. "length_scale"
  const char* yaml_key;     ///< the key under the group, e.g. "length_scale", "cost"
  SettingMember<S> member;
  param::Range range;       ///< numbers and whole numbers
  param::Presence presence;
  const char* unit;         ///< "m", "s", ...; "-" when it has none
  const char* doc;          ///< one line
};

/// The rows of world_params.def, planner_params.def and radio_params.def, in file order.
const std::vector<SettingSpec<WorldParams>>& worldParamTable();
const std::vector<SettingSpec<PlannerParams>>& plannerParamTable();
const std::vector<SettingSpec<RadioParams>>& radioParamTable();

/// What is wrong with the number `v` for a row with this range, presence and unit: "" when it
/// lies in the range (or is 0 for an unset row), else "must be a finite number > 0" or "must lie in
/// [0, 1] [unit]", with " (0: <what 0 means>)" for an unset row. validateScenario and the planner
/// core's validate() both ask it.
std::string numberProblem(const param::Range& range, const param::Presence& presence, const char* unit, double v);

/// The row of `table` with this yaml_key. Throws std::logic_error when there is none.
template <class S>
const SettingSpec<S>& settingRow(const std::vector<SettingSpec<S>>& table, const std::string& yaml_key);

/// The value as the scenario file writes it, so that it reads back exactly: a number in its
/// shortest round-trip form ("0.05", "1e-05"; "0" for -0), "true"/"false", a choice's name, a
/// whole number's digits.
template <class S>
std::string settingText(const SettingSpec<S>& row, const S& values);

/// Whether two structs hold the same value (bit for bit for numbers) for this row.
template <class S>
bool sameSetting(const SettingSpec<S>& row, const S& a, const S& b);

/// A Markdown table of one group's rows: key (`group.key`), unit, range, default, meaning.
template <class S>
std::string describeSettings(const std::string& group, const std::vector<SettingSpec<S>>& table);

/// The shortest text that reads back as the same double ("12.34", "0.05", "1e-05"); "0" for -0.
/// Locale-independent (std::to_chars).
std::string shortestNumber(double v);

} // namespace swarmnet
