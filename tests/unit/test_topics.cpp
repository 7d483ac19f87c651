// The one topic table (swarmnet/topics.def) against what is written elsewhere by hand: the roles'
// permissions (scripts/make_security.sh), the Fast DDS interop reader's topics, types and
// partitions, the topic tables of docs/architecture.md and docs/interop.md, and the partition
// names of interest.hpp. The topic traits (topics.hpp) are made from the table itself.
#include "swarmnet/interest.hpp"
#include "swarmnet/topic_table.hpp"

#include "read_text.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// A file of the tree, by its path from the source folder.
std::string readText(const std::string& relative) {
  return swarmnet::test::readText(std::string(SWARMNET_SOURCE_DIR) + "/" + relative);
}

std::set<std::string> words(const std::string& list) {
  std::istringstream in(list);
  std::set<std::string> out;
  for (std::string w; in >> w;) {
    out.insert(w);
  }
  return out;
}

const swarmnet::TopicRow* row(const std::string& name) {
  for (const auto& r : swarmnet::topicTable()) {
    if (name == r.name) {
      return &r;
    }
  }
  return nullptr;
}

/// The topics role `role` writes (pub) or reads, by the table.
std::set<std::string> byRole(const std::string& role, bool pub) {
  std::set<std::string> out;
  for (const auto& r : swarmnet::topicTable()) {
    if (words(pub ? r.writers : r.readers).count(role) != 0) {
      out.insert(r.name);
    }
  }
  return out;
}

} // namespace

TEST_CASE("the topic table: one row per topic, roles known, every topic written by someone", "[topics]") {
  const std::set<std::string> roles = {"world", "planner", "agent", "fault"};
  std::set<std::string> names, types;
  for (const auto& r : swarmnet::topicTable()) {
    INFO(r.name);
    CHECK(names.insert(r.name).second);
    CHECK(types.insert(r.idl_type).second);
    CHECK(std::string(r.name).rfind("swarmnet_", 0) == 0);
    CHECK_FALSE(words(r.writers).empty());
    for (const auto& w : words(r.writers)) {
      CHECK(roles.count(w) == 1);
    }
    for (const auto& w : words(r.readers)) {
      CHECK(roles.count(w) == 1);
    }
  }
  CHECK(names.size() == 12);
  // The partitions the table names are interest.hpp's.
  CHECK(std::string(row("swarmnet_world_state")->partition) == swarmnet::interest::kWorldPartition);
  CHECK(std::string(row("swarmnet_uav_state")->partition) == swarmnet::interest::kOnePartition);
  const std::string process = swarmnet::interest::processPartition(0x1234);
  CHECK(process.rfind("swarmnet.process.", 0) == 0);
  CHECK(std::string(row("swarmnet_slot_grant")->partition) == "swarmnet.process.<nonce>");
  CHECK(std::string(row("swarmnet_radio_frame")->partition) == "swarmnet.process.<nonce>");
}

TEST_CASE("scripts/make_security.sh grants each role exactly the topics the table gives it", "[topics][security]") {
  const std::string script = readText("scripts/make_security.sh");
  std::map<std::string, std::string> lists;
  const std::regex assignment(R"re((\w+)="([^"$]*)")re");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), assignment); it != std::sregex_iterator(); ++it) {
    lists[(*it)[1]] = (*it)[2];
  }
  for (const std::string role : {"world", "planner", "agent", "fault"}) {
    INFO(role);
    REQUIRE(lists.count(role + "_pub") == 1);
    REQUIRE(lists.count(role + "_sub") == 1);
    CHECK(words(lists[role + "_pub"]) == byRole(role, true));
    CHECK(words(lists[role + "_sub"]) == byRole(role, false));
  }
  // The monitor subscribes to everything: `all` is every topic of the table.
  REQUIRE(lists.count("all") == 1);
  std::set<std::string> every;
  for (const auto& r : swarmnet::topicTable()) {
    every.insert(r.name);
  }
  CHECK(words(lists["all"]) == every);
  CHECK(script.find(R"(permissions monitor "" "$all")") != std::string::npos);
}

TEST_CASE("the Fast DDS interop reader reads table topics with their types, in their partitions", "[topics][interop]") {
  const std::string src = readText("tools/interop/src/fastdds_reader.cpp");
  std::map<std::string, std::string> constants; // kMissionTopic -> "swarmnet_mission"
  const std::regex constant(R"re(constexpr const char\* (k\w+) = "([^"]+)";)re");
  for (auto it = std::sregex_iterator(src.begin(), src.end(), constant); it != std::sregex_iterator(); ++it) {
    constants[(*it)[1]] = (*it)[2];
  }
  const std::map<std::string, std::string> partition_of = {
      {"sub_plain", ""}, {"sub_states", constants["kStatesPartition"]}, {"sub_world", constants["kWorldPartition"]}};
  const std::regex reader(R"re(reader\((sub_\w+), (k\w+), fdds::TypeSupport\(new swarmnet::msg::(\w+)PubSubType)re");
  int readers = 0;
  for (auto it = std::sregex_iterator(src.begin(), src.end(), reader); it != std::sregex_iterator(); ++it) {
    const std::string sub = (*it)[1], topic = constants[(*it)[2]], type = (*it)[3];
    INFO(topic << " as " << type << " through " << sub);
    const auto* r = row(topic);
    REQUIRE(r != nullptr);
    CHECK(type == r->idl_type);
    REQUIRE(partition_of.count(sub) == 1);
    CHECK(partition_of.at(sub) == r->partition);
    ++readers;
  }
  CHECK(readers == 5); // mission, route, the agents' states, the world's states, the status
}

TEST_CASE("docs/architecture.md and docs/interop.md list the table's topics with their types and keys", "[topics][docs]") {
  // docs/architecture.md: "| `name` | `Type` | `key` or — | ...", every topic, in table order.
  const std::string arch = readText("docs/architecture.md");
  const std::regex arch_row(R"re(\n\| `(swarmnet_\w+)` \| `(\w+)` \| (?:`(\w+)`|—) \|)re");
  std::vector<std::string> order;
  for (auto it = std::sregex_iterator(arch.begin(), arch.end(), arch_row); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    INFO("architecture.md: " << name);
    const auto* r = row(name);
    REQUIRE(r != nullptr);
    CHECK((*it)[2] == r->idl_type);
    CHECK((*it)[3] == r->key);
    order.push_back(name);
  }
  std::vector<std::string> table_order;
  for (const auto& r : swarmnet::topicTable()) {
    table_order.push_back(r.name);
  }
  CHECK(order == table_order);

  // docs/interop.md: "| `name` (note), `name2` | `swarmnet::msg::Type`, `Type2` | `key` or — | ...".
  const std::string interop = readText("docs/interop.md");
  const std::regex interop_row(R"re(\n\| (`swarmnet_[^|]*)\| (`swarmnet::msg::[^|]*)\| ([^|]*)\|)re");
  const std::regex name_re(R"re(`(swarmnet_\w+)`)re"), type_re(R"re(`(?:swarmnet::msg::)?(\w+)`)re");
  std::set<std::string> listed;
  for (auto it = std::sregex_iterator(interop.begin(), interop.end(), interop_row); it != std::sregex_iterator(); ++it) {
    const std::string names_cell = (*it)[1], types_cell = (*it)[2], key_cell = (*it)[3];
    std::vector<std::string> names, types;
    for (auto n = std::sregex_iterator(names_cell.begin(), names_cell.end(), name_re); n != std::sregex_iterator(); ++n) {
      names.push_back((*n)[1]);
    }
    for (auto t = std::sregex_iterator(types_cell.begin(), types_cell.end(), type_re); t != std::sregex_iterator(); ++t) {
      types.push_back((*t)[1]);
    }
    INFO("interop.md: " << names_cell);
    REQUIRE(names.size() == types.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto* r = row(names[i]);
      REQUIRE(r != nullptr);
      CHECK(types[i] == r->idl_type);
      const std::string key = std::string(r->key).empty() ? "—" : "`" + std::string(r->key) + "`";
      CHECK(key_cell.find(key) != std::string::npos);
      listed.insert(names[i]);
    }
  }
  CHECK(listed.size() == swarmnet::topicTable().size()); // any vendor can read every topic
}
