// report.json: the run's record as pretty JSON (report.hpp lists the keys).
#include "swarmnet/world/report.hpp"

#include <nlohmann/json.hpp>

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

} // namespace

std::string reportJson(const RunReport& r) {
  Json j = Json::object();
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

  if (r.route.present) {
    Json route = Json::object();
    Json wps = Json::array();
    for (const Vec2& p : r.route.waypoints) {
      wps.push_back(point(p));
    }
    route["waypoints"] = std::move(wps);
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
    Json wps = Json::array();
    for (const Vec2& p : rv.waypoints) {
      wps.push_back(point(p));
    }
    jr["waypoints"] = std::move(wps);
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
    uavs.push_back(std::move(ju));
  }
  j["uavs"] = std::move(uavs);

  Json hits = Json::array();
  for (const HitRecord& h : r.hits) {
    Json jh = Json::object();
    jh["kind"] = h.kind;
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
    jf["kind"] = fr.kind;
    jf["uav_id"] = fr.uav_id;
    jf["t_injected"] = number(fr.t_injected);
    jf["t_detected"] = timeOrNull(fr.t_detected);
    jf["detection_delay_s"] = timeOrNull(fr.detection_delay_s);
    jf["outcome"] = fr.outcome;
    faults.push_back(std::move(jf));
  }
  j["faults"] = std::move(faults);
  j["dropped_samples"] = r.dropped_samples;

  j["success"] = r.success;
  j["end_reason"] = r.end_reason;
  j["warnings"] = r.warnings;
  // Invalid UTF-8 in a string (e.g. a file name) is replaced rather than thrown on.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

} // namespace swarmnet::world
