#pragma once
// The options every process on the bus shares (the DDS domain and configuration, and the log
// level), on top of swarmnet/cli.hpp.
#include "swarmnet/cli.hpp"
#include "swarmnet/dds.hpp"

#include <string>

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

/// cli::parse with the domain id checked (0..232, what Cyclone's port mapping allows).
inline int parse(const char* program, const std::string& synopsis, const po::options_description& desc, int argc,
                 char** argv, const CommonOptions& common) {
  return parse(program, synopsis, desc, argc, argv, common.log_level, [&] {
    if (common.dds.domain_id > 232) {
      throw po::error("option '--domain' must be 0..232, got " + std::to_string(common.dds.domain_id));
    }
  });
}

} // namespace swarmnet::cli
