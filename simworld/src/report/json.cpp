// report.json: the run's record as pretty JSON (report_json.hpp lists the keys; json_read.cpp
// reads it back).
#include "swarmnet/world/report_json.hpp"

#include "swarmnet/output_util.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <cstdint>
#include <utility>

namespace swarmnet::world {
namespace {

using Json = nlohmann::ordered_json; // keeps the keys in the documented order

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// A time where < 0 means "never".
Json timeOrNull(double t) { return (std::isfinite(t) && t >= 0.0) ? Json(t) : Json(nullptr); }

/// A tick count where < 0 means "never".
Json countOrNull(std::int64_t n) { return n >= 0 ? Json(n) : Json(nullptr); }

Json point(const Vec2& p) { return Json::array({number(p.x()), number(p.y())}); }

Json series(const MetricSeries& s) {
  Json j = Json::object();
  if (s.count() == 0) {
    j["min"] = nullptr;
    j["mean"] = nullptr;
    j["final"] = nullptr;
  } else {
    j["min"] = number(s.min());
    j["mean"] = number(s.mean());
    j["final"] = number(s.last());
  }
  return j;
}

/// `v` rounded to `digits` significant digits (null when not finite): a long timeline stays small.
Json rounded(double v, int digits) { return std::isfinite(v) ? Json(roundSignificant(v, digits)) : Json(nullptr); }

/// [s] a tick's time to the microsecond: k dt prints as the tick's time, not 0.30000000000000004.
Json microseconds(double t) {
  return std::isfinite(t) ? Json(std::round(t * 1e6) / 1e6) : Json(nullptr);
}

/// One line `    "key": [v, v, ...]` of the timeline object.
template <typename F>
std::string timelineLine(const char* key, const std::vector<TimelineSample>& samples, F value) {
  std::string out = std::string("    \"") + key + "\": [";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out += (i == 0 ? "" : ", ") + value(samples[i]).dump();
  }
  return out + "]";
}

/// The timeline object as text at the top level's indent: one array per quantity (the keys once,
/// not per tick), each on one line; the pretty dump's one number per line would make a long run's
/// report.json ten times larger. The same JSON value either way.
std::string timelineText(const std::vector<TimelineSample>& samples) {
  const auto metric = [](double TimelineSample::*m) {
    return [m](const TimelineSample& s) { return rounded(s.*m, kTimelineDigits); };
  };
  const auto count = [](std::uint32_t TimelineSample::*m) {
    return [m](const TimelineSample& s) { return Json(s.*m); };
  };
  return "{\n" +
         timelineLine("t", samples, [](const TimelineSample& s) { return microseconds(s.t); }) + ",\n" +
         timelineLine("order", samples, metric(&TimelineSample::order)) + ",\n" +
         timelineLine("safety", samples, metric(&TimelineSample::safety)) + ",\n" +
         timelineLine("union", samples, metric(&TimelineSample::union_)) + ",\n" +
         timelineLine("algebraic_connectivity", samples, metric(&TimelineSample::connectivity)) + ",\n" +
         timelineLine("min_separation", samples, metric(&TimelineSample::min_separation)) + ",\n" +
         timelineLine("min_clearance", samples, metric(&TimelineSample::min_clearance)) + ",\n" +
         timelineLine("arrived", samples, count(&TimelineSample::arrived)) + ",\n" +
         timelineLine("active", samples, count(&TimelineSample::active)) + ",\n" +
         timelineLine("intervening", samples, count(&TimelineSample::intervening)) + "\n  }";
}

Json points(const std::vector<Vec2>& ps) {
  Json j = Json::array();
  for (const Vec2& p : ps) {
    j.push_back(point(p));
  }
  return j;
}

/// What the safety filter did (SafetyRecord): the swarm's with `enabled` and `uavs_changed`.
Json safetyJson(const SafetyRecord& f, bool swarm) {
  Json j = Json::object();
  if (swarm) {
    j["enabled"] = f.enabled;
  }
  j["ticks_changed"] = f.ticks_changed;
  j["change_sum"] = number(f.change_sum);
  j["change_max"] = number(f.change_max);
  j["ticks_relaxed"] = f.ticks_relaxed;
  j["ticks_relaxed_threats"] = f.ticks_relaxed_threats;
  if (swarm) {
    j["uavs_changed"] = f.uavs_changed;
  }
  return j;
}

/// The timeline's value: one array per quantity (timelineText writes the same as text).
Json timeline(const std::vector<TimelineSample>& samples) {
  return Json::parse(timelineText(samples));
}

} // namespace

/// What a viewer draws the map with (report_json.hpp, reportJson).
void to_json(Json& j, const SceneGeometry& g) {
  j = Json::object();
  j["target"] = point(g.target);
  j["target_radius"] = number(g.target_radius);
  j["collision_radius"] = g.collision_radius > 0.0 ? number(g.collision_radius) : Json(nullptr);
  Json threats = Json::array();
  for (std::size_t i = 0; i < g.threats.size(); ++i) {
    Json jt = Json::object();
    jt["id"] = i + 1;
    jt["center"] = point(g.threats[i].center);
    jt["radius"] = number(g.threats[i].radius);
    threats.push_back(std::move(jt));
  }
  j["threats"] = std::move(threats);
  j["starts"] = points(g.starts);
  Json edges = Json::array();
  for (const auto& e : g.voronoi_edges) {
    edges.push_back(Json::array({point(e.first), point(e.second)}));
  }
  j["voronoi_edges"] = std::move(edges);
  Json history = Json::array();
  for (const ThreatHistory& h : g.threat_history) {
    Json jh = Json::object();
    jh["id"] = h.id;
    jh["radius"] = number(h.radius);
    jh["t_appeared"] = number(h.t_appeared);
    jh["t_removed"] = timeOrNull(h.t_removed);
    jh["added"] = h.added;
    Json track = Json::array();
    for (const auto& [t, c] : h.track) {
      track.push_back(Json::array({number(t), number(c.x()), number(c.y())}));
    }
    jh["track"] = std::move(track);
    history.push_back(std::move(jh));
  }
  j["threat_history"] = std::move(history);
}

void to_json(Json& j, const RunReport& r) {
  j = Json::object();
  j["scenario"] = r.scenario;
  j["scenario_source"] = r.scenario_source;
  j["mode"] = r.mode;
  j["uav_count"] = r.uav_count;
  j["arrived_count"] = r.arrived_count;
  j["mission_time_s"] = number(r.mission_time_s);
  j["wall_time_s"] = number(r.wall_time_s);
  j["threat_entries_total"] = r.threat_entries_total;
  j["collisions"] = r.collisions;
  j["min_separation"] = number(r.min_separation);
  j["min_threat_clearance"] = number(r.min_threat_clearance);

  Json metrics = Json::object();
  metrics["order"] = series(r.order);
  metrics["safety"] = series(r.safety);
  metrics["union"] = series(r.union_);
  metrics["algebraic_connectivity"] = series(r.connectivity);
  j["metrics"] = std::move(metrics);
  j["timeline"] = timeline(r.timeline);
  j["scene"] = nullptr;

  if (r.route.present) {
    Json route = Json::object();
    route["waypoints"] = points(r.route.waypoints);
    route["cost"] = number(r.route.cost);
    route["length"] = number(r.route.length);
    route["threat_cost"] = number(r.route.threat_cost);
    route["k"] = number(r.route.k);
    route["length_scale"] = number(r.route.length_scale);
    route["mode"] = r.route.mode;
    route["version"] = r.route.version;
    j["route"] = std::move(route);
  } else {
    j["route"] = nullptr;
  }

  Json routes = Json::array();
  for (const RouteVersionRecord& rv : r.routes) {
    Json jr = Json::object();
    jr["version"] = rv.version;
    jr["picture_version"] = rv.picture_version;
    jr["reason"] = rv.reason;
    jr["t"] = number(rv.t);
    jr["tick"] = rv.tick;
    jr["length"] = number(rv.length);
    jr["cost"] = number(rv.cost);
    jr["waypoints"] = points(rv.waypoints);
    routes.push_back(std::move(jr));
  }
  j["routes"] = std::move(routes);

  Json replans = Json::array();
  for (const ReplanRecord& rp : r.replans) {
    Json jp = Json::object();
    jp["picture_version"] = rp.picture_version;
    jp["reason"] = rp.reason;
    jp["t"] = number(rp.t);
    jp["tick"] = rp.tick;
    jp["route_version"] = rp.route_version != 0 ? Json(rp.route_version) : Json(nullptr);
    jp["t_flown"] = timeOrNull(rp.t_flown);
    jp["tick_flown"] = countOrNull(rp.tick_flown);
    jp["latency_ticks"] = countOrNull(rp.latency_ticks);
    jp["latency_wall_ms"] = timeOrNull(rp.latency_wall_ms);
    replans.push_back(std::move(jp));
  }
  j["replans"] = std::move(replans);

  Json uavs = Json::array();
  for (const UavRecord& u : r.uavs) {
    Json ju = Json::object();
    ju["id"] = u.id;
    ju["status"] = u.status;
    ju["arrived"] = u.arrived;
    ju["arrival_time_s"] = timeOrNull(u.arrival_time_s);
    ju["path_length"] = number(u.path_length);
    ju["threat_entries"] = u.threat_entries;
    ju["lost_time_s"] = timeOrNull(u.lost_time_s);
    ju["loss_reason"] = u.loss_reason.empty() ? Json(nullptr) : Json(u.loss_reason);
    ju["safety_filter"] = safetyJson(u.safety_filter, false);
    uavs.push_back(std::move(ju));
  }
  j["uavs"] = std::move(uavs);

  Json hits = Json::array();
  for (const HitRecord& h : r.hits) {
    Json jh = Json::object();
    jh["kind"] = toString(h.kind);
    jh["uav_id"] = h.uav_id;
    jh["other_id"] = h.other_id;
    jh["t"] = number(h.t);
    jh["position"] = point(h.position);
    jh["depth"] = number(h.depth);
    hits.push_back(std::move(jh));
  }
  j["hits"] = std::move(hits);

  Json faults = Json::array();
  for (const FaultRecord& fr : r.faults) {
    Json jf = Json::object();
    jf["kind"] = toString(fr.kind);
    jf["uav_id"] = fr.uav_id;
    jf["t_injected"] = number(fr.t_injected);
    jf["t_detected"] = timeOrNull(fr.t_detected);
    jf["detection_delay_s"] = timeOrNull(fr.detection_delay_s);
    jf["outcome"] = fr.outcome;
    faults.push_back(std::move(jf));
  }
  j["faults"] = std::move(faults);

  Json slots = Json::array();
  for (const SlotRecord& sr : r.slots) {
    Json js = Json::object();
    js["uav"] = sr.id;
    js["agent"] = fmt::format("{:#018x}", sr.agent_nonce);
    js["granted_s"] = number(sr.granted_s);
    js["released_s"] = timeOrNull(sr.released_s);
    slots.push_back(std::move(js));
  }
  j["slots"] = std::move(slots);
  j["dropped_samples"] = r.dropped_samples;

  const CommsRecord& c = r.comms;
  Json radio = Json::object();
  radio["comms"] = c.mode;
  radio["model"] = toString(c.radio.model);
  radio["range"] = number(c.radio.range);
  radio["loss"] = number(c.radio.loss);
  radio["latency_ticks"] = c.radio.latency_ticks;
  radio["seed"] = c.radio.seed;
  radio["hold_ticks"] = c.radio.hold_ticks;
  radio["path_loss_exponent"] = number(c.radio.path_loss_exponent);
  radio["shadowing_db"] = number(c.radio.shadowing_db);
  auto count = [&](std::uint64_t v) { return c.radio_measured ? Json(v) : Json(nullptr); };
  radio["offered"] = count(c.offered);
  radio["heard"] = count(c.heard);
  radio["lost"] = count(c.lost);
  radio["late_dropped"] = count(c.late_dropped);
  radio["obstacles"] = count(c.obstacles);
  radio["loss_rate"] = c.radio_measured ? number(c.loss_rate) : Json(nullptr);
  j["radio"] = std::move(radio);
  Json commands = Json::object();
  commands["applied"] = c.applied;
  commands["late"] = c.late;
  commands["age_ticks"] = Json{{"median", c.age_median}, {"p99", c.age_p99}, {"max", c.age_max}};
  commands["ticks_without_fresh"] = Json{{"median", c.stale_median}, {"p99", c.stale_p99}, {"max", c.stale_max}};
  j["commands"] = std::move(commands);

  j["safety_filter"] = safetyJson(r.safety_filter, true);
  j["success"] = r.success;
  j["end_reason"] = r.end_reason;
  j["warnings"] = r.warnings;
}

namespace {

std::string reportJsonWith(const RunReport& r, const SceneGeometry* g) {
  Json j = r;
  j["timeline"] = nullptr; // a place for timelineText, filled in after the dump
  if (g != nullptr) {
    j["scene"] = *g;
  }
  // Invalid UTF-8 in a string (e.g. a file name) is replaced rather than thrown on.
  std::string text = j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  // The top level's key: strings hold no raw newline, deeper keys have a deeper indent.
  const std::string mark = "\n  \"timeline\": null";
  const std::size_t at = text.find(mark);
  text.replace(at + mark.size() - 4, 4, timelineText(r.timeline));
  return text;
}

} // namespace

std::string reportJson(const RunReport& report, const SceneGeometry& scene) {
  return reportJsonWith(report, &scene);
}

std::string reportJson(const RunReport& report) { return reportJsonWith(report, nullptr); }

} // namespace swarmnet::world
