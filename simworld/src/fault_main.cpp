// swarm-fault: injects one fault at a given simulated time. It waits for the world's status to
// reach --at, tells the world (FaultEvent, so the report lists it), then sends --signal to --pid
// (or to the PID in --pid-file) if one is given. Used by scripts/run_swarm.sh --kill/--restart.
#include "swarmnet/cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/shutdown.hpp"
#include "swarmnet/topics.hpp"

#include <chrono>
#include <csignal>
#include <fstream>

namespace {

struct FaultOptions {
  double at = 0.0;           // [s] simulated time
  std::string kind = "kill";
  std::uint32_t uav = 0;
  long pid = 0;
  std::string pid_file;
  int signal = SIGKILL;
  double timeout = 300.0;    // [s] wall time to wait for the run to reach `at`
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
  shutdown.onSignal([&](int) {
    try {
      g_stop.set(true);
    } catch (...) {
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout);
  double t = -1.0;
  bool finished = false;
  while (t < o.at && !finished && !shutdown.requested()) {
    if (std::chrono::steady_clock::now() > deadline) {
      log.error("the run did not reach t = {:.2f} s within {:.0f} s", o.at, o.timeout);
      return 1;
    }
    ws.wait(DDS_MSECS(100));
    r_status.take([&](const swarmnet_msg_SwarmStatus& s, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      if (s.phase == swarmnet_msg_RUN_RUNNING) {
        t = std::max(t, s.t);
      } else if (s.phase == swarmnet_msg_RUN_FINISHED) {
        finished = true;
      }
    });
  }
  if (shutdown.requested()) {
    return 130;
  }
  if (finished && t < o.at) {
    log.error("the run finished before t = {:.2f} s: no {} injected", o.at, o.kind);
    return 1;
  }
  swarmnet_msg_FaultEvent e{};
  std::string kind = o.kind;
  e.kind = kind.data();
  e.uav_id = o.uav;
  e.t = t;
  e.wall_time_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  w_fault.write(e);
  dds_wait_for_acks(w_fault.get(), DDS_SECS(2)); // the world has it before the fault lands
  const long pid = !o.pid_file.empty() ? readPid(o.pid_file) : o.pid;
  if (pid > 0) {
    if (::kill(static_cast<pid_t>(pid), o.signal) != 0) {
      log.error("kill -{} {} failed: {}", o.signal, pid, std::strerror(errno));
      return 1;
    }
  }
  log.info("{} UAV {} at t = {:.2f} s{}", o.kind, o.uav, t, pid > 0 ? fmt::format(" (signal {} to PID {})", o.signal, pid) : "");
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown;
  return swarmnet::cli::guarded("swarm-fault", [&] {
    namespace po = boost::program_options;
    swarmnet::cli::CommonOptions common;
    const char* synopsis = "--at T [--kind K] [--uav ID] [--pid P|--pid-file F] [--domain N]";
    FaultOptions o;
    po::options_description desc("swarm-fault options");
    desc.add_options()
        ("at", po::value<double>(&o.at)->required(), "[s] simulated time at which to inject")
        ("kind", po::value<std::string>(&o.kind)->default_value("kill"),
         "what is injected: kill, restart, kill-planner, restart-planner, kill-world (recorded in the report)")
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
    if (!(o.at >= 0.0) || !(o.timeout > 0.0)) {
      return swarmnet::cli::usageError("swarm-fault", synopsis, "--at must be >= 0 and --timeout > 0");
    }
    auto log = swarmnet::makeLogger("fault", common.log_level);
    return run(o, common.dds, shutdown, *log);
  });
}
