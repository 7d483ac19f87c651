// swarm-scenario: writes a seeded, valid scenario YAML (tools/include/swarmnet/tools/scenario_gen.hpp
// says how the field, its density, the moving threats and the pop-ups are laid out). Exit 0:
// written; 1: no acceptable field (or no place for the pop-ups or velocity for the movers) found;
// 2: bad options.
#include "swarmnet/cli.hpp"
#include "swarmnet/params.hpp"
#include "swarmnet/tools/scenario_gen.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

namespace {

const char* const kProgram = "swarm-scenario";
const char* const kSynopsis =
    "--seed S --uavs N (--threats M | --density RHO) [--popups P] [--moving K] [--out FILE] [--base FILE] [--spacing D] "
    "[--clearance C]";

/// Whole decimal number without sign, spaces or overflow; false otherwise.
bool parseUnsigned(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.size() > 20) {
    return false;
  }
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') {
      return false;
    }
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) {
      return false;
    }
    v = v * 10 + digit;
  }
  out = v;
  return true;
}

/// A finite decimal number, the whole text.
bool parseNumber(const std::string& text, double& out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front())) != 0) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

} // namespace

int main(int argc, char** argv) {
  return swarmnet::cli::guarded(kProgram, [&] {
    namespace po = boost::program_options;
    namespace tools = swarmnet::tools;
    std::string seed_text, uavs_text, threats_text, density_text, popups_text, moving_text, spacing_text, clearance_text,
        out_path, base_path;
    po::options_description desc("swarm-scenario options");
    desc.add_options()
        ("help,h", "print this help and exit")
        ("params", "print every key a scenario file's world, planner, radio and behavior take (unit, range, "
                   "default, meaning: the parameter tables, as docs/running.md shows them) and exit")
        ("seed", po::value<std::string>(&seed_text)->required(), "random seed, 0..2^64-1 (same seed, same file)")
        ("uavs", po::value<std::string>(&uavs_text)->required(), "number of UAVs N, 1..10000")
        ("threats", po::value<std::string>(&threats_text), "number of threats M, 0..1000 (this or --density)")
        ("density", po::value<std::string>(&density_text),
         "[threats per hectare] instead of --threats: M = round(RHO x A) with A the area of the threat box (the "
         "bounding box of the start block and the target grown by 30 m) laid out for M threats, the smallest M "
         "that meets it (the box grows with M); same seed and RHO, same file")
        ("popups", po::value<std::string>(&popups_text)->default_value("0"),
         "number of pop-up threats P, 0..10 (0: none, the file as without the option): P add_threat events "
         "whose threats appear on the route ahead of the swarm, so that a swarm that does not replan flies into "
         "them. The field is flown once without them (in-process, lock-step; T = the first arrival); each "
         "appears at a t drawn in [0.2 T, 0.6 T] (0.1 s steps, >= min(3 s, window / 2P) apart; the window ends "
         "earlier when the route leaves no room), radius as the threats', centred on the route r + l + 2 s x v "
         "ahead of the swarm's front at t; redrawn until it is >= r + l from every UAV of that flight at t, "
         ">= r + l + target_radius from the target and 2 (l + d/2) edge to edge from every other threat (then "
         "no overlap; then, if need be, only >= r + target_radius from the target). Exact rule: "
         "tools/include/swarmnet/tools/scenario_gen.hpp")
        ("moving", po::value<std::string>(&moving_text)->default_value("0"),
         "number of moving threats K, 0..M (0: none, the file as without the option): K of the field's threats, "
         "drawn from the seed, get a move_threat event at t = 0, speed drawn in [s_hi / 4, s_hi], s_hi = min(4 m/s, "
         "0.3 v) (1..4 m/s with the built-in base), heading in [0, 360) degrees, redrawn while the disc would come within r + l + d "
         "of the start block in its first 10 s + block diagonal / v, or within r + l + target_radius of the target "
         "during the mission. Exact rule: tools/include/swarmnet/tools/scenario_gen.hpp")
        ("out", po::value<std::string>(&out_path), "write the scenario to FILE (default: standard output)")
        ("base", po::value<std::string>(&base_path),
         "take clock, world dt/collision_radius/target_radius, planner and behavior from this scenario "
         "(default: scenarios/paper2012.yaml, built in)")
        ("spacing", po::value<std::string>(&spacing_text),
         "[m] start grid spacing (default: the base's behavior.d); must exceed the collision radius")
        ("clearance", po::value<std::string>(&clearance_text),
         "[m] the planned route must keep this far from every threat disc (default: the base's planner.clearance)");
    if (argc == 2 && std::string(argv[1]) == "--params") { // alone: the other options are required
      std::cout << "### world\n\n" << swarmnet::describeSettings("world", swarmnet::worldParamTable())
                << "\n### planner\n\n" << swarmnet::describeSettings("planner", swarmnet::plannerParamTable())
                << "\n### radio\n\n" << swarmnet::describeSettings("radio", swarmnet::radioParamTable())
                << "\n### behavior\n\n" << swarmnet::describeBehaviorParams();
      return 0;
    }
    if (const int rc = swarmnet::cli::parse(kProgram, kSynopsis, desc, argc, argv, "info"); rc >= 0) {
      return rc;
    }
    auto bad = [&](const std::string& message) { return swarmnet::cli::usageError(kProgram, kSynopsis, message); };

    tools::GeneratorOptions opt;
    std::uint64_t v = 0;
    if (!parseUnsigned(seed_text, opt.seed)) {
      return bad("option '--seed' must be a whole number 0..18446744073709551615, got '" + seed_text + "'");
    }
    if (!parseUnsigned(uavs_text, v) || v < 1 || v > static_cast<std::uint64_t>(tools::kMaxUavs)) {
      return bad("option '--uavs' must be a whole number 1.." + std::to_string(tools::kMaxUavs) + ", got '" +
                 uavs_text + "'");
    }
    opt.uavs = static_cast<int>(v);
    if (threats_text.empty() == density_text.empty()) {
      return bad(threats_text.empty() ? "one of the options '--threats' and '--density' is required"
                                      : "the options '--threats' and '--density' exclude each other");
    }
    if (!threats_text.empty()) {
      if (!parseUnsigned(threats_text, v) || v > static_cast<std::uint64_t>(tools::kMaxThreats)) {
        return bad("option '--threats' must be a whole number 0.." + std::to_string(tools::kMaxThreats) + ", got '" +
                   threats_text + "'");
      }
      opt.threats = static_cast<int>(v);
    } else if (!parseNumber(density_text, opt.density) || !(opt.density >= 0.0)) {
      return bad("option '--density' must be a number of threats per hectare >= 0, got '" + density_text + "'");
    } else {
      opt.density += 0.0; // -0 -> 0
    }
    if (!parseUnsigned(popups_text, v) || v > static_cast<std::uint64_t>(tools::kMaxPopups)) {
      return bad("option '--popups' must be a whole number 0.." + std::to_string(tools::kMaxPopups) + ", got '" +
                 popups_text + "'");
    }
    opt.popups = static_cast<int>(v);
    if (!parseUnsigned(moving_text, v) || v > static_cast<std::uint64_t>(tools::kMaxThreats)) {
      return bad("option '--moving' must be a whole number 0..M (the field's threats), got '" + moving_text + "'");
    }
    opt.moving = static_cast<int>(v);
    if (!spacing_text.empty() && (!parseNumber(spacing_text, opt.spacing) || !(opt.spacing > 0.0))) {
      return bad("option '--spacing' must be a number of metres > 0, got '" + spacing_text + "'");
    }
    if (!clearance_text.empty() && (!parseNumber(clearance_text, opt.clearance) || !(opt.clearance >= 0.0))) {
      return bad("option '--clearance' must be a number of metres >= 0, got '" + clearance_text + "'");
    }

    swarmnet::Scenario base;
    if (base_path.empty()) {
      base = tools::defaultBase();
    } else {
      try {
        base = swarmnet::loadScenarioFile(base_path);
      } catch (const swarmnet::ScenarioError& e) {
        return bad(std::string("option '--base': ") + e.what());
      }
    }
    try {
      tools::validate(opt, base);
    } catch (const std::invalid_argument& e) {
      return bad(e.what());
    }

    tools::GeneratorInfo info;
    swarmnet::Scenario scenario;
    try {
      scenario = tools::generateScenario(opt, base, &info);
    } catch (const tools::GeneratorError& e) {
      std::cerr << kProgram << ": error: " << e.what() << "\n";
      return 1;
    }
    const std::string text = tools::toYaml(scenario, tools::generatorHeader(opt, base_path, info, scenario));
    // The file must load: check it the way swarm-world will read it.
    swarmnet::parseScenario(text, out_path.empty() ? std::string("<generated>") : out_path);

    if (out_path.empty()) {
      std::cout << text << std::flush;
      return std::cout ? 0 : 1;
    }
    std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
    if (!out) {
      return bad("option '--out': cannot open '" + out_path + "' for writing");
    }
    out << text;
    out.close();
    if (!out) {
      std::cerr << kProgram << ": error: cannot write '" << out_path << "'\n";
      return 1;
    }
    return 0;
  });
}
