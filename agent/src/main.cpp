// swarm-agent: one UAV of the swarm (or several in one process with --ids).
#include "swarmnet/agent/agent_app.hpp"
#include "swarmnet/dds_cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/shutdown.hpp"

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown; // first: blocks SIGINT/SIGTERM before any thread starts
  swarmnet::cli::BusCommand cmd("swarm-agent", "--id N|auto | --ids LIST [--domain N]");
  swarmnet::agent::AgentOptions opt;
  std::string id_text;
  std::string ids_text;
  bool no_filter = false;
  namespace po = boost::program_options;
  cmd.options().add_options()
      ("id", po::value<std::string>(&id_text),
       "UAV id 1..N (slot N of the mission's start positions), or 'auto' for any free slot the world grants")
      ("ids", po::value<std::string>(&ids_text),
       "several UAVs in this one process, e.g. 1-100 or 1,3,5-9: each with its own slot, state writer and "
       "behaviour, sharing one DDS participant")
      ("lease", po::value<double>(&opt.lease_s)->default_value(1.0), "[s] liveliness lease of the agent's writers")
      ("cells", po::bool_switch(&opt.cells),
       "write this UAV's state in the DDS partition of its spatial cell and read the neighbours' from the 3 x 3 "
       "cells around it (default: every state in one partition)")
      ("no-filter", po::bool_switch(&no_filter),
       "take every neighbour state of the partitions read (default: a content filter drops the states of UAVs "
       "that cannot matter this tick)")
      ("persist", po::bool_switch(&opt.persist), "stay up after the run finishes and join the next run");
  return cmd.run(argc, argv, [&] {
    if (id_text.empty() == ids_text.empty()) {
      return cmd.usageError("give exactly one of '--id' and '--ids'");
    }
    if (!ids_text.empty()) {
      try {
        opt.ids = swarmnet::agent::parseIdList(ids_text);
      } catch (const std::invalid_argument& e) {
        return cmd.usageError(std::string("option '--ids': ") + e.what());
      }
    } else if (id_text != "auto") {
      std::size_t used = 0;
      unsigned long v = 0;
      try {
        v = std::stoul(id_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != id_text.size() || v == 0 || v > 100000) {
        return cmd.usageError(std::string("option '--id' must be a UAV id >= 1 or 'auto', got '") + id_text + "'");
      }
      opt.id = static_cast<std::uint32_t>(v);
    }
    if (!(opt.lease_s > 0.0)) {
      return cmd.usageError("option '--lease' must be > 0");
    }
    opt.filter = !no_filter;
    opt.dds = cmd.common.dds;
    std::string name = opt.id != 0 ? "agent-" + std::to_string(opt.id) : "agent-auto";
    if (!opt.ids.empty()) {
      name = opt.ids.size() == 1 ? "agent-" + std::to_string(opt.ids.front())
                                 : "agent-" + std::to_string(opt.ids.front()) + "-" + std::to_string(opt.ids.back());
    }
    auto log = swarmnet::makeLogger(name, cmd.common.log_level);
    swarmnet::agent::AgentApp app(opt, log);
    return app.run(shutdown);
  });
}
