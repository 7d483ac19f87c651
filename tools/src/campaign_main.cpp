// swarm-campaign: collects run folders into campaign.json, campaign.md and campaign.svg, prints
// the table and the success rate. Exit 0: every scenario succeeded; 1: not all; 2: bad options or
// the outputs could not be written. scripts/campaign.sh loops over the scenarios and calls this.
#include "swarmnet/cli.hpp"
#include "swarmnet/tools/campaign.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

const char* const kProgram = "swarm-campaign";
const char* const kSynopsis = "--out DIR [--list FILE] [--collision-radius R] [--quiet] [RUN_DIR...]";

} // namespace

int main(int argc, char** argv) {
  return swarmnet::cli::guarded(kProgram, [&] {
    namespace po = boost::program_options;
    std::string out_dir, list_path, radius_text;
    std::vector<std::string> runs;
    bool quiet = false;
    po::options_description desc("swarm-campaign options");
    desc.add_options()
        ("help,h", "print this help and exit")
        ("out", po::value<std::string>(&out_dir)->required(), "folder for campaign.json, campaign.md and campaign.svg")
        ("list", po::value<std::string>(&list_path),
         "file with one run folder per line (blank lines and lines starting with # are skipped), before RUN_DIR...")
        ("collision-radius", po::value<std::string>(&radius_text),
         "[m] the line in the picture (default: the runs' scenario files, else 1)")
        ("quiet", po::bool_switch(&quiet), "do not print the table");
    po::options_description hidden;
    hidden.add_options()("run", po::value<std::vector<std::string>>(&runs), "run folder");
    po::options_description all;
    all.add(desc).add(hidden);
    po::positional_options_description positional;
    positional.add("run", -1);
    auto bad = [&](const std::string& message) { return swarmnet::cli::usageError(kProgram, kSynopsis, message); };
    try {
      po::variables_map vm;
      po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
      if (vm.count("help") != 0) {
        std::cout << "usage: " << kProgram << " " << kSynopsis << "\n\n" << desc << "\n";
        return 0;
      }
      po::notify(vm);
    } catch (const po::error& e) {
      return bad(e.what());
    }

    std::optional<double> radius;
    if (!radius_text.empty()) {
      char* end = nullptr;
      errno = 0;
      const double r = std::strtod(radius_text.c_str(), &end);
      if (end != radius_text.c_str() + radius_text.size() || errno == ERANGE || !std::isfinite(r) || r < 0.0) {
        return bad("option '--collision-radius' must be a number of metres >= 0, got '" + radius_text + "'");
      }
      radius = r;
    }
    std::vector<std::string> dirs;
    if (!list_path.empty()) {
      std::ifstream in(list_path);
      if (!in) {
        return bad("option '--list': cannot open '" + list_path + "'");
      }
      for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.back() == '\r') {
          line.pop_back();
        }
        if (line.empty() || line[0] == '#') {
          continue;
        }
        dirs.push_back(line);
      }
    }
    dirs.insert(dirs.end(), runs.begin(), runs.end());
    if (dirs.empty()) {
      return bad("no run folders: give RUN_DIR... or --list FILE");
    }

    const auto campaign = swarmnet::tools::aggregate(dirs, radius);
    swarmnet::tools::writeCampaign(out_dir, campaign);
    if (!quiet) {
      std::cout << swarmnet::tools::campaignMarkdown(campaign) << std::flush;
    }
    return swarmnet::tools::campaignExitCode(campaign);
  });
}
