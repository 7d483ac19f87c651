#include "swarmnet/world/sim_world.hpp"

#include "swarmnet/world/hazards.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarmnet::world {

namespace {
/// Swarms up to this size get their algebraic connectivity computed every tick.
constexpr std::size_t kConnectivityEveryTickUpTo = 100;

/// Every threat id a run can have: the scenario's threats and the added ones.
std::uint32_t threatIdCount(const Scenario& s) {
  const auto added = std::count_if(s.events.begin(), s.events.end(),
                                   [](const ThreatEvent& e) { return e.kind == ThreatEvent::Kind::Add; });
  return static_cast<std::uint32_t>(s.threats.size() + static_cast<std::size_t>(added));
}
} // namespace

const char* toString(UavStatus s) {
  switch (s) {
    case UavStatus::Waiting: return "waiting";
    case UavStatus::Active: return "active";
    case UavStatus::Arrived: return "arrived";
    case UavStatus::Lost: return "lost";
    case UavStatus::Absent: return "absent";
  }
  return "unknown";
}

SimWorld::SimWorld(const Scenario& scenario)
    : scenario_(scenario),
      limits_{scenario.behavior.max_speed, scenario.behavior.max_accel},
      bodies_(scenario.uavs.size()),
      commands_(scenario.uavs.size(), Vec2::Zero()),
      safety_tally_(scenario.uavs.size()),
      applied_safety_(scenario.uavs.size()),
      status_(scenario.uavs.size(), UavStatus::Waiting),
      arrival_time_(scenario.uavs.size(), -1.0),
      lost_time_(scenario.uavs.size(), -1.0),
      path_length_(scenario.uavs.size(), 0.0),
      entries_per_uav_(scenario.uavs.size(), 0),
      hazards_(scenario.threats, scenario.world.collision_radius, scenario.uavs, threatIdCount(scenario)),
      picture_(scenario),
      min_separation_(std::numeric_limits<double>::infinity()),
      min_clearance_(std::numeric_limits<double>::infinity()) {
  const std::size_t nt = scenario.threats.size();
  leaving_start_threat_.assign(bodies_.size() * nt, 0);
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    bodies_[i].position = scenario.uavs[i];
    for (std::size_t k = 0; k < nt; ++k) {
      const auto& th = scenario.threats[k];
      leaving_start_threat_[i * nt + k] = (scenario.uavs[i] - th.center).norm() < th.radius;
    }
  }
  advancePicture(); // the events at t = 0
}

std::vector<ThreatSpan> SimWorld::threatSpans(double dt) const {
  std::vector<ThreatSpan> spans;
  spans.reserve(picture_.threats().size());
  for (const LiveThreat& l : picture_.threats()) {
    spans.push_back(ThreatSpan{l.id, l.disc.center, l.disc.center + l.velocity * dt, l.disc.radius});
  }
  return spans;
}

void SimWorld::advancePicture() {
  // Ids are never reused and added threats take the next ones: those above every id live before
  // this update are the ones that appeared (the live list is in id order).
  const std::uint32_t last_id = picture_.threats().empty() ? 0 : picture_.threats().back().id;
  if (!picture_.update(time())) {
    return;
  }
  std::vector<Vec2> pos(uavCount());
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    pos[id - 1] = bodies_[id - 1].position;
  }
  for (const LiveThreat& l : picture_.threats()) {
    if (l.id > last_id) {
      hazards_.threatAppeared(l.id, l.disc, pos);
    }
  }
}

Vec2 SimWorld::flyingCentroid() const {
  Vec2 sum = Vec2::Zero();
  std::size_t n = 0;
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    if (flying(id)) {
      sum += bodies_[id - 1].position;
      ++n;
    }
  }
  return n == 0 ? swarmStart(scenario_) : Vec2(sum / static_cast<double>(n));
}

std::optional<SwarmPicture> SimWorld::takePicture() {
  std::vector<std::string> reasons = picture_.takeChanges();
  const std::vector<LiveThreat>& live = picture_.threats();
  if (told_version_ != 0 && reasons.empty()) {
    // No event: due only when a moving threat has moved far enough from where the last picture had it.
    std::size_t j = 0;
    for (const LiveThreat& l : live) {
      while (j < told_centres_.size() && told_centres_[j].first < l.id) {
        ++j;
      }
      if (l.velocity == Vec2::Zero() || j == told_centres_.size() || told_centres_[j].first != l.id) {
        continue;
      }
      const double moved = (l.disc.center - told_centres_[j].second).norm();
      if (moved >= scenario_.planner.replan_motion * l.disc.radius) {
        reasons.push_back(fmt::format("T{} moved {:.1f} m", l.id, moved));
      }
    }
    if (reasons.empty()) {
      return std::nullopt;
    }
  }
  SwarmPicture p;
  p.version = ++told_version_;
  p.tick = tick_;
  p.t = time();
  p.replan_from = p.version == 1 ? swarmStart(scenario_) : flyingCentroid();
  std::string why;
  for (const auto& r : reasons) {
    why += (why.empty() ? "" : ", ") + r;
  }
  p.reason = p.version == 1 ? (why.empty() ? std::string("start") : "start, " + why) : why;
  p.threats = picture_.tracks();
  told_centres_.clear();
  for (const LiveThreat& l : live) {
    told_centres_.emplace_back(l.id, l.disc.center);
  }
  return p;
}

bool SimWorld::flying(std::uint32_t id) const {
  const auto s = status_.at(id - 1);
  return s == UavStatus::Active || s == UavStatus::Arrived;
}

std::vector<std::uint32_t> SimWorld::flyingIds() const {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    if (flying(id)) {
      ids.push_back(id);
    }
  }
  return ids;
}

std::uint32_t SimWorld::arrivedCount() const {
  std::uint32_t n = 0;
  for (double t : arrival_time_) {
    n += t >= 0.0 ? 1 : 0;
  }
  return n;
}

std::uint32_t SimWorld::lostCount() const {
  std::uint32_t n = 0;
  for (auto s : status_) {
    n += (s == UavStatus::Lost || s == UavStatus::Absent) ? 1 : 0;
  }
  return n;
}

void SimWorld::activate(std::uint32_t id) {
  auto& s = status_.at(id - 1);
  if (s == UavStatus::Waiting || s == UavStatus::Absent) {
    s = UavStatus::Active;
  }
}

bool SimWorld::reclaimable(std::uint32_t id) const {
  return status_.at(id - 1) == UavStatus::Lost && time() - lost_time_[id - 1] <= grace_s_ + 1e-9;
}

bool SimWorld::reclaim(std::uint32_t id) {
  if (!reclaimable(id)) {
    return false;
  }
  status_[id - 1] = arrival_time_[id - 1] >= 0.0 ? UavStatus::Arrived : UavStatus::Active;
  commands_[id - 1] = Vec2::Zero();
  safety_tally_.hold(id, {});
  return true;
}

void SimWorld::markLost(std::uint32_t id) {
  auto& s = status_.at(id - 1);
  if (s == UavStatus::Active || s == UavStatus::Arrived) {
    s = UavStatus::Lost;
    lost_time_[id - 1] = time();
  }
}

void SimWorld::markAbsent(std::uint32_t id) {
  auto& s = status_.at(id - 1);
  if (s == UavStatus::Waiting) {
    s = UavStatus::Absent;
  }
}

void SimWorld::setCommand(std::uint32_t id, const Vec2& accel, const SafetyNote& safety) {
  commands_.at(id - 1) = isFinite(accel) ? accel : Vec2(Vec2::Zero());
  safety_tally_.hold(id, safety);
}

std::optional<SimWorld::Snapshot> SimWorld::record(const std::vector<Vec2>& prev, const std::vector<ThreatSpan>& threats) {
  Snapshot s;
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    if (!flying(id)) {
      continue;
    }
    const auto& b = bodies_[id - 1];
    samples_.push_back(TrajectorySample{time(), id, b.position, b.velocity, applied_safety_[id - 1]});
    s.ids.push_back(id);
    s.pos.push_back(b.position);
    s.vel.push_back(b.velocity);
    s.from.push_back(prev[id - 1]);
  }
  if (s.ids.empty()) {
    return std::nullopt;
  }
  s.t = time();
  s.tick = tick_;
  s.intervening = intervening_;
  s.arrived = arrivedCount();
  s.threats = threats;
  return s;
}

void SimWorld::measure() {
  if (pending_) {
    const Snapshot s = std::move(*pending_);
    pending_.reset();
    measure(s);
  }
}

void SimWorld::measure(const Snapshot& s) {
  // The algebraic connectivity costs O(N^3): for large swarms it is sampled every
  // (N / kConnectivityEveryTickUpTo)^2 ticks (every tick up to that size), the rest every tick.
  const std::size_t n = s.pos.size();
  const std::size_t every = std::max<std::size_t>(1, (n / kConnectivityEveryTickUpTo) * (n / kConnectivityEveryTickUpTo));
  const bool connectivity = s.tick % every == 0;
  const auto m = computeMetrics(s.pos, s.vel, scenario_.behavior.sense_radius, scenario_.world.collision_radius, connectivity);
  order_.add(m.order);
  safety_.add(m.safety);
  union_.add(m.union_);
  if (connectivity) {
    connectivity_.add(m.connectivity);
  }
  TimelineSample sample;
  sample.t = s.t;
  sample.intervening = s.intervening;
  sample.order = m.order;
  sample.safety = m.safety;
  sample.union_ = m.union_;
  if (connectivity) {
    sample.connectivity = m.connectivity;
  }
  sample.min_separation = m.min_separation;
  sample.arrived = s.arrived;
  sample.active = static_cast<std::uint32_t>(n);
  if (s.tick == 0) {
    // The start, a zero-length step. After a step the hazard monitor's sweep has already lowered
    // min_separation_ to the step's closest approach (step()).
    min_separation_ = std::min(min_separation_, sample.min_separation);
  }
  // Clearance to every threat over the step's segment from -> pos (the closest approach of the
  // segment to the centre), except to a threat a UAV started inside, until it is out by the
  // safety margin l (UAV 1 of the paper's scenario starts at the centre of T1: its way out is the
  // start, not a threat entry; a re-entry is still counted by the hazard monitor). The step in
  // which it gets out by the margin counts only its end point: the rest of that segment is the
  // way out.
  const std::size_t nt = scenario_.threats.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t id = s.ids[k];
    const Vec2& from = s.from[k];
    const Vec2& to = s.pos[k];
    for (const ThreatSpan& th : s.threats) {
      if (th.id <= nt) {
        char& leaving = leaving_start_threat_[(id - 1) * nt + (th.id - 1)];
        if (leaving) {
          const double end_clearance = (to - th.to).norm() - th.radius;
          if (end_clearance >= scenario_.behavior.safety_margin) {
            leaving = 0;
            min_clearance_ = std::min(min_clearance_, end_clearance);
            sample.min_clearance = std::min(sample.min_clearance, end_clearance);
          }
          continue;
        }
      }
      min_clearance_ = std::min(min_clearance_, closestApproach(from, to, th.from, th.to).distance - th.radius);
      // The instant's clearance: to where the threat is at the end of the step (this tick).
      sample.min_clearance = std::min(sample.min_clearance, (to - th.to).norm() - th.radius);
    }
  }
  timeline_.push_back(sample);
}

std::vector<Hazard> SimWorld::step(Measure when) {
  measure(); // the last step's, if it is still pending
  std::vector<Vec2> prev(uavCount()); // [m] every UAV's position before the step
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    prev[id - 1] = bodies_[id - 1].position;
  }
  const double dt = scenario_.world.dt;
  if (tick_ == 0 && samples_.empty()) {
    pending_ = record(prev, threatSpans(0.0)); // tick 0: a zero-length step
    measure();
  }
  const std::vector<ThreatSpan> threats = threatSpans(dt); // the threats over this step
  intervening_ = 0;
  applied_safety_.assign(applied_safety_.size(), SafetyNote{});
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    auto& b = bodies_[id - 1];
    Vec2 demand = commands_[id - 1];
    if (reclaimable(id)) {
      demand = -b.velocity / dt; // failsafe: brake (clamped to max_accel) and hover
    } else if (!flying(id)) {
      continue;
    } else if (safety_tally_.count(id)) {
      ++intervening_;
      applied_safety_[id - 1] = safety_tally_.held(id);
    }
    const Body next = world::step(b, demand, dt, limits_);
    path_length_[id - 1] += (next.position - b.position).norm();
    b = next;
  }
  ++tick_;
  std::vector<Vec2> pos(uavCount());
  std::vector<bool> present(uavCount());
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    pos[id - 1] = bodies_[id - 1].position;
    present[id - 1] = flying(id);
    if (present[id - 1] && arrival_time_[id - 1] < 0.0 &&
        (pos[id - 1] - scenario_.target).norm() <= scenario_.world.target_radius) {
      arrival_time_[id - 1] = time();
      status_[id - 1] = UavStatus::Arrived;
    }
  }
  // Hazards over the step's segments prev -> pos; lowers min_separation_ to the step's closest
  // approach of any two present UAVs (exact, see HazardMonitor::update).
  auto events = hazards_.update(prev, pos, present, &min_separation_, &threats);
  for (const auto& e : events) {
    HitRecord h;
    h.kind = e.kind;
    h.uav_id = e.uav_id;
    h.other_id = e.other_id;
    h.t = time();
    h.position = e.position;
    h.depth = e.depth;
    hits_.push_back(h);
    if (e.kind == Hazard::Kind::ThreatEntry) {
      ++threat_entries_;
      ++entries_per_uav_[e.uav_id - 1];
    } else {
      ++collisions_;
    }
  }
  pending_ = record(prev, threats);
  if (when == Measure::Now) {
    measure();
  }
  advancePicture();
  return events;
}

bool SimWorld::finished() const {
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    if (status_[id - 1] == UavStatus::Waiting) {
      return false;
    }
    if (flying(id)) {
      if (arrival_time_[id - 1] < 0.0) {
        return false;
      }
    }
  }
  return true;
}

RunReport SimWorld::report() const {
  if (pending_) {
    throw std::logic_error("SimWorld::report: the measurement of tick " + std::to_string(pending_->tick) +
                           " is pending (measure() first)");
  }
  RunReport r;
  r.scenario = scenario_.name;
  r.scenario_source = scenario_.source;
  r.mode = toString(scenario_.clock);
  r.uav_count = uavCount();
  r.arrived_count = arrivedCount();
  r.mission_time_s = time();
  r.threat_entries_total = threat_entries_;
  r.collisions = collisions_;
  r.min_separation = min_separation_;
  r.min_threat_clearance = min_clearance_;
  r.order = order_;
  r.safety = safety_;
  r.union_ = union_;
  r.connectivity = connectivity_;
  r.timeline = timeline_;
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    UavRecord u;
    u.id = id;
    u.status = toString(status_[id - 1]);
    u.arrived = arrival_time_[id - 1] >= 0.0;
    u.arrival_time_s = arrival_time_[id - 1];
    u.path_length = path_length_[id - 1];
    u.threat_entries = entries_per_uav_[id - 1];
    u.lost_time_s = lost_time_[id - 1];
    r.uavs.push_back(u);
  }
  safety_tally_.fill(r, scenario_.behavior.safety != 0.0);
  r.hits = hits_;
  r.warnings = scenario_.warnings;
  // Success: no threat entry, no collision, and every UAV arrived but those lost in flight (an
  // agent killed mid-mission is a fault the swarm must ride out; one that never came is not).
  std::uint32_t lost_in_flight = 0;
  std::uint32_t absent = 0;
  for (auto s : status_) {
    lost_in_flight += s == UavStatus::Lost ? 1 : 0;
    absent += s == UavStatus::Absent || s == UavStatus::Waiting ? 1 : 0;
  }
  std::uint32_t arrived_not_lost = 0;
  for (std::uint32_t id = 1; id <= uavCount(); ++id) {
    arrived_not_lost += (arrival_time_[id - 1] >= 0.0 && status_[id - 1] != UavStatus::Lost) ? 1 : 0;
  }
  r.success = absent == 0 && arrived_not_lost == uavCount() - lost_in_flight && arrived_not_lost > 0 &&
              threat_entries_ == 0 && collisions_ == 0;
  return r;
}

} // namespace swarmnet::world
