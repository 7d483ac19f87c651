#pragma once
// Input checks shared by the planner's sources (private to planner/src).
#include "swarmnet/geometry.hpp"
#include "swarmnet/planner/cost.hpp"
#include "swarmnet/scenario.hpp"

#include <string>
#include <vector>

namespace swarmnet::planner::detail {

/// Shortest text that reads back to the same double.
std::string num(double v);

/// Throws std::invalid_argument "swarmnet planner: <what> is not finite (x, y)".
void requireFinite(const Vec2& v, const std::string& what);

/// Throws std::invalid_argument naming the threat when a centre is not finite or a radius is not
/// finite and >= 0.
void validateThreats(const std::vector<Threat>& threats);

/// edgeCost() without the input checks, with the length scale [m] already resolved; with `field`
/// (of these threats) its disc metres come from the near threats only, bit for bit the same.
EdgeCost edgeCostUnchecked(const Vec2& a, const Vec2& b, const std::vector<Threat>& threats, const PlannerConfig& config,
                           double length_scale, const ThreatField* field = nullptr);

} // namespace swarmnet::planner::detail
