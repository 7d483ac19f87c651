#pragma once
// Interest management: which UAVs can matter to a UAV in one tick, and the spatial cells whose DDS
// partitions carry the UAVs' states so that a UAV's state reaches only the agents near it. No DDS.
//
// Reach. Behaviours use only neighbours closer than the sense radius r. The world tells each UAV,
// with its state of tick k, the UAVs within the reach R = r + 2 v_max dt of it at tick k (a
// superset of those within r, with the margin the issue asks for: two UAVs closing at full speed
// for a tick). In lock-step an agent waits for exactly those states, so the neighbours it computes
// with are the same as if it had heard everyone (the behaviours drop the ones beyond r).
//
// Cells. The plane is cut into square cells of side s = 1.5 R. A UAV writes its state into the
// partition of its cell and reads the 3 x 3 cells around it. Its cell changes only once it is more
// than h = 0.2 R outside it (hysteresis: no thrashing on a boundary). Two UAVs within R of each
// other are then always in adjacent (or the same) cells: were their cells two apart, their
// distance along that axis would be at least s - 2h = 1.1 R > R.
#include "swarmnet/geometry.hpp"
#include "swarmnet/scenario.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::interest {

/// [m] R = r + 2 v_max dt: how far another UAV can be at tick k and still be within r at k + 1.
double reach(const BehaviorParams& b, double dt);

/// [m] the perfect radio's range (comms radio): the sense radius r, widened by 1e-9 r against
/// rounding. The behaviours use the neighbours strictly within r of the fixes of tick k, and the
/// world hands each UAV its frame of tick k with its neighbours' fixes of that same tick, so no
/// margin for motion is needed (R is for an agent that knows only its own state of k - 1: the
/// content filters and cells of comms direct). Every UAV the behaviours use is heard.
double hearingRange(const BehaviorParams& b);

/// [m] the radius of an agent's content filter on its neighbours' states: R + 2 v_max dt around its
/// newest own position. In lock-step a neighbour's state of tick k can arrive while the agent
/// knows its own position of tick k - 1 only (it moved at most v_max dt since); a UAV within R at
/// tick k is then within R + v_max dt of it, so the filter never drops a state the tick waits for.
double filterRadius(const BehaviorParams& b, double dt);

/// [m] the safety filter's reach (issue 24; 0 with behavior.safety false): beyond it no
/// neighbour's constraint can bind, whatever the two UAVs do. The pair's half-plane (agent::
/// SafetyFilter) holds for every |u| <= a_max once its slack s = d - D (D = collision_radius +
/// safety_uav_margin) satisfies gamma s + (1 - gamma) w^2 / (4 a) >= R0 for the fastest closing
/// w = 2 v_max, R0 = ((2 v_max + 2 (a_max + a) dt)^2 - 4 a^2 dt^2) / (4 a), a = a_max cos(pi / 16)
/// the filter's braking (its 16-gon's inradius). Plus D, and what a stale state can hide:
/// 2 v_max (radio.latency_ticks + radio.hold_ticks) dt. docs/method.md, "The safety filter".
double safetyReach(const Scenario& s);
/// The same for pairs that close at most at `closing` [m/s] (|v_i - v_j| bounds it; clamped to
/// [0, 2 v_max]): w = closing in R0 and in the gamma term, so safetyReach(s) = safetyReach(s, 2 v_max).
/// The bound grows with `closing`: the world's radio searches a swarm that flies together only
/// this far (world::Run, Radio::setRelevance).
double safetyReach(const Scenario& s, double closing);

/// [m] how far a UAV must hear its neighbours: the sense radius r, or the safety reach when larger.
/// The behaviours use only those within r (so more neighbours change nothing there); the filter
/// needs every one within safetyReach().
double neighbourRange(const Scenario& s);

/// reach(), hearingRange() and filterRadius() with neighbourRange(s) in place of r: what the world's
/// radio, the reach lists, the cells and the content filters use.
double reach(const Scenario& s);
double hearingRange(const Scenario& s);
double filterRadius(const Scenario& s);

/// True when a UAV at `other` is within `radius` of one at `self` (the content filter's test).
inline bool mayMatter(const Vec2& self, const Vec2& other, double radius) {
  return (other - self).squaredNorm() <= radius * radius;
}

/// [m] side of a cell for reach R (1.5 R).
double cellSize(double reach);

struct Cell {
  std::int64_t x = 0;
  std::int64_t y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

/// The DDS partition of a cell's UAV states: "swarmnet.cell.<x>.<y>".
std::string cellPartition(const Cell& c);
/// The DDS partition of the world's states of the UAVs: one writer, batched, each agent process
/// reading its own UAVs' states through a content filter on the id.
inline const char* kWorldPartition = "swarmnet.world";
/// The DDS partition of one agent process (its SlotRequest's process_nonce): what the world writes
/// to that process alone, its UAVs' radio frames (idl/RadioFrame.idl) and its slot grants
/// (idl/Slot.idl): "swarmnet.process.<nonce as 16 lower-case hex digits>".
std::string processPartition(std::uint64_t process_nonce);
/// The DDS partition of the status that ends a run, a copy of the last swarm status, for the
/// readers that need no other (the planner). The world writes a status every tick in the default
/// partition for monitors; without this partition the planner would receive each of them (a content
/// filter drops them only after they arrived: a packet and a wake-up a tick).
inline const char* kRunEndPartition = "swarmnet.run_end";
/// The one partition of every UAV state when cells are off.
inline const char* kOnePartition = "swarmnet.states";

/// One UAV's cell, with hysteresis.
class CellTracker {
 public:
  /// Cells for reach R [m] (> 0, finite; std::invalid_argument otherwise).
  explicit CellTracker(double reach);
  /// The UAV is at p (finite): keeps the cell while p is within it widened by h on every side, else
  /// takes p's cell. True when the cell changed (and at the first position).
  bool update(const Vec2& p);
  /// The current cell (nullopt before the first update).
  const std::optional<Cell>& cell() const { return cell_; }
  /// The cell's partition and those of the 8 around it (empty before the first update).
  std::vector<std::string> neighbourhood() const;
  double size() const { return size_; }
  double hysteresis() const { return h_; }
  /// The cell of p without hysteresis.
  Cell cellOf(const Vec2& p) const;

 private:
  double size_;
  double h_;
  std::optional<Cell> cell_;
};

} // namespace swarmnet::interest
