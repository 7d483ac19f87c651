#include "swarmnet/world/run.hpp"

#include "swarmnet/agent/safety_filter.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/world/hazards.hpp"

#include <algorithm>

#include <utility>

namespace swarmnet::world {

Run::Run(const Scenario& scenario)
    : sim_(scenario),
      radio_(scenario.radio, interest::hearingRange(scenario)),
      loss_reason_(scenario.uavs.size()),
      reach_radius_(interest::reach(scenario)) {
  // The perfect radio hears every neighbour within the sense radius, and out to the safety filter's
  // reach (about three times as far) only the ones whose constraint binds: exactly the ones the
  // filter would keep (agent::SafetyFilter::binds, on the fixes the frame carries), so the
  // trajectories are those of hearing them all, and a frame of a dense swarm stays a few states.
  if (scenario.behavior.safety != 0.0 && scenario.radio.model == RadioModel::Perfect) {
    agent::SafetyFilter filter;
    filter.configure(scenario.behavior, scenario.world);
    const double collision_radius = scenario.world.collision_radius;
    Scenario limits; // what safetyReach reads
    limits.behavior = scenario.behavior;
    limits.world = scenario.world;
    limits.radio = scenario.radio;
    radio_.setRelevance(interest::hearingRange(scenario.behavior), [filter, collision_radius](const Radio::Fix& rx,
                                                                                        const Radio::Fix& tx) {
      agent::SafetyFilter::Obstacle o;
      o.position = tx.position;
      o.velocity = tx.velocity;
      o.radius = collision_radius;
      o.shared = true;
      return filter.binds(filter.constraint(rx.position, rx.velocity, o));
    }, [limits](double spread) { return interest::safetyReach(limits, spread); });
  }
}

void Run::markLost(std::uint32_t id, std::string reason) {
  sim_.markLost(id);
  setLossReason(id, std::move(reason));
}

void Run::markAbsent(std::uint32_t id, std::string reason) {
  sim_.markAbsent(id);
  setLossReason(id, std::move(reason));
}

void Run::hearTick() {
  if (radio_tick_ == sim_.tick()) {
    return;
  }
  tx_.clear();
  silent_.clear();
  for (std::uint32_t id = 1; id <= sim_.uavCount(); ++id) {
    const auto& b = sim_.body(id);
    if (sim_.flying(id)) {
      tx_.push_back({id, b.position, b.velocity});
    } else if (sim_.reclaimable(id)) {
      silent_.push_back({id, b.position, b.velocity});
    }
  }
  radio_.update(sim_.tick(), tx_, silent_);
  radio_tick_ = sim_.tick();
}

std::string Run::endReason() const {
  if (sim_.flyingIds().empty()) {
    return "every agent is gone";
  }
  if (sim_.finished()) {
    return sim_.lostCount() == 0 ? "all arrived" : "every UAV still flying arrived";
  }
  if (sim_.timeUp()) {
    return "time limit";
  }
  return {};
}

bool Run::onRoute(RouteData r) {
  if (route_ && r.picture_version < route_->picture_version) {
    return false;
  }
  if (knownRoute(r.version) == nullptr) {
    RouteVersionRecord v;
    v.version = r.version;
    v.picture_version = r.picture_version;
    v.reason = r.reason;
    v.t = sim_.time();
    v.tick = sim_.tick();
    v.length = r.length;
    v.cost = r.cost;
    v.waypoints = r.waypoints;
    routes_.push_back(std::move(v));
  }
  for (auto& p : replans_) {
    if (p.route_version == 0 && r.picture_version >= p.picture_version) {
      p.route_version = r.version;
    }
  }
  route_ = std::move(r);
  return true;
}

bool Run::routeCurrent() const {
  return route_ && (!scenario().planner.replan || route_->picture_version >= told_);
}

std::uint32_t Run::routePicture(std::uint32_t version) const {
  const RouteVersionRecord* v = knownRoute(version);
  return v != nullptr ? v->picture_version : 0;
}

void Run::reachTick() {
  // Uniform grid (sweptPairsWithin of the positions with themselves): O(N) for a spread swarm.
  const std::uint32_t n = sim_.uavCount();
  std::vector<Vec2> p(n);
  std::vector<bool> present(n);
  for (std::uint32_t id = 1; id <= n; ++id) {
    p[id - 1] = sim_.body(id).position;
    present[id - 1] = sim_.flying(id);
  }
  reach_.assign(n, {});
  for (const auto& pr : sweptPairsWithin(p, p, present, reach_radius_)) {
    reach_[pr.i].push_back(static_cast<std::uint32_t>(pr.j + 1));
    reach_[pr.j].push_back(static_cast<std::uint32_t>(pr.i + 1));
  }
  for (auto& r : reach_) {
    std::sort(r.begin(), r.end());
  }
  reach_tick_ = sim_.tick();
}

const std::vector<std::uint32_t>* Run::reach(std::uint32_t id) const {
  if (reach_tick_ != sim_.tick() || !sim_.flying(id) || id > reach_.size()) {
    return nullptr;
  }
  return &reach_[id - 1];
}

const RouteVersionRecord* Run::knownRoute(std::uint32_t version) const {
  for (const auto& v : routes_) {
    if (v.version == version) {
      return &v;
    }
  }
  return nullptr;
}

ReplanRecord& Run::addReplan(const SwarmPicture& picture) {
  ReplanRecord r;
  r.picture_version = picture.version;
  r.reason = picture.reason;
  r.t = picture.t;
  r.tick = picture.tick;
  replans_.push_back(std::move(r));
  return replans_.back();
}

RunReport Run::report(const std::string& end_reason, double wall_time_s) const {
  RunReport report = sim_.report();
  report.end_reason = end_reason;
  report.wall_time_s = wall_time_s;
  report.routes = routes_;
  report.replans = replans_;
  for (UavRecord& u : report.uavs) {
    if ((u.status == "lost" || u.status == "absent") && u.id >= 1 && u.id <= loss_reason_.size()) {
      u.loss_reason = loss_reason_[u.id - 1];
    }
  }
  if (route_) {
    report.route.present = true;
    report.route.waypoints = route_->waypoints;
    copyRouteFigures(report.route, *route_);
    report.route.mode = route_->mode;
    report.route.version = route_->version;
  }
  return report;
}

SceneGeometry Run::scene(double mission_time_s) const {
  const Scenario& s = scenario();
  SceneGeometry g;
  g.threats = s.threats;
  g.target = s.target;
  g.target_radius = s.world.target_radius;
  g.collision_radius = s.world.collision_radius;
  g.starts = s.uavs;
  if (route_) {
    g.voronoi_edges = route_->voronoi_edges;
    g.route = route_->waypoints;
  }
  for (const auto& r : routes_) {
    if (!route_ || r.version != route_->version) {
      g.earlier_routes.push_back(r.waypoints);
    }
  }
  g.threat_history = threatHistory(s.threats, s.events, mission_time_s);
  return g;
}

} // namespace swarmnet::world
