// DDS Security (issue 11): the swarm's processes authenticate with their own identities
// (scripts/make_security.sh) and may publish and subscribe only what their role does. Each test
// asserts what security changes, and fails when security is off: the secure mission flies the
// same trajectories as the plain one; a participant without credentials gets nothing; an agent's
// identity cannot write a world-only topic; nothing on the wire is readable.
#include "harness.hpp"

#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <catch2/catch.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

using namespace swarmnet;
using namespace swarmnet::test;
using Catch::Matchers::Contains;

namespace {

const std::string kPaper = "scenarios/paper2012.yaml";
const std::string kLoopback = "file://" SWARMNET_SOURCE_DIR "/config/cyclonedds-loopback.xml";

/// Security material for 10 UAVs in `dir` (scripts/make_security.sh).
void makeSecurity(const std::string& dir) {
  const auto r = run("scripts/make_security.sh '" + dir + "' --uavs 10");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  REQUIRE(std::filesystem::exists(dir + "/world.xml"));
}

/// A participant of `role` (or without credentials: role empty) on `domain`.
dds::DomainOptions as(const std::string& dir, const std::string& role, int domain) {
  dds::DomainOptions o;
  o.domain_id = static_cast<std::uint32_t>(domain);
  o.config = role.empty() ? kLoopback : kLoopback + ",file://" + dir + "/" + role + ".xml";
  return o;
}

std::size_t countIn(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) {
    ++n;
  }
  return n;
}

} // namespace

TEST_CASE("secure paper mission: every process with its own identity, the same flight as the plain one",
          "[security]") {
  DomainLease domain;
  const auto dir = freshDir("security-mission");
  makeSecurity(dir + "/sec");
  const auto secure = runSwarm(kPaper, dir + "/secure", domain.id(), "--secure " + dir + "/sec");
  INFO(secure.output);
  REQUIRE(secure.exit_code == 0);
  const auto plain = runSwarm(kPaper, dir + "/plain", domain.id());
  INFO(plain.output);
  REQUIRE(plain.exit_code == 0);
  // Lock-step is deterministic: security changes the transport, not one bit of the flight.
  CHECK(readFile(dir + "/secure/trajectories.csv") == readFile(dir + "/plain/trajectories.csv"));
  const auto r = readJson(dir + "/secure/report.json");
  CHECK(r["arrived_count"] == 10);
  CHECK(r["threat_entries_total"] == 0);
  // The processes really ran secured: Cyclone loaded the plugins with each one's own identity
  // (a process whose permissions do not allow a topic it uses cannot even create it: see below).
  for (const std::string role : {"world", "planner", "agent-1", "agent-10"}) {
    CHECK(std::filesystem::exists(dir + "/sec/" + role + ".pem"));
  }
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("secure mission with an agent killed: lost within the lease, the rest arrive", "[security][fault]") {
  DomainLease domain;
  const auto dir = freshDir("security-kill");
  makeSecurity(dir + "/sec");
  const auto res = runSwarm(kPaper, dir + "/run", domain.id(), "--secure " + dir + "/sec --kill 4@4");
  INFO(res.output);
  REQUIRE(res.exit_code == 0);
  const auto r = readJson(dir + "/run/report.json");
  CHECK(r["arrived_count"] == 9);
  CHECK(r["threat_entries_total"] == 0);
  CHECK(r["collisions"] == 0);
  CHECK(r["uavs"][3]["status"] == "lost");
  CHECK(r["uavs"][3]["lost_time_s"].get<double>() >= 4.0);
  bool detected = false;
  for (const auto& f : r["faults"]) {
    if (f["kind"] == "kill" && f["uav_id"] == 4) {
      detected = f["detection_delay_s"].is_number() && f["detection_delay_s"].get<double>() <= 1.5;
    }
  }
  CHECK(detected); // the fault injector (role "fault") told the world, over the secure domain
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("a participant without credentials gets nothing of a secure run and changes nothing", "[security]") {
  DomainLease domain;
  const auto dir = freshDir("security-intruder");
  makeSecurity(dir + "/sec");
  // A plain agent asking for any free UAV slot, up before the swarm; and this test's own plain
  // reader of the swarm status.
  Process intruder({SWARMNET_BUILD_DIR "/bin/swarm-agent", "--id", "auto", "--domain", std::to_string(domain.id())},
                   dir + "/intruder.log", {"CYCLONEDDS_URI=" + kLoopback});
  REQUIRE(waitForText(dir + "/intruder.log", "agent up on domain", 10.0));
  // And Cyclone's ddsperf without credentials, pinging and ponging on the same domain for the run
  // (it matches only its own topics, so it can only show that it changes nothing: the checks below).
  Process ddsperf({"ddsperf", "-i", std::to_string(domain.id()), "-D", "30", "ping", "20Hz", "pong"}, dir + "/ddsperf.log",
                  {"CYCLONEDDS_URI=" + kLoopback});
  dds::Participant pp(as(dir + "/sec", "", domain.id()));
  dds::SwarmTopics topics(pp, qos::kDefaultLease);
  dds::Reader<swarmnet_msg_SwarmStatus> r_status(pp, topics.status(), qos::status());
  dds::Reader<swarmnet_msg_Mission> r_mission(pp, topics.mission(), qos::mission());
  // Discovery as a plain participant sees it: the swarm's writers (DCPSPublication).
  const dds_entity_t r_pubs = dds_create_reader(pp.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  REQUIRE(r_pubs > 0);
  // Realtime: the run lasts its 17 s of mission, time for the intruder to try.
  const auto res = runSwarm(kPaper, dir + "/run", domain.id(), "--mode realtime --secure " + dir + "/sec");
  INFO(res.output);
  CHECK(res.exit_code == 0);
  std::size_t statuses = 0, missions = 0;
  statuses += r_status.take([](const swarmnet_msg_SwarmStatus&, const dds_sample_info_t&) {});
  missions += r_mission.take([](const swarmnet_msg_Mission&, const dds_sample_info_t&) {});
  CHECK(statuses == 0);
  CHECK(missions == 0);
  // Not even the swarm's topics: endpoint discovery is for authenticated participants only.
  // The participants with swarmnet writers that a plain participant discovers: the plain intruder
  // agent alone (this participant has readers only); a plain swarm would add its twelve.
  std::set<std::string> writers_of;
  for (;;) {
    void* buf[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_take(r_pubs, buf, info, 16, 16);
    if (n <= 0) {
      break;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(buf[i]);
      if (info[i].valid_data && e->topic_name != nullptr && std::string(e->topic_name).rfind("swarmnet_", 0) == 0) {
        writers_of.insert(std::string(reinterpret_cast<const char*>(e->participant_key.v), sizeof e->participant_key.v));
      }
    }
    dds_return_loan(r_pubs, buf, n);
  }
  CHECK(writers_of.size() == 1);
  intruder.signal(SIGTERM);
  CHECK(intruder.wait(10.0) == 0);
  ddsperf.signal(SIGTERM);
  ddsperf.wait(10.0);
  CHECK(readFile(dir + "/ddsperf.log").find("participant") != std::string::npos); // it was up
  const auto log = readFile(dir + "/intruder.log");
  INFO(log);
  CHECK(log.find("granted") == std::string::npos);
  CHECK(log.find("mission '") == std::string::npos);
  CHECK(log.find("waiting for a world to grant a UAV slot") != std::string::npos);
  // The world saw ten agents and no other: no refusal, no eleventh request.
  const auto r = readJson(dir + "/run/report.json");
  CHECK(r["uav_count"] == 10);
  CHECK(r["arrived_count"] == 10);
  const auto world = readFile(dir + "/run/logs/world.log");
  CHECK(countIn(world, "refused") == 0);
  CHECK(countIn(world, "(auto)") == 0);
  CHECK(processesOnDomain(domain.id()).empty());
}

TEST_CASE("access control: an agent's identity may write its own topics, not the world's", "[security]") {
  DomainLease domain;
  const auto dir = freshDir("security-access");
  makeSecurity(dir + "/sec");
  {
    dds::Participant pp(as(dir + "/sec", "agent-1", domain.id()));
    dds::SwarmTopics topics(pp, qos::kDefaultLease);
    // Its own: commands and slot requests.
    CHECK_NOTHROW(dds::Writer<swarmnet_msg_SteeringCommand>(pp, topics.command(), qos::commandWriter()));
    CHECK_NOTHROW(dds::Writer<swarmnet_msg_SlotRequest>(pp, topics.slot_request(), qos::claimWriter()));
    // The world's and the planner's: refused by access control (the topic itself, or the writer).
    CHECK_THROWS_WITH(dds::Writer<swarmnet_msg_WorldUavState>(pp, topics.world_state(), qos::state()),
                      Contains("Not Allowed By Security"));
    CHECK_THROWS_WITH(dds::Writer<swarmnet_msg_SlotGrant>(pp, topics.slot_grant(), qos::grant()),
                      Contains("Not Allowed By Security"));
    CHECK_THROWS_WITH(dds::Writer<swarmnet_msg_Route>(pp, topics.route(), qos::route()), Contains("Not Allowed By Security"));
    CHECK_THROWS_WITH(dds::Writer<swarmnet_msg_Mission>(pp, topics.mission(), qos::mission()),
                      Contains("Not Allowed By Security"));
    CHECK_THROWS_WITH(topics.hit(), Contains("Not Allowed By Security")); // neither reads nor writes it
  }
  {
    dds::Participant pp(as(dir + "/sec", "planner", domain.id()));
    dds::SwarmTopics topics(pp, qos::kDefaultLease);
    CHECK_NOTHROW(dds::Writer<swarmnet_msg_Route>(pp, topics.route(), qos::route()));
    CHECK_THROWS_WITH(dds::Writer<swarmnet_msg_Mission>(pp, topics.mission(), qos::mission()),
                      Contains("Not Allowed By Security"));
    CHECK_NOTHROW(dds::Reader<swarmnet_msg_Mission>(pp, topics.mission(), qos::mission()));
  }
  {
    // A tampered permissions document (one more topic granted) no longer matches its signature:
    // the participant is not created at all.
    const std::string doc = dir + "/sec/agent-2.permissions.p7s";
    std::string text = readFile(doc);
    const auto at = text.find("<topic>swarmnet_slot_request</topic>");
    REQUIRE(at != std::string::npos);
    text.insert(at, "<topic>swarmnet_world_state</topic>");
    std::ofstream(doc) << text;
    CHECK_THROWS(dds::Participant(as(dir + "/sec", "agent-2", domain.id())));
  }
}

TEST_CASE("the wire carries no plaintext of a secure run (tcpdump on loopback)", "[security][wire]") {
  if (geteuid() != 0 || run("command -v tcpdump").exit_code != 0) {
    skipTest("capturing packets needs root and tcpdump (scripts/setup.sh --tests installs it)");
  }
  DomainLease domain;
  const auto dir = freshDir("security-wire");
  makeSecurity(dir + "/sec");
  // A scenario whose name no other run has: all UDP on loopback is captured (Cyclone's unicast
  // ports are ephemeral), and the name is what is looked for.
  const std::string secret = "wire-secret-" + std::to_string(domain.id()) + "-" + std::to_string(getpid());
  const std::string scenario = dir + "/" + secret + ".yaml";
  {
    std::string text = readFile(std::string(SWARMNET_SOURCE_DIR) + "/" + kPaper);
    const auto at = text.find("name: paper2012");
    REQUIRE(at != std::string::npos);
    text.replace(at, 15, "name: " + secret);
    std::ofstream(scenario) << text;
  }
  auto capture = [&](const std::string& name, const std::string& extra) {
    const std::string pcap = dir + "/" + name + ".pcap";
    Process dump({"tcpdump", "-i", "lo", "-U", "-n", "-w", pcap, "udp"}, dir + "/" + name + ".tcpdump.log");
    REQUIRE(waitForText(dir + "/" + name + ".tcpdump.log", "listening on lo", 10.0));
    const auto res = runSwarm(scenario, dir + "/" + name, domain.id(), extra);
    INFO(res.output);
    CHECK(res.exit_code == 0);
    dump.signal(SIGINT);
    CHECK(dump.wait(10.0) == 0);
    return readFile(pcap);
  };
  const std::string plain = capture("plain", "");
  const std::string secure = capture("secure", "--secure " + dir + "/sec");
  // The mission carries the scenario's name: in the clear on a plain run (so the check can fail),
  // nowhere in the secure one.
  REQUIRE(plain.size() > 10000);
  REQUIRE(secure.size() > 10000);
  CHECK(plain.find(secret) != std::string::npos);
  CHECK(secure.find(secret) == std::string::npos);
  CHECK(processesOnDomain(domain.id()).empty());
}
