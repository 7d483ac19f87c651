#include "swarmnet/world/fault_book.hpp"

#include "swarmnet/world/run.hpp"

#include <spdlog/fmt/fmt.h>

#include <utility>

namespace swarmnet::world {

FaultBook::Fault* FaultBook::find(FaultKind kind, std::uint32_t id) {
  for (auto it = faults_.rbegin(); it != faults_.rend(); ++it) {
    if (it->record.kind == kind && it->record.uav_id == id && it->record.t_detected < 0.0) {
      return &*it;
    }
  }
  return nullptr;
}

const FaultBook::Fault* FaultBook::open(FaultKind kind, std::uint32_t id) const {
  return const_cast<FaultBook*>(this)->find(kind, id);
}

void FaultBook::detected(Fault& f, double t, std::int64_t wall_now_ns) {
  f.record.t_detected = t;
  f.record.detection_delay_s = static_cast<double>(wall_now_ns - f.wall_time_ns) * 1e-9;
}

void FaultBook::add(Fault f, Run& run) {
  if (f.record.kind == FaultKind::Crash) {
    // The launcher saw the agent die of a signal of its own. Seen before its lease ran out, the
    // loss (onLost) names the crash; seen after, the loss is named again here.
    const std::uint32_t id = f.record.uav_id;
    const SimWorld& sim = run.sim();
    f.record.outcome = crashedReason(f.detail);
    if (id >= 1 && id <= sim.uavCount() && sim.status(id) == UavStatus::Lost &&
        run.lossReason(id) != crashedReason(f.detail)) {
      run.setLossReason(id, crashedReason(f.detail));
      f.record.t_detected = sim.lostTime(id);
      f.record.outcome = "lost at t = " + fmt::format("{:.2f}", sim.lostTime(id)) + " s: its " + crashedReason(f.detail);
    }
  }
  faults_.push_back(std::move(f));
}

const FaultBook::Fault* FaultBook::onLost(std::uint32_t id, Run& run, std::int64_t wall_now_ns) {
  Fault* f = find(FaultKind::Kill, id);
  if (f == nullptr) {
    f = find(FaultKind::Pause, id);
  }
  if (f == nullptr && (f = find(FaultKind::Crash, id)) != nullptr) {
    run.setLossReason(id, crashedReason(f->detail));
  }
  if (f != nullptr) {
    detected(*f, run.sim().time(), wall_now_ns);
    f->record.outcome = "lost, detected " + fmt::format("{:.3f}", f->record.detection_delay_s) + " s after the " + toString(f->record.kind);
  }
  return f;
}

const FaultBook::Fault* FaultBook::onReclaimed(std::uint32_t id, const Run& run, std::int64_t wall_now_ns) {
  Fault* f = find(FaultKind::Restart, id);
  if (f == nullptr) {
    f = find(FaultKind::Resume, id);
  }
  if (f != nullptr) {
    detected(*f, run.sim().time(), wall_now_ns);
    f->record.outcome = f->record.kind == FaultKind::Restart ? "the restarted agent took its UAV back" : "the agent took its UAV back";
  }
  return f;
}

std::string FaultBook::absentReason(std::uint32_t id) const {
  const Fault* crash = open(FaultKind::Crash, id);
  return crash != nullptr ? "its agent crashed (" + crash->detail + ") before the start" : "its agent never came";
}

std::vector<FaultRecord> FaultBook::records(const std::optional<RouteData>& route) const {
  std::vector<FaultRecord> out;
  for (const auto& f : faults_) {
    FaultRecord rec = f.record;
    if (rec.t_detected < 0.0) {
      // Faults the world does not see directly: say what the swarm did.
      if (rec.kind == FaultKind::KillPlanner || rec.kind == FaultKind::RestartPlanner) {
        rec.outcome = route ? fmt::format("the swarm kept route {:#010x}", route->version) : "no route was ever published";
      } else if (rec.kind == FaultKind::Kill || rec.kind == FaultKind::Pause) {
        rec.outcome = "not detected: the UAV was not flying (or the run ended first)";
      }
    }
    out.push_back(std::move(rec));
  }
  return out;
}

} // namespace swarmnet::world
