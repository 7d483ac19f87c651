#pragma once
// swarm-view's glue: a read-only participant (a monitor, late-joiner safe: every topic it reads is
// transient-local) that feeds the view's model from the bus, and the web server beside it; or,
// with a replay folder, the server alone on the finished run.
#include "swarmnet/dds.hpp"
#include "swarmnet/shutdown.hpp"
#include "swarmnet/topics.hpp"
#include "swarmnet/view/http_server.hpp"
#include "swarmnet/view/run_view.hpp"

#include <spdlog/logger.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

namespace swarmnet::view {

struct ViewOptions {
  dds::DomainOptions dds;
  ServerOptions server;
  std::string replay; ///< a run folder: serve it instead of the bus
};

/// The fix of a world state as the page draws it (its status; what the safety filter did to the
/// command applied to reach it), or nullopt with `why` for a sample to drop: checkWorldState's
/// checks against the mission (uav_count, max_speed), and checkSafetyNote's (max_accel).
std::optional<UavFix> fixFromMsg(const swarmnet_msg_WorldUavState& s, std::uint32_t uav_count, double max_speed,
                                 double max_accel, std::string* why);

class ViewApp {
 public:
  /// Binds the server (throws naming the address) and, live, joins the domain.
  ViewApp(const ViewOptions& options, std::shared_ptr<spdlog::logger> log);
  ~ViewApp();
  /// The URL of the page.
  std::string url() const;
  /// Serves until SIGINT or SIGTERM. Returns the exit code (0).
  int run(ShutdownSignal& shutdown);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace swarmnet::view
