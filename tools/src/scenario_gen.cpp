#include "swarmnet/tools/scenario_gen.hpp"

#include "swarmnet/params.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/tools/offline.hpp"

#include "gen_field.hpp"
#include "gen_text.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace swarmnet::tools {

// scenarios/paper2012.yaml as text, from the configure step (tools/CMakeLists.txt).
extern const char* const kPaper2012Yaml;

namespace {

using detail::distanceToBox;
using detail::fixed;
using detail::kPi;
using detail::Layout;
using detail::num;
using detail::Random;
using detail::round1;
using detail::round2;

constexpr double kFill = 0.45;          ///< [-] share of the threat box given to the threats' exclusion discs
constexpr int kAttemptsPerThreat = 5000; ///< centre draws per threat before the field is redrawn

double effectiveSpacing(const GeneratorOptions& o, const Scenario& base) {
  return o.spacing > 0.0 ? o.spacing : base.behavior.desired_distance;
}
double effectiveClearance(const GeneratorOptions& o, const Scenario& base) {
  return o.clearance >= 0.0 ? o.clearance : base.planner.clearance;
}

/// The samples [begin, end) of one tick along `route`: s_c, the arc length of the point of the
/// route nearest the UAVs' centroid, and the front f, how far (>= 0) the furthest UAV's nearest
/// route point is ahead of it.
std::pair<double, double> centroidAndFront(const Polyline& route, const std::vector<world::TrajectorySample>& samples,
                                           std::size_t begin, std::size_t end) {
  Vec2 c = Vec2::Zero();
  for (std::size_t k = begin; k < end; ++k) {
    c += samples[k].position;
  }
  c /= static_cast<double>(end - begin);
  const double s_c = route.project(c).s;
  double front = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    front = std::max(front, route.project(samples[k].position).s - s_c);
  }
  return {s_c, front};
}

/// The route the swarm flies at time t in `flight`: the newest version it had by then.
const std::vector<Vec2>& routeAt(const OfflineRun& flight, double t) {
  const std::vector<Vec2>* w = &flight.report.routes.front().waypoints;
  for (const auto& version : flight.report.routes) {
    if (version.t <= t + 1e-9) {
      w = &version.waypoints;
    }
  }
  return *w;
}

/// Adds o.popups add_threat events to `s` (its field drawn and accepted, no events yet), drawing
/// from `rng` after the field's draws. The rule: scenario_gen.hpp's top comment.
void placePopups(const GeneratorOptions& o, Scenario& s, Random& rng, double gap, GeneratorInfo& info) {
  const int p = o.popups;
  const OfflineRun run = flyOffline(s);
  // T: the first arrival (the swarm's front at the target), else the flight's end.
  double total = -1.0;
  for (const auto& u : run.report.uavs) {
    if (u.arrived && u.arrival_time_s >= 0.0 && (total < 0.0 || u.arrival_time_s < total)) {
      total = u.arrival_time_s;
    }
  }
  if (total < 0.0) {
    total = run.report.mission_time_s;
  }
  info.popup_free_time = total;
  info.popup_free_end = run.report.end_reason;
  info.popup_free_mission_time = run.report.mission_time_s;
  info.popup_route = run.report.routes.front().waypoints;
  const double l = s.behavior.safety_margin;
  const double v = s.behavior.migration_speed;
  const double rt = s.world.target_radius;

  // The window ends at the last tick in [0.2 T, 0.6 T] of that flight that leaves room on the route
  // it flies then (it is replanned when threats move) for the smallest pop-up ahead of the swarm's
  // front (s_c + f, from the UAVs' positions then) and clear of the target region, measured along
  // that route. (The samples of one tick are consecutive: SimWorld::record.)
  const auto& samples = run.samples;
  const double t_lo = 0.2 * total;
  double t_hi = 0.6 * total;
  double last_room = -1.0; // [s] < 0: no tick has room
  const std::vector<Vec2>* version = nullptr;
  Polyline route;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i;
    while (j < samples.size() && samples[j].t == samples[i].t) {
      ++j;
    }
    if (samples[i].t >= t_lo - 1e-9 && samples[i].t <= t_hi + 1e-9) {
      if (const auto* now = &routeAt(run, samples[i].t); now != version) {
        version = now;
        route = Polyline(*now);
      }
      const auto [s_c, front] = centroidAndFront(route, samples, i, j);
      if (s_c + o.radius_min + l + kPopupLead * v + front <= route.length() - (o.radius_min + rt)) {
        last_room = samples[i].t;
      }
    }
    i = j;
  }
  if (last_room < 0.0) {
    throw GeneratorError("no room for pop-ups: in the flight without them (first arrival T = " + fixed(total, 1) +
                         " s) no tick in [0.2 T, 0.6 T] leaves room on the route for a pop-up " +
                         fixed(o.radius_min + l, 1) + " m + " + num(kPopupLead) +
                         " s x v ahead of the swarm's front and clear of the target region (route " +
                         fixed(route.length(), 1) + " m; try --popups 0 or fewer UAVs)");
  }
  t_hi = std::min(t_hi, last_room);
  const double separation = std::min(kPopupSeparation, (t_hi - t_lo) / (2.0 * p));
  info.popup_window_end = t_hi;
  info.popup_separation = separation;

  // Pop-up by pop-up, in time order: the n-th in the n-th of P equal slots of [t_lo, t_hi], placed
  // against the flight with the earlier ones (which replans around them): its UAVs at the tick and
  // the route the swarm flies then. The first is placed against the flight without pop-ups.
  auto id = static_cast<std::uint32_t>(s.threats.size());
  std::vector<Vec2> velocities(s.threats.size(), Vec2::Zero()); // from the move_threat events at t = 0
  for (const ThreatEvent& q : s.events) {
    if (q.kind == ThreatEvent::Kind::Move) {
      velocities[q.id - 1] = q.velocity;
    }
  }
  const double slot = (t_hi - t_lo) / static_cast<double>(p);
  OfflineRun flight = run;
  for (int n = 0; n < p; ++n) {
    if (n > 0) {
      flight = flyOffline(s);
    }
    const auto& fs = flight.samples;
    // The first tick at or after t (the event is in effect from there, within 1e-9 s): its samples.
    auto tickAt = [&](double t, std::size_t& begin, std::size_t& end) {
      begin = static_cast<std::size_t>(
          std::lower_bound(fs.begin(), fs.end(), t - 1e-9, [](const world::TrajectorySample& a, double x) { return a.t < x; }) -
          fs.begin());
      end = begin;
      while (end < fs.size() && fs[end].t == fs[begin].t) {
        ++end;
      }
      return begin < fs.size();
    };
    const double a = t_lo + slot * n;
    const double b = n + 1 == p ? t_hi : t_lo + slot * (n + 1);
    const double earliest = info.popups.empty() ? a : std::max(a, info.popups.back().t + separation);
    bool done = false;
    for (int pass = 0; pass < 3 && !done; ++pass) {
      for (int draw = 0; draw < kPopupDraws && !done; ++draw) {
        const double t = round1(rng.uniform(a, b));
        const double r = std::clamp(round1(rng.uniform(o.radius_min, o.radius_max)), o.radius_min, o.radius_max);
        std::size_t begin = 0, end = 0;
        if (t < earliest - 1e-9 || !tickAt(t, begin, end)) {
          continue;
        }
        const Polyline here(routeAt(flight, fs[begin].t));
        const auto [s_c, front] = centroidAndFront(here, fs, begin, end);
        const double ahead = r + l + kPopupLead * v + front;
        if (s_c + ahead > here.length()) {
          continue;
        }
        Threat th;
        const Vec2 on_route = here.pointAt(s_c + ahead);
        th.center = Vec2(round2(on_route.x()), round2(on_route.y()));
        th.radius = r;
        double nearest_uav = std::numeric_limits<double>::infinity();
        for (std::size_t k = begin; k < end; ++k) {
          nearest_uav = std::min(nearest_uav, (fs[k].position - th.center).norm());
        }
        if (nearest_uav < r + l + kPopupClear * v) {
          continue;
        }
        if ((s.target - th.center).norm() < r + (pass < 2 ? l : 0.0) + rt) {
          continue;
        }
        // Edge to edge to the other threats: gap (pass 0), no overlap (pass 1), anything (pass 2).
        const double keep = pass == 0 ? gap : 0.0;
        bool apart = true;
        for (std::size_t i = 0; i < s.threats.size(); ++i) {
          const Threat& other = s.threats[i];
          const Vec2 there = other.center + velocities[i] * t; // a mover where it is at t
          apart = apart && (th.center - there).norm() - r - other.radius >= keep;
        }
        for (const ThreatEvent& q : s.events) {
          apart = apart && (q.kind != ThreatEvent::Kind::Add ||
                            (th.center - q.threat.center).norm() - r - q.threat.radius >= keep);
        }
        if (!apart && pass < 2) {
          continue;
        }
        PopupInfo pi;
        pi.t = t;
        pi.tick_time = fs[begin].t;
        pi.centroid_arc = s_c;
        pi.front = front;
        pi.centre_arc = s_c + ahead;
        pi.min_uav_distance = nearest_uav;
        pi.pass = pass;
        pi.id = ++id;
        ThreatEvent ev;
        ev.t = t;
        ev.kind = ThreatEvent::Kind::Add;
        ev.id = pi.id;
        ev.threat = th;
        s.events.push_back(ev);
        info.popups.push_back(pi);
        done = true;
      }
    }
    if (!done) {
      throw GeneratorError("pop-up " + std::to_string(n + 1) + " of " + std::to_string(p) +
                           ": no place on the route ahead of the swarm in " + std::to_string(3 * kPopupDraws) +
                           " draws (its slot " + fixed(a, 1) + ".." + fixed(b, 1) + " s, >= " + fixed(separation, 2) +
                           " s after the one before; try fewer --popups)");
    }
  }
}

} // namespace

void validate(const GeneratorOptions& o, const Scenario& base) {
  if (o.uavs < 1 || o.uavs > kMaxUavs) {
    throw std::invalid_argument("option '--uavs' must be 1.." + std::to_string(kMaxUavs) + ", got " +
                                std::to_string(o.uavs));
  }
  if (o.threats < 0 || o.threats > kMaxThreats) {
    throw std::invalid_argument("option '--threats' must be 0.." + std::to_string(kMaxThreats) + ", got " +
                                std::to_string(o.threats));
  }
  if (o.popups < 0 || o.popups > kMaxPopups) {
    throw std::invalid_argument("option '--popups' must be 0.." + std::to_string(kMaxPopups) + ", got " +
                                std::to_string(o.popups));
  }
  if (!std::isfinite(o.spacing) || o.spacing < 0.0) {
    throw std::invalid_argument("option '--spacing' must be a finite number of metres > 0");
  }
  const double d = effectiveSpacing(o, base);
  if (!(d > base.world.collision_radius)) {
    throw std::invalid_argument("option '--spacing' must exceed the collision radius " +
                                num(base.world.collision_radius) + " m, got " + num(d));
  }
  if (d > 1000.0) {
    throw std::invalid_argument("option '--spacing' must be at most 1000 m, got " + num(d));
  }
  if (!std::isfinite(o.clearance)) {
    throw std::invalid_argument("option '--clearance' must be a finite number of metres >= 0");
  }
  if (effectiveClearance(o, base) > 1000.0) {
    throw std::invalid_argument("option '--clearance' must be at most 1000 m");
  }
  if (!(o.radius_min > 0.0 && o.radius_min <= o.radius_max && std::isfinite(o.radius_max))) {
    throw std::invalid_argument("threat radii: need 0 < radius_min <= radius_max");
  }
  if (!(o.base_distance > 0.0 && std::isfinite(o.base_distance)) ||
      !(o.field_margin >= 0.0 && std::isfinite(o.field_margin)) || o.max_fields < 1) {
    throw std::invalid_argument("base_distance > 0, field_margin >= 0 and max_fields >= 1 are needed");
  }
  if (!std::isfinite(o.density)) {
    throw std::invalid_argument("option '--density' must be a finite number of threats per hectare >= 0");
  }
  if (o.moving < 0) {
    throw std::invalid_argument("option '--moving' must be 0..M (the field's threats), got " + std::to_string(o.moving));
  }
  const int m = fieldThreats(o, base); // the density's: invalid_argument naming --density when none
  if (o.moving > m) {
    throw std::invalid_argument("option '--moving' must be 0.." + std::to_string(m) + " (the field's threats), got " +
                                std::to_string(o.moving));
  }
}

namespace {

/// The threat box for m threats and the target on its north-east corner's side.
struct Box {
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero(), target = Vec2::Zero();
  double distance = 0.0; ///< [m] block centroid to target
};

Layout layoutOf(const GeneratorOptions& o, const Scenario& base) {
  Layout a;
  const int n = o.uavs;
  a.d = effectiveSpacing(o, base);
  a.l = base.behavior.safety_margin;
  const double d = a.d;
  // Start block: cols = ceil(sqrt(N)), rows = ceil(N / cols), ids along the rows.
  a.cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)) - 1e-12));
  a.rows = (n + a.cols - 1) / a.cols;
  for (int i = 0; i < n; ++i) {
    const int row = i / a.cols;
    const int col = i % a.cols;
    const int in_row = std::min(a.cols, n - row * a.cols);
    const double shift = 0.5 * static_cast<double>(a.cols - in_row) * d; // centre a partial row
    a.uavs.emplace_back(col * d + shift, row * d);
  }
  a.block_hi = Vec2((a.cols - 1) * d, (a.rows - 1) * d);
  Scenario block;
  block.uavs = a.uavs;
  a.centroid = swarmStart(block);
  // Keep-outs: every threat at least these distances (beyond its radius) from the block and the target.
  a.block_keepout = a.l + d;
  a.target_keepout = a.l + base.world.target_radius;
  a.gap = 2.0 * a.l + base.behavior.desired_distance; // = 2 (l + d/2) edge to edge
  return a;
}

Box boxFor(const GeneratorOptions& o, const Layout& a, int m) {
  // Distance to the target: D + sqrt(N) d, and at least what gives the M threats room.
  const Vec2 dir = Vec2(1.0, 1.0).normalized();
  const double r_mean = 0.5 * (o.radius_min + o.radius_max);
  const double per_threat = kPi * std::pow(r_mean + 0.5 * a.gap, 2) / kFill;
  const double block_area = (a.block_hi.x() - a.block_lo.x() + 2.0 * (o.radius_max + a.block_keepout)) *
                            (a.block_hi.y() - a.block_lo.y() + 2.0 * (o.radius_max + a.block_keepout));
  const double target_area = kPi * std::pow(o.radius_max + a.target_keepout, 2);
  const double needed_area = m * per_threat + (m > 0 ? block_area + target_area : 0.0);
  auto boxOf = [&](double dist, Vec2& lo, Vec2& hi, Vec2& target) {
    target = Vec2(round2(a.centroid.x() + dist * dir.x()), round2(a.centroid.y() + dist * dir.y()));
    lo = (a.block_lo.cwiseMin(target).array() - o.field_margin).matrix();
    hi = (a.block_hi.cwiseMax(target).array() + o.field_margin).matrix();
  };
  double base_dist = o.base_distance;
  for (int i = 0; i < 10000; ++i) { // grows by 1 % a step: at most a few hundred steps
    Vec2 lo, hi, t;
    boxOf(base_dist, lo, hi, t);
    if ((hi - lo).prod() >= needed_area) {
      break;
    }
    base_dist *= 1.01;
  }
  Box b;
  boxOf(base_dist + std::sqrt(static_cast<double>(a.uavs.size())) * a.d, b.lo, b.hi, b.target);
  b.distance = (b.target - a.centroid).norm();
  return b;
}

/// M for a density: the smallest m with m >= round(rho A(m) / 10^4), or -1 when none <= kMaxThreats.
int densityThreats(const GeneratorOptions& o, const Layout& a) {
  for (int m = 0; m <= kMaxThreats; ++m) {
    const Box b = boxFor(o, a, m);
    if (m >= std::round(o.density * (b.hi - b.lo).prod() / 1e4)) {
      return m;
    }
  }
  return -1;
}

} // namespace

double threatBoxArea(const GeneratorOptions& o, const Scenario& base, int threats) {
  const Box b = boxFor(o, layoutOf(o, base), threats);
  return (b.hi - b.lo).prod();
}

int fieldThreats(const GeneratorOptions& o, const Scenario& base) {
  if (!(o.density >= 0.0)) {
    return o.threats;
  }
  const int m = densityThreats(o, layoutOf(o, base));
  if (m < 0) {
    throw std::invalid_argument("option '--density': " + num(o.density) +
                                " threats per hectare is denser than any field of up to " + std::to_string(kMaxThreats) +
                                " threats can be (the threat box grows to give them room)");
  }
  return m;
}

Scenario generateScenario(const GeneratorOptions& o, const Scenario& base, GeneratorInfo* info_out) {
  validate(o, base);
  const int m = fieldThreats(o, base);
  const double required = effectiveClearance(o, base);
  const Layout a = layoutOf(o, base);

  Scenario s;
  s.name = generatedName(o, base);
  s.source = s.name + ".yaml";
  s.clock = base.clock;
  s.world = base.world;
  s.planner = base.planner;
  s.behavior = base.behavior;
  s.radio = base.radio;
  s.uavs = a.uavs;

  GeneratorInfo info;
  info.cols = a.cols;
  info.rows = a.rows;
  info.spacing = a.d;
  info.required_clearance = required;
  const Vec2 block_lo = a.block_lo;
  const Vec2 block_hi = a.block_hi;
  const Vec2 centroid = a.centroid;
  const double block_diag = (block_hi - block_lo).norm();
  const double block_keepout = a.block_keepout;
  const double target_keepout = a.target_keepout;
  const double gap = a.gap;
  info.min_gap = gap;

  const Box box = boxFor(o, a, m);
  const Vec2 box_lo = box.lo, box_hi = box.hi;
  s.target = box.target;
  info.distance = box.distance;
  info.box_area = (box_hi - box_lo).prod();

  planner::PlannerConfig config = planner::PlannerConfig::from(s.planner);
  config.mode = CostMode::Safe;

  Random rng(o.seed);
  for (int field = 1; field <= o.max_fields; ++field) {
    info.fields = field;
    std::vector<Threat> threats;
    bool placed_all = true;
    for (int k = 0; k < m && placed_all; ++k) {
      bool placed = false;
      for (int attempt = 0; attempt < kAttemptsPerThreat && !placed; ++attempt) {
        Threat t;
        t.center = Vec2(round2(rng.uniform(box_lo.x(), box_hi.x())), round2(rng.uniform(box_lo.y(), box_hi.y())));
        t.radius = std::clamp(round1(rng.uniform(o.radius_min, o.radius_max)), o.radius_min, o.radius_max);
        if ((t.center - s.target).norm() < t.radius + target_keepout) {
          continue;
        }
        if (distanceToBox(t.center, block_lo, block_hi) < t.radius + block_keepout) {
          continue;
        }
        bool apart = true;
        for (const Threat& other : threats) {
          if ((t.center - other.center).norm() - t.radius - other.radius < gap) {
            apart = false;
            break;
          }
        }
        if (apart) {
          threats.push_back(t);
          placed = true;
        }
      }
      placed_all = placed;
    }
    if (!placed_all) {
      continue;
    }
    const planner::Route route = planner::plan(threats, centroid, s.target, config);
    if (!route.found || !(route.min_clearance >= required) || route.intrusion > 0.0 ||
        route.length > kMaxDetour * info.distance) {
      continue;
    }
    s.threats = std::move(threats);
    info.route_length = route.length;
    info.route_clearance = route.min_clearance;
    // The route is at most kMaxDetour * L long: the duration bounds 3 x route / v + 30 s and grows with N.
    const double duration = 3.0 * (kMaxDetour * info.distance + block_diag) / s.behavior.migration_speed + 30.0;
    s.world.duration = std::ceil(duration);
    validateScenario(s);
    if (o.moving > 0) {
      detail::placeMovers(o, s, rng, a, info);
      s.warnings.clear();
      validateScenario(s);
    }
    if (o.popups > 0) {
      placePopups(o, s, rng, gap, info);
      s.warnings.clear(); // the final scenario's warnings: validated again, with the events
      validateScenario(s);
    }
    if (info_out != nullptr) {
      *info_out = info;
    }
    return s;
  }
  throw GeneratorError("no threat field with " + std::to_string(m) + " threats and a route clear by " + num(required) +
                       " m found in " + std::to_string(o.max_fields) + " draws (try fewer threats or a smaller --clearance)");
}

Scenario defaultBase() { return parseScenario(kPaper2012Yaml, "scenarios/paper2012.yaml"); }

std::string generatedName(const GeneratorOptions& o, const Scenario& base) {
  return "gen-s" + std::to_string(o.seed) + "-n" + std::to_string(o.uavs) + "-m" + std::to_string(fieldThreats(o, base)) +
         (o.popups > 0 ? "-p" + std::to_string(o.popups) : std::string()) +
         (o.moving > 0 ? "-k" + std::to_string(o.moving) : std::string());
}

std::string generatedName(const GeneratorOptions& o) { return generatedName(o, defaultBase()); }

} // namespace swarmnet::tools
