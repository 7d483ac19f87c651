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
//  - Density (--density RHO [threats per hectare], instead of --threats: exactly one of the two):
//    M is derived. The threat box (below) depends on M (L_M makes room for the threats), so
//    M = the smallest m in 0..kMaxThreats with m >= round(RHO x A(m) / 10^4), A(m) [m^2] the area
//    of the threat box laid out for m threats (same N, spacing and base; threatBoxArea). A(m) does
//    not decrease with m, so this m is a fixed point, m = round(RHO x A(m) / 10^4) (std::round):
//    on the generated file |M - RHO x A / 10^4| <= 0.5, A = the area of the bounding box of its
//    UAVs and its target grown by field_margin (that is the threat box). No such m (the box grows
//    with the threats: at most about 10^4 kFill / (pi (r_mean + gap / 2)^2), 1.9 a hectare with the
//    defaults): std::invalid_argument naming --density. The field is then drawn as for --threats M.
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
//  - Pop-ups (--popups P, 0..kMaxPopups = 10; default 0, and then nothing below happens: no
//    flight, no draws, the file byte for byte as without the option): P `add_threat` events
//    (`events:`, threat ids M+1..M+P in time order) whose threats appear on the route ahead of the
//    swarm, so that a swarm that does not replan flies into them. The scenario above is flown once
//    without them by flyOffline() (tools/offline.hpp: lock-step; R = R(t) the route it flies at t,
//    as a polyline: the one swarm-planner plans for the scenario, or with moving threats its
//    newest replanned version by t); T = the earliest arrival_time_s of
//    that flight (the swarm's front at the target; its mission_time_s when no UAV arrives). For
//    each of its ticks in [0.2 T, 0.6 T]: c = the centroid of the UAVs flying then, s_c = the arc
//    length along R of the point of R nearest c, and the swarm's front f = max over those UAVs of
//    (the arc length of the point of R nearest the UAV) - s_c, at least 0. The window
//    [0.2 T, t_hi] ends at the last such tick with
//      s_c + radius_min + l + kPopupLead v + f <= length(R) - radius_min - target_radius
//    (no such tick: GeneratorError). Then pop-up by pop-up n = 0..P-1, in time order, from the
//    same random stream right after the field's draws, against the reference flight F_n: the
//    scenario with pop-ups 0..n-1 flown by flyOffline() (which replans around them; F_0 is the
//    flight above) and the route R_n(t) the swarm flies at t in it (the newest route version of
//    F_n by then; R_0 = R). Each draw takes
//      * t uniform in the n-th of P equal slots of [0.2 T, t_hi], rounded to 0.1 s; refused when
//        earlier than the previous pop-up's t + min(kPopupSeparation = 3 s, (t_hi - 0.2 T) / (2 P));
//      * r uniform in [radius_min, radius_max], 0.1 m steps (as the threats');
//    and, at the first tick of F_n at or after t (when the event is in effect), with c, s_c and f
//    as above but along R_n(t), puts the centre at the point of R_n(t) at arc length s_c + A,
//    A = r + l + kPopupLead x v + f (kPopupLead = 2 s, v = behavior.v), rounded to 0.01 m: on the
//    route the swarm flies, 2 s of flight beyond r + l ahead of its front. The draw is refused
//    when s_c + A is beyond the route's end or the centre is closer than
//      * r + l + kPopupClear x v to any UAV flying at that tick of F_n (kPopupClear = 1 s: no UAV
//        is within a second of the safety margin as it appears, also where the route bends back
//        towards the swarm),
//      * r + l + target_radius to the target,
//      * gap, edge to edge, to any threat or earlier pop-up.
//    After kPopupDraws = 2000 refused draws the last condition becomes "no overlap" (edge to edge
//    >= 0) for 2000 more draws; then for 2000 more it is dropped and the target's becomes
//    r + target_radius (the disc stays off the arrival region); PopupInfo::pass says which
//    (0, 1, 2). None accepted: GeneratorError. So each pop-up is in the way of the swarm as it
//    flies then (with the earlier pop-ups, replanned around); world.duration is not changed.
//  - Moving threats (--moving K, 0..M; default 0, and then nothing below happens: no draws, the
//    file byte for byte as without the option): K of the field's threats get a `move_threat`
//    event at t = 0 (before any pop-up, in increasing id), drawn from the same random stream right
//    after the field's draws (before the pop-ups'). Speeds in [s_lo, s_hi], s_hi = min(kMoveSpeedMax
//    = 4 m/s, kMoveSpeedFraction = 0.3 x v), s_lo = s_hi / 4 (1..4 m/s with the paper's v = 15 m/s).
//    Mover by mover: a threat index uniform among the threats not yet chosen nor set aside, then up
//    to kMoveDraws draws of speed s uniform in [s_lo, s_hi] and heading uniform in [0, 2 pi), the
//    velocity (s cos, s sin) rounded to 0.01 m/s a component; a draw is refused when
//      * the rounded velocity's norm is outside [s_lo, s_hi] (so the file's speeds are within it),
//      * in t in [0, tau_b] the disc's centre comes closer than r + l + d to the start block's
//        rectangle (the field's block keep-out, kept while the swarm leaves the block):
//        tau_b = kMoveBlockTime (10 s, the start) + block diagonal / v (the rear's flight across it),
//      * in t in [0, world.duration] its centre comes closer than r + l + target_radius to the
//        target (the field's target keep-out: the arrival region stays free the whole mission).
//    None of kMoveDraws accepted: that threat is set aside and another drawn; none left:
//    GeneratorError. A mover keeps its velocity for the whole flight (it leaves the box in the
//    end); it may cross the route and other threats: the world's threat picture and the
//    planner's replanning on motion (planner.replan_motion) are what the swarm has. The field is
//    not flown to accept the movers (a campaign of them judges the swarm, not the generator's
//    choice). With --popups the reference flights include the movers, and a pop-up's gap to a
//    moving threat is measured to where that threat is at the pop-up's t.
// Random numbers: std::mt19937_64(seed), u = (x >> 11) * 2^-53 (the same on every platform).
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarmnet::tools {

struct GeneratorOptions {
  std::uint64_t seed = 1;
  int uavs = 10;             ///< N, 1..kMaxUavs
  int threats = 10;          ///< M, 0..kMaxThreats
  int popups = 0;            ///< P, 0..kMaxPopups: add_threat events on the route ahead of the swarm
  double density = -1.0;     ///< [threats per hectare of the threat box] >= 0: M derived from it (threats ignored)
  int moving = 0;            ///< K, 0..M: threats given a move_threat event at t = 0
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
inline constexpr int kMaxPopups = 10;
/// [s] of flight at the migration speed v: how far beyond r + l ahead of the swarm's front a pop-up appears.
inline constexpr double kPopupLead = 2.0;
/// [s] of flight at v: every UAV is at least this far beyond r + l from a pop-up as it appears.
inline constexpr double kPopupClear = 1.0;
/// [s] wanted spacing of the pop-ups' times (less when the window is short for P of them).
inline constexpr double kPopupSeparation = 3.0;
/// Draws per pop-up and pass (gap, no overlap, relaxed) before the next pass or giving up.
inline constexpr int kPopupDraws = 2000;

/// [m/s] the movers' top speed (--moving), and as a fraction of the migration speed v (the lower wins).
inline constexpr double kMoveSpeedMax = 4.0;
inline constexpr double kMoveSpeedFraction = 0.3;
/// [s] a mover keeps off the start block for this long plus the block diagonal / v.
inline constexpr double kMoveBlockTime = 10.0;
/// Velocity draws per moving threat before it is set aside.
inline constexpr int kMoveDraws = 1000;

/// One moving threat as drawn (for the header and the tests).
struct MoverInfo {
  std::uint32_t id = 0;        ///< the threat's id (1..M)
  Vec2 velocity = Vec2::Zero(); ///< [m/s] as written
  int draws = 0;               ///< velocity draws it took (1: the first)
};

/// One pop-up as placed (for the header and the tests).
struct PopupInfo {
  double t = 0.0;                ///< [s] appearance time (the event's t)
  double tick_time = 0.0;        ///< [s] the flight's tick it was placed at (first at or after t)
  std::uint32_t id = 0;          ///< its threat id (M + 1, ...)
  double centroid_arc = 0.0;     ///< [m] s_c: arc length along the route of the centroid there
  double front = 0.0;            ///< [m] f: the swarm's front ahead of s_c
  double centre_arc = 0.0;       ///< [m] s_c + A
  double min_uav_distance = 0.0; ///< [m] from the centre to the nearest UAV of the flight there
  int pass = 0;                  ///< 0: gap to other threats kept, 1: no overlap, 2: relaxed
};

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
  double popup_free_time = 0.0;  ///< [s] T: the first arrival in the flight without pop-ups (0: not flown)
  double popup_free_mission_time = 0.0; ///< [s] that flight's mission_time_s
  std::string popup_free_end;    ///< its end_reason ("all arrived", ...)
  std::vector<Vec2> popup_route; ///< [m] R(0): the route that flight planned first
  double popup_window_end = 0.0; ///< [s] t_hi: the pop-ups appear in [0.2 T, t_hi]
  double popup_separation = 0.0; ///< [s] the least spacing of their times
  std::vector<PopupInfo> popups; ///< in time order (as the events)
  double box_area = 0.0;         ///< [m^2] the threat box's area
  double speed_min = 0.0, speed_max = 0.0; ///< [m/s] s_lo, s_hi of the movers (0: none)
  double block_time = 0.0;       ///< [s] tau_b: the movers keep off the block this long
  int set_aside = 0;             ///< threats set aside: no velocity of kMoveDraws kept them clear
  std::vector<MoverInfo> movers; ///< in increasing id (as the events)
};

/// Thrown when no acceptable field was found within max_fields draws.
class GeneratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws std::invalid_argument naming the option ("--uavs ...") when a value is unusable
/// (with the base: spacing must exceed the base's collision radius).
void validate(const GeneratorOptions& options, const Scenario& base);

/// [m^2] The area of the threat box laid out for `threats` threats (options.threats and
/// options.density are not read): the bounding box of the start block and the target, grown by
/// field_margin. Needs valid options (validate).
double threatBoxArea(const GeneratorOptions& options, const Scenario& base, int threats);

/// M: options.threats, or for options.density >= 0 the count the density gives (the rule above;
/// std::invalid_argument naming --density when none does).
int fieldThreats(const GeneratorOptions& options, const Scenario& base);

/// The scenario for `options`, settings taken from `base` (its threats, target and UAVs are
/// ignored). Deterministic: same options and base -> same scenario. Throws std::invalid_argument
/// (bad options) or GeneratorError (no field found).
Scenario generateScenario(const GeneratorOptions& options, const Scenario& base, GeneratorInfo* info = nullptr);

/// The YAML text of a scenario: `header` (each line prefixed with "# "), then name, clock, world,
/// threats, events (only when there are any: one flow mapping per event, as docs/running.md
/// writes them), target, uavs, planner, behavior. Numbers are written in the shortest form that reads
/// back to the same double. parseScenario() of the text gives back the same values.
std::string toYaml(const Scenario& scenario, const std::string& header);

/// The settings of scenarios/paper2012.yaml, embedded at build time (source "scenarios/paper2012.yaml").
Scenario defaultBase();

/// The header swarm-scenario writes: the canonical command (options that change the content,
/// not --out) and the layout summary from `info`.
std::string generatorHeader(const GeneratorOptions& options, const std::string& base_path,
                            const GeneratorInfo& info, const Scenario& scenario);

/// gen-s<S>-n<N>-m<M>, with -p<P> appended when there are pop-ups and -k<K> when threats move;
/// M is fieldThreats (from the density when there is one)
std::string generatedName(const GeneratorOptions& options, const Scenario& base);
/// The same with the built-in base
std::string generatedName(const GeneratorOptions& options);

} // namespace swarmnet::tools
