// swarm-agent: one UAV of the swarm.
#include "swarmnet/agent/agent_app.hpp"
#include "swarmnet/cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/shutdown.hpp"

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown; // first: blocks SIGINT/SIGTERM before any thread starts
  return swarmnet::cli::guarded("swarm-agent", [&] {
    namespace po = boost::program_options;
    swarmnet::cli::CommonOptions common;
    const char* synopsis = "--id N|auto [--domain N]";
    swarmnet::agent::AgentOptions opt;
    std::string id_text;
    po::options_description desc("swarm-agent options");
    desc.add_options()
        ("id", po::value<std::string>(&id_text)->required(),
         "UAV id 1..N (slot N of the mission's start positions), or 'auto' for any free slot the world grants")
        ("lease", po::value<double>(&opt.lease_s)->default_value(1.0), "[s] liveliness lease of the agent's writers")
        ("persist", po::bool_switch(&opt.persist), "stay up after the run finishes and join the next run");
    swarmnet::cli::addCommonOptions(desc, common);
    if (const int rc = swarmnet::cli::parse("swarm-agent", synopsis, desc, argc, argv, common); rc >= 0) {
      return rc;
    }
    if (id_text != "auto") {
      std::size_t used = 0;
      unsigned long v = 0;
      try {
        v = std::stoul(id_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != id_text.size() || v == 0 || v > 100000) {
        return swarmnet::cli::usageError("swarm-agent", synopsis, std::string("option '--id' must be a UAV id >= 1 or 'auto', got '") + id_text + "'");
      }
      opt.id = static_cast<std::uint32_t>(v);
    }
    if (!(opt.lease_s > 0.0)) {
      return swarmnet::cli::usageError("swarm-agent", synopsis, "option '--lease' must be > 0");
    }
    opt.dds = common.dds;
    auto log = swarmnet::makeLogger(opt.id != 0 ? "agent-" + std::to_string(opt.id) : "agent-auto", common.log_level);
    swarmnet::agent::AgentApp app(opt, log);
    return app.run(shutdown);
  });
}
