#pragma once
// SlotAuthority: the world as the one authority on which agent flies which UAV. No DDS: the glue
// (WorldApp) feeds it the agents' slot requests and the loss of their liveliness, writes its
// decisions as SlotGrant samples, and applies what it says to SimWorld.
//
// Rules (docs/architecture.md):
//   - an agent (its nonce) asks for a UAV id, or for 0: any free slot;
//   - an agent that holds a slot gets the same grant again, whatever it asks;
//   - an id held by another (live) agent is refused ("UAV id N is held by a live agent");
//   - before the start every unheld slot is free; once the run is on, a slot is free while its
//     UAV is Waiting or Absent (never flown: a late join) or Lost within the grace period
//     (SimWorld::reclaimable: the airframe is taken back); a UAV lost for longer is out of the
//     mission;
//   - id 0 gets the lowest never-flown free slot, else the lowest reclaimable one, else "no free
//     slot";
//   - a grant made while the run is on takes effect at the next tick boundary (takeJoins());
//   - nonce 0 is no agent (it marks a free slot): a request with it is a caller's error (the glue
//     drops such a sample first: checkSlotRequest).
// Every tenure (who held which UAV, from when to when) is kept for the report: tenures().
#include "swarmnet/world/sim_world.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::world {

class SlotAuthority {
 public:
  /// An agent's slot request (the SlotRequest sample).
  struct Request {
    std::uint64_t nonce = 0;        ///< the agent process
    std::uint32_t requested_id = 0; ///< 1..N; 0: any free slot
    std::uint32_t attempt = 0;      ///< how often it asked again after a refusal (not used to decide)
  };

  /// Why a request was refused (idl/Slot.idl SlotRefusal).
  enum class Refusal { None, UnknownId, Held, OutOfMission, NoneFree };

  /// The answer to a request (the SlotGrant sample to write).
  struct Decision {
    std::uint64_t nonce = 0;
    bool granted = false;
    std::uint32_t id = 0;     ///< the UAV granted (0 when refused)
    std::string reason;       ///< why refused (empty when granted)
    Refusal refusal = Refusal::None;
    bool repeat = false;      ///< granted: the agent held it already (the same answer again, nothing new)
    bool automatic = false;   ///< granted: the agent asked for any free slot (id 0)
  };

  /// One agent's hold on one UAV, from its grant to the loss of its holder: the report's record
  /// (report.json `slots`); its times are the caller's clock (`now` below).
  using Tenure = SlotRecord;

  /// The agent that held a slot is gone.
  struct Loss {
    std::uint32_t id = 0;     ///< the UAV it held (now free)
    bool was_flying = false;  ///< the run is on and the UAV flies: the glue marks it lost
  };

  /// `sim` is read (status, reclaimable, lost time), never changed; it must outlive this.
  explicit SlotAuthority(const SimWorld& sim);

  /// The run is on (from now on: grants are late joins or reclaims; see the rules above).
  void setRunning(bool running) { running_ = running; }
  bool running() const { return running_; }

  /// Decides on a request; a grant holds the slot for the nonce until holderLost(). `now`: the
  /// caller's clock [s], kept in the tenure. Throws std::invalid_argument for nonce 0.
  Decision request(const Request& r, double now = 0.0);

  /// The agent `nonce` is gone (its liveliness lost, or it left): the slot it held is free.
  /// nullopt: it held none.
  std::optional<Loss> holderLost(std::uint64_t nonce, double now = 0.0);

  /// Every tenure so far, in the order of the grants (a held slot's has released_s < 0).
  const std::vector<Tenure>& tenures() const { return tenures_; }

  /// The nonce of the agent holding UAV `id` (0: free).
  std::uint64_t holder(std::uint32_t id) const { return holder_.at(id - 1); }
  /// The UAV the agent `nonce` holds, if any.
  std::optional<std::uint32_t> slotOf(std::uint64_t nonce) const;

  /// The UAVs granted while the run was on and not yet joined, ascending; forgets them. The glue
  /// calls it at a tick boundary and reclaims (SimWorld::reclaim) or activates each.
  std::vector<std::uint32_t> takeJoins();

 private:
  /// Unheld and, once the run is on, never flown or reclaimable.
  bool available(std::uint32_t id) const;
  Decision refuse(std::uint64_t nonce, Refusal why, std::string reason) const;

  const SimWorld& sim_;
  bool running_ = false;
  std::vector<std::uint64_t> holder_;          ///< [id - 1] nonce of the holder (0: free)
  std::vector<char> join_pending_;             ///< [id - 1] granted while running: joins at the next tick
  std::map<std::uint64_t, std::uint32_t> slot_of_; ///< agent nonce -> UAV id it holds
  std::vector<Tenure> tenures_;
  std::vector<std::size_t> open_tenure_;       ///< [id - 1] index in tenures_ of the holder's tenure
};

} // namespace swarmnet::world
