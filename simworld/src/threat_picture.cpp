#include "swarmnet/world/threat_picture.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnet::world {

ThreatPicture::ThreatPicture(const std::vector<Threat>& initial, const std::vector<ThreatEvent>& events) : events_(events) {
  tracks_.reserve(initial.size() + events.size());
  for (std::size_t i = 0; i < initial.size(); ++i) {
    Track t;
    t.id = static_cast<std::uint32_t>(i + 1);
    t.base = initial[i].center;
    t.radius = initial[i].radius;
    tracks_.push_back(t);
  }
  double last = 0.0;
  std::size_t known = initial.size();
  for (const auto& e : events_) {
    if (!(e.t >= last)) {
      throw std::invalid_argument("threat events out of time order at t = " + std::to_string(e.t) + " s");
    }
    last = e.t;
    if (e.kind == ThreatEvent::Kind::Add) {
      if (e.id != known + 1) {
        throw std::invalid_argument("added threat id " + std::to_string(e.id) + ", expected " + std::to_string(known + 1));
      }
      ++known;
    } else if (e.id < 1 || e.id > known) {
      throw std::invalid_argument(std::string(toString(e.kind)) + " of unknown threat " + std::to_string(e.id));
    }
  }
  refresh();
}

void ThreatPicture::apply(const ThreatEvent& e) {
  switch (e.kind) {
    case ThreatEvent::Kind::Add: {
      Track t;
      t.id = e.id;
      t.base = e.threat.center;
      t.base_t = e.t;
      t.radius = e.threat.radius;
      tracks_.push_back(t);
      changes_.push_back(fmt::format("T{} added", e.id));
      break;
    }
    case ThreatEvent::Kind::Remove:
      tracks_[e.id - 1].alive = false;
      changes_.push_back(fmt::format("T{} removed", e.id));
      break;
    case ThreatEvent::Kind::Move: {
      Track& t = tracks_[e.id - 1];
      t.base += t.velocity * (e.t - t.base_t); // where it is when its velocity changes
      t.base_t = e.t;
      t.velocity = e.velocity;
      changes_.push_back(e.velocity == Vec2::Zero()
                             ? fmt::format("T{} stopped", e.id)
                             : fmt::format("T{} moving at ({:.2f}, {:.2f}) m/s", e.id, e.velocity.x(), e.velocity.y()));
      break;
    }
  }
  ++version_;
}

bool ThreatPicture::update(double t) {
  if (!(t >= time_)) {
    throw std::invalid_argument("threat picture asked for t = " + std::to_string(t) + " s, before its time " +
                                std::to_string(time_) + " s");
  }
  time_ = t;
  const std::uint32_t before = version_;
  while (next_event_ < events_.size() && events_[next_event_].t <= t + kEventTimeTolerance) {
    apply(events_[next_event_++]);
  }
  refresh();
  return version_ != before;
}

void ThreatPicture::refresh() {
  live_.clear();
  for (const auto& t : tracks_) {
    if (!t.alive) {
      continue;
    }
    LiveThreat l;
    l.id = t.id;
    l.disc.center = t.base + t.velocity * (time_ - t.base_t);
    l.disc.radius = t.radius;
    l.velocity = t.velocity;
    live_.push_back(l);
  }
}

std::vector<Threat> ThreatPicture::discs() const {
  std::vector<Threat> out;
  out.reserve(live_.size());
  for (const auto& l : live_) {
    out.push_back(l.disc);
  }
  return out;
}

std::vector<ThreatTrack> ThreatPicture::tracks() const {
  std::vector<ThreatTrack> out;
  out.reserve(live_.size());
  for (const auto& t : tracks_) {
    if (t.alive) {
      out.push_back(ThreatTrack{t.id, t.base, t.base_t, t.radius, t.velocity});
    }
  }
  return out;
}

std::vector<std::string> ThreatPicture::takeChanges() {
  std::vector<std::string> out;
  out.swap(changes_);
  return out;
}

bool ThreatPicture::moving() const {
  for (const auto& l : live_) {
    if (l.velocity != Vec2::Zero()) {
      return true;
    }
  }
  return false;
}

std::vector<ThreatHistory> threatHistory(const std::vector<Threat>& initial, const std::vector<ThreatEvent>& events,
                                         double t_end) {
  if (!std::isfinite(t_end) || t_end < 0.0) {
    return {};
  }
  struct Entry {
    ThreatHistory h;
    Vec2 velocity = Vec2::Zero(); ///< [m/s] since the last corner of the track
    bool alive = true;
    bool moved = false;           ///< had a velocity other than 0 for some time before t_end
  };
  ThreatPicture picture(initial, events);
  std::vector<Entry> entries; // id order
  for (const LiveThreat& l : picture.threats()) {
    Entry e;
    e.h.id = l.id;
    e.h.radius = l.disc.radius;
    e.h.track.emplace_back(0.0, l.disc.center);
    entries.push_back(e);
  }
  // The highest id seen: one added and removed at the same time never shows, so ids may skip.
  std::uint32_t last_id = static_cast<std::uint32_t>(initial.size());

  // The picture at each event time up to t_end, then at t_end.
  std::vector<double> times;
  for (const ThreatEvent& e : events) {
    if (e.t <= t_end && (times.empty() || e.t > times.back())) {
      times.push_back(std::max(e.t, 0.0));
    }
  }
  times.push_back(t_end);
  for (const double t : times) {
    picture.update(t);
    const auto& live = picture.threats(); // id order
    std::size_t k = 0;
    for (Entry& e : entries) {
      if (!e.alive) {
        continue;
      }
      while (k < live.size() && live[k].id < e.h.id) {
        ++k;
      }
      if (k < live.size() && live[k].id == e.h.id) {
        const LiveThreat& l = live[k];
        if (l.velocity != e.velocity && t < t_end) { // a corner of the track
          if (e.h.track.back().first == t) {
            e.h.track.back().second = l.disc.center;
          } else {
            e.h.track.emplace_back(t, l.disc.center);
          }
          e.velocity = l.velocity;
          e.moved = e.moved || l.velocity != Vec2::Zero();
        }
        continue;
      }
      // Removed: where it was then, in the picture's closed form from the last corner.
      e.alive = false;
      e.h.t_removed = t;
      if (e.moved) {
        const auto [t0, c0] = e.h.track.back(); // a copy: emplace_back may reallocate
        const Vec2 c = c0 + e.velocity * (t - t0);
        e.h.track.emplace_back(t, c);
      }
    }
    for (const LiveThreat& l : live) {
      if (l.id > last_id) { // appeared now
        last_id = l.id;
        Entry e;
        e.h.id = l.id;
        e.h.radius = l.disc.radius;
        e.h.t_appeared = t;
        e.h.added = true;
        e.h.track.emplace_back(t, l.disc.center);
        if (t < t_end) {
          e.velocity = l.velocity;
          e.moved = l.velocity != Vec2::Zero();
        }
        entries.push_back(e);
      }
    }
  }

  std::vector<ThreatHistory> out;
  for (Entry& e : entries) {
    if (e.alive && e.moved && e.h.track.back().first < t_end) {
      const auto [t0, c0] = e.h.track.back();
      const Vec2 c = c0 + e.velocity * (t_end - t0);
      e.h.track.emplace_back(t_end, c);
    }
    if (e.h.added || !e.alive || e.moved) {
      out.push_back(std::move(e.h));
    }
  }
  return out;
}

} // namespace swarmnet::world
