// The start-up storm (issue 23): 100 agent processes start at once on 2 cores (lock-step, a
// generated scenario, the agents at the launcher's nice level) while run_swarm.sh --storm kills 20
// random agents (kill -9) during the first seconds of the slot claims and starts each again at once.
// Passes when:
//   - no process died of a signal other than the storm's own kills (processes.json, storm.json);
//   - every UAV flew (arrived or still flying) or is reported lost or absent with its reason;
//   - no slot was held by two agents: the world's tenures of one UAV never overlap, and every grant
//     an agent logged is one of the world's tenures (agent nonce and UAV);
//   - the run ended with a report.
// SWARMNET_STORM_SEED picks the field and the storm's draw (default 1); bench/storm.sh repeats it.
#include "harness.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace swarmnet::test;
using nlohmann::json;

namespace {

int stormSeed() {
  const char* s = std::getenv("SWARMNET_STORM_SEED");
  return s != nullptr && *s != '\0' ? std::atoi(s) : 1;
}

/// (UAV, agent nonce as the logs write it) of every "UAV N granted by the world (run R) to agent X"
/// line in the run's agent logs (a restarted agent appends to its UAV's log).
std::set<std::pair<int, std::string>> loggedGrants(const std::string& logs) {
  std::set<std::pair<int, std::string>> out;
  const std::regex line(R"(UAV (\d+) granted by the world \(run 0x[0-9a-f]+\) to agent (0x[0-9a-f]{16}))");
  for (const auto& e : std::filesystem::directory_iterator(logs)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("agent-", 0) != 0) {
      continue;
    }
    std::ifstream in(e.path());
    for (std::string l; std::getline(in, l);) {
      std::smatch m;
      if (std::regex_search(l, m, line)) {
        out.emplace(std::stoi(m[1].str()), m[2].str());
      }
    }
  }
  return out;
}

} // namespace

TEST_CASE("start-up storm: 100 agent processes, 20 killed and restarted during the slot claims", "[integration][fault][storm]") {
  DomainLease domain;
  const int seed = stormSeed();
  const auto dir = freshDir("storm-" + std::to_string(seed));
  const auto generated = dir + "/gen.yaml";
  REQUIRE(run(SWARMNET_BUILD_DIR "/bin/swarm-scenario --seed " + std::to_string(seed) + " --uavs 100 --threats 10 --out " +
              generated).exit_code == 0);
  const auto out = dir + "/run";
  const auto rd = runSwarm(generated, out, domain.id(),
                           "--mode lockstep --storm 20:5:" + std::to_string(seed) + " --time-limit 240 --start-timeout 120");
  INFO(rd.output);
  CHECK(processesOnDomain(domain.id()).empty());

  // The storm happened: 20 distinct agents killed.
  const json storm = readJson(out + "/storm.json");
  REQUIRE(storm.size() == 20);
  std::set<int> storm_pids, storm_uavs;
  for (const auto& k : storm) {
    storm_pids.insert(k["pid"].get<int>());
    storm_uavs.insert(k["uav"].get<int>());
    CHECK(k["at_s"].get<double>() <= 5.0);
  }
  CHECK(storm_uavs.size() == 20);

  // No process died of a signal other than the storm's kills; the restarted agents are there too.
  const json procs = readJson(out + "/processes.json");
  std::map<int, int> agents_of_uav;
  for (const auto& p : procs) {
    INFO(p.dump());
    const std::string how = p["how"];
    CHECK(how.rfind("crashed", 0) != 0);
    if (!p["signal"].is_null()) {
      CHECK(storm_pids.count(p["pid"].get<int>()) == 1);
      CHECK(p["signal"] == "SIGKILL");
    }
    for (const auto& u : p["uavs"]) {
      ++agents_of_uav[u.get<int>()];
    }
  }
  for (const int u : storm_uavs) {
    CHECK(agents_of_uav[u] == 2); // the killed agent and the one started again
  }

  // The run ended with a report, and every UAV flew or is reported lost with its reason.
  const json r = readJson(out + "/report.json");
  CHECK(r["uav_count"] == 100);
  CHECK(r["end_reason"] != "wall time limit (240 s)");
  CHECK(r["collisions"] == 0);
  REQUIRE(r["uavs"].size() == 100);
  int flown = 0;
  for (const auto& u : r["uavs"]) {
    INFO(u.dump());
    const std::string status = u["status"];
    if (status == "arrived" || status == "active") {
      ++flown;
    } else {
      CHECK((status == "lost" || status == "absent"));
      CHECK(u["loss_reason"].is_string());
      CHECK_FALSE(u["loss_reason"].get<std::string>().empty());
    }
  }
  WARN("storm seed " << seed << ": " << flown << " of 100 UAVs flown, " << r["arrived_count"] << " arrived, end: " << r["end_reason"]);

  // No slot held by two agents: one UAV's tenures follow each other, and every grant an agent
  // believed it had is one the world made.
  std::map<int, std::vector<json>> tenures;
  std::set<std::pair<int, std::string>> world_grants;
  for (const auto& s : r["slots"]) {
    tenures[s["uav"].get<int>()].push_back(s);
    world_grants.emplace(s["uav"].get<int>(), s["agent"].get<std::string>());
  }
  for (const auto& [uav, list] : tenures) {
    INFO("UAV " << uav);
    for (std::size_t i = 0; i + 1 < list.size(); ++i) {
      REQUIRE_FALSE(list[i]["released_s"].is_null()); // released before the next grant
      CHECK(list[i]["released_s"].get<double>() <= list[i + 1]["granted_s"].get<double>());
    }
  }
  CHECK(tenures.size() == 100); // every UAV's slot was granted to some agent
  const auto logged = loggedGrants(out + "/logs");
  CHECK(logged.size() >= 100);
  for (const auto& g : logged) {
    INFO("agent " << g.second << " logged a grant of UAV " << g.first);
    CHECK(world_grants.count(g) == 1);
  }
}
