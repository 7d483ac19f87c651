#include "swarmnet/planner/config.hpp"

#include "check.hpp"

#include "swarmnet/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace swarmnet::planner {

namespace detail {

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void requireFinite(const Vec2& v, const std::string& what) {
  if (!isFinite(v)) {
    throw std::invalid_argument("swarmnet planner: " + what + " is not finite (" + num(v.x()) + ", " + num(v.y()) + ")");
  }
}

void validateThreats(const std::vector<Threat>& threats) {
  for (std::size_t j = 0; j < threats.size(); ++j) {
    requireFinite(threats[j].center, "threat " + std::to_string(j) + " centre");
    if (!std::isfinite(threats[j].radius) || threats[j].radius < 0.0) {
      throw std::invalid_argument("swarmnet planner: threat " + std::to_string(j) + " radius " + num(threats[j].radius) +
                                  " must be finite and >= 0");
    }
  }
}

} // namespace detail

PlannerConfig PlannerConfig::from(const PlannerParams& p) {
  PlannerConfig c;
  c.k = p.k;
  c.mode = p.mode;
  c.clearance = p.clearance;
  c.length_scale = p.length_scale;
  return c;
}

void validate(const PlannerConfig& c) {
  using detail::num;
  auto fail = [](const std::string& what) { throw std::invalid_argument("swarmnet planner: " + what); };
  // The scenario's parameters, checked by their rows of planner_params.def (one range each).
  const std::pair<const char*, double> values[] = {{"k", c.k}, {"clearance", c.clearance}, {"length_scale", c.length_scale}};
  for (const auto& [key, v] : values) {
    const auto& row = settingRow(plannerParamTable(), key);
    if (const std::string problem = numberProblem(row.range, row.presence, row.unit, v); !problem.empty()) {
      const std::string unit = std::string(row.unit) == "-" ? "" : std::string(" ") + row.unit;
      fail(std::string(key) + " = " + num(v) + unit + " " + problem);
    }
  }
  if (c.mode != CostMode::Paper && c.mode != CostMode::Safe) {
    fail("mode must be paper or safe");
  }
  if (c.links < 1) {
    fail("links = " + std::to_string(c.links) + " must be >= 1");
  }
  if (!std::isfinite(c.box_margin) || c.box_margin < 0.0) {
    fail("box_margin = " + num(c.box_margin) + " m must be finite and >= 0");
  }
  if (!(c.cutoff_tolerance > 0.0 && c.cutoff_tolerance <= 1.0)) {
    fail("cutoff_tolerance = " + num(c.cutoff_tolerance) + " must be in (0, 1]");
  }
}

} // namespace swarmnet::planner
