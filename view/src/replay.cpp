#include "swarmnet/view/replay.hpp"

#include "swarmnet/world/report_json.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

namespace swarmnet::view {

using world::ReportJson;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

/// A value report.json holds as null (infinity, a distance not measured) as the view's NaN.
double finiteOrNaN(double v) { return std::isfinite(v) ? v : std::nan(""); }

struct Row {
  double t;
  UavFix fix;
};

/// The samples with a position (the others have nothing to draw), as the frames' fixes.
std::vector<Row> readRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    fail(path, "cannot read (is this a run folder?)");
  }
  std::vector<Row> rows;
  for (const world::TrajectorySample& s : world::readTrajectoriesCsv(in, path)) {
    if (!(std::isfinite(s.position.x()) && std::isfinite(s.position.y()))) {
      continue;
    }
    const double vx = std::isfinite(s.velocity.x()) ? s.velocity.x() : 0.0;
    const double vy = std::isfinite(s.velocity.y()) ? s.velocity.y() : 0.0;
    rows.push_back(Row{s.t, UavFix{s.id, s.position.x(), s.position.y(), vx, vy, UavMark::Active, s.safety}});
  }
  return rows;
}

} // namespace

RunView loadRun(const std::string& dir, std::size_t max_frames) {
  const std::string path = dir + "/report.json";
  world::RunReport r;
  world::SceneGeometry scene;
  {
    std::ifstream in(path);
    if (!in) {
      fail(path, "cannot read (is this a run folder?)");
    }
    ReportJson j;
    try {
      j = ReportJson::parse(in);
    } catch (const std::exception& e) {
      fail(path, std::string("not JSON: ") + e.what());
    }
    if (!j.is_object()) {
      fail(path, "must hold a JSON object");
    }
    const auto it = j.find("scene");
    if (it == j.end() || !it->is_object() || it->empty()) {
      fail(path, "key 'scene' is missing (a run written before swarm-view existed; fly it again)");
    }
    try {
      j.get_to(r);
      it->get_to(scene);
    } catch (const std::exception& e) {
      fail(path, e.what());
    }
  }

  // The mission as far as the report tells it.
  Scenario s;
  s.name = r.scenario;
  s.clock = r.mode == "realtime" ? ClockMode::Realtime : ClockMode::Lockstep;
  s.world.duration = r.mission_time_s;
  s.world.target_radius = scene.target_radius;
  s.world.collision_radius = scene.collision_radius;
  s.behavior.sense_radius = 0.0; // report.json does not hold it: the page draws no sense discs
  s.target = scene.target;
  s.uavs = scene.starts;
  const auto rows = readRows(dir + "/trajectories.csv");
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

  // Threats: the scenario's (T1..Tn), and the history of those that appeared, vanished or moved.
  std::map<std::uint32_t, ThreatMark> threats;
  for (std::size_t i = 0; i < scene.threats.size(); ++i) {
    ThreatMark m;
    m.id = static_cast<std::uint32_t>(i + 1);
    m.radius = scene.threats[i].radius;
    m.track.push_back({0.0, scene.threats[i].center, Vec2::Zero()});
    threats[m.id] = m;
  }
  for (const world::ThreatHistory& h : scene.threat_history) {
    ThreatMark m{h.id, h.radius, h.t_appeared, h.t_removed, h.added, {}};
    for (const auto& [t, centre] : h.track) {
      m.track.push_back({t, centre, Vec2::Zero()});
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
  for (const world::RouteVersionRecord& rv : r.routes) {
    routes.push_back(RouteMark{rv.version, rv.picture_version, rv.reason, rv.t, rv.cost, rv.length, rv.waypoints});
  }
  v.setRoutes(std::move(routes), scene.voronoi_edges);

  for (const world::HitRecord& h : r.hits) {
    v.addHit(HitMark{h.kind, h.uav_id, h.other_id, h.t, h.position.x(), h.position.y(), h.depth});
  }
  for (const world::FaultRecord& f : r.faults) {
    v.addFault(FaultMark{f.kind, f.uav_id, f.t_injected});
  }

  // Per UAV: when it arrived and when it was lost.
  std::map<std::uint32_t, std::pair<double, double>> fate; // id -> (arrival, lost), < 0: never
  for (const world::UavRecord& u : r.uavs) {
    fate[u.id] = {u.arrival_time_s, u.lost_time_s};
  }

  // The timeline, as the report has it (one point per tick), thinned like the live one.
  for (const world::TimelineSample& t : r.timeline) {
    const StatusPoint p{t.t, t.arrived, t.active, 0, 0, 0, t.order, t.safety, t.union_, t.connectivity,
                        finiteOrNaN(t.min_separation), finiteOrNaN(t.min_clearance)};
    v.addStatus(p, "finished", r.success);
  }
  v.setPhase("finished", r.success);

  // Frames: the rows of one time together; a UAV lost before keeps its last fix, marked lost. A frame
  // kept after ticks left out carries each UAV's largest safety note since the frame before, so that
  // the filter's interventions on the ticks between are not lost from view.
  std::vector<Frame> frames;
  std::map<std::uint32_t, UavFix> last;
  std::map<std::uint32_t, SafetyNote> since; // id -> the largest change and relaxation since the last frame kept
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
      SafetyNote& n = since[f.id];
      n.change = std::max(n.change, f.safety.change);
      n.relaxed = std::max(n.relaxed, f.safety.relaxed);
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
        fr.uavs.back().safety = since[id];
      } else {
        UavFix gone = f;
        gone.status = UavMark::Lost;
        gone.vx = gone.vy = 0.0;
        gone.safety = {};
        fr.uavs.push_back(gone);
      }
    }
    since.clear();
    frames.push_back(std::move(fr));
  }
  v.setFrames(std::move(frames));
  return v;
}

} // namespace swarmnet::view
