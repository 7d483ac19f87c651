#pragma once
// What the integration tests share: a leased DDS domain, running commands, reading outputs,
// and finding processes left behind.
#include "swarmnet/geometry.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace swarmnet::test {

/// A DDS domain id no other test run on this machine holds (flock under /tmp/swarmnet-domains).
class DomainLease {
 public:
  DomainLease();
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int id() const { return id_; }

 private:
  int id_ = -1;
  int fd_ = -1;
};

/// The exit code CTest takes for "skipped" (SKIP_RETURN_CODE on every integration test).
constexpr int kSkipped = 77;
/// The test cannot run on this machine (a tool or a privilege it needs is missing): prints
/// "SKIPPED: why" and ends the test process with kSkipped, so CTest reports the test as skipped, not
/// passed. Call it before the test starts anything. (CTest runs one test case a process; run by hand,
/// the binary stops at the first test case that skips.)
[[noreturn]] void skipTest(const std::string& why);

/// A fresh, empty folder under the build tree's test-output/ for one test.
std::string freshDir(const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string output; ///< stdout and stderr together
};
/// Runs a shell command line from the source root; returns its exit code and output.
CommandResult run(const std::string& command_line);

/// scripts/run_swarm.sh with the test's build tree, no rebuild, the given domain and extra options.
CommandResult runSwarm(const std::string& scenario, const std::string& out, int domain, const std::string& extra = "");

nlohmann::json readJson(const std::string& path);
std::string readFile(const std::string& path);

/// A child process (argv[0] found on PATH or given as a path), stdout and stderr to `log_path`,
/// in a process group of its own. The destructor kills the group if it still runs: a failing test
/// leaves nothing behind.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::string& log_path,
          const std::vector<std::string>& env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  int pid() const { return pid_; }
  bool running();
  /// Waits up to `timeout_s` for the exit; returns the exit code (128 + signal), or -1 on timeout.
  int wait(double timeout_s);
  void signal(int sig);

 private:
  int pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
};

/// Waits up to `timeout_s` until `path` contains `text` (a log line a process writes); true if it did.
bool waitForText(const std::string& path, const std::string& text, double timeout_s);

/// PIDs of live processes whose command line has `--domain N` (processes of that run).
std::vector<int> processesOnDomain(int domain);

struct Disc {
  Vec2 center;
  double radius;
};
/// The threats of a scenario file, read independently of the project's loader.
std::vector<Disc> threatsOf(const std::string& scenario_path);

} // namespace swarmnet::test
