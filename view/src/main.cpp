// swarm-view: the swarm in a web browser. Joins the domain as a read-only monitor and serves the
// live page on 127.0.0.1:PORT; with --replay DIR serves a finished run's folder instead.
#include "swarmnet/dds_cli.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/shutdown.hpp"
#include "swarmnet/view/view_app.hpp"

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  swarmnet::ShutdownSignal shutdown;
  return swarmnet::cli::guarded("swarm-view", [&] {
    namespace po = boost::program_options;
    swarmnet::cli::CommonOptions common;
    swarmnet::view::ViewOptions opt;
    int port = 8080;
    int timeout_ms = 10000;
    po::options_description desc("swarm-view options");
    desc.add_options()
        ("port", po::value<int>(&port)->default_value(8080), "TCP port of the page (0: any free port; the URL is printed)")
        ("bind", po::value<std::string>(&opt.server.bind)->default_value("127.0.0.1"),
         "address to serve on (default loopback only; 0.0.0.0 serves every interface)")
        ("replay", po::value<std::string>(&opt.replay), "serve the finished run in this folder (report.json, trajectories.csv) instead of the bus")
        ("max-clients", po::value<std::size_t>(&opt.server.max_clients)->default_value(64), "connections served at once (more get 503)")
        ("io-timeout", po::value<int>(&timeout_ms)->default_value(10000),
         "[ms] a request must arrive, and a client must take what is sent, within this; else it is closed");
    swarmnet::cli::addCommonOptions(desc, common);
    const char* synopsis = "[--port N] [--bind ADDR] [--replay RUN_DIR] [--domain N]";
    if (const int rc = swarmnet::cli::parse("swarm-view", synopsis, desc, argc, argv, common); rc >= 0) {
      return rc;
    }
    auto usage = [&](const std::string& m) { return swarmnet::cli::usageError("swarm-view", synopsis, m); };
    if (port < 0 || port > 65535) {
      return usage("option '--port' must be 0..65535, got " + std::to_string(port));
    }
    if (timeout_ms < 100 || timeout_ms > 600000) {
      return usage("option '--io-timeout' must be 100..600000 [ms], got " + std::to_string(timeout_ms));
    }
    if (opt.server.max_clients < 1 || opt.server.max_clients > 10000) {
      return usage("option '--max-clients' must be 1..10000");
    }
    if (!opt.replay.empty() && !std::filesystem::is_directory(opt.replay)) {
      return usage("option '--replay': '" + opt.replay + "' is not a folder");
    }
    opt.server.port = static_cast<std::uint16_t>(port);
    opt.server.io_timeout = std::chrono::milliseconds(timeout_ms);
    opt.dds = common.dds;
    auto log = swarmnet::makeLogger("view", common.log_level);
    swarmnet::view::ViewApp app(opt, log);
    // On stdout, one line, flushed: scripts and tests read the URL from it.
    std::cout << "swarm-view: serving " << app.url() << (opt.replay.empty() ? "" : " (replay of " + opt.replay + ")") << std::endl;
    return app.run(shutdown);
  });
}
