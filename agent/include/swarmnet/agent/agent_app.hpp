#pragma once
// AgentApp: the glue of swarm-agent for one UAV. Mission, route, the world's state of its UAV,
// the neighbours' states and the swarm status in; its own state and steering command out.
#include "swarmnet/dds.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/shutdown.hpp"

#include <cstdint>
#include <memory>

namespace swarmnet::agent {

/// Exit code of an agent the world refused a UAV slot (id held by a live agent, no free slot, ...).
constexpr int kRefused = 3;

struct AgentOptions {
  std::uint32_t id = 0;         ///< UAV id wanted, 1..N; 0: any free slot (--id auto)
  dds::DomainOptions dds;
  double lease_s = 1.0;         ///< [s] liveliness lease of the agent's writers
  bool persist = false;         ///< stay up after the run finishes and join the next one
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
