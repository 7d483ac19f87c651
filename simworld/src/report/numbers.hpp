#pragma once
// The report writers' names for output_util's one number formatter (private to simworld/src/report).
#include "swarmnet/output_util.hpp"

#include <string>

namespace swarmnet::world::report_detail {

using swarmnet::g17;

/// Fixed-point with `decimals` digits; non-finite gives "0" (callers skip such values anyway).
inline std::string fx(double v, int decimals = 2) { return fixed(v, decimals, "0"); }

} // namespace swarmnet::world::report_detail
