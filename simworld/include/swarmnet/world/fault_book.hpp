#pragma once
// FaultBook: the faults injected into a run (swarm-fault and the launcher tell the world of them:
// the FaultEvent topic) and what the world saw of each (swarm-world; no DDS, no clock: the wall
// times are the caller's, in ns). Rules:
//  - a UAV lost (its agent gone) answers the newest open kill of it, else its pause, else its
//    crash, which then names the loss ("agent crashed (SIGSEGV)"); the detection's delay is the
//    wall time from the injection;
//  - a UAV taken back answers its open restart, else its resume;
//  - a crash told after the loss (the launcher saw the agent die after its lease ran out) names
//    the loss again; a crash before the start names the absence;
//  - at the end, a fault the world could not see says what the swarm did (records()).
#include "swarmnet/route_data.hpp"
#include "swarmnet/world/report.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::world {

class Run;

class FaultBook {
 public:
  struct Fault {
    FaultRecord record;
    std::int64_t wall_time_ns = 0; ///< when it was injected (the injector's wall clock)
    std::string detail;            ///< a crash's signal name
  };

  /// A UAV's loss reason when its agent died of signal `signal` ("SIGSEGV").
  static std::string crashedReason(const std::string& signal) { return "agent crashed (" + signal + ")"; }

  /// A fault told to the world ("not detected" until it is); a crash is noted at once (see above).
  void add(Fault f, Run& run);
  /// The newest fault of `kind` for UAV id not yet detected, or nullptr.
  const Fault* open(FaultKind kind, std::uint32_t id) const;
  /// UAV id was lost now (Run::markLost): the fault it answers, detected (nullptr: none).
  const Fault* onLost(std::uint32_t id, Run& run, std::int64_t wall_now_ns);
  /// UAV id was taken back by its agent now (SimWorld::reclaim): the fault it answers (nullptr: none).
  const Fault* onReclaimed(std::uint32_t id, const Run& run, std::int64_t wall_now_ns);
  /// Why UAV id, never flown, is reported absent.
  std::string absentReason(std::uint32_t id) const;
  /// report.json `faults`: every fault, those never seen with what the swarm did (`route`: the
  /// route it flew at the end).
  std::vector<FaultRecord> records(const std::optional<RouteData>& route) const;

 private:
  Fault* find(FaultKind kind, std::uint32_t id);
  void detected(Fault& f, double t, std::int64_t wall_now_ns);
  std::vector<Fault> faults_;
};

} // namespace swarmnet::world
