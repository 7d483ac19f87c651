// The generator's writer: a Scenario as the YAML text parseScenario() reads back to the same values
// (every settings table row by row, the behaviour table's nested mappings), and the header
// swarm-scenario puts above it. Apart from the field layout (scenario_gen.cpp), which only makes
// the Scenario.
#include "swarmnet/tools/scenario_gen.hpp"

#include "swarmnet/params.hpp"

#include "gen_text.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace swarmnet::tools {

namespace {

using detail::fixed;
using detail::num;

/// `text`, padded to a column, then "# comment", then a line end.
std::string commented(const std::string& text, const std::string& comment) {
  constexpr std::size_t kColumn = 28;
  std::string line = text;
  line.append(line.size() < kColumn ? kColumn - line.size() : 1, ' ');
  return line + "# " + comment + "\n";
}

/// Writes the rows of the behaviour parameter table (swarmnet/params.hpp) whose yaml_key starts
/// with `prefix` ("" or "weights."), as the parser reads them: this mapping's own keys in table
/// order, then each nested mapping ("weights: ...") in the order of its first row.
void writeBehavior(std::ostream& os, const BehaviorParams& b, const std::string& prefix, const std::string& indent) {
  std::vector<std::string> nested;
  for (const auto& p : behaviorParamTable()) {
    const std::string key = p.yaml_key;
    if (key.compare(0, prefix.size(), prefix) != 0) {
      continue;
    }
    const auto dot = key.find('.', prefix.size());
    if (dot == std::string::npos) {
      const double v = b.*(p.member);
      os << indent << key.substr(prefix.size()) << ": " << (p.bound == Bound::Flag ? (v != 0.0 ? "true" : "false") : num(v)) << "\n";
    } else {
      const std::string name = key.substr(prefix.size(), dot - prefix.size());
      if (std::find(nested.begin(), nested.end(), name) == nested.end()) {
        nested.push_back(name);
      }
    }
  }
  for (const auto& name : nested) {
    os << indent << name << ":\n";
    writeBehavior(os, b, prefix + name + ".", indent + "  ");
  }
}


/// Writes every row of a settings table (world_params.def, ...) as the parser reads it, one
/// "  key: value" line each with its unit as a comment; an unset row (0: left out) is left out.
template <class S>
void writeSettings(std::ostream& os, const std::vector<SettingSpec<S>>& table, const S& values) {
  for (const auto& row : table) {
    const std::string line = std::string("  ") + row.yaml_key + ": " + settingText(row, values);
    if (row.presence.kind == param::Presence::Unset && std::holds_alternative<double S::*>(row.member) &&
        values.*std::get<double S::*>(row.member) == 0.0) {
      continue;
    }
    os << (std::string(row.unit) == "-" ? line + "\n" : commented(line, std::string("[") + row.unit + "]"));
  }
}

} // namespace

std::string toYaml(const Scenario& s, const std::string& header) {
  std::ostringstream os;
  std::istringstream hs(header);
  for (std::string line; std::getline(hs, line);) {
    os << (line.empty() ? "#" : "# " + line) << "\n";
  }
  // The name is quoted when it would not read back as a plain string.
  const bool plain = !s.name.empty() && s.name.find_first_of(":#'\"{}[],&*!|>%@`\n\\") == std::string::npos &&
                     s.name.front() != ' ' && s.name.back() != ' ' && s.name.front() != '-' && s.name.front() != '?';
  if (plain) {
    os << "name: " << s.name << "\n";
  } else {
    std::string q;
    for (const char c : s.name) {
      if (c == '"' || c == '\\') {
        q += '\\';
      }
      q += c == '\n' ? ' ' : c;
    }
    os << "name: \"" << q << "\"\n";
  }
  os << "clock: " << toString(s.clock) << "\n";
  os << "world:\n";
  writeSettings(os, worldParamTable(), s.world);
  if (s.threats.empty()) {
    os << "threats: []\n";
  } else {
    os << commented("threats:", "[x, y, radius] in m");
    for (std::size_t i = 0; i < s.threats.size(); ++i) {
      const auto& t = s.threats[i];
      os << commented("  - [" + num(t.center.x()) + ", " + num(t.center.y()) + ", " + num(t.radius) + "]",
                      "T" + std::to_string(i + 1));
    }
  }
  if (!s.events.empty()) {
    const bool moves = std::any_of(s.events.begin(), s.events.end(),
                                   [](const ThreatEvent& e) { return e.kind == ThreatEvent::Kind::Move; });
    os << commented("events:", std::string("t [s]; add_threat [x, y, radius] in m") +
                                   (moves ? "; move_threat velocity in m/s" : ""));
    for (std::size_t i = 0; i < s.events.size(); ++i) {
      const ThreatEvent& e = s.events[i];
      std::string item = "  - {t: " + num(e.t) + ", " + toString(e.kind) + ": ";
      switch (e.kind) {
        case ThreatEvent::Kind::Add:
          item += "[" + num(e.threat.center.x()) + ", " + num(e.threat.center.y()) + ", " + num(e.threat.radius) + "]}";
          break;
        case ThreatEvent::Kind::Remove:
          item += std::to_string(e.id) + "}";
          break;
        case ThreatEvent::Kind::Move:
          item += "{id: " + std::to_string(e.id) + ", velocity: [" + num(e.velocity.x()) + ", " + num(e.velocity.y()) +
                  "]}}";
          break;
      }
      const char* what = e.kind == ThreatEvent::Kind::Add      ? " appears"
                         : e.kind == ThreatEvent::Kind::Remove ? " is removed"
                                                               : " moves";
      os << commented(item, "T" + std::to_string(e.id) + what);
    }
  }
  os << "target: [" << num(s.target.x()) << ", " << num(s.target.y()) << "]\n";
  os << commented("uavs:", "[x, y] in m, UAV id = index + 1");
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    os << commented("  - [" + num(s.uavs[i].x()) + ", " + num(s.uavs[i].y()) + "]", "U" + std::to_string(i + 1));
  }
  os << "planner:\n";
  writeSettings(os, plannerParamTable(), s.planner);
  os << "behavior:\n";
  writeBehavior(os, s.behavior, "", "  ");
  // The radio only when it is not the default one (older files stay as they were); then every key,
  // hold_ticks included, so that it reads back exactly whatever the model's defaults.
  const RadioParams none;
  bool default_radio = true;
  for (const auto& row : radioParamTable()) {
    default_radio = default_radio && sameSetting(row, s.radio, none);
  }
  if (!default_radio) {
    os << "radio:\n";
    writeSettings(os, radioParamTable(), s.radio);
  }
  return os.str();
}

std::string generatorHeader(const GeneratorOptions& o, const std::string& base_path, const GeneratorInfo& info,
                            const Scenario& s) {
  std::ostringstream h;
  h << "Generated by: swarm-scenario --seed " << o.seed << " --uavs " << o.uavs;
  if (o.density >= 0.0) {
    h << " --density " << num(o.density);
  } else {
    h << " --threats " << o.threats;
  }
  if (o.popups > 0) {
    h << " --popups " << o.popups;
  }
  if (o.moving > 0) {
    h << " --moving " << o.moving;
  }
  if (!base_path.empty()) {
    h << " --base " << base_path;
  }
  if (o.spacing > 0.0) {
    h << " --spacing " << num(o.spacing);
  }
  if (o.clearance >= 0.0) {
    h << " --clearance " << num(o.clearance);
  }
  h << "\n";
  h << "Start block: " << o.uavs << (o.uavs == 1 ? " UAV" : " UAVs") << " on " << info.rows << " x " << info.cols << " (rows x cols) at "
    << num(info.spacing) << " m, U1 at (0, 0), ids along the rows (+x), rows upward (+y).\n";
  h << "Target: " << fixed(info.distance, 1) << " m north-east of the block's centroid. ";
  if (s.threats.empty()) {
    h << "No threats.\n";
  } else {
    h << s.threats.size() << (s.threats.size() == 1 ? " threat" : " threats") << ", radius " << num(o.radius_min)
      << ".." << num(o.radius_max) << " m, >= " << num(info.min_gap) << " m apart edge to edge,\n";
    h << "clear of the block by r + l + d and of the target by r + l + target_radius.\n";
  }
  h << "Planned route (safe mode): " << fixed(info.route_length, 1) << " m, min clearance ";
  if (info.route_clearance >= std::numeric_limits<double>::max()) {
    h << "- (no threats)";
  } else {
    h << fixed(info.route_clearance, 1) << " m (>= " << num(info.required_clearance) << ")";
  }
  h << "; field " << info.fields << " drawn.\n";
  if (o.density >= 0.0) {
    h << "Density " << num(o.density) << " threats per hectare of the threat box (" << fixed(info.box_area / 1e4, 4)
      << " ha: block and target grown by " << num(o.field_margin) << " m): " << s.threats.size()
      << " = round(density x box).\n";
  }
  if (!info.movers.empty()) {
    h << info.movers.size() << " moving (move_threat at t = 0):";
    for (std::size_t i = 0; i < info.movers.size(); ++i) {
      h << (i == 0 ? " T" : ", T") << info.movers[i].id << " " << fixed(info.movers[i].velocity.norm(), 2) << " m/s";
    }
    h << "; speeds " << fixed(info.speed_min, 2) << ".." << fixed(info.speed_max, 2) << " m/s, off the block by r + l + d for "
      << fixed(info.block_time, 1) << " s\nand off the target by r + l + target_radius for the whole duration ("
      << info.set_aside << " set aside).\n";
  }
  if (!info.popups.empty()) {
    int kept_gap = 0, no_overlap = 0, relaxed = 0;
    h << info.popups.size() << (info.popups.size() == 1 ? " pop-up" : " pop-ups") << " (add_threat events) at t =";
    for (std::size_t i = 0; i < info.popups.size(); ++i) {
      h << (i == 0 ? " " : ", ") << num(info.popups[i].t);
      const int pass = info.popups[i].pass;
      (pass == 0 ? kept_gap : pass == 1 ? no_overlap : relaxed) += 1;
    }
    h << " s: on the route, r + l + " << num(kPopupLead) << " s x v ahead of the swarm's front\n";
    h << "and >= r + l + " << num(kPopupClear) << " s x v from its UAVs (each against the flight with the earlier ones; first arrival without them " << fixed(info.popup_free_time, 1)
      << " s; " << info.popup_free_end << " at " << fixed(info.popup_free_mission_time, 1) << " s);\n";
    h << kept_gap << " keep the gap to the other threats, " << no_overlap << " only no overlap, " << relaxed
      << " relaxed.\n";
  }
  h << "duration = ceil(3 (" << num(kMaxDetour) << " x distance + block diagonal) / v + 30 s). Settings (world, planner, behavior) from "
    << (base_path.empty() ? std::string("scenarios/paper2012.yaml") : base_path) << ".";
  return h.str();
}

} // namespace swarmnet::tools
