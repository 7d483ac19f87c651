#include "swarmnet/view/run_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace swarmnet::view {

using Json = nlohmann::json;

Json rounded(double v, int digits) {
  if (!std::isfinite(v)) {
    return nullptr;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

namespace {

Json xy(const Vec2& p) { return Json::array({rounded(p.x()), rounded(p.y())}); }

Json fixJson(const UavFix& f) {
  // An unchanged command is the integer 0 (as short as the stream can carry it; 0.0 would dump as "0.0").
  const Json safety = f.safety.change > 0.0 ? rounded(f.safety.change, 3) : Json(0);
  return Json::array({f.id, rounded(f.x), rounded(f.y), rounded(f.vx, 4), rounded(f.vy, 4), static_cast<int>(f.status),
                      safety, static_cast<int>(f.safety.relaxed)});
}

Json frameJson(const Frame& f) {
  Json uavs = Json::array();
  for (const auto& u : f.uavs) {
    uavs.push_back(fixJson(u));
  }
  return Json{{"tick", f.tick}, {"t", rounded(f.t, 9)}, {"uavs", std::move(uavs)}};
}

Json hitJson(const HitMark& h) {
  return Json{{"kind", toString(h.kind)}, {"uav", h.uav}, {"other", h.other}, {"t", rounded(h.t, 9)},
              {"x", rounded(h.x)}, {"y", rounded(h.y)}, {"depth", rounded(h.depth, 4)}};
}

Json faultJson(const FaultMark& f) { return Json{{"kind", toString(f.kind)}, {"uav", f.uav}, {"t", rounded(f.t, 9)}}; }

/// Items from..end of a list, each as JSON.
template <typename T, typename F>
Json listJson(const std::vector<T>& list, std::size_t from, F&& each) {
  Json out = Json::array();
  for (std::size_t i = from; i < list.size(); ++i) {
    out.push_back(each(list[i]));
  }
  return out;
}

bool sameTrack(const ThreatMark::Corner& c, const ThreatTrack& tr) {
  // The corner's line is the track's when the velocity is the same and the base lies on it.
  if ((c.velocity - tr.velocity).norm() > 1e-12) {
    return false;
  }
  const Vec2 at_base = c.at + c.velocity * (tr.base_t - c.t);
  return (at_base - tr.base).norm() <= 1e-9 * std::max(1.0, tr.base.norm());
}

} // namespace

void RunView::setMission(const Scenario& s, std::uint64_t run_id) {
  if (has_mission_ && run_id == run_id_) {
    return;
  }
  *this = RunView(mode_);
  has_mission_ = true;
  run_id_ = run_id;
  scenario_ = s.name;
  clock_ = toString(s.clock);
  dt_ = s.world.dt;
  duration_ = s.world.duration;
  target_ = s.target;
  target_radius_ = s.world.target_radius;
  collision_radius_ = s.world.collision_radius;
  sense_radius_ = s.behavior.sense_radius;
  starts_ = s.uavs;
  for (std::size_t i = 0; i < s.threats.size(); ++i) {
    ThreatMark m;
    m.id = static_cast<std::uint32_t>(i + 1);
    m.radius = s.threats[i].radius;
    m.track.push_back({0.0, s.threats[i].center, Vec2::Zero()});
    threats_.push_back(std::move(m));
  }
  touch();
}

void RunView::setPicture(const SwarmPicture& p) {
  if (p.version <= picture_version_) {
    return;
  }
  picture_version_ = p.version;
  for (const auto& tr : p.threats) {
    auto it = std::find_if(threats_.begin(), threats_.end(), [&](const ThreatMark& m) { return m.id == tr.id; });
    if (it == threats_.end() || it->t_off >= 0.0) {
      ThreatMark m;
      m.id = tr.id;
      m.radius = tr.radius;
      m.t_on = p.version == 1 ? 0.0 : p.t;
      m.added = true;
      m.track.push_back({m.t_on, tr.centerAt(m.t_on), tr.velocity});
      if (it == threats_.end()) {
        threats_.push_back(std::move(m));
      } else {
        m.added = it->added;
        *it = std::move(m);
      }
      continue;
    }
    it->radius = tr.radius;
    if (it->track.empty() || !sameTrack(it->track.back(), tr)) {
      it->track.push_back({p.t, tr.centerAt(p.t), tr.velocity});
    }
  }
  for (auto& m : threats_) {
    const bool live = std::any_of(p.threats.begin(), p.threats.end(), [&](const ThreatTrack& tr) { return tr.id == m.id; });
    if (!live && m.t_off < 0.0) {
      m.t_off = p.t;
    }
  }
  std::sort(threats_.begin(), threats_.end(), [](const ThreatMark& a, const ThreatMark& b) { return a.id < b.id; });
  touch();
}

void RunView::setRoute(std::uint32_t version, std::uint32_t picture_version, const std::string& reason, double t,
                       double cost, double length, const std::vector<Vec2>& waypoints,
                       const std::vector<std::pair<Vec2, Vec2>>& voronoi_edges) {
  if (std::any_of(routes_.begin(), routes_.end(), [&](const RouteMark& r) { return r.version == version; })) {
    return;
  }
  routes_.push_back(RouteMark{version, picture_version, reason, t, cost, length, waypoints});
  voronoi_ = voronoi_edges;
  touch();
}

void RunView::addFix(std::uint64_t tick, double t, const UavFix& fix) {
  auto it = last_.find(fix.id);
  if (it == last_.end() || it->second.first <= tick) {
    last_[fix.id] = {tick, fix};
  }
  const bool committed = !frames_.empty();
  if (committed && !assembling_ && tick <= frames_.back().tick) {
    if (tick == frames_.back().tick) {
      // The newest tick's word after its frame was forced out (a slow poll, or the run's end):
      // it amends that frame, so a UAV drawn lost for want of its fix is drawn as it is.
      auto& uavs = frames_.back().uavs;
      const auto at = std::lower_bound(uavs.begin(), uavs.end(), fix.id, [](const UavFix& u, std::uint32_t id) { return u.id < id; });
      if (at != uavs.end() && at->id == fix.id) {
        *at = fix;
      } else {
        uavs.insert(at, fix);
      }
      ++frame_seq_;
    }
    return; // an older tick's word: kept in last_ for the next frame
  }
  if (assembling_ && tick < asm_tick_) {
    return;
  }
  if (assembling_ && tick > asm_tick_) {
    commitAssembled();
  }
  if (!assembling_) {
    assembling_ = true;
    asm_tick_ = tick;
    asm_t_ = t;
    assembly_.clear();
  }
  assembly_[fix.id] = fix;
}

bool RunView::flushFrame(bool force) {
  if (!assembling_ || (!force && (expected_ == 0 || assembly_.size() < expected_))) {
    return false;
  }
  commitAssembled();
  return true;
}

void RunView::commitAssembled() {
  Frame f;
  f.tick = asm_tick_;
  f.t = asm_t_;
  std::size_t flying = 0;
  for (const auto& [id, tf] : last_) {
    const auto a = assembly_.find(id);
    if (a != assembly_.end()) {
      f.uavs.push_back(a->second);
      flying += a->second.status == UavMark::Active || a->second.status == UavMark::Arrived ? 1 : 0;
    } else {
      // Not in this tick: the world no longer flies it (its last word said lost, or none came).
      UavFix gone = tf.second;
      gone.status = UavMark::Lost;
      gone.vx = gone.vy = 0.0;
      gone.safety = {}; // no command applied any more
      f.uavs.push_back(gone);
    }
  }
  if (mode_ == "live") {
    frames_.clear();
  }
  frames_.push_back(std::move(f));
  expected_ = flying;
  assembling_ = false;
  assembly_.clear();
  ++frame_seq_;
}

void RunView::addStatus(const StatusPoint& s, const std::string& phase, bool success) {
  phase_ = phase;
  success_ = success;
  if (!timeline_.empty() && s.t <= timeline_.back().t) {
    timeline_.back() = s; // the same tick again (the final status): the newer counts
  } else {
    timeline_.push_back(s);
  }
  if (timeline_.size() > kMaxTimeline) {
    std::vector<StatusPoint> thin;
    thin.reserve(timeline_.size() / 2 + 1);
    for (std::size_t i = 0; i < timeline_.size(); i += 2) {
      thin.push_back(timeline_[i]);
    }
    if (thin.back().t != timeline_.back().t) {
      thin.push_back(timeline_.back());
    }
    timeline_ = std::move(thin);
    ++timeline_epoch_;
  }
}

void RunView::addHit(const HitMark& h) { hits_.push_back(h); }
void RunView::addFault(const FaultMark& f) { faults_.push_back(f); }

void RunView::setFrames(std::vector<Frame> frames) {
  frames_ = std::move(frames);
  ++frame_seq_;
}

void RunView::setThreats(std::vector<ThreatMark> threats) {
  threats_ = std::move(threats);
  touch();
}

void RunView::setRoutes(std::vector<RouteMark> routes, std::vector<std::pair<Vec2, Vec2>> voronoi) {
  routes_ = std::move(routes);
  voronoi_ = std::move(voronoi);
  touch();
}

void RunView::setPhase(const std::string& phase, bool success) {
  phase_ = phase;
  success_ = success;
}

Json RunView::scene() const {
  Json threats = Json::array();
  for (const auto& m : threats_) {
    Json track = Json::array();
    for (const auto& c : m.track) {
      track.push_back(Json::array({rounded(c.t, 9), rounded(c.at.x()), rounded(c.at.y()), rounded(c.velocity.x()),
                                   rounded(c.velocity.y())}));
    }
    threats.push_back(Json{{"id", m.id},
                           {"r", rounded(m.radius)},
                           {"t_on", rounded(m.t_on, 9)},
                           {"t_off", m.t_off >= 0.0 ? rounded(m.t_off, 9) : Json(nullptr)},
                           {"added", m.added},
                           {"track", std::move(track)}});
  }
  Json routes = Json::array();
  for (const auto& r : routes_) {
    Json wps = Json::array();
    for (const auto& w : r.waypoints) {
      wps.push_back(xy(w));
    }
    routes.push_back(Json{{"version", r.version},
                          {"picture_version", r.picture_version},
                          {"reason", r.reason},
                          {"t", rounded(r.t, 9)},
                          {"cost", rounded(r.cost)},
                          {"length", rounded(r.length)},
                          {"waypoints", std::move(wps)}});
  }
  Json voronoi = Json::array();
  for (const auto& [a, b] : voronoi_) {
    voronoi.push_back(Json::array({rounded(a.x()), rounded(a.y()), rounded(b.x()), rounded(b.y())}));
  }
  return Json{{"threats", std::move(threats)}, {"routes", std::move(routes)}, {"voronoi", std::move(voronoi)}};
}

Json RunView::timelineJson(std::size_t from) const {
  Json t = Json::array(), arrived = Json::array(), active = Json::array(), lost = Json::array(),
       entries = Json::array(), collisions = Json::array(), order = Json::array(), safety = Json::array(),
       uni = Json::array(), conn = Json::array(), sep = Json::array(), clear = Json::array();
  for (std::size_t i = from; i < timeline_.size(); ++i) {
    const auto& s = timeline_[i];
    t.push_back(rounded(s.t, 9));
    arrived.push_back(s.arrived);
    active.push_back(s.active);
    lost.push_back(s.lost);
    entries.push_back(s.entries);
    collisions.push_back(s.collisions);
    order.push_back(rounded(s.order, 4));
    safety.push_back(rounded(s.safety, 4));
    uni.push_back(rounded(s.union_, 4));
    conn.push_back(rounded(s.connectivity, 4));
    sep.push_back(rounded(s.min_separation, 4));
    clear.push_back(rounded(s.min_clearance, 4));
  }
  return Json{{"t", std::move(t)},           {"arrived", std::move(arrived)},
              {"active", std::move(active)}, {"lost", std::move(lost)},
              {"entries", std::move(entries)}, {"collisions", std::move(collisions)},
              {"order", std::move(order)},   {"safety", std::move(safety)},
              {"union", std::move(uni)},     {"connectivity", std::move(conn)},
              {"min_separation", std::move(sep)}, {"min_clearance", std::move(clear)}};
}

Json RunView::document() const {
  Json d = scene();
  d["mode"] = mode_;
  d["scenario"] = scenario_;
  d["clock"] = clock_;
  char id[24];
  std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(run_id_));
  d["run_id"] = id;
  d["dt"] = rounded(dt_, 9);
  d["duration"] = rounded(duration_, 9);
  d["target"] = xy(target_);
  d["target_radius"] = rounded(target_radius_);
  d["collision_radius"] = rounded(collision_radius_);
  d["sense_radius"] = rounded(sense_radius_);
  d["uav_count"] = starts_.size();
  Json starts = Json::array();
  for (const auto& s : starts_) {
    starts.push_back(xy(s));
  }
  d["starts"] = std::move(starts);
  d["hits"] = listJson(hits_, 0, hitJson);
  d["faults"] = listJson(faults_, 0, faultJson);
  d["timeline"] = timelineJson(0);
  d["phase"] = phase_;
  d["success"] = success_;
  d["frame"] = frames_.empty() ? Json(nullptr) : frameJson(frames_.back());
  if (mode_ == "replay") {
    Json frames = Json::array();
    for (const auto& f : frames_) {
      frames.push_back(frameJson(f));
    }
    d["frames"] = std::move(frames);
  }
  return d;
}

Json RunView::delta(Cursor& c) const {
  if (!has_mission_) {
    return nullptr;
  }
  if (c.scene_version == 0 || c.run_id != run_id_) {
    Json d = document();
    d["reset"] = true;
    c = Cursor{run_id_, scene_version_, frame_seq_, hits_.size(), faults_.size(), timeline_.size(), timeline_epoch_, phase_};
    return d;
  }
  Json d = Json::object();
  if (c.scene_version != scene_version_) {
    const Json s = scene(); // kept: items() refers into it
    for (const auto& [k, v] : s.items()) {
      d[k] = v;
    }
    c.scene_version = scene_version_;
  }
  if (c.frame_seq != frame_seq_ && !frames_.empty()) {
    d["frame"] = frameJson(frames_.back());
    c.frame_seq = frame_seq_;
  }
  if (c.hits < hits_.size()) {
    d["hits"] = listJson(hits_, c.hits, hitJson);
    c.hits = hits_.size();
  }
  if (c.faults < faults_.size()) {
    d["faults"] = listJson(faults_, c.faults, faultJson);
    c.faults = faults_.size();
  }
  if (c.timeline_epoch != timeline_epoch_) {
    d["timeline"] = timelineJson(0);
    d["timeline_reset"] = true;
    c.timeline_epoch = timeline_epoch_;
    c.timeline = timeline_.size();
  } else if (c.timeline < timeline_.size()) {
    d["timeline"] = timelineJson(c.timeline);
    c.timeline = timeline_.size();
  }
  if (c.phase != phase_) {
    d["phase"] = phase_;
    d["success"] = success_;
    c.phase = phase_;
  }
  return d.empty() ? Json(nullptr) : d;
}

} // namespace swarmnet::view
