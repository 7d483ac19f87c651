#include "swarmnet/tools/campaign.hpp"

#include "swarmnet/scenario.hpp"
#include "swarmnet/output_util.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace swarmnet::tools {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Reading

/// The file's JSON; throws std::runtime_error with the reason.
Json readJsonFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("cannot open " + path.string());
  }
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return Json::parse(ss.str());
  } catch (const Json::exception& e) {
    throw std::runtime_error(path.filename().string() + " is not valid JSON: " + e.what());
  }
}

std::optional<double> optDouble(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) {
    return std::nullopt;
  }
  const double v = it->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::optional<std::uint64_t> optUnsigned(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !(it->is_number_unsigned() || (it->is_number_integer() && it->get<std::int64_t>() >= 0))) {
    return std::nullopt;
  }
  return it->get<std::uint64_t>();
}

std::optional<int> optInt(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_integer()) {
    return std::nullopt;
  }
  const auto v = it->get<std::int64_t>();
  if (v < -1000000 || v > 1000000) {
    return std::nullopt;
  }
  return static_cast<int>(v);
}

std::optional<std::uint32_t> optCount(const Json& j, const char* key) {
  const auto v = optUnsigned(j, key);
  if (!v || *v > 0xffffffffULL) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(*v);
}

std::string optString(const Json& j, const char* key) {
  const auto it = j.find(key);
  return (it != j.end() && it->is_string()) ? it->get<std::string>() : std::string();
}

std::string exitText(const std::optional<int>& code) {
  return code ? " (exit " + std::to_string(*code) + ")" : std::string();
}

// ---------------------------------------------------------------------------------------------
// Text

/// Fixed-point, locale independent; "-" when unknown.
std::string fx(double v, int decimals) {
  if (!std::isfinite(v)) {
    return "-";
  }
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, decimals);
  std::string s(buf.data(), r.ptr);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1); // no "-0.00"
  }
  return s;
}
std::string fx(const std::optional<double>& v, int decimals) { return v ? fx(*v, decimals) : "-"; }
template <typename T>
std::string intText(const std::optional<T>& v) {
  return v ? std::to_string(*v) : "-";
}


std::string mdCell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

template <typename T>
Json orNull(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}



} // namespace

// -----------------------------------------------------------------------------------------------

CampaignEntry readRun(const std::string& dir) {
  CampaignEntry e;
  e.run = dir;
  const fs::path root(dir);
  std::string scenario_file;
  std::error_code ec;

  // What campaign.sh recorded (optional).
  std::string meta_problem;
  if (fs::exists(root / kRunMetaFile, ec)) {
    try {
      const Json meta = readJsonFile(root / kRunMetaFile);
      if (meta.is_object()) {
        e.seed = optUnsigned(meta, "seed");
        e.uavs = optInt(meta, "uavs");
        e.threats = optInt(meta, "threats");
        e.popups = optInt(meta, "popups");
        e.exit_code = optInt(meta, "exit_code");
        e.generator_exit_code = optInt(meta, "generator_exit_code");
        scenario_file = optString(meta, "scenario");
      } else {
        meta_problem = std::string(kRunMetaFile) + " is not a JSON object";
      }
    } catch (const std::exception& ex) {
      meta_problem = ex.what();
    }
  }

  // The world's report.
  std::string report_problem;
  bool report_success = false;
  std::string end_reason;
  const fs::path report_path = root / "report.json";
  if (!fs::exists(report_path, ec)) {
    report_problem = "no report";
  } else {
    try {
      const Json r = readJsonFile(report_path);
      if (!r.is_object()) {
        throw std::runtime_error("report.json is not a JSON object");
      }
      e.have_report = true;
      e.scenario = optString(r, "scenario");
      e.uav_count = optCount(r, "uav_count");
      e.arrived = optCount(r, "arrived_count");
      e.entries = optCount(r, "threat_entries_total");
      e.collisions = optCount(r, "collisions");
      e.min_separation = optDouble(r, "min_separation");
      e.min_threat_clearance = optDouble(r, "min_threat_clearance");
      e.mission_time_s = optDouble(r, "mission_time_s");
      e.wall_time_s = optDouble(r, "wall_time_s");
      const auto it = r.find("success");
      report_success = it != r.end() && it->is_boolean() && it->get<bool>();
      end_reason = optString(r, "end_reason");
      if (scenario_file.empty()) {
        scenario_file = optString(r, "scenario_source");
      }
    } catch (const std::exception& ex) {
      report_problem = std::string("unreadable report: ") + ex.what();
    }
  }
  if (!e.uavs && e.uav_count) {
    e.uavs = static_cast<int>(*e.uav_count);
  }

  // The collision radius of the run's scenario, for the picture, and its pop-ups when not recorded.
  if (!scenario_file.empty()) {
    try {
      const Scenario s = loadScenarioFile(scenario_file);
      e.collision_radius = s.world.collision_radius;
      if (!e.popups) {
        e.popups = static_cast<int>(std::count_if(s.events.begin(), s.events.end(), [](const ThreatEvent& ev) {
          return ev.kind == ThreatEvent::Kind::Add;
        }));
      }
    } catch (const std::exception&) {
      // Not needed for the verdict.
    }
  }

  if (e.generator_exit_code && *e.generator_exit_code != 0) {
    e.reason = "scenario generation failed" + exitText(e.generator_exit_code);
  } else if (!e.have_report) {
    e.reason = report_problem + exitText(e.exit_code);
  } else if (!report_success) {
    e.reason = "mission failed" + (end_reason.empty() ? std::string() : ": " + end_reason) + exitText(e.exit_code);
  } else if (e.exit_code && *e.exit_code != 0) {
    e.reason = "exit code " + std::to_string(*e.exit_code) + " despite a successful report";
  } else {
    e.success = true;
  }
  if (!meta_problem.empty()) {
    e.reason += (e.reason.empty() ? "" : "; ") + meta_problem;
    e.success = false;
  }
  return e;
}

Campaign aggregate(const std::vector<std::string>& dirs, std::optional<double> collision_radius) {
  Campaign c;
  for (const auto& d : dirs) {
    c.entries.push_back(readRun(d));
    c.successes += c.entries.back().success ? 1 : 0;
  }
  c.success_rate = c.entries.empty() ? 0.0 : static_cast<double>(c.successes) / static_cast<double>(c.entries.size());
  if (collision_radius) {
    c.collision_radius = *collision_radius;
  } else {
    for (const auto& e : c.entries) {
      if (e.collision_radius) {
        c.collision_radius = *e.collision_radius;
        break;
      }
    }
  }
  return c;
}

int campaignExitCode(const Campaign& c) {
  return (!c.entries.empty() && c.successes == c.entries.size()) ? 0 : 1;
}

std::string campaignJson(const Campaign& c) {
  Json runs = Json::array();
  for (const auto& e : c.entries) {
    Json j = Json::object();
    j["run"] = e.run;
    j["scenario"] = e.scenario.empty() ? Json(nullptr) : Json(e.scenario);
    j["seed"] = orNull(e.seed);
    j["uavs"] = orNull(e.uavs);
    j["threats"] = orNull(e.threats);
    j["popups"] = orNull(e.popups);
    j["uav_count"] = orNull(e.uav_count);
    j["arrived"] = orNull(e.arrived);
    j["entries"] = orNull(e.entries);
    j["collisions"] = orNull(e.collisions);
    j["min_separation"] = orNull(e.min_separation);
    j["min_threat_clearance"] = orNull(e.min_threat_clearance);
    j["mission_time_s"] = orNull(e.mission_time_s);
    j["wall_time_s"] = orNull(e.wall_time_s);
    j["success"] = e.success;
    j["exit_code"] = orNull(e.exit_code);
    j["generator_exit_code"] = orNull(e.generator_exit_code);
    j["report"] = e.have_report;
    j["reason"] = e.reason.empty() ? Json(nullptr) : Json(e.reason);
    runs.push_back(std::move(j));
  }
  Json totals = Json::object();
  totals["scenarios"] = c.entries.size();
  totals["successes"] = c.successes;
  totals["success_rate"] = c.success_rate;
  Json root = Json::object();
  root["runs"] = std::move(runs);
  root["totals"] = std::move(totals);
  root["collision_radius"] = c.collision_radius;
  return root.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string successLine(const Campaign& c) {
  return "Success rate: " + std::to_string(c.successes) + "/" + std::to_string(c.entries.size()) + " (" +
         fx(100.0 * c.success_rate, 1) + " %)";
}

std::string campaignMarkdown(const Campaign& c) {
  std::ostringstream md;
  md << "# Campaign\n\n";
  md << "| UAVs | seed | threats | pop-ups | arrived | entries | collisions | min separation [m] | mission time [s] | wall time [s] | result |\n";
  md << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---|\n";
  for (const auto& e : c.entries) {
    std::string arrived = intText(e.arrived);
    if (e.arrived && e.uav_count) {
      arrived += "/" + std::to_string(*e.uav_count);
    }
    md << "| " << intText(e.uavs) << " | " << intText(e.seed) << " | " << intText(e.threats) << " | "
       << intText(e.popups) << " | " << arrived
       << " | " << intText(e.entries) << " | " << intText(e.collisions) << " | " << fx(e.min_separation, 2) << " | "
       << fx(e.mission_time_s, 1) << " | " << fx(e.wall_time_s, 1) << " | "
       << (e.success ? std::string("ok") : "FAILED: " + mdCell(e.reason)) << " |\n";
  }
  md << "\n" << successLine(c) << "\n";
  return md.str();
}

std::string campaignSvg(const Campaign& c) {
  constexpr double kLeft = 92.0, kTop = 56.0, kPlotW = 560.0, kPlotH = 360.0, kLegendW = 260.0;
  constexpr double kWidth = kLeft + kPlotW + 30.0 + kLegendW;
  constexpr double kHeight = kTop + kPlotH + 70.0;
  constexpr const char* kOk = "#2e7d32";
  constexpr const char* kFail = "#c62828";
  constexpr const char* kLine = "#ef6c00";

  // Axes: swarm size on a log scale (campaigns span 1 to 1000 UAVs), separation from 0; both
  // cover every value, the collision radius too.
  double xmin_v = 1e9, xmax_v = 1.0, ymax_v = c.collision_radius;
  for (const auto& e : c.entries) {
    if (e.uavs && *e.uavs > 0) {
      xmax_v = std::max(xmax_v, static_cast<double>(*e.uavs));
      xmin_v = std::min(xmin_v, static_cast<double>(*e.uavs));
    }
    if (e.min_separation) {
      ymax_v = std::max(ymax_v, *e.min_separation);
    }
  }
  xmin_v = std::min(xmin_v, xmax_v);
  const double lxmin = std::log10(xmin_v) - 0.25, lxmax = std::log10(xmax_v) + 0.25; // [log10 UAVs]
  const double ystep = niceStep(std::max(ymax_v, 1e-3) * 1.15, 6.0);
  const double ymax = std::ceil(std::max(ymax_v, 1e-3) * 1.15 / ystep) * ystep;
  auto X = [&](double n) { return kLeft + (std::log10(std::max(n, 1.0)) - lxmin) / (lxmax - lxmin) * kPlotW; };
  auto Y = [&](double y) { return kTop + kPlotH - y / ymax * kPlotH; };
  const int ydec = ystep >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(ystep)));

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << fx(kWidth, 0) << "\" height=\""
    << fx(kHeight, 0) << "\" viewBox=\"0 0 " << fx(kWidth, 0) << " " << fx(kHeight, 0)
    << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  const std::string title = "Campaign: minimum separation against swarm size (" + std::to_string(c.successes) + "/" +
                            std::to_string(c.entries.size()) + " succeeded)";
  s << "<title>" << xmlEscape(title) << "</title>\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << fx(kWidth, 0) << "\" height=\"" << fx(kHeight, 0) << "\" fill=\"#fafafa\"/>\n";
  s << "<text x=\"" << fx(kWidth / 2, 1) << "\" y=\"30\" font-size=\"16\" font-weight=\"bold\" text-anchor=\"middle\">"
    << xmlEscape(title) << "</text>\n";
  s << "<rect x=\"" << fx(kLeft, 1) << "\" y=\"" << fx(kTop, 1) << "\" width=\"" << fx(kPlotW, 1) << "\" height=\""
    << fx(kPlotH, 1) << "\" fill=\"#ffffff\" stroke=\"#333333\"/>\n";

  // Grid, ticks and labels.
  s << "<g id=\"axes\" font-size=\"12\" fill=\"#333333\">\n";
  std::vector<double> xticks; // 1, 2, 5, 10, 20, 50, ... inside the axis
  for (double decade = 1.0; decade <= 1e6; decade *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double l = std::log10(m * decade);
      if (l >= lxmin && l <= lxmax) {
        xticks.push_back(m * decade);
      }
    }
  }
  for (const double v : xticks) {
    const double x = X(v);
    {
      s << "<line x1=\"" << fx(x, 2) << "\" y1=\"" << fx(kTop, 2) << "\" x2=\"" << fx(x, 2) << "\" y2=\""
        << fx(kTop + kPlotH, 2) << "\" stroke=\"#e6e6e6\"/>\n";
    }
    s << "<line x1=\"" << fx(x, 2) << "\" y1=\"" << fx(kTop + kPlotH, 2) << "\" x2=\"" << fx(x, 2) << "\" y2=\""
      << fx(kTop + kPlotH + 5, 2) << "\" stroke=\"#333333\"/>\n";
    s << "<text x=\"" << fx(x, 2) << "\" y=\"" << fx(kTop + kPlotH + 19, 2) << "\" text-anchor=\"middle\">" << fx(v, 0)
      << "</text>\n";
  }
  const auto ny = static_cast<long>(std::llround(ymax / ystep));
  for (long i = 0; i <= ny; ++i) {
    const double v = i * ystep;
    const double y = Y(v);
    if (i > 0 && i < ny) {
      s << "<line x1=\"" << fx(kLeft, 2) << "\" y1=\"" << fx(y, 2) << "\" x2=\"" << fx(kLeft + kPlotW, 2) << "\" y2=\""
        << fx(y, 2) << "\" stroke=\"#e6e6e6\"/>\n";
    }
    s << "<line x1=\"" << fx(kLeft - 5, 2) << "\" y1=\"" << fx(y, 2) << "\" x2=\"" << fx(kLeft, 2) << "\" y2=\""
      << fx(y, 2) << "\" stroke=\"#333333\"/>\n";
    s << "<text x=\"" << fx(kLeft - 8, 2) << "\" y=\"" << fx(y + 4, 2) << "\" text-anchor=\"end\">" << fx(v, ydec)
      << "</text>\n";
  }
  s << "<text x=\"" << fx(kLeft + kPlotW / 2, 1) << "\" y=\"" << fx(kTop + kPlotH + 44, 1)
    << "\" font-size=\"13\" text-anchor=\"middle\">swarm size N [UAVs] (log scale)</text>\n";
  const double ylx = kLeft - 60.0, yly = kTop + kPlotH / 2;
  s << "<text x=\"" << fx(ylx, 1) << "\" y=\"" << fx(yly, 1) << "\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 "
    << fx(ylx, 1) << " " << fx(yly, 1) << ")\">minimum separation [m]</text>\n";
  s << "</g>\n";

  // The collision radius.
  const double yc = Y(c.collision_radius);
  s << "<g id=\"collision-radius\">\n<line x1=\"" << fx(kLeft, 2) << "\" y1=\"" << fx(yc, 2) << "\" x2=\""
    << fx(kLeft + kPlotW, 2) << "\" y2=\"" << fx(yc, 2) << "\" stroke=\"" << kLine
    << "\" stroke-width=\"1.5\" stroke-dasharray=\"6,4\"/>\n";
  s << "<text x=\"" << fx(kLeft + kPlotW - 4, 2) << "\" y=\"" << fx(yc - 5, 2) << "\" font-size=\"11\" text-anchor=\"end\" fill=\""
    << kLine << "\">collision radius " << fx(c.collision_radius, 2) << " m</text>\n</g>\n";

  // One marker per entry; runs of one swarm size side by side.
  std::map<int, int> per_size, placed;
  for (const auto& e : c.entries) {
    ++per_size[e.uavs.value_or(0)];
  }
  s << "<g id=\"dots\">\n";
  for (const auto& e : c.entries) {
    const int n = e.uavs.value_or(0);
    const int k = placed[n]++;
    // Runs of one size spread over at most 30 px around their size.
    const double gap = per_size[n] > 1 ? std::min(9.0, 30.0 / (per_size[n] - 1)) : 0.0;
    const double x = X(static_cast<double>(n)) + (k - 0.5 * (per_size[n] - 1)) * gap;
    const bool have = e.min_separation.has_value();
    const double y = have ? Y(std::clamp(*e.min_separation, 0.0, ymax)) : Y(0.0);
    const char* colour = e.success ? kOk : kFail;
    const std::string fill = have ? std::string("fill=\"") + colour + "\"" : std::string("fill=\"#ffffff\"");
    const std::string cls = std::string("dot ") + (e.success ? "success" : "failure") + (have ? "" : " no-value");
    std::string tip = e.run + ": N=" + intText(e.uavs) + ", seed " + intText(e.seed) +
                      (e.popups && *e.popups > 0 ? ", " + std::to_string(*e.popups) + " pop-ups" : std::string()) +
                      ", min separation " +
                      fx(e.min_separation, 2) + " m, " + (e.success ? "success" : "FAILED: " + e.reason);
    if (e.success) {
      s << "<circle class=\"" << cls << "\" cx=\"" << fx(x, 2) << "\" cy=\"" << fx(y, 2) << "\" r=\"5\" " << fill
        << " stroke=\"" << colour << "\" stroke-width=\"1.5\">";
    } else {
      s << "<polygon class=\"" << cls << "\" points=\"" << fx(x, 2) << "," << fx(y - 6.5, 2) << " " << fx(x + 6, 2) << ","
        << fx(y + 4, 2) << " " << fx(x - 6, 2) << "," << fx(y + 4, 2) << "\" " << fill << " stroke=\"" << colour
        << "\" stroke-width=\"1.5\">";
    }
    s << "<title>" << xmlEscape(tip) << "</title>" << (e.success ? "</circle>\n" : "</polygon>\n");
  }
  s << "</g>\n";

  // Legend.
  const double lx = kLeft + kPlotW + 30.0;
  double ly = kTop + 14.0;
  s << "<g id=\"legend\" font-size=\"12\">\n";
  s << "<text x=\"" << fx(lx, 1) << "\" y=\"" << fx(ly, 1) << "\" font-size=\"13\" font-weight=\"bold\">Legend</text>\n";
  ly += 22.0;
  s << "<circle cx=\"" << fx(lx + 8, 1) << "\" cy=\"" << fx(ly - 4, 1) << "\" r=\"5\" fill=\"" << kOk << "\"/>"
    << "<text x=\"" << fx(lx + 22, 1) << "\" y=\"" << fx(ly, 1) << "\">success</text>\n";
  ly += 20.0;
  s << "<polygon points=\"" << fx(lx + 8, 1) << "," << fx(ly - 10.5, 1) << " " << fx(lx + 14, 1) << "," << fx(ly, 1) << " "
    << fx(lx + 2, 1) << "," << fx(ly, 1) << "\" fill=\"" << kFail << "\"/>"
    << "<text x=\"" << fx(lx + 22, 1) << "\" y=\"" << fx(ly, 1) << "\">failure</text>\n";
  ly += 20.0;
  s << "<circle cx=\"" << fx(lx + 8, 1) << "\" cy=\"" << fx(ly - 4, 1) << "\" r=\"5\" fill=\"#ffffff\" stroke=\"#555555\" stroke-width=\"1.5\"/>"
    << "<text x=\"" << fx(lx + 22, 1) << "\" y=\"" << fx(ly, 1) << "\">hollow: no min separation</text>\n";
  ly += 15.0;
  s << "<text x=\"" << fx(lx + 22, 1) << "\" y=\"" << fx(ly, 1) << "\">(no report, or 1 UAV), on the axis</text>\n";
  ly += 20.0;
  s << "<line x1=\"" << fx(lx, 1) << "\" y1=\"" << fx(ly - 4, 1) << "\" x2=\"" << fx(lx + 16, 1) << "\" y2=\"" << fx(ly - 4, 1)
    << "\" stroke=\"" << kLine << "\" stroke-width=\"1.5\" stroke-dasharray=\"6,4\"/>"
    << "<text x=\"" << fx(lx + 22, 1) << "\" y=\"" << fx(ly, 1) << "\">collision radius</text>\n";
  ly += 26.0;
  s << "<text x=\"" << fx(lx, 1) << "\" y=\"" << fx(ly, 1) << "\">" << xmlEscape(successLine(c)) << "</text>\n";
  s << "</g>\n</svg>\n";
  return s.str();
}

void writeCampaign(const std::string& dir, const Campaign& c) {
  const fs::path root(dir.empty() ? "." : dir);
  ensureDirectory(root);
  writeFile(root / "campaign.json", campaignJson(c));
  writeFile(root / "campaign.md", campaignMarkdown(c));
  writeFile(root / "campaign.svg", campaignSvg(c));
}

} // namespace swarmnet::tools
