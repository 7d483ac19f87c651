#include "swarmnet/world/radio.hpp"

#include "swarmnet/world/hazards.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace swarmnet::world {
namespace {

/// [-] the z of Q(z) = 1e-3: LogDistance links are tried out to the distance where P(arrive) falls to it.
constexpr double kZCut = 3.0902;
/// Xor-ed into the seed for the second (`loss`) draw of a LogDistance link, so that it is
/// independent of the first (path loss and shadowing). Any odd 64-bit constant does.
constexpr std::uint64_t kLossStream = 0x5851f42d4c957f2dULL;
/// in_flight_tick_ of an empty slot.
constexpr std::uint64_t kEmptySlot = std::numeric_limits<std::uint64_t>::max();

/// One step of splitmix64 (S. Vigna's constants): the state advances by the golden gamma and is mixed.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Q(z) = P(N(0, 1) > z).
double gaussianTail(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

} // namespace

Radio::Radio(const RadioParams& params, double reach) : params_(params), reach_(reach), max_range_(reach) {
  if (!std::isfinite(reach) || !(reach > 0.0)) {
    throw std::invalid_argument("world::Radio: reach must be a finite number > 0 [m], got " + std::to_string(reach));
  }
  // validateScenario() has checked these; a Radio built from anything else must not compute with NaN.
  if (params.model != RadioModel::Perfect) {
    if (!std::isfinite(params.range) || !(params.range > 0.0)) {
      throw std::invalid_argument("world::Radio: range must be a finite number > 0 [m], got " +
                                  std::to_string(params.range));
    }
    if (!(params.loss >= 0.0 && params.loss < 1.0)) {
      throw std::invalid_argument("world::Radio: loss must lie in [0, 1), got " + std::to_string(params.loss));
    }
  }
  switch (params.model) {
    case RadioModel::Perfect:
      latency_ = 0; // the perfect radio has none (validation makes the field 0 anyway)
      break;
    case RadioModel::Disc:
      max_range_ = params.range;
      latency_ = params.latency_ticks;
      break;
    case RadioModel::LogDistance: {
      const double n = params.path_loss_exponent;
      const double sigma = params.shadowing_db;
      if (!std::isfinite(n) || !(n > 0.0) || !std::isfinite(sigma) || !(sigma > 0.0)) {
        throw std::invalid_argument("world::Radio: path_loss_exponent and shadowing_db must be finite numbers > 0");
      }
      // 10 n log10(d / range) / sigma = kZCut.
      max_range_ = params.range * std::pow(10.0, kZCut * sigma / (10.0 * n));
      latency_ = params.latency_ticks;
      break;
    }
    default:
      throw std::invalid_argument("world::Radio: unknown radio model " +
                                  std::to_string(static_cast<int>(params.model)));
  }
  in_flight_.resize(static_cast<std::size_t>(latency_) + 1);
  in_flight_tick_.assign(in_flight_.size(), kEmptySlot);
}

void Radio::setRelevance(double within, Relevance relevant, RelevanceReach relevant_reach) {
  if (params_.model != RadioModel::Perfect) {
    throw std::invalid_argument("world::Radio::setRelevance: the perfect radio only");
  }
  within_ = within;
  relevant_ = std::move(relevant);
  relevant_reach_ = std::move(relevant_reach);
}

double Radio::searchRange(const std::vector<Fix>& transmitters, bool any_obstacles) const {
  double range = max_range_;
  if (relevant_ && relevant_reach_ && !transmitters.empty()) {
    Vec2 lo = transmitters.front().velocity, hi = lo;
    for (const Fix& f : transmitters) {
      lo = lo.cwiseMin(f.velocity);
      hi = hi.cwiseMax(f.velocity);
    }
    const double spread = (hi - lo).norm();
    const double bound = relevant_reach_(spread);
    if (std::isfinite(spread) && std::isfinite(bound)) {
      range = std::min(max_range_, std::max(within_, bound));
    }
  }
  return any_obstacles ? std::max(range, reach_) : range;
}

void Radio::record(CommsRecord& c) const {
  c.radio = params_;
  c.radio_measured = true;
  c.offered = stats_.offered;
  c.heard = stats_.heard;
  c.lost = stats_.lost;
  c.late_dropped = stats_.late_dropped;
  c.obstacles = stats_.obstacles;
  c.loss_rate = stats_.lossRate();
}

double Radio::arrivalProbability(double d) const {
  if (!(d <= max_range_)) {
    return 0.0; // beyond the last distance tried (or NaN)
  }
  if (params_.model != RadioModel::LogDistance || d <= 0.0) {
    return 1.0;
  }
  return gaussianTail(10.0 * params_.path_loss_exponent * std::log10(d / params_.range) / params_.shadowing_db);
}

double Radio::draw(std::uint64_t seed, std::uint64_t tick, std::uint32_t sender, std::uint32_t receiver) {
  // Each input folded into the state, then one more splitmix64 step: sender and receiver share one
  // word (sender high), so a -> b and b -> a are different inputs.
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ tick);
  h = splitmix64(h ^ ((static_cast<std::uint64_t>(sender) << 32) | receiver));
  return static_cast<double>(h >> 11) * 0x1.0p-53; // the top 53 bits: exact in a double, in [0, 1)
}

bool Radio::arrives(std::uint64_t tick, std::uint32_t sender, std::uint32_t receiver, double d) const {
  switch (params_.model) {
    case RadioModel::Perfect:
      return true;
    case RadioModel::Disc:
      return draw(params_.seed, tick, sender, receiver) >= params_.loss;
    case RadioModel::LogDistance:
      return draw(params_.seed, tick, sender, receiver) < arrivalProbability(d) &&
             draw(params_.seed ^ kLossStream, tick, sender, receiver) >= params_.loss;
  }
  return false;
}

void Radio::update(std::uint64_t tick, const std::vector<Fix>& transmitters, const std::vector<Fix>& obstacles) {
  if (started_ && tick <= tick_) {
    throw std::invalid_argument("world::Radio::update: tick " + std::to_string(tick) + " after tick " +
                                std::to_string(tick_) + " (ticks must increase)");
  }
  std::uint32_t max_id = 0;
  auto check = [&](const Fix& f) {
    if (f.id == 0) {
      throw std::invalid_argument("world::Radio::update: UAV id 0 (ids start at 1)");
    }
    if (!isFinite(f.position)) {
      throw std::invalid_argument("world::Radio::update: UAV " + std::to_string(f.id) + " has a non-finite position");
    }
    max_id = std::max(max_id, f.id);
  };
  for (const Fix& f : transmitters) {
    check(f);
  }
  for (const Fix& f : obstacles) {
    check(f);
  }
  const std::size_t size = static_cast<std::size_t>(max_id) + 1; // the tables are indexed by id
  if (heard_.size() < size) {
    heard_.resize(size);
    flying_.resize(size, 0);
    role_.resize(size, kNone);
    fix_.resize(size, nullptr);
    sensed_.resize(size);
  }

  // This tick's roles (role_ and fix_ are all kNone / nullptr between calls), checked before
  // anything of the last tick is touched.
  for (const Fix& f : transmitters) {
    if (role_[f.id] != kNone) {
      resetRoles(transmitters, obstacles);
      throw std::invalid_argument("world::Radio::update: transmitter " + std::to_string(f.id) + " is listed twice");
    }
    role_[f.id] = kTransmitter;
    fix_[f.id] = &f;
  }
  for (const Fix& f : obstacles) {
    if (role_[f.id] == kObstacle) {
      resetRoles(transmitters, obstacles);
      throw std::invalid_argument("world::Radio::update: obstacle " + std::to_string(f.id) + " is listed twice");
    }
    if (role_[f.id] == kNone) { // an id in both lists is a transmitter
      role_[f.id] = kObstacle;
      fix_[f.id] = &f;
    }
  }
  for (const std::uint32_t id : flying_ids_) {
    heard_[id].clear();
    flying_[id] = 0;
  }
  flying_ids_.clear();
  for (const Fix& f : transmitters) {
    flying_[f.id] = 1;
    flying_ids_.push_back(f.id);
  }
  tick_ = tick;
  started_ = true;

  // 1. Deliver the states due now (sent at tick - latency); those whose tick was skipped are dropped.
  for (std::size_t slot = 0; slot < in_flight_.size(); ++slot) {
    if (in_flight_tick_[slot] != kEmptySlot && in_flight_tick_[slot] + latency_ <= tick) {
      deliver(slot, in_flight_tick_[slot] + latency_ == tick);
    }
  }

  // 2. This tick's links and sightings. One grid search over transmitters and obstacles out to the
  // larger of the two distances (d <= r is d < nextafter(r, inf)); each pair is then sorted out.
  const double within =
      std::nextafter(searchRange(transmitters, !obstacles.empty()), std::numeric_limits<double>::infinity());
  positions_.assign(max_id, Vec2::Zero());
  present_.assign(max_id, false);
  for (std::uint32_t id = 1; id <= max_id; ++id) {
    if (role_[id] != kNone) {
      positions_[id - 1] = fix_[id]->position;
      present_[id - 1] = true;
    }
  }
  const std::size_t slot = static_cast<std::size_t>(tick % in_flight_.size());
  auto& queue = in_flight_[slot]; // empty: its last states were due by tick - 1 at the latest
  if (queue.size() < size) {
    queue.resize(size);
  }
  in_flight_tick_[slot] = tick;
  auto link = [&](std::uint32_t sender, std::uint32_t receiver, double d) {
    ++stats_.offered;
    if (!arrives(tick, sender, receiver, d)) {
      ++stats_.lost;
      return;
    }
    const Fix& f = *fix_[sender];
    queue[receiver].push_back(Heard{sender, tick, f.position, f.velocity, false});
  };
  auto sight = [&](std::uint32_t receiver, std::uint32_t obstacle) {
    const Fix& f = *fix_[obstacle];
    sensed_[receiver].push_back(Heard{obstacle, tick, f.position, f.velocity, true});
    ++stats_.obstacles;
  };
  for (const PairApproach& p : pairsWithin(positions_, present_, within)) {
    const auto a = static_cast<std::uint32_t>(p.i + 1);
    const auto b = static_cast<std::uint32_t>(p.j + 1);
    const double d = p.approach.distance;
    const bool ta = role_[a] == kTransmitter;
    const bool tb = role_[b] == kTransmitter;
    if (ta && tb) {
      if (d <= max_range_) {
        // Each direction is its own link, with its own draw (and, beyond within_, its own need).
        if (!relevant_ || d <= within_) {
          link(a, b, d);
          link(b, a, d);
        } else {
          if (relevant_(*fix_[b], *fix_[a])) {
            link(a, b, d);
          }
          if (relevant_(*fix_[a], *fix_[b])) {
            link(b, a, d);
          }
        }
      }
    } else if (ta && d <= reach_) {
      sight(a, b); // b is silent (an obstacle-obstacle pair senses nothing)
    } else if (tb && d <= reach_) {
      sight(b, a);
    }
  }
  if (latency_ == 0) {
    deliver(slot, true);
  }

  // 3. Each receiver's list: ascending id, an obstacle sighting in place of an old state of the same id.
  for (const std::uint32_t id : flying_ids_) {
    auto& list = heard_[id];
    auto& seen = sensed_[id];
    if (!seen.empty()) {
      list.insert(list.end(), seen.begin(), seen.end());
      seen.clear();
    }
    // Obstacles first among equal ids, so that unique() keeps them. (A state it replaces, sent before
    // its sender fell silent, has been counted as heard: it was delivered.)
    std::sort(list.begin(), list.end(),
              [](const Heard& x, const Heard& y) { return x.id != y.id ? x.id < y.id : x.obstacle > y.obstacle; });
    list.erase(std::unique(list.begin(), list.end(), [](const Heard& x, const Heard& y) { return x.id == y.id; }),
               list.end());
  }
  resetRoles(transmitters, obstacles);
}

void Radio::deliver(std::size_t slot, bool due_now) {
  auto& queue = in_flight_[slot];
  for (std::size_t receiver = 0; receiver < queue.size(); ++receiver) {
    auto& states = queue[receiver];
    if (states.empty()) {
      continue;
    }
    if (due_now && receiver < flying_.size() && flying_[receiver] != 0) {
      heard_[receiver].insert(heard_[receiver].end(), states.begin(), states.end());
      stats_.heard += states.size();
    } else {
      stats_.late_dropped += states.size();
    }
    states.clear();
  }
  in_flight_tick_[slot] = kEmptySlot;
}

void Radio::resetRoles(const std::vector<Fix>& transmitters, const std::vector<Fix>& obstacles) {
  for (const Fix& f : transmitters) {
    role_[f.id] = kNone;
    fix_[f.id] = nullptr;
  }
  for (const Fix& f : obstacles) {
    role_[f.id] = kNone;
    fix_[f.id] = nullptr;
  }
}

const std::vector<Radio::Heard>& Radio::heard(std::uint32_t receiver) const {
  static const std::vector<Heard> kNothing;
  if (receiver >= heard_.size() || flying_[receiver] == 0) {
    return kNothing;
  }
  return heard_[receiver];
}

} // namespace swarmnet::world
