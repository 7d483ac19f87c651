// Bad input through the real binaries and the launcher: every malformed scenario in tests/data/bad/
// (each is scenarios/paper2012.yaml with ONE defect) and every bad option gets a clear message
// naming the file, the key and the problem, exit code 2, and leaves no process behind.
#include "harness.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

using namespace swarmnet::test;

namespace {

const std::string kBin = std::string(SWARMNET_BUILD_DIR) + "/bin/";
const std::string kBadDir = "tests/data/bad/";
const std::string kPaper = "scenarios/paper2012.yaml";

struct BadScenario {
  std::string file;    ///< under tests/data/bad/
  std::string message; ///< what must follow "<path>" in the error: ":LINE: key 'K': problem" or ": ..."
};

// The exact message of each fixture, after its path. Line numbers are those of the fixture files.
const std::vector<BadScenario> kBadScenarios = {
    {"missing_dt.yaml", ":6: key 'world.dt': missing"},
    {"wrong_type_dt.yaml", ":6: key 'world.dt': expected a number, got 'fast'"},
    {"wrong_type_threat.yaml", ":12: key 'threats[1]': expected [x, y, radius]"},
    {"negative_radius.yaml", ": key 'threats[4][2]': must be a finite number > 0, got -10"},
    {"nan_target.yaml", ":21: key 'target[0]': must be a finite number, got '.nan'"},
    {"nan_weight.yaml", ":49: key 'behavior.weights.path': must be a finite number, got '.NaN'"},
    {"inf_duration.yaml", ":7: key 'world.duration': must be a finite number, got '.inf'"},
    {"neg_inf_uav.yaml", ":26: key 'uavs[3][1]': must be a finite number, got '-.inf'"},
    {"no_uavs.yaml", ": key 'uavs': no UAVs: the list must hold at least one [x, y] start position"},
    {"missing_uavs.yaml", ":3: key 'uavs': missing"},
    {"duplicate_start.yaml", ": key 'uavs[9]': duplicate start point: same as uavs[1] (UAV 2)"},
    {"target_in_threat.yaml", ": key 'target': lies inside threat 10 (threats[9])"},
    {"bad_point.yaml", ":25: key 'uavs[2]': expected a point [x, y]"},
    {"unknown_key.yaml",
     ":8: key 'world.colision_radius': unknown key (allowed: collision_radius, dt, duration, target_radius)"},
    {"duplicate_key.yaml", ":7: key 'world.dt': given more than once"},
    {"nonscalar_key.yaml", ":6: key 'world': expected a plain key name, got a list as a key"},
    {"planner_k_range.yaml", ": key 'planner.k': must lie in [0, 1], got 2"},
    {"planner_length_scale.yaml", ":37: key 'planner.length_scale': must be a finite number > 0 [m] (leave the key out for the mean threat radius), got -12.5"},
    {"planner_replan.yaml", ":38: key 'planner.replan': expected true or false, got 'sometimes'"},
    {"bad_cost.yaml", ":35: key 'planner.cost': expected 'paper' or 'safe', got 'cheap'"},
    {"unbalanced_brackets.yaml", ":14: not valid YAML: illegal block entry"},
    {"binary.yaml", ":1: not valid YAML"},
    {"not_yaml_csv.yaml", ":1: expected a mapping with keys world, threats, target, uavs at the top level"},
    {"empty.yaml", ": empty file: expected a mapping with keys world, threats, target, uavs"},
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// A command of the project's binaries, bounded in time: a wrongly accepted option must not hang the test.
CommandResult runBounded(const std::string& command_line, int seconds = 30) {
  return run("timeout -k 5 " + std::to_string(seconds) + " " + command_line);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct BadOption {
  std::string args;                  ///< after the program name
  std::vector<std::string> expected; ///< substrings of the output, all required
  bool usage = false;                ///< the output must carry the "usage: PROGRAM" line
};

void checkBadOptions(const std::string& program, const std::vector<BadOption>& cases) {
  for (const auto& c : cases) {
    const auto res = runBounded(kBin + program + " " + c.args);
    INFO(program << " " << c.args << "\n--- output ---\n" << res.output);
    CHECK(res.exit_code == 2);
    CHECK(contains(res.output, program + ": error: "));
    for (const auto& e : c.expected) {
      CHECK(contains(res.output, e));
    }
    if (c.usage) {
      CHECK(contains(res.output, "usage: " + program + " "));
      CHECK(contains(res.output, program + " --help lists the options"));
    }
  }
}

} // namespace

TEST_CASE("bad input: every fixture in tests/data/bad is listed here and the good scenario passes", "[bad][scenario]") {
  std::set<std::string> listed;
  for (const auto& b : kBadScenarios) {
    listed.insert(b.file);
  }
  CHECK(listed.size() == kBadScenarios.size());
  std::set<std::string> on_disk;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SWARMNET_SOURCE_DIR) + "/" + kBadDir)) {
    on_disk.insert(e.path().filename().string());
  }
  CHECK(on_disk == listed); // no fixture goes untested, none is missing
  // The control: the scenario every fixture derives from is fine, so each failure is its one defect.
  const auto res = runBounded(kBin + "swarm-world --check --scenario " + kPaper);
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  CHECK(contains(res.output, "10\n"));
  CHECK_FALSE(contains(res.output, "error"));
}

TEST_CASE("bad input: swarm-world --check rejects each bad scenario naming file and key and problem", "[bad][scenario]") {
  for (const auto& b : kBadScenarios) {
    const std::string path = kBadDir + b.file;
    const auto res = runBounded(kBin + "swarm-world --check --scenario " + quoted(path));
    INFO(path << "\n--- output ---\n" << res.output);
    CHECK(res.exit_code == 2);
    CHECK(contains(res.output, "swarm-world: error: " + path + b.message));
    CHECK_FALSE(contains(res.output, "usage:")); // a bad file is not a bad option
  }
}

TEST_CASE("bad input: swarm-planner --plan-only rejects each bad scenario with the same message", "[bad][scenario]") {
  for (const auto& b : kBadScenarios) {
    const std::string path = kBadDir + b.file;
    const auto res = runBounded(kBin + "swarm-planner --plan-only --scenario " + quoted(path));
    INFO(path << "\n--- output ---\n" << res.output);
    CHECK(res.exit_code == 2);
    CHECK(contains(res.output, "swarm-planner: error: " + path + b.message));
    CHECK_FALSE(contains(res.output, "\"waypoints\"")); // no route printed
  }
}

TEST_CASE("bad input: run_swarm.sh rejects each bad scenario and starts nothing and leaves no process", "[bad][launcher]") {
  DomainLease domain;
  for (const auto& b : kBadScenarios) {
    const std::string path = kBadDir + b.file;
    const auto out = freshDir("bad-input-" + b.file.substr(0, b.file.find('.')));
    const auto res = runSwarm(path, out, domain.id());
    INFO(path << " on domain " << domain.id() << "\n--- output ---\n" << res.output);
    CHECK(res.exit_code == 2);
    CHECK(contains(res.output, "swarm-world: error: " + path + b.message));
    // Rejected at the check, before any process started: no world log, no report, no survivor.
    CHECK_FALSE(contains(res.output, "swarm: " + path + ","));
    CHECK_FALSE(std::filesystem::exists(out + "/logs/world.log"));
    CHECK_FALSE(std::filesystem::exists(out + "/report.json"));
    CHECK(processesOnDomain(domain.id()).empty());
  }
}

TEST_CASE("bad options: swarm-world gives a clear error and exit code 2", "[bad][options]") {
  DomainLease domain;
  const std::string d = " --domain " + std::to_string(domain.id());
  const std::string s = " --scenario " + kPaper;
  checkBadOptions("swarm-world",
                  {
                      {"--check --bogus" + s + d, {"unrecognised option '--bogus'"}, true},
                      {"--check" + d, {"the option '--scenario' is required but missing"}, true},
                      {"--check" + s + " --domain 999", {"option '--domain' must be 0..232, got 999"}, true},
                      {"--check" + s + " --domain abc", {"the argument ('abc') for option '--domain' is invalid"}, true},
                      {"--check" + s + d + " --start-timeout abc", {"option '--start-timeout' is invalid"}, true},
                      {"--check" + s + d + " --mode sideways", {"option '--mode' must be lockstep or realtime, got 'sideways'"}},
                      {"--check" + s + d + " --log-level loud", {"option '--log-level' must be", "got 'loud'"}},
                      {"--check" + s + d + " --start-timeout 0", {"--start-timeout, --lease and --progress must be > 0"}},
                      {"--check --scenario tests/data/no-such-file.yaml" + d,
                       {"tests/data/no-such-file.yaml: cannot open the scenario file"}},
                  });
  CHECK(processesOnDomain(domain.id()).empty());
  const auto help = runBounded(kBin + "swarm-world --help");
  CHECK(help.exit_code == 0);
  CHECK(contains(help.output, "usage: swarm-world --scenario FILE"));
}

TEST_CASE("bad options: swarm-planner gives a clear error and exit code 2", "[bad][options]") {
  DomainLease domain;
  const std::string d = " --domain " + std::to_string(domain.id());
  const std::string p = "--plan-only --scenario " + kPaper;
  checkBadOptions("swarm-planner",
                  {
                      {p + " --bogus", {"unrecognised option '--bogus'"}, true},
                      {p + " --domain 999", {"option '--domain' must be 0..232, got 999"}, true},
                      {p + " --k abc", {"the argument ('abc') for option '--k' is invalid"}, true},
                      {"--plan-only" + d, {"--plan-only needs --scenario FILE"}},
                      {p + " --k 2", {"option '--k' must lie in [0, 1]"}},
                      {p + " --k -0.5", {"option '--k' must lie in [0, 1]"}},
                      {p + " --k -1", {"option '--k' must lie in [0, 1]"}},
                      {p + " --cost cheap", {"option '--cost' must be paper or safe, got 'cheap'"}},
                      {p + " --length-scale -1", {"option '--length-scale' must be a finite number > 0"}},
                      {p + " --length-scale 0", {"option '--length-scale' must be a finite number > 0"}},
                      {p + " --length-scale nan", {"option '--length-scale' must be a finite number > 0"}},
                      {p + " --cutoff-tolerance 0", {"option '--cutoff-tolerance' must lie in (0, 1]"}},
                      {"--sweep-k --scenario " + kPaper + " --steps 0", {"option '--steps' must be >= 1, got 0"}},
                      {"--sweep-k" + d, {"--sweep-k needs --scenario FILE"}},
                      {p + " --sweep-k", {"give one of --plan-only and --sweep-k"}},
                      {"--scenario " + kPaper + d, {"--scenario goes with --plan-only"}},
                      // Over DDS (no --plan-only) the logger is made first, so the bad level stops it before DDS.
                      {"--log-level loud" + d, {"option '--log-level' must be", "got 'loud'"}},
                  });
  CHECK(processesOnDomain(domain.id()).empty());
  const auto help = runBounded(kBin + "swarm-planner --help");
  CHECK(help.exit_code == 0);
  CHECK(contains(help.output, "usage: swarm-planner "));
}

TEST_CASE("bad options: swarm-agent gives a clear error and exit code 2", "[bad][options]") {
  DomainLease domain;
  const std::string d = " --domain " + std::to_string(domain.id());
  checkBadOptions("swarm-agent",
                  {
                      {"--id 1 --bogus" + d, {"unrecognised option '--bogus'"}, true},
                      {d.substr(1), {"give exactly one of '--id' and '--ids'"}, true},
                      {"--id 1 --ids 2-3" + d, {"give exactly one of '--id' and '--ids'"}, true},
                      {"--ids 3-1" + d, {"option '--ids': range '3-1' in '3-1' runs backwards"}},
                      {"--ids 1,1" + d, {"option '--ids': UAV 1 is named twice in '1,1'"}},
                      {"--id 1 --domain 999", {"option '--domain' must be 0..232, got 999"}, true},
                      {"--id 0" + d, {"option '--id' must be a UAV id >= 1 or 'auto', got '0'"}},
                      {"--id abc" + d, {"option '--id' must be a UAV id >= 1 or 'auto', got 'abc'"}},
                      {"--id -1" + d, {"option '--id' must be a UAV id >= 1 or 'auto', got '-1'"}},
                      {"--id 3x" + d, {"option '--id' must be a UAV id >= 1 or 'auto', got '3x'"}},
                      {"--id 1 --lease 0" + d, {"option '--lease' must be > 0"}},
                      {"--id 1 --log-level loud" + d, {"option '--log-level' must be", "got 'loud'"}},
                  });
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("bad options: swarm-fault gives a clear error and exit code 2", "[bad][options]") {
  DomainLease domain;
  const std::string d = " --domain " + std::to_string(domain.id());
  // The kinds are a closed list (idl/FaultEvent.idl): a kind the world does not know is refused
  // before anything is injected, with the kinds it does know.
  const std::string kinds = "kill, restart, kill-planner, restart-planner, kill-world, pause, resume, crash";
  checkBadOptions("swarm-fault",
                  {
                      {"--now --kind nonsense" + d, {"option '--kind' must be one of " + kinds + ", got 'nonsense'"}, true},
                      {"--at 1 --kind KILL" + d, {"option '--kind' must be one of " + kinds + ", got 'KILL'"}, true},
                      {"--now --kind ''" + d, {"option '--kind' must be one of " + kinds + ", got ''"}, true},
                  });
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("bad options: run_swarm.sh gives a clear error and exit code 2 and leaves no process", "[bad][launcher]") {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  const std::string base = "scripts/run_swarm.sh --no-build --build-dir '" SWARMNET_BUILD_DIR "' --out '" +
                           freshDir("bad-options-launcher") + "'";
  const std::vector<BadOption> cases = {
      {kPaper + " --domain " + d + " --bogus", {"run_swarm.sh: error: unknown option '--bogus'", "usage: scripts/run_swarm.sh"}},
      {"--domain " + d, {"run_swarm.sh: error: no scenario given", "usage: scripts/run_swarm.sh"}},
      {"tests/data/no-such-file.yaml --domain " + d, {"tests/data/no-such-file.yaml: no such scenario file"}},
      {kPaper + " --domain 999", {"--domain must be 0..232, got '999'"}},
      {kPaper + " --domain " + d + " --mode sideways", {"--mode must be lockstep or realtime, got 'sideways'"}},
      {kPaper + " --domain " + d + " --cost cheap", {"--cost must be safe or paper, got 'cheap'"}},
      // An option without its value (at the end, or followed by another option): a usage error.
      {kPaper + " --domain " + d + " --grace", {"run_swarm.sh: error: --grace needs seconds", "usage: scripts/run_swarm.sh"}},
      {kPaper + " --domain " + d + " --kill --no-planner", {"run_swarm.sh: error: --kill needs WHO@T"}},
      // Not checked by the script itself: the world is started and refuses the level; nothing may survive it.
      {kPaper + " --domain " + d + " --log-level loud", {"run_swarm.sh: error: --log-level must be", "'loud'"}},
  };
  for (const auto& c : cases) {
    const auto res = runBounded(base + " " + c.args, 120);
    INFO("run_swarm.sh " << c.args << "\n--- output ---\n" << res.output);
    CHECK(res.exit_code == 2);
    for (const auto& e : c.expected) {
      CHECK(contains(res.output, e));
    }
    CHECK_FALSE(contains(res.output, "mission succeeded"));
    CHECK(processesOnDomain(domain.id()).empty());
  }
}

// Gaps found while writing these tests, in code this test does not own (common/include/swarmnet/cli.hpp
// and the main.cpp files); they were fixed, and this keeps them fixed.
TEST_CASE("bad options: a usage line on every bad option, stray arguments and the plan-only log level",
          "[bad][options]") {
  DomainLease domain;
  const std::string d = " --domain " + std::to_string(domain.id());
  // Options rejected by the programs' own checks print an error but no usage line.
  const std::vector<std::pair<std::string, std::string>> semantic = {
      {"swarm-world", "--check --scenario " + kPaper + d + " --mode sideways"},
      {"swarm-world", "--check --scenario " + kPaper + d + " --log-level loud"},
      {"swarm-planner", "--plan-only --scenario " + kPaper + " --cost cheap"},
      {"swarm-planner", "--plan-only --scenario " + kPaper + " --k 2"},
      {"swarm-planner", "--plan-only" + d},
      {"swarm-agent", "--id 0" + d},
      {"swarm-agent", "--id abc" + d},
  };
  for (const auto& [program, args] : semantic) {
    const auto res = runBounded(kBin + program + " " + args);
    INFO(program << " " << args << "\n--- output ---\n" << res.output);
    CHECK(res.exit_code == 2);
    CHECK(contains(res.output, "usage: " + program + " "));
  }
  {
    // A stray positional argument is silently ignored (boost::program_options without positional options).
    const auto res = runBounded(kBin + "swarm-world --check --scenario " + kPaper + " stray" + d);
    INFO(res.output);
    CHECK(res.exit_code == 2);
  }
  {
    // --plan-only never makes a logger, so a bad --log-level goes unnoticed there.
    const auto res = runBounded(kBin + "swarm-planner --plan-only --scenario " + kPaper + " --log-level loud");
    INFO(res.output);
    CHECK(res.exit_code == 2);
  }
  CHECK(processesOnDomain(domain.id()).empty());
}
