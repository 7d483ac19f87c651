#include "harness.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <spawn.h>
#include <thread>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

namespace swarmnet::test {

DomainLease::DomainLease() {
  std::filesystem::create_directories("/tmp/swarmnet-domains");
  // Domains 20..99 only: a domain's ports (7400 + 250 d + 0..11 + 2 x participant index) then stay
  // below 32768, out of Linux's ephemeral range (32768..60999), where another process's ephemeral
  // socket can hold a port of the domain ("failed to bind to ANY:44150: address in use", seen on
  // domain 147 with the tests running two at a time).
  const int start = static_cast<int>(getpid() % 80);
  for (int i = 0; i < 80; ++i) {
    const int d = (start + i) % 80 + 20;
    const std::string path = "/tmp/swarmnet-domains/" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) {
      continue;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = d;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id in 20..99");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

void skipTest(const std::string& why) {
  std::fprintf(stdout, "SKIPPED: %s\n", why.c_str());
  std::fflush(stdout);
  std::exit(kSkipped);
}

std::string freshDir(const std::string& name) {
  const auto dir = std::filesystem::path(SWARMNET_BUILD_DIR) / "test-output" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

CommandResult run(const std::string& command_line) {
  CommandResult r;
  const std::string full = "cd '" SWARMNET_SOURCE_DIR "' && " + command_line + " 2>&1";
  FILE* p = ::popen(full.c_str(), "r");
  if (p == nullptr) {
    throw std::runtime_error("popen failed for: " + command_line);
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) {
    r.output.append(buf.data(), n);
  }
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

CommandResult runSwarm(const std::string& scenario, const std::string& out, int domain, const std::string& extra) {
  return run("scripts/run_swarm.sh '" + scenario + "' --out '" + out + "' --build-dir '" SWARMNET_BUILD_DIR
             "' --no-build --domain " + std::to_string(domain) + " " + extra);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot read " + path);
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json readJson(const std::string& path) { return nlohmann::json::parse(readFile(path)); }

Process::Process(const std::vector<std::string>& argv, const std::string& log_path, const std::vector<std::string>& env) {
  std::vector<char*> args;
  for (const auto& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    env_strings.emplace_back(*e);
  }
  env_strings.insert(env_strings.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (auto& e : env_strings) {
    envp.push_back(e.data());
  }
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &fa, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  pid_ = pid;
}

Process::~Process() {
  if (!reaped_ && pid_ > 0) {
    ::kill(-pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
  }
}

bool Process::running() {
  if (reaped_) {
    return false;
  }
  const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    return false;
  }
  return true;
}

int Process::wait(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (running()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20)); // polling a child's exit, not a stand-in for sync
  }
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
}

void Process::signal(int sig) {
  if (!reaped_) {
    ::kill(pid_, sig);
  }
}

bool waitForText(const std::string& path, const std::string& text, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find(text) != std::string::npos) {
      return true;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50)); // polling a log file for a condition
  }
}

std::vector<int> processesOnDomain(int domain) {
  std::vector<int> pids;
  DIR* d = ::opendir("/proc");
  if (d == nullptr) {
    return pids;
  }
  const std::string needle = std::string("--domain") + '\0' + std::to_string(domain) + '\0';
  while (dirent* e = ::readdir(d)) {
    const int pid = std::atoi(e->d_name);
    if (pid <= 0 || pid == getpid()) {
      continue;
    }
    std::ifstream in("/proc/" + std::string(e->d_name) + "/cmdline", std::ios::binary);
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find(needle) == std::string::npos) {
      continue;
    }
    // A zombie is already dead; only count processes that still run.
    std::ifstream st("/proc/" + std::string(e->d_name) + "/stat");
    std::string stat_line;
    std::getline(st, stat_line);
    const auto close = stat_line.rfind(')');
    if (close != std::string::npos && close + 2 < stat_line.size() && stat_line[close + 2] == 'Z') {
      continue;
    }
    pids.push_back(pid);
  }
  ::closedir(d);
  return pids;
}

std::vector<Disc> threatsOf(const std::string& scenario_path) {
  std::vector<Disc> out;
  const YAML::Node root = YAML::LoadFile(scenario_path);
  for (const auto& t : root["threats"]) {
    out.push_back(Disc{{t[0].as<double>(), t[1].as<double>()}, t[2].as<double>()});
  }
  return out;
}

} // namespace swarmnet::test
