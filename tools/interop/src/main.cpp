// swarm-interop-fastdds: reads a swarmnet run with eProsima Fast DDS (not Cyclone) and writes every
// decoded sample of the mission, the route, the UAVs' states and the swarm status as JSON lines.
// Exits 0 once the swarm status says the run finished, 1 on --timeout, 2 on bad options.
#include "fastdds_reader.hpp"

#include <boost/program_options.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cmath>
#include <exception>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  swarmnet::interop::ReaderOptions o;
  std::string level = "info";
  po::options_description desc("options");
  desc.add_options()
      ("help,h", "print this help and exit")
      ("domain", po::value<std::uint32_t>(&o.domain)->required(), "DDS domain id of the run (0..232)")
      ("out", po::value<std::string>(&o.out)->required(), "file for the decoded samples, one JSON object a line")
      ("timeout", po::value<double>(&o.timeout_s)->default_value(o.timeout_s),
       "[s] give up (exit 1) when the run has not finished by then")
      ("log-level", po::value<std::string>(&level)->default_value(level),
       "trace, debug, info, warn, error, critical or off");
  const char* synopsis = "swarm-interop-fastdds --domain N --out FILE [--timeout S]";
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(desc).positional(po::positional_options_description()).run(), vm);
    if (vm.count("help") != 0) {
      std::cout << "usage: " << synopsis << "\n\n" << desc << "\n";
      return 0;
    }
    po::notify(vm);
    if (o.domain > 232) {
      throw po::error("option '--domain' must be 0..232, got " + std::to_string(o.domain));
    }
    if (!std::isfinite(o.timeout_s) || o.timeout_s <= 0.0) {
      throw po::error("option '--timeout' must be a number of seconds > 0");
    }
    const auto lvl = spdlog::level::from_str(level);
    if (lvl == spdlog::level::off && level != "off") {
      throw po::error("option '--log-level' must be trace, debug, info, warn, error, critical or off, got '" + level + "'");
    }
    auto log = spdlog::stderr_color_mt("swarm-interop-fastdds");
    log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
    log->set_level(lvl);
    try {
      return swarmnet::interop::readSwarm(o, *log);
    } catch (const std::exception& e) {
      log->critical("{}", e.what());
      return 3;
    }
  } catch (const po::error& e) {
    std::cerr << "swarm-interop-fastdds: error: " << e.what() << "\nusage: " << synopsis << "\n";
    return 2;
  }
}
