#pragma once
// The options every process on the bus shares (the DDS domain and configuration, and the log
// level), on top of swarmnet/cli.hpp.
#include "swarmnet/cli.hpp"
#include "swarmnet/dds.hpp"

#include <string>
#include <utility>

namespace swarmnet::cli {

struct CommonOptions {
  dds::DomainOptions dds;
  std::string log_level = "info";
};

inline void addCommonOptions(po::options_description& desc, CommonOptions& o) {
  addLogOption(desc, o.log_level);
  desc.add_options()
      ("domain", po::value<std::uint32_t>(&o.dds.domain_id)->default_value(0), "DDS domain id (0..232)")
      ("dds-config", po::value<std::string>(&o.dds.config),
       "Cyclone DDS configuration (XML or file:// URI); default: $CYCLONEDDS_URI if set, else loopback only");
}

/// The domain id must be 0..232, what Cyclone's port mapping allows (throws po::error).
inline void checkDomain(const CommonOptions& common) {
  if (common.dds.domain_id > 232) {
    throw po::error("option '--domain' must be 0..232, got " + std::to_string(common.dds.domain_id));
  }
}

/// cli::parse with the domain id checked.
inline int parse(const char* program, const std::string& synopsis, const po::options_description& desc, int argc,
                 char** argv, const CommonOptions& common) {
  return parse(program, synopsis, desc, argc, argv, common.log_level, [&] { checkDomain(common); });
}

/// The command line of a process on the bus: a Command with the options every such process
/// shares (`common`), listed after the program's own.
class BusCommand : public Command {
 public:
  BusCommand(const char* program, std::string synopsis) : Command(program, std::move(synopsis)) {}

  CommonOptions common;

  /// Command::run with the common options added (call it once the program's own are declared)
  /// and the domain id checked.
  template <typename F>
  int run(int argc, char** argv, F&& body) {
    addCommonOptions(options(), common);
    return Command::run(argc, argv, common.log_level, std::forward<F>(body), [this] { checkDomain(common); });
  }
};

} // namespace swarmnet::cli
