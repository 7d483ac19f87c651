#include "swarmnet/view/replay.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace swarmnet::view {

using Json = nlohmann::json;

namespace {

struct Source {
  std::string path;
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path + ": " + what); }
};

double num(const Source& src, const Json& j, const std::string& key, double fallback = std::nan("")) {
  if (!j.contains(key) || j.at(key).is_null()) {
    return fallback;
  }
  if (!j.at(key).is_number()) {
    src.fail("key '" + key + "' must be a number");
  }
  return j.at(key).get<double>();
}

std::string str(const Source& src, const Json& j, const std::string& key) {
  if (!j.contains(key) || j.at(key).is_null()) {
    return {};
  }
  if (!j.at(key).is_string()) {
    src.fail("key '" + key + "' must be a string");
  }
  return j.at(key).get<std::string>();
}

const Json& arr(const Source& src, const Json& j, const std::string& key) {
  static const Json empty = Json::array();
  if (!j.contains(key) || j.at(key).is_null()) {
    return empty;
  }
  if (!j.at(key).is_array()) {
    src.fail("key '" + key + "' must be an array");
  }
  return j.at(key);
}

Vec2 point(const Source& src, const Json& p, const std::string& key) {
  if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) {
    src.fail("key '" + key + "' must hold points [x, y]");
  }
  return {p[0].get<double>(), p[1].get<double>()};
}

double at(const Json& column, std::size_t i) {
  return i < column.size() && column[i].is_number() ? column[i].get<double>() : std::nan("");
}

struct Row {
  double t;
  UavFix fix;
};

std::vector<Row> readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot read (is this a run folder?)");
  }
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,id,x,y,vx,vy", 0) != 0) {
    throw std::runtime_error(path + ": line 1: expected the header 't,id,x,y,vx,vy'");
  }
  std::vector<Row> rows;
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) {
      continue;
    }
    double v[6];
    const char* p = line.c_str();
    for (int k = 0; k < 6; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(p, &end);
      if (end == p || (k < 5 && *end != ',') || (k == 5 && *end != '\0')) {
        throw std::runtime_error(path + ": line " + std::to_string(n) + ": expected 6 numbers t,id,x,y,vx,vy");
      }
      p = end + (k < 5 ? 1 : 0);
    }
    if (!(v[1] >= 1.0 && v[1] <= 1e7) || !std::isfinite(v[0])) {
      throw std::runtime_error(path + ": line " + std::to_string(n) + ": bad time or id");
    }
    if (!(std::isfinite(v[2]) && std::isfinite(v[3]))) {
      continue; // no position, nothing to draw (the report writes non-finite numbers as empty fields)
    }
    rows.push_back(Row{v[0], UavFix{static_cast<std::uint32_t>(v[1]), v[2], v[3], std::isfinite(v[4]) ? v[4] : 0.0,
                                    std::isfinite(v[5]) ? v[5] : 0.0, UavMark::Active}});
  }
  return rows;
}

} // namespace

RunView loadRun(const std::string& dir, std::size_t max_frames) {
  const Source src{dir + "/report.json"};
  Json r;
  {
    std::ifstream in(src.path);
    if (!in) {
      src.fail("cannot read (is this a run folder?)");
    }
    try {
      r = Json::parse(in);
    } catch (const std::exception& e) {
      src.fail(std::string("not JSON: ") + e.what());
    }
  }
  if (!r.is_object()) {
    src.fail("must hold a JSON object");
  }
  const Json scene = r.contains("scene") && r["scene"].is_object() ? r["scene"] : Json::object();
  if (scene.empty()) {
    src.fail("key 'scene' is missing (a run written before swarm-view existed; fly it again)");
  }

  // The mission as far as the report tells it.
  Scenario s;
  s.name = str(src, r, "scenario");
  s.clock = str(src, r, "mode") == "realtime" ? ClockMode::Realtime : ClockMode::Lockstep;
  s.world.duration = num(src, r, "mission_time_s", 0.0);
  s.world.target_radius = num(src, scene, "target_radius", 0.0);
  s.world.collision_radius = num(src, scene, "collision_radius", 0.0);
  s.behavior.sense_radius = num(src, scene, "sense_radius", 0.0);
  if (scene.contains("target")) {
    s.target = point(src, scene["target"], "scene.target");
  }
  for (const auto& p : arr(src, scene, "starts")) {
    s.uavs.push_back(point(src, p, "scene.starts"));
  }
  const auto rows = readCsv(dir + "/trajectories.csv");
  // dt: the smallest step between two sample times.
  double dt = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double step = rows[i].t - rows[i - 1].t;
    if (step > 1e-9 && (dt == 0.0 || step < dt)) {
      dt = step;
    }
  }
  s.world.dt = dt;
  RunView v("replay");
  v.setMission(s, 0);

  // Threats: the scenario's, and the history of those that appeared, vanished or moved.
  std::map<std::uint32_t, ThreatMark> threats;
  for (const auto& t : arr(src, scene, "threats")) {
    ThreatMark m;
    m.id = static_cast<std::uint32_t>(num(src, t, "id", 0.0));
    m.radius = num(src, t, "radius");
    m.track.push_back({0.0, point(src, t.value("center", Json()), "scene.threats.center"), Vec2::Zero()});
    threats[m.id] = m;
  }
  for (const auto& h : arr(src, scene, "threat_history")) {
    ThreatMark m;
    m.id = static_cast<std::uint32_t>(num(src, h, "id", 0.0));
    m.radius = num(src, h, "radius");
    m.t_on = num(src, h, "t_appeared", 0.0);
    m.t_off = num(src, h, "t_removed", -1.0);
    m.added = h.value("added", false);
    const Json& track = arr(src, h, "track");
    for (std::size_t i = 0; i < track.size(); ++i) {
      const Json& c = track[i];
      if (!c.is_array() || c.size() < 3 || !c[0].is_number() || !c[1].is_number() || !c[2].is_number()) {
        src.fail("key 'scene.threat_history.track' must hold [t, x, y]");
      }
      m.track.push_back({c[0].get<double>(), {c[1].get<double>(), c[2].get<double>()}, Vec2::Zero()});
    }
    // Between corners a threat moves at constant velocity.
    for (std::size_t i = 0; i + 1 < m.track.size(); ++i) {
      const double span = m.track[i + 1].t - m.track[i].t;
      if (span > 0.0) {
        m.track[i].velocity = (m.track[i + 1].at - m.track[i].at) / span;
      }
    }
    if (m.track.empty() && threats.count(m.id) != 0) {
      m.track = threats[m.id].track;
    }
    threats[m.id] = m;
  }
  std::vector<ThreatMark> marks;
  for (auto& [id, m] : threats) {
    marks.push_back(std::move(m));
  }
  v.setThreats(std::move(marks));

  std::vector<RouteMark> routes;
  for (const auto& rt : arr(src, r, "routes")) {
    RouteMark m;
    m.version = static_cast<std::uint32_t>(num(src, rt, "version", 0.0));
    m.picture_version = static_cast<std::uint32_t>(num(src, rt, "picture_version", 0.0));
    m.reason = str(src, rt, "reason");
    m.t = num(src, rt, "t", 0.0);
    m.cost = num(src, rt, "cost");
    m.length = num(src, rt, "length");
    for (const auto& w : arr(src, rt, "waypoints")) {
      m.waypoints.push_back(point(src, w, "routes.waypoints"));
    }
    routes.push_back(std::move(m));
  }
  std::vector<std::pair<Vec2, Vec2>> voronoi;
  for (const auto& e : arr(src, scene, "voronoi_edges")) {
    if (!e.is_array() || e.size() != 2) {
      src.fail("key 'scene.voronoi_edges' must hold [[ax, ay], [bx, by]]");
    }
    voronoi.emplace_back(point(src, e[0], "scene.voronoi_edges"), point(src, e[1], "scene.voronoi_edges"));
  }
  v.setRoutes(std::move(routes), std::move(voronoi));

  for (const auto& h : arr(src, r, "hits")) {
    HitMark m;
    m.kind = str(src, h, "kind");
    m.uav = static_cast<std::uint32_t>(num(src, h, "uav_id", 0.0));
    m.other = static_cast<std::uint32_t>(num(src, h, "other_id", 0.0));
    m.t = num(src, h, "t", 0.0);
    const Vec2 p = h.contains("position") ? point(src, h["position"], "hits.position") : Vec2(Vec2::Zero());
    m.x = p.x();
    m.y = p.y();
    m.depth = num(src, h, "depth", 0.0);
    v.addHit(m);
  }
  for (const auto& f : arr(src, r, "faults")) {
    v.addFault(FaultMark{str(src, f, "kind"), static_cast<std::uint32_t>(num(src, f, "uav_id", 0.0)), num(src, f, "t_injected", 0.0)});
  }

  // Per UAV: when it arrived and when it was lost.
  std::map<std::uint32_t, std::pair<double, double>> fate; // id -> (arrival, lost), < 0: never
  for (const auto& u : arr(src, r, "uavs")) {
    fate[static_cast<std::uint32_t>(num(src, u, "id", 0.0))] = {num(src, u, "arrival_time_s", -1.0), num(src, u, "lost_time_s", -1.0)};
  }

  // The timeline, as the report has it (one point per tick), thinned like the live one.
  if (r.contains("timeline") && r["timeline"].is_object()) {
    const Json& tl = r["timeline"];
    const Json& t = arr(src, tl, "t");
    for (std::size_t i = 0; i < t.size(); ++i) {
      StatusPoint p;
      p.t = at(t, i);
      p.arrived = static_cast<std::uint32_t>(std::max(0.0, at(arr(src, tl, "arrived"), i)));
      p.active = static_cast<std::uint32_t>(std::max(0.0, at(arr(src, tl, "active"), i)));
      p.order = at(arr(src, tl, "order"), i);
      p.safety = at(arr(src, tl, "safety"), i);
      p.union_ = at(arr(src, tl, "union"), i);
      p.connectivity = at(arr(src, tl, "algebraic_connectivity"), i);
      p.min_separation = at(arr(src, tl, "min_separation"), i);
      p.min_clearance = at(arr(src, tl, "min_clearance"), i);
      v.addStatus(p, "finished", r.value("success", false));
    }
  }
  v.setPhase("finished", r.value("success", false));

  // Frames: the rows of one time together; a UAV lost before keeps its last fix, marked lost.
  std::vector<Frame> frames;
  std::map<std::uint32_t, UavFix> last;
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    distinct += (i == 0 || rows[i].t != rows[i - 1].t) ? 1 : 0;
  }
  const std::size_t every = std::max<std::size_t>(1, (distinct + max_frames - 1) / std::max<std::size_t>(1, max_frames));
  std::size_t index = 0;
  for (std::size_t i = 0; i < rows.size();) {
    const double t = rows[i].t;
    std::map<std::uint32_t, UavFix> now;
    for (; i < rows.size() && rows[i].t == t; ++i) {
      UavFix f = rows[i].fix;
      const auto it = fate.find(f.id);
      if (it != fate.end() && it->second.first >= 0.0 && t >= it->second.first - 1e-9) {
        f.status = UavMark::Arrived;
      }
      now[f.id] = f;
      last[f.id] = f;
    }
    const bool keep = index % every == 0 || i == rows.size();
    ++index;
    if (!keep) {
      continue;
    }
    Frame fr;
    fr.t = t;
    fr.tick = dt > 0.0 ? static_cast<std::uint64_t>(std::llround(t / dt)) : index - 1;
    for (const auto& [id, f] : last) {
      if (now.count(id) != 0) {
        fr.uavs.push_back(now[id]);
      } else {
        UavFix gone = f;
        gone.status = UavMark::Lost;
        gone.vx = gone.vy = 0.0;
        fr.uavs.push_back(gone);
      }
    }
    frames.push_back(std::move(fr));
  }
  v.setFrames(std::move(frames));
  return v;
}

} // namespace swarmnet::view
