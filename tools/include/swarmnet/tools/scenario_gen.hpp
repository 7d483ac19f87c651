#pragma once
// swarm-scenario's core: a seeded scenario generator (no DDS, no I/O but the YAML text).
//
// Layout of a generated scenario (all lengths in metres; d = the start spacing, --spacing or the
// base's behavior.d; l = the base's behavior.l; D = GeneratorOptions::base_distance = 250):
//  - Start block: N UAVs on a near-square grid of cols = ceil(sqrt(N)) columns and
//    rows = ceil(N / cols) rows, spacing d, lower-left UAV at (0, 0); row r (0 first) lies at
//    y = r * d, UAV ids run along the rows (U1 at (0, 0), U2 at (d, 0), ...); a last, partial row
//    is centred on the block. Exact multiples of d / 2 (no rounding).
//  - Target: north-east of the block's centroid c (along +45 degrees) at the distance
//    L = max(D, L_M) + sqrt(N) * d, rounded to 0.01. L_M: the distance at which the threat box
//    (below) has room for the M threats: area >= M * pi (r_mean + gap / 2)^2 / 0.45 plus the
//    keep-outs of the block and the target (grown in 1 % steps from D).
//  - Threats: M discs, radius uniform in [radius_min, radius_max] = [8, 15] (0.1 m steps), centres
//    uniform (0.01 m steps) in the bounding box of the block and the target grown by field_margin
//    (30 m), placed one after the other by rejection (5000 draws each), each
//      * at least radius + l + target_radius from the target,
//      * at least radius + l + d from the start block's rectangle,
//      * at least gap = 2 (l + behavior.d / 2) edge to edge from every other threat, so each
//        corridor between two discs is behavior.d wide beyond both safety margins, and its Voronoi
//        edge keeps gap / 2 - (radius_max - radius_min) / 2 (12.5 m with the defaults) from both.
//  - The field is accepted when planner::plan(threats, c, target, PlannerConfig::from(planner)) in
//    safe mode finds a route with min_clearance >= the required clearance, no metre inside a disc,
//    and a length of at most kMaxDetour * L; else it is redrawn from the same random stream
//    (deterministic), up to max_fields times.
//  - world.duration = ceil(3 * (kMaxDetour * L + block diagonal) / v + 30) s: at least
//    3 x route length / v + 30 s, and growing with N (L and the block do).
//  - world dt / collision_radius / target_radius, clock, planner and behavior: the base's.
// Random numbers: std::mt19937_64(seed), u = (x >> 11) * 2^-53 (the same on every platform).
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace swarmnet::tools {

struct GeneratorOptions {
  std::uint64_t seed = 1;
  int uavs = 10;             ///< N, 1..kMaxUavs
  int threats = 10;          ///< M, 0..kMaxThreats
  double spacing = 0.0;      ///< [m] start grid spacing; <= 0: the base's behavior.d
  double clearance = -1.0;   ///< [m] route.min_clearance required; < 0: the base's planner.clearance
  double radius_min = 8.0;   ///< [m] threat radii
  double radius_max = 15.0;  ///< [m]
  double base_distance = 250.0; ///< [m] D: the target's distance from the block before growth
  double field_margin = 30.0;   ///< [m] the threat box around the block and the target
  int max_fields = 200;      ///< fields drawn before giving up
};

inline constexpr int kMaxUavs = 10000;
/// [-] longest accepted route, as a multiple of the straight distance L from the block to the target.
inline constexpr double kMaxDetour = 1.5;
inline constexpr int kMaxThreats = 1000;

/// What the generator did, for the file's header and the tests.
struct GeneratorInfo {
  int rows = 0, cols = 0;
  double spacing = 0.0;          ///< [m]
  double distance = 0.0;         ///< [m] block centroid to target
  double route_length = 0.0;     ///< [m] of the accepted field's route
  double route_clearance = 0.0;  ///< [m] its min_clearance (DBL_MAX without threats)
  double required_clearance = 0.0; ///< [m]
  double min_gap = 0.0;          ///< [m] edge-to-edge gap kept between threats
  int fields = 0;                ///< fields drawn (1 = the first was accepted)
};

/// Thrown when no acceptable field was found within max_fields draws.
class GeneratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws std::invalid_argument naming the option ("--uavs ...") when a value is unusable
/// (with the base: spacing must exceed the base's collision radius).
void validate(const GeneratorOptions& options, const Scenario& base);

/// The scenario for `options`, settings taken from `base` (its threats, target and UAVs are
/// ignored). Deterministic: same options and base -> same scenario. Throws std::invalid_argument
/// (bad options) or GeneratorError (no field found).
Scenario generateScenario(const GeneratorOptions& options, const Scenario& base, GeneratorInfo* info = nullptr);

/// The YAML text of a scenario: `header` (each line prefixed with "# "), then name, clock, world,
/// threats, target, uavs, planner, behavior. Numbers are written in the shortest form that reads
/// back to the same double. parseScenario() of the text gives back the same values.
std::string toYaml(const Scenario& scenario, const std::string& header);

/// The settings of scenarios/paper2012.yaml, embedded at build time (source "scenarios/paper2012.yaml").
Scenario defaultBase();

/// The header swarm-scenario writes: the canonical command (options that change the content,
/// not --out) and the layout summary from `info`.
std::string generatorHeader(const GeneratorOptions& options, const std::string& base_path,
                            const GeneratorInfo& info, const Scenario& scenario);

/// gen-s<S>-n<N>-m<M>
std::string generatedName(const GeneratorOptions& options);

} // namespace swarmnet::tools
