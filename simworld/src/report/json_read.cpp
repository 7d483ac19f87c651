// report.json read back (report_json.hpp: a key that is missing or null reads as what the writer
// writes null for, else the struct's default; a key of the wrong type is named): swarm-view's
// replay and swarm-campaign read the world's record through these.
#include "swarmnet/world/report_json.hpp"

#include "swarmnet/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace swarmnet::world {
namespace {

using Json = ReportJson;


[[noreturn]] void wrongType(const char* key, const char* what) {
  throw std::runtime_error(std::string("key '") + key + "' must be " + what);
}

/// j[key] when it is there and not null, else nullptr.
const Json* field(const Json& j, const char* key) {
  if (!j.is_object()) {
    return nullptr;
  }
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? nullptr : &*it;
}

double numberAt(const Json& j, const char* key, double if_null) {
  const Json* v = field(j, key);
  if (v == nullptr) {
    return if_null;
  }
  if (!v->is_number()) {
    wrongType(key, "a number");
  }
  return v->get<double>();
}

/// A time where null means "never" (< 0).
double timeAt(const Json& j, const char* key) { return numberAt(j, key, -1.0); }

template <typename T>
T countAt(const Json& j, const char* key, T if_null = 0) {
  const Json* v = field(j, key);
  if (v == nullptr) {
    return if_null;
  }
  if (!(v->is_number_unsigned() || (v->is_number_integer() && v->get<std::int64_t>() >= 0))) {
    wrongType(key, "a whole number >= 0");
  }
  return static_cast<T>(v->get<std::uint64_t>());
}

std::string textAt(const Json& j, const char* key) {
  const Json* v = field(j, key);
  if (v == nullptr) {
    return {};
  }
  if (!v->is_string()) {
    wrongType(key, "a string");
  }
  return v->get<std::string>();
}

/// A kind by its name (event_kinds.hpp); missing or null: `if_null`; a name not in the list is
/// refused with the names that are.
template <typename K>
K kindAt(const Json& j, const char* key, K if_null, std::optional<K> (*parse)(std::string_view), const std::string& names) {
  if (field(j, key) == nullptr) {
    return if_null;
  }
  const std::string name = textAt(j, key);
  const std::optional<K> kind = parse(name);
  if (!kind) {
    throw std::runtime_error(std::string("key '") + key + "': unknown kind '" + name + "' (one of " + names + ")");
  }
  return *kind;
}

bool flagAt(const Json& j, const char* key) {
  const Json* v = field(j, key);
  if (v != nullptr && !v->is_boolean()) {
    wrongType(key, "true or false");
  }
  return v != nullptr && v->get<bool>();
}

/// j[key]'s elements (none when missing or null).
const Json& listAt(const Json& j, const char* key) {
  static const Json empty = Json::array();
  const Json* v = field(j, key);
  if (v == nullptr) {
    return empty;
  }
  if (!v->is_array()) {
    wrongType(key, "an array");
  }
  return *v;
}

/// An array of `n` numbers (null: NaN), as point() and the track write them.
std::vector<double> numbersAt(const Json& a, std::size_t n, const char* key, const char* shape) {
  if (!a.is_array() || a.size() < n) {
    wrongType(key, shape);
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!a[i].is_null() && !a[i].is_number()) {
      wrongType(key, shape);
    }
    out.push_back(a[i].is_null() ? std::nan("") : a[i].get<double>());
  }
  return out;
}

Vec2 pointAt(const Json& a, const char* key) {
  const auto v = numbersAt(a, 2, key, "hold points [x, y]");
  return {v[0], v[1]};
}

std::vector<Vec2> pointsAt(const Json& j, const char* key) {
  std::vector<Vec2> out;
  for (const Json& p : listAt(j, key)) {
    out.push_back(pointAt(p, key));
  }
  return out;
}

/// The timeline's samples from its arrays (as long as `t`); an entry that is missing or null is
/// "not measured": NaN for the metrics, +infinity for the distances, 0 for the counts.
std::vector<TimelineSample> timelineOf(const Json& tl) {
  const auto entry = [&tl](const char* key, std::size_t i, double if_null) {
    const Json& column = listAt(tl, key);
    if (i >= column.size() || column[i].is_null()) {
      return if_null;
    }
    if (!column[i].is_number()) {
      wrongType(key, "hold numbers");
    }
    return column[i].get<double>();
  };
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<TimelineSample> out(listAt(tl, "t").size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    TimelineSample& s = out[i];
    s.t = entry("t", i, nan);
    s.order = entry("order", i, nan);
    s.safety = entry("safety", i, nan);
    s.union_ = entry("union", i, nan);
    s.connectivity = entry("algebraic_connectivity", i, nan);
    s.min_separation = entry("min_separation", i, inf);
    s.min_clearance = entry("min_clearance", i, inf);
    s.arrived = static_cast<std::uint32_t>(std::max(0.0, entry("arrived", i, 0.0)));
    s.active = static_cast<std::uint32_t>(std::max(0.0, entry("active", i, 0.0)));
    s.intervening = static_cast<std::uint32_t>(std::max(0.0, entry("intervening", i, 0.0)));
  }
  return out;
}

/// A `safety_filter` object (missing: a report from before the filter, all 0 and not enabled).
SafetyRecord safetyOf(const Json& j) {
  SafetyRecord f;
  const Json* o = field(j, "safety_filter");
  if (o == nullptr) {
    return f;
  }
  f.enabled = flagAt(*o, "enabled");
  f.ticks_changed = countAt<std::uint64_t>(*o, "ticks_changed");
  f.change_sum = numberAt(*o, "change_sum", 0.0);
  f.change_max = numberAt(*o, "change_max", 0.0);
  f.ticks_relaxed = countAt<std::uint64_t>(*o, "ticks_relaxed");
  f.ticks_relaxed_threats = countAt<std::uint64_t>(*o, "ticks_relaxed_threats");
  f.uavs_changed = countAt<std::uint32_t>(*o, "uavs_changed");
  return f;
}

} // namespace

void from_json(const Json& j, SceneGeometry& g) {
  g = SceneGeometry{};
  if (const Json* t = field(j, "target")) {
    g.target = pointAt(*t, "target");
  }
  g.target_radius = numberAt(j, "target_radius", 0.0);
  g.collision_radius = numberAt(j, "collision_radius", 0.0);
  for (const Json& t : listAt(j, "threats")) {
    const Json* c = field(t, "center");
    g.threats.push_back(Threat{c != nullptr ? pointAt(*c, "center") : Vec2(Vec2::Zero()), numberAt(t, "radius", 0.0)});
  }
  g.starts = pointsAt(j, "starts");
  for (const Json& e : listAt(j, "voronoi_edges")) {
    if (!e.is_array() || e.size() != 2) {
      wrongType("voronoi_edges", "hold [[ax, ay], [bx, by]]");
    }
    g.voronoi_edges.emplace_back(pointAt(e[0], "voronoi_edges"), pointAt(e[1], "voronoi_edges"));
  }
  for (const Json& jh : listAt(j, "threat_history")) {
    ThreatHistory h;
    h.id = countAt<std::uint32_t>(jh, "id");
    h.radius = numberAt(jh, "radius", h.radius);
    h.t_appeared = numberAt(jh, "t_appeared", 0.0);
    h.t_removed = timeAt(jh, "t_removed");
    h.added = flagAt(jh, "added");
    for (const Json& c : listAt(jh, "track")) {
      const auto v = numbersAt(c, 3, "track", "hold [t, x, y]");
      h.track.emplace_back(v[0], Vec2(v[1], v[2]));
    }
    g.threat_history.push_back(std::move(h));
  }
}

void from_json(const Json& j, RunReport& r) {
  r = RunReport{};
  r.scenario = textAt(j, "scenario");
  r.scenario_source = textAt(j, "scenario_source");
  if (field(j, "mode") != nullptr) {
    r.mode = textAt(j, "mode");
  }
  r.uav_count = countAt<std::uint32_t>(j, "uav_count");
  r.arrived_count = countAt<std::uint32_t>(j, "arrived_count");
  r.mission_time_s = numberAt(j, "mission_time_s", r.mission_time_s);
  r.wall_time_s = numberAt(j, "wall_time_s", r.wall_time_s);
  r.threat_entries_total = countAt<std::uint32_t>(j, "threat_entries_total");
  r.collisions = countAt<std::uint32_t>(j, "collisions");
  r.min_separation = numberAt(j, "min_separation", std::numeric_limits<double>::infinity());
  r.min_threat_clearance = numberAt(j, "min_threat_clearance", std::numeric_limits<double>::infinity());
  if (const Json* tl = field(j, "timeline")) {
    r.timeline = timelineOf(*tl);
  }
  if (const Json* route = field(j, "route")) {
    RouteRecord& rr = r.route;
    rr.present = true;
    rr.waypoints = pointsAt(*route, "waypoints");
    rr.cost = numberAt(*route, "cost", rr.cost);
    rr.length = numberAt(*route, "length", rr.length);
    rr.threat_cost = numberAt(*route, "threat_cost", rr.threat_cost);
    rr.k = numberAt(*route, "k", rr.k);
    rr.length_scale = numberAt(*route, "length_scale", rr.length_scale);
    rr.mode = textAt(*route, "mode");
    rr.version = countAt<std::uint32_t>(*route, "version");
  }
  for (const Json& jr : listAt(j, "routes")) {
    RouteVersionRecord rv;
    rv.version = countAt<std::uint32_t>(jr, "version");
    rv.picture_version = countAt<std::uint32_t>(jr, "picture_version");
    rv.reason = textAt(jr, "reason");
    rv.t = numberAt(jr, "t", 0.0);
    rv.tick = countAt<std::uint64_t>(jr, "tick");
    rv.length = numberAt(jr, "length", rv.length);
    rv.cost = numberAt(jr, "cost", rv.cost);
    rv.waypoints = pointsAt(jr, "waypoints");
    r.routes.push_back(std::move(rv));
  }
  for (const Json& jp : listAt(j, "replans")) {
    ReplanRecord rp;
    rp.picture_version = countAt<std::uint32_t>(jp, "picture_version");
    rp.reason = textAt(jp, "reason");
    rp.t = numberAt(jp, "t", rp.t);
    rp.tick = countAt<std::uint64_t>(jp, "tick");
    rp.route_version = countAt<std::uint32_t>(jp, "route_version");
    rp.t_flown = timeAt(jp, "t_flown");
    rp.tick_flown = countAt<std::int64_t>(jp, "tick_flown", -1);
    rp.latency_ticks = countAt<std::int64_t>(jp, "latency_ticks", -1);
    rp.latency_wall_ms = timeAt(jp, "latency_wall_ms");
    r.replans.push_back(std::move(rp));
  }
  for (const Json& ju : listAt(j, "uavs")) {
    UavRecord u;
    u.id = countAt<std::uint32_t>(ju, "id");
    if (field(ju, "status") != nullptr) {
      u.status = textAt(ju, "status");
    }
    u.arrived = flagAt(ju, "arrived");
    u.arrival_time_s = timeAt(ju, "arrival_time_s");
    u.path_length = numberAt(ju, "path_length", u.path_length);
    u.threat_entries = countAt<std::uint32_t>(ju, "threat_entries");
    u.lost_time_s = timeAt(ju, "lost_time_s");
    u.loss_reason = textAt(ju, "loss_reason");
    u.safety_filter = safetyOf(ju);
    r.uavs.push_back(std::move(u));
  }
  for (const Json& jh : listAt(j, "hits")) {
    HitRecord h;
    h.kind = kindAt(jh, "kind", h.kind, parseHitKind, hitKindNames());
    h.uav_id = countAt<std::uint32_t>(jh, "uav_id");
    h.other_id = countAt<std::uint32_t>(jh, "other_id");
    h.t = numberAt(jh, "t", 0.0);
    if (const Json* p = field(jh, "position")) {
      h.position = pointAt(*p, "position");
    }
    h.depth = numberAt(jh, "depth", 0.0);
    r.hits.push_back(std::move(h));
  }
  for (const Json& jf : listAt(j, "faults")) {
    FaultRecord f;
    f.kind = kindAt(jf, "kind", f.kind, parseFaultKind, faultKindNames());
    f.uav_id = countAt<std::uint32_t>(jf, "uav_id");
    f.t_injected = numberAt(jf, "t_injected", 0.0);
    f.t_detected = timeAt(jf, "t_detected");
    f.detection_delay_s = timeAt(jf, "detection_delay_s");
    f.outcome = textAt(jf, "outcome");
    r.faults.push_back(std::move(f));
  }
  for (const Json& js : listAt(j, "slots")) {
    SlotRecord sr;
    sr.id = countAt<std::uint32_t>(js, "uav");
    sr.agent_nonce = std::strtoull(textAt(js, "agent").c_str(), nullptr, 16); // "0x" and 16 hex digits
    sr.granted_s = numberAt(js, "granted_s", sr.granted_s);
    sr.released_s = timeAt(js, "released_s");
    r.slots.push_back(sr);
  }
  r.dropped_samples = countAt<std::uint64_t>(j, "dropped_samples");
  CommsRecord& c = r.comms;
  if (const Json* radio = field(j, "radio")) {
    if (field(*radio, "comms") != nullptr) {
      c.mode = textAt(*radio, "comms");
    }
    const std::string model = textAt(*radio, "model");
    for (const auto& choice : param::kRadioModels) {
      c.radio.model = model == choice.name ? choice.value : c.radio.model;
    }
    c.radio.range = numberAt(*radio, "range", c.radio.range);
    c.radio.loss = numberAt(*radio, "loss", c.radio.loss);
    c.radio.latency_ticks = countAt<std::uint32_t>(*radio, "latency_ticks", c.radio.latency_ticks);
    c.radio.seed = countAt<std::uint64_t>(*radio, "seed", c.radio.seed);
    c.radio.hold_ticks = countAt<std::uint32_t>(*radio, "hold_ticks", c.radio.hold_ticks);
    c.radio.path_loss_exponent = numberAt(*radio, "path_loss_exponent", c.radio.path_loss_exponent);
    c.radio.shadowing_db = numberAt(*radio, "shadowing_db", c.radio.shadowing_db);
    c.radio_measured = field(*radio, "offered") != nullptr; // null under comms direct
    c.offered = countAt<std::uint64_t>(*radio, "offered");
    c.heard = countAt<std::uint64_t>(*radio, "heard");
    c.lost = countAt<std::uint64_t>(*radio, "lost");
    c.late_dropped = countAt<std::uint64_t>(*radio, "late_dropped");
    c.obstacles = countAt<std::uint64_t>(*radio, "obstacles");
    c.loss_rate = numberAt(*radio, "loss_rate", 0.0);
  }
  if (const Json* commands = field(j, "commands")) {
    c.applied = countAt<std::uint64_t>(*commands, "applied");
    c.late = countAt<std::uint64_t>(*commands, "late");
    const Json none = Json::object();
    const Json* age = field(*commands, "age_ticks");
    const Json* stale = field(*commands, "ticks_without_fresh");
    c.age_median = countAt<std::uint64_t>(age ? *age : none, "median");
    c.age_p99 = countAt<std::uint64_t>(age ? *age : none, "p99");
    c.age_max = countAt<std::uint64_t>(age ? *age : none, "max");
    c.stale_median = countAt<std::uint64_t>(stale ? *stale : none, "median");
    c.stale_p99 = countAt<std::uint64_t>(stale ? *stale : none, "p99");
    c.stale_max = countAt<std::uint64_t>(stale ? *stale : none, "max");
  }
  r.safety_filter = safetyOf(j);
  r.success = flagAt(j, "success");
  r.end_reason = textAt(j, "end_reason");
  for (const Json& w : listAt(j, "warnings")) {
    if (!w.is_string()) {
      wrongType("warnings", "hold strings");
    }
    r.warnings.push_back(w.get<std::string>());
  }
}

} // namespace swarmnet::world
