#pragma once
// The planner's output: a route and a k sweep as JSON, the sweep as an SVG picture. No DDS here.
#include "swarmnet/planner/search.hpp"
#include "swarmnet/scenario.hpp"

#include <string>
#include <vector>

namespace swarmnet::planner {

struct Sweep;

/// One line of JSON (nlohmann writes the keys in alphabetical order; doubles round-trip exactly):
/// {"waypoints":[[x,y],...], "found", "mode":"paper"|"safe", "k", "length_scale" [m], "cost" [-]
/// (the sum of eq. 6 over the route's own edges), "length" [m], "fuel_cost" [-], "threat_cost" [-],
/// "intrusion" [m], "min_clearance" [m], "closest_threat", "exact",
/// "constraint": null in Paper mode, else {"kind":"clearance", "clearance" [m], "violation" [m],
/// "satisfied", "graph":"paper"|"paper+extras"},
/// "search": {"edges", "exact_edges", "candidate_edges", "summed_per_edge"}}.
std::string toJson(const Route& route);

/// One line of JSON: {"mode", "length_scale", "steps", "routes":[{"k_min", "k_max", "k_samples",
/// "length", "fuel_cost", "threat_cost", "min_clearance", "closest_threat", "intrusion",
/// "violation", "waypoints"}, ...]}.
std::string sweepJson(const Sweep& sweep);

/// An SVG of the sweep: left, the front (threat cost against length, each route a point labelled
/// with its k range); right, the routes over the map (threat discs, start, target), in the same colours.
std::string sweepSvg(const Sweep& sweep, const std::vector<Threat>& threats, const std::string& title);

} // namespace swarmnet::planner
