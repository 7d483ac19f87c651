#include "swarmnet/world/command_book.hpp"

#include "swarmnet/world/run.hpp"
#include "swarmnet/world/sim_world.hpp"

namespace swarmnet::world {

CommandBook::CommandBook(const SimWorld& sim)
    : sim_(sim),
      tick_(sim.uavCount(), -1),
      picture_(sim.uavCount(), 0),
      route_(sim.uavCount(), 0),
      timing_(sim.uavCount()) {}

CommandBook::Verdict CommandBook::offer(const Command& c, bool lockstep) {
  const auto tick = static_cast<std::int64_t>(c.tick);
  const auto now = static_cast<std::int64_t>(sim_.tick());
  if (tick > now) {
    return Verdict::Early;
  }
  if ((lockstep && tick < now) || tick < tick_.at(c.id - 1)) {
    ++late_;
    return Verdict::Late;
  }
  if (tick_[c.id - 1] != tick && tick == now && missing_ > 0) {
    --missing_;
  }
  tick_[c.id - 1] = tick;
  picture_[c.id - 1] = c.picture_version;
  route_[c.id - 1] = c.route_version;
  return Verdict::Taken;
}

void CommandBook::rejoin(std::uint32_t id) {
  tick_.at(id - 1) = -1;
  timing_.reset(id);
}

bool CommandBook::awaited(std::uint32_t id) const {
  return sim_.flying(id) && tick_.at(id - 1) != static_cast<std::int64_t>(sim_.tick());
}

std::vector<std::uint32_t> CommandBook::awaitedIds() const {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t id = 1; id <= sim_.uavCount(); ++id) {
    if (awaited(id)) {
      ids.push_back(id);
    }
  }
  return ids;
}

void CommandBook::recount() {
  std::size_t n = 0;
  for (std::uint32_t id = 1; id <= sim_.uavCount(); ++id) {
    n += awaited(id) ? 1 : 0;
  }
  missing_ = n;
}

void CommandBook::onStep() {
  for (const std::uint32_t id : sim_.flyingIds()) {
    timing_.onApplied(sim_.tick(), id, tick_[id - 1]);
  }
}

std::vector<std::size_t> CommandBook::noteFlown(Run& run) const {
  const bool replan = run.scenario().planner.replan;
  const std::vector<std::uint32_t> ids = sim_.flyingIds();
  std::vector<std::size_t> flown;
  for (std::size_t i = 0; i < run.replans().size(); ++i) {
    ReplanRecord& p = run.replans()[i];
    if (p.tick_flown >= 0 || ids.empty()) {
      continue;
    }
    if (replan && p.route_version == 0) {
      continue; // no route on it yet
    }
    bool all = true;
    for (const std::uint32_t id : ids) {
      all = all && tick_[id - 1] >= static_cast<std::int64_t>(p.tick) && picture_[id - 1] >= p.picture_version &&
            (!replan || run.routePicture(route_[id - 1]) >= p.picture_version);
    }
    if (all) {
      p.tick_flown = static_cast<std::int64_t>(sim_.tick());
      p.t_flown = sim_.time();
      p.latency_ticks = p.tick_flown - static_cast<std::int64_t>(p.tick);
      flown.push_back(i);
    }
  }
  return flown;
}

void CommandBook::record(CommsRecord& c) const {
  c.applied = timing_.age().count();
  c.late = late_;
  c.age_median = timing_.age().quantile(0.5);
  c.age_p99 = timing_.age().quantile(0.99);
  c.age_max = timing_.age().max();
  c.stale_median = timing_.stale().quantile(0.5);
  c.stale_p99 = timing_.stale().quantile(0.99);
  c.stale_max = timing_.stale().max();
}

bool CommandBook::tooLate(const CommsRecord& c) {
  return c.age_p99 > CommandTiming::kAgeP99Bound || c.stale_max > CommandTiming::kStaleBound;
}

} // namespace swarmnet::world
