#pragma once
// world::Run: one run of a mission, as swarm-world (over DDS) and swarm-sim (in one process) both
// fly it. It owns the SimWorld, the routes the run received and the replans it asked for, the rule
// that ends the flight, and the assembly of the report and the scene of its pictures. No DDS and
// no clock: the drivers decide when to step and time what they time, so the two cannot drift
// apart on what a run is (issue 21: "every UAV still flying arrived" existed only in the world).
#include "swarmnet/route_data.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/swarm_picture.hpp"
#include "swarmnet/world/radio.hpp"
#include "swarmnet/world/report.hpp"
#include "swarmnet/world/sim_world.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::world {

class Run {
 public:
  explicit Run(const Scenario& scenario);

  const Scenario& scenario() const { return sim_.scenario(); }
  SimWorld& sim() { return sim_; }
  const SimWorld& sim() const { return sim_; }

  /// The radio between the UAVs (comms radio): who hears whom this tick.
  const Radio& radio() const { return radio_; }
  /// The radio decides this tick's links, once a tick (a re-offered tick is the same tick): the
  /// flying UAVs transmit; a lost UAV's airframe, still there (reclaimable), is sensed as a
  /// silent obstacle. Then radio().heard(id) is what UAV id hears.
  void hearTick();

  /// UAV id's agent is gone (SimWorld::markLost), and why: the report's loss_reason.
  void markLost(std::uint32_t id, std::string reason);
  /// UAV id's agent never came (SimWorld::markAbsent), and why.
  void markAbsent(std::uint32_t id, std::string reason);
  /// Why UAV id is lost or absent, said again when more is learnt (a crash told after the lease).
  void setLossReason(std::uint32_t id, std::string reason) { loss_reason_.at(id - 1) = std::move(reason); }
  const std::string& lossReason(std::uint32_t id) const { return loss_reason_.at(id - 1); }

  /// The rule that ends the flight, asked after each step: why it ends now, or empty while it goes
  /// on. "every agent is gone" (nobody flies), "all arrived", "every UAV still flying arrived"
  /// (some were lost), "time limit". The world adds its own ends (no agent came, the wall time
  /// limit, interrupted), which do not depend on the flight.
  std::string endReason() const;

  /// A route from the planner, at the current tick. A route planned on an older threat picture
  /// than the current route's is not taken (false): a restarted planner's plan of the mission,
  /// before it reads the picture. Otherwise it becomes the current route; its version is recorded
  /// the first time it comes (routes()), and the replans waiting for a route on its picture (or an
  /// older one) get its version.
  bool onRoute(RouteData route);
  /// The current route: the one planned on the newest picture that came; none before the first.
  const std::optional<RouteData>& route() const { return route_; }
  /// Every route version received, in order.
  const std::vector<RouteVersionRecord>& routes() const { return routes_; }
  /// The record of route `version`, or nullptr when the run never had it.
  const RouteVersionRecord* knownRoute(std::uint32_t version) const;

  /// The threat picture told to the swarm (published) is now `version` (1, 2, ...).
  void setTold(std::uint32_t version) { told_ = version; }
  /// The newest threat picture told to the swarm (0: none yet).
  std::uint32_t told() const { return told_; }
  /// The route answers the newest picture told (or nothing is replanned): the agents may be told
  /// to fly it. False before the first route.
  bool routeCurrent() const;
  /// The picture route `version` was planned on (0: a route the run never had).
  std::uint32_t routePicture(std::uint32_t version) const;

  /// Comms direct: for each flying UAV, the flying UAVs within reach of it now (interest
  /// management: the world models who is in range; swarmnet/interest.hpp), ascending. Decided
  /// again at each call (a UAV lost within the tick is out). Then reach(id) is UAV id's list.
  void reachTick();
  /// UAV id's reach list of the last reachTick(), or nullptr when that was not at this tick or
  /// id does not fly.
  const std::vector<std::uint32_t>* reach(std::uint32_t id) const;

  /// A threat picture after the first was told to the swarm: a replan is asked for (the record's
  /// picture, reason, time and tick from it). The caller fills in how the swarm answered it.
  ReplanRecord& addReplan(const SwarmPicture& picture);
  std::vector<ReplanRecord>& replans() { return replans_; }
  const std::vector<ReplanRecord>& replans() const { return replans_; }

  /// The report: SimWorld's, with the end reason, the wall time, the current route, its versions,
  /// the replans and each lost or absent UAV's loss reason. What only a driver knows (faults, slots, comms, loss reasons) is its to add.
  RunReport report(const std::string& end_reason, double wall_time_s) const;
  /// What the pictures draw: threats (and their history over the mission time), target, starts,
  /// the current route with its Voronoi edges, and the routes flown before it.
  SceneGeometry scene(double mission_time_s) const;

 private:
  SimWorld sim_;
  Radio radio_;
  std::uint64_t radio_tick_ = UINT64_MAX; ///< the tick the radio last decided
  std::vector<Radio::Fix> tx_, silent_;
  std::optional<RouteData> route_;
  std::vector<RouteVersionRecord> routes_;
  std::vector<ReplanRecord> replans_;
  std::vector<std::string> loss_reason_; ///< [id - 1]
  std::uint32_t told_ = 0;
  double reach_radius_;                          ///< [m] interest::reach
  std::vector<std::vector<std::uint32_t>> reach_; ///< [id - 1] at reach_tick_
  std::uint64_t reach_tick_ = UINT64_MAX;
};

} // namespace swarmnet::world
