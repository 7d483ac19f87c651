#pragma once
// AgentApp: the glue of swarm-agent for one UAV, or several sharing one participant (--ids).
// Mission, route, the world's state of its UAV, the neighbours' states and the swarm status in;
// its own state and steering command out. Each UAV has its own slot (nonce), state writer,
// readers and behaviour, exactly as it would in a process of its own.
#include "swarmnet/agent/id_list.hpp"
#include "swarmnet/dds.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/shutdown.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace swarmnet::agent {

/// Exit code of an agent the world refused a UAV slot (id held by a live agent, no free slot, ...).
constexpr int kRefused = 3;

struct AgentOptions {
  std::uint32_t id = 0;         ///< UAV id wanted, 1..N; 0: any free slot (--id auto)
  std::vector<std::uint32_t> ids; ///< several UAVs in this process (--ids); when set, `id` is unused
  dds::DomainOptions dds;
  double lease_s = 1.0;         ///< [s] liveliness lease of the agent's writers
  bool persist = false;
  /// UAV states in the DDS partition of the UAV's spatial cell, neighbours' read from the 3 x 3
  /// cells around (interest.hpp); false: every state in one partition (swarmnet.states).
  bool cells = false;
  /// Neighbours' states through a content filter around the UAV (interest::filterRadius): a far
  /// UAV's state never wakes this process.
  bool filter = true;         ///< stay up after the run finishes and join the next one
};

class AgentApp {
 public:
  AgentApp(AgentOptions options, std::shared_ptr<spdlog::logger> log);
  ~AgentApp();
  /// Flies until the run finishes (or for ever with `persist`) or a signal; returns the exit code.
  int run(ShutdownSignal& shutdown);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace swarmnet::agent
