#pragma once
// The behaviour parameter table: one row per member of struct BehaviorParams, read from the list
// in swarmnet/behavior_params.def (the one place the parameters are listed for the C++ side).
//
// The table drives:
//  - the scenario file (parseScenario): the keys allowed under `behavior:` and its nested mappings
//    (a row "weights.path" is `behavior: {weights: {path: ...}}`), each value read as a number;
//  - validateScenario: each row's bound, with the key "behavior." + yaml_key in the error
//    (relations between parameters, such as r > d, are explicit code after the table's bounds);
//  - describeBehaviorParams(): the docs table.
// The mission's IDL struct cannot be walked at run time: common/src/convert.cpp expands
// behavior_params.def itself (IDL field name == C++ member name) and static_asserts that the IDL
// struct has exactly the listed fields, in the listed order.
#include "swarmnet/scenario.hpp"

#include <string>
#include <vector>

namespace swarmnet {

/// What a parameter's value must be; every value must also be finite.
enum class Bound {
  Positive,    ///< > 0
  NonNegative, ///< >= 0
};

/// "> 0", ">= 0".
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
/// unit, bound, default, meaning. For the docs; nothing uses it yet.
std::string describeBehaviorParams();

} // namespace swarmnet
