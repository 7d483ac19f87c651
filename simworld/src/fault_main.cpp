// swarm-fault: injects one fault at a given simulated time. It waits for the world's status to
// reach --at, tells the world (FaultEvent, so the report lists it), then sends --signal to --pid
// (or to the PID in --pid-file) if one is given. Used by scripts/run_swarm.sh --kill/--restart.
// --now tells the world at once (the launcher's word that an agent crashed: --kind crash);
// --no-event signals without telling the world (a crash staged by a test).
#include "swarmnet/convert.hpp"
#include "swarmnet/dds_cli.hpp"
#include "swarmnet/event_kinds.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/shutdown.hpp"
#include "swarmnet/topics.hpp"

#include <chrono>
#include <csignal>
#include <fstream>

namespace {

struct FaultOptions {
  double at = -1.0;          // [s] simulated time (< 0: not given)
  swarmnet::FaultKind kind = swarmnet::FaultKind::Kill;
  std::uint32_t uav = 0;
  long pid = 0;
  std::string pid_file;
  int signal = SIGKILL;
  double timeout = 300.0;    // [s] wall time to wait for the run to reach `at`
  bool now = false;          // tell the world at once, whatever the run's time
  bool no_event = false;     // signal only, tell nobody
  std::string detail;        // FaultEvent.detail
};

long readPid(const std::string& path) {
  std::ifstream in(path);
  long pid = 0;
  if (!(in >> pid) || pid <= 0) {
    throw std::runtime_error(path + ": no PID in the file");
  }
  return pid;
}

int run(const FaultOptions& o, const swarmnet::dds::DomainOptions& dds, swarmnet::ShutdownSignal& shutdown,
        spdlog::logger& log) {
  using namespace swarmnet;
  dds::Participant pp(dds);
  dds::SwarmTopics topics(pp, qos::kDefaultLease);
  dds::Reader<swarmnet_msg_SwarmStatus> r_status(pp, topics.status(), qos::status());
  dds::Writer<swarmnet_msg_FaultEvent> w_fault(pp, topics.fault(), qos::event());
  dds::ReadCondition c_status(r_status.get());
  dds::GuardCondition g_stop(pp);
  dds::WaitSet ws(pp);
  ws.attach(c_status.get(), 1);
  ws.attach(g_stop.get(), 2);
  const auto hook = shutdown.onSignal([&](int) {
    try {
      g_stop.set(true);
    } catch (...) {
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout);
  // --now: the newest status says the run's time, if one comes within a second (transient-local);
  // the event is written either way.
  const auto now_until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  double t = -1.0;
  bool finished = false;
  while ((o.now ? t < 0.0 && std::chrono::steady_clock::now() < now_until : t < o.at) && !finished && !shutdown.requested()) {
    if (std::chrono::steady_clock::now() > deadline) {
      log.error("the run did not reach t = {:.2f} s within {:.0f} s", o.at, o.timeout);
      return 1;
    }
    ws.wait(DDS_MSECS(100));
    r_status.take([&](const swarmnet_msg_SwarmStatus& s, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      if (s.phase == swarmnet_msg_RUN_RUNNING || o.now) {
        t = std::max(t, s.t);
      } else if (s.phase == swarmnet_msg_RUN_FINISHED) {
        finished = true;
      }
    });
  }
  if (shutdown.requested()) {
    return 130;
  }
  if (o.now) {
    t = std::max(t, 0.0);
  } else if (finished && t < o.at) {
    log.error("the run finished before t = {:.2f} s: no {} injected", o.at, toString(o.kind));
    return 1;
  }
  // The signal lands as soon as the run reaches --at: a lock-step world flies the paper's scenario at
  // about 80x real time, so the event's matching and acknowledgement first (milliseconds) let it fly
  // on by seconds of mission ("kill -9 of three agents": a kill due at 3 s landed at 5). The world
  // takes a killed agent for gone only when its lease runs out (1 s), long after the event below
  // has reached it. Only a killed world must have the event first: nobody would hear it after.
  const long pid = !o.pid_file.empty() ? readPid(o.pid_file) : o.pid;
  auto land = [&] {
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), o.signal) != 0) {
      log.error("kill -{} {} failed: {}", o.signal, pid, std::strerror(errno));
      return false;
    }
    return true;
  };
  const bool world_dies = o.kind == FaultKind::KillWorld;
  if (!world_dies && !land()) {
    return 1;
  }
  if (!o.no_event) {
    // The event must reach the world: write it once a reader (the world's) is matched, or its
    // transient-local copy would go with this process before the world matched it (wait_for_acks
    // returns at once with no reader).
    dds::check(dds_set_status_mask(w_fault.get(), DDS_PUBLICATION_MATCHED_STATUS), "dds_set_status_mask");
    ws.attach(w_fault.get(), 3);
    const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (w_fault.matchedReaders() == 0 && !shutdown.requested() && std::chrono::steady_clock::now() < match_deadline) {
      ws.wait(DDS_MSECS(100));
    }
    if (w_fault.matchedReaders() == 0) {
      log.warn("no reader of the fault events (is the world up?): the {} of UAV {} is told to nobody", toString(o.kind), o.uav);
    }
    swarmnet_msg_FaultEvent e{};
    std::string detail = o.detail;
    e.kind = toMsg(o.kind);
    e.detail = detail.data();
    e.uav_id = o.uav;
    e.t = t;
    e.wall_time_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    w_fault.write(e);
    dds_wait_for_acks(w_fault.get(), DDS_SECS(2)); // the world has it (before a killed world's end)
  }
  if (world_dies && !land()) {
    return 1;
  }
  log.info("{} UAV {} at t = {:.2f} s{}", toString(o.kind), o.uav, t, pid > 0 ? fmt::format(" (signal {} to PID {})", o.signal, pid) : "");
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown;
  return swarmnet::cli::guarded("swarm-fault", [&] {
    namespace po = boost::program_options;
    swarmnet::cli::CommonOptions common;
    const char* synopsis = "--at T|--now [--kind K] [--uav ID] [--detail S] [--pid P|--pid-file F] [--no-event] [--domain N]";
    FaultOptions o;
    std::string kind;
    po::options_description desc("swarm-fault options");
    desc.add_options()
        ("at", po::value<double>(&o.at), "[s] simulated time at which to inject")
        ("now", po::bool_switch(&o.now), "tell the world at once, whatever the run's time (instead of --at)")
        ("kind", po::value<std::string>(&kind)->default_value(toString(o.kind)),
         "what is injected: kill, restart, kill-planner, restart-planner, kill-world, pause, resume; "
         "crash: the launcher saw an agent die of its own signal (recorded in the report)")
        ("detail", po::value<std::string>(&o.detail)->default_value(""), "what else the report should say (a crash's signal name)")
        ("no-event", po::bool_switch(&o.no_event), "send the signal only: tell nobody (a crash staged by a test)")
        ("uav", po::value<std::uint32_t>(&o.uav)->default_value(0), "UAV concerned (0: none)")
        ("pid", po::value<long>(&o.pid), "process to signal")
        ("pid-file", po::value<std::string>(&o.pid_file), "file holding the PID of the process to signal (read at injection)")
        ("signal", po::value<int>(&o.signal)->default_value(SIGKILL), "signal number to send")
        ("timeout", po::value<double>(&o.timeout)->default_value(300.0), "[s] wall time to wait for the run to reach --at");
    swarmnet::cli::addCommonOptions(desc, common);
    if (const int rc = swarmnet::cli::parse("swarm-fault", synopsis,
                                            desc, argc, argv, common);
        rc >= 0) {
      return rc;
    }
    if (o.now == (o.at != -1.0)) {
      return swarmnet::cli::usageError("swarm-fault", synopsis, "give exactly one of --at T and --now");
    }
    if (o.now) {
      o.at = 0.0;
    }
    if (const auto k = swarmnet::parseFaultKind(kind)) {
      o.kind = *k;
    } else {
      return swarmnet::cli::usageError("swarm-fault", synopsis,
                                       "option '--kind' must be one of " + swarmnet::faultKindNames() + ", got '" + kind + "'");
    }
    if (!(o.at >= 0.0) || !(o.timeout > 0.0)) {
      return swarmnet::cli::usageError("swarm-fault", synopsis, "--at must be >= 0 and --timeout > 0");
    }
    if (o.detail.size() > 64) {
      return swarmnet::cli::usageError("swarm-fault", synopsis, "--detail: at most 64 characters");
    }
    auto log = swarmnet::makeLogger("fault", common.log_level);
    return run(o, common.dds, shutdown, *log);
  });
}
