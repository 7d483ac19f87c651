#pragma once
// Bottom level of Dong, Zhu, Long (2012), section 2 of docs/method.md: the behaviours of one UAV
// (neighbour, threat, migration, Reynolds path following), each a desired-velocity contribution,
// scaled, summed and turned into one steering acceleration. No DDS, no clock, no globals: the
// caller feeds states and gets an acceleration back (PX4-like: setters, then update()).
//
// Robustness contract: every function returns finite values for every input, including
// degenerate ones (UAV exactly on a threat centre, two UAVs on one point, zero velocity, empty
// route, one-point route, non-finite or astronomically large neighbour data, NaN parameters).
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"

#include <cstdint>
#include <vector>

namespace swarmnet::agent {

struct Kinematics {
  Vec2 position = Vec2::Zero(); ///< [m]
  Vec2 velocity = Vec2::Zero(); ///< [m/s]
};

struct Neighbour {
  std::uint32_t id = 0;
  Vec2 position = Vec2::Zero(); ///< [m]
  Vec2 velocity = Vec2::Zero(); ///< [m/s]
  /// A silent airframe (its agent is gone, it hovers): kept clear of by separation, never flocked
  /// with (the neighbour term leaves it out).
  bool obstacle = false;
  /// [s] how old the state heard is (radio latency, or held through lost packets): position is
  /// dead-reckoned from it over `age` (HeardTable); the safety filter widens its margin by what
  /// the neighbour could have moved since. 0: the state of this very tick.
  double age = 0.0;
};

struct BehaviorTerms {
  // Each the UNWEIGHTED term, a desired-velocity contribution [m/s].
  Vec2 separation = Vec2::Zero(); ///< not in the paper: see separationTerm()
  Vec2 neighbour = Vec2::Zero();
  Vec2 threat = Vec2::Zero();
  Vec2 migration = Vec2::Zero();
  Vec2 path = Vec2::Zero();
  Vec2 settle = Vec2::Zero();     ///< not in the paper: see settleTerm() (arrived UAVs only)
  Vec2 desired_velocity = Vec2::Zero(); ///< [m/s] weighted sum, clamped to max_speed
  Vec2 acceleration = Vec2::Zero();     ///< [m/s^2] (desired - velocity) / response_time, clamped to max_accel
};

/// Below this distance [m] two points count as coincident (no direction between them).
inline constexpr double kCoincidentEps = 1e-9;

/// Neighbour behaviour (paper eq. for V_neighbour, divisor read as "number of neighbours"):
/// mean over neighbours j (id != self_id, finite position, |qj - qi| < r) of
/// unit(qj - qi) * (|qj - qi| - d) [m/s per m of spacing error, i.e. gain 1 1/s].
/// Zero with no neighbours. Sorted by (id, x, y) before summing: bit-identical whatever the order
/// of `others`. A neighbour closer than kCoincidentEps uses onTopDirection(self_id, id) as
/// unit(qj - qi), so the pair is pushed apart in opposite directions with magnitude d.
Vec2 neighbourTerm(std::uint32_t self_id, const Vec2& self, const std::vector<Neighbour>& others,
                   const BehaviorParams& p);

/// Unit vector used as "direction from UAV self_id to UAV other_id" when the two are on the same
/// point: derived from a hash of the unordered id pair, negated for the larger id, so
/// onTopDirection(a, b) == -onTopDirection(b, a) exactly. Deterministic, never NaN.
Vec2 onTopDirection(std::uint32_t self_id, std::uint32_t other_id);

/// Threat behaviour: sum over threats k with |q - T_k| <= radius_k + l of
/// unit(q - T_k) * min(threat_gain * (radius_k + l - |q - T_k|), threat_push_max) [m/s].
/// Zero outside every margin (and exactly on the margin's edge). Threats with a non-finite centre
/// or radius, or a negative radius, are ignored.
/// Exactly at a centre (closer than kCoincidentEps) the direction is opposite the velocity when
/// |velocity| > kCoincidentEps (the side the UAV came from: the limit of the field along its
/// approach), else +x. Its magnitude is min(threat_gain * (radius + l), threat_push_max), which is
/// the saturation threat_push_max whenever threat_gain * (radius + l) >= threat_push_max (always
/// with the default parameters and any threat of radius >= 0).
Vec2 threatTerm(const Vec2& self, const Vec2& velocity, const std::vector<Threat>& threats,
                const BehaviorParams& p);

/// Migration: v * unit(goal - q) [m/s]; zero at the goal.
Vec2 migrationTerm(const Vec2& self, const Vec2& goal, const BehaviorParams& p);

/// Closest point of `route` to `q` among the points with arc length in [s_min, s_max]
/// (clamped to [0, length]; ties: smallest arc length). Empty route, or one with a non-finite
/// point or length: a default Projection with distance = +inf. A non-finite `q` gives the window
/// start with distance = +inf.
Polyline::Projection projectOnWindow(const Polyline& route, const Vec2& q, double s_min, double s_max);

/// Reynolds (1999) path following over the whole route: predicted = q + velocity * path_predict_time;
/// project it on the route; within path_radius of the route: zero; otherwise seek the route point
/// at (projection s + path_lookahead): v * unit(seek - q) [m/s]. Empty route (or one with a
/// non-finite point or length): zero. One-point route: seek that point.
Vec2 pathFollowTerm(const Kinematics& self, const Polyline& route, const BehaviorParams& p);

/// Same, with the projection searched only in the arc-length window [s_min, s_max] [m].
Vec2 pathFollowTerm(const Kinematics& self, const Polyline& route, const BehaviorParams& p, double s_min,
                    double s_max);

/// Separation (not in the paper; Reynolds 1987, Olfati-Saber 2006, Vasarhelyi et al. 2018): what
/// keeps two UAVs apart whatever the rest of the swarm does. The paper's neighbour term is a mean,
/// so one neighbour closing in is outweighed by the many that pull; this term is a SUM over the
/// neighbours within the sense radius r, so each close neighbour counts in full:
///  - repulsion: for |qj - qi| < separation_radius, separation_gain * (separation_radius - |qj - qi|)
///    away from j [m/s] (Vasarhelyi's short-range repulsion: linear in the intrusion);
///  - braking (Vasarhelyi's braking curve, used on the closing speed): with c = (vi - vj) .
///    unit(qj - qi) > 0 the speed at which i closes on j, stopping separation_stop short of j takes
///    the deceleration a = c^2 / (2 (|qj - qi| - separation_stop)). When a exceeds
///    separation_brake_accel, response_time * a away from j [m/s]: the change of desired velocity
///    that combineTerms() turns into that deceleration. Each of the pair computes the same c, so
///    both brake; below the curve nothing (a formation that drifts together slowly is left to the
///    repulsion and the paper's neighbour term);
///  - avoidance (Reynolds 1999's unaligned collision avoidance, reciprocal as in ORCA): with
///    w = vj - vi, the closest approach at t* = clamp(-(qj - qi).w / |w|^2, 0, avoid_horizon); when
///    t* > 0 and j would pass closer than avoid_distance (miss m = |qj - qi + w t*|), half the
///    change of relative velocity that widens the miss to avoid_distance at t*, (avoid_distance -
///    m) / (2 t*), away from j's position at t* [m/s]. Exactly head-on, j is taken as passing on
///    i's left, so each steps to its right.
/// Zero with no neighbour inside the radii. Sorted by id before summing (bit-identical whatever the
/// order of `others`); coincident pairs use onTopDirection().
Vec2 separationTerm(std::uint32_t self_id, const Kinematics& self, const std::vector<Neighbour>& others,
                    const BehaviorParams& p);

/// Separation yields to threats: for every threat whose margin (radius + l) holds the UAV, the
/// part of `separation` that points toward the threat's centre is removed (the sideways part
/// stays). A crowd's pressure, which separation passes on with priority, then cannot shove a UAV
/// into a threat disc; the neighbour that pushes feels the same repulsion and gives way instead.
/// combineTerms() does the same to the sum of the pulls (neighbour, migration, path, settle).
Vec2 yieldToThreats(const Vec2& separation, const Vec2& self, const std::vector<Threat>& threats,
                    const BehaviorParams& p);

/// Settling at the target (not in the paper), for a UAV that has arrived: a region around the
/// target sized to the swarm, [inner, outer] [m] from the target (see SwarmBehavior). Inside the
/// inner radius the UAV is pushed out (the target disc stays free for the UAVs still coming):
/// settle_gain * (inner - dist) away from the target; beyond the outer radius pulled back:
/// settle_gain * (dist - outer) toward it; in between zero [m/s].
Vec2 settleTerm(const Vec2& self, const Vec2& target, double inner, double outer, const BehaviorParams& p);

/// Prioritised sum (Reynolds 1987, "prioritized acceleration allocation"): the weighted separation
/// term, clamped to max_speed, takes the speed budget first; the weighted sum of the others
/// (neighbour, threat, migration, path, settle) is clamped to what is left, max_speed -
/// |separation|. Given the UAV's position `self` and the threats, the pulls (the weighted sum of
/// neighbour, migration, path and settle) first yield to the threats (yieldToThreats: within a
/// threat's radius + l, their part toward its centre is dropped), so that no pull cancels a
/// threat's push. Then the acceleration toward it, (desired - velocity) / response_time clamped to
/// max_accel. Fills desired_velocity and acceleration of `terms` from its term fields.
void combineTerms(BehaviorTerms& terms, const Vec2& velocity, const BehaviorParams& p, const Vec2* self = nullptr,
                  const std::vector<Threat>* threats = nullptr);

/// The behaviour core of one UAV.
///
/// Route progress [m]: the arc length the UAV has reached along the route. Each update() projects
/// the UAV's current position on the route window [progress, progress + progressWindow()] and
/// moves progress to that projection when it is larger: it never moves backwards, and it moves at
/// most progressWindow() per update, so a route passing near itself (a hairpin) does not make the
/// UAV jump to the other leg. Default window: 30 m (more than a UAV at 20 m/s flies in one update
/// at >= 1 Hz, plus the 10 m Reynolds prediction at 20 m/s * 0.5 s; far less than the arc length
/// between the two legs of any route the planner makes). The Reynolds projection of the predicted
/// position uses the same window, so the seek point is never behind the UAV's progress.
///
/// A UAV far from the window (more than path_radius farther from it than from some point ahead)
/// takes the nearest point anywhere ahead instead: a wide swarm's flanks and UAVs held back by
/// the crowd while the route doubles back past them would otherwise keep a stale progress and
/// fly back to it.
///
/// Migration goal: route point at progress + migration_lookahead (the "target on the swarm
/// path"), or the target when there is no route. Arrival (setArrival()): once within the
/// target radius, migration and path following stop and settleTerm() keeps the UAV in a ring
/// around the target sized to the swarm, so the swarm does not compress into the target disc.
class SwarmBehavior {
 public:
  static constexpr double kDefaultProgressWindow = 30.0; ///< [m]

  void setParams(const BehaviorParams& p) { params_ = p; }
  const BehaviorParams& params() const { return params_; }

  /// Threats with a non-finite centre or radius, or a negative radius, are dropped. They stand still.
  void setThreats(std::vector<Threat> threats);
  const std::vector<Threat>& threats() const { return threats_; }
  /// [m/s] each threat's velocity (threats()' order): its track's, from setPicture(); 0 from setThreats().
  const std::vector<Vec2>& threatVelocities() const { return threat_velocities_; }

  /// Final target [m]. A non-finite target is ignored (the previous one is kept).
  void setTarget(const Vec2& target);
  const Vec2& target() const { return target_; }

  /// Route waypoints [m]; non-finite waypoints are dropped. Empty: no route (migrate straight to
  /// the target, no path following). A different route resets progress to 0 (the window search
  /// then catches up by up to progressWindow() per update while the route comes nearer; after a
  /// mid-flight replan call setProgress() with a better guess). The same waypoints again (a
  /// re-delivered route sample) keep the progress.
  void setRoute(std::vector<Vec2> waypoints);
  bool hasRoute() const { return !route_.empty(); }
  const Polyline& route() const { return route_; }

  /// Arrival as the world counts it: within target_radius [m] of the target (latched). An arrived
  /// UAV stops migrating and following the route and settles in the ring [settleInner(),
  /// settleOuter()] around the target, sized to hold swarm_size UAVs at spacing d. Default: never
  /// arrives (radius 0 is reached only exactly at the target), swarm of 1.
  void setArrival(double target_radius, std::size_t swarm_size);
  bool arrived() const { return arrived_; }
  double settleInner() const; ///< [m] target_radius + settle_margin
  double settleOuter() const; ///< [m] sqrt(inner^2 + swarm_size * 2 sqrt(3) d^2 / (2 pi))

  /// Window [m] of the progress search (>= 0; non-finite or negative values are ignored).
  void setProgressWindow(double window);
  double progressWindow() const { return window_; }

  /// Sets progress [m] (e.g. after a replan, from a global projection), clamped to [0, length].
  void setProgress(double s);

  /// A route that replaces the one flown mid-flight (a replan, or a first route after the start):
  /// setRoute(), then the progress of the UAV's nearest point on it (at `position` [m]).
  void switchRoute(std::vector<Vec2> waypoints, const Vec2& position);

  /// The threats of a threat picture (issue 10), where they are at time t [s]. Sets them when the
  /// picture's version is not the one the threats came from, and at every call while a threat of
  /// it moves. Returns true when the version is new. swarm-agent and swarm-sim both call this, so
  /// their threats are the same bit for bit.
  bool setPicture(const SwarmPicture& p, double t);
  /// The version of the picture the threats came from (0: setThreats() alone, or none yet).
  std::uint32_t pictureVersion() const { return picture_version_; }
  double progress() const { return progress_; } ///< [m]

  /// Migration goal of the last update() [m].
  const Vec2& migrationGoal() const { return goal_; }

  /// One control step of UAV self_id. `others` may contain self_id (skipped), far UAVs (filtered
  /// by r) and entries with a non-finite position or velocity (dropped). Neighbours are summed in
  /// ascending id order: bit-identical whatever the order of `others`. A non-finite own position
  /// or velocity gives all-zero terms and acceleration (and leaves progress unchanged).
  BehaviorTerms update(std::uint32_t self_id, const Kinematics& self, const std::vector<Neighbour>& others);

 private:
  BehaviorParams params_;
  void assignThreats(std::vector<Threat> threats, const std::vector<Vec2>& velocities);

  std::vector<Threat> threats_;
  std::vector<Vec2> threat_velocities_; ///< [m/s] threats_' order
  std::uint32_t picture_version_ = 0;
  std::uint64_t picture_run_ = 0;
  bool picture_moves_ = false; ///< the picture of picture_version_ holds a moving threat
  Vec2 target_ = Vec2::Zero();
  Polyline route_;
  double window_ = kDefaultProgressWindow;
  double arrival_radius_ = 0.0; ///< [m]
  std::size_t swarm_size_ = 1;
  bool arrived_ = false;
  double progress_ = 0.0;
  Vec2 goal_ = Vec2::Zero();
  std::vector<Neighbour> scratch_; ///< filtered neighbours, reused between updates
};

} // namespace swarmnet::agent
