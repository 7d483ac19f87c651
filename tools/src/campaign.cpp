#include "swarmnet/tools/campaign.hpp"

#include "swarmnet/scenario.hpp"
#include "swarmnet/output_util.hpp"
#include "swarmnet/svg_writer.hpp"
#include "swarmnet/world/report_json.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace swarmnet::tools {
namespace {

using Json = world::ReportJson; // nlohmann::ordered_json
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
std::string fx(double v, int decimals) { return fixed(v, decimals, "-"); }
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
      const Json j = readJsonFile(report_path);
      if (!j.is_object()) {
        throw std::runtime_error("report.json is not a JSON object");
      }
      const auto r = j.get<world::RunReport>();
      e.have_report = true;
      e.scenario = r.scenario;
      report_success = r.success;
      end_reason = r.end_reason;
      // The counts, distances and times; a distance or time that does not exist (null) is unknown.
      const auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
      e.uav_count = r.uav_count;
      e.arrived = r.arrived_count;
      e.entries = r.threat_entries_total;
      e.collisions = r.collisions;
      e.min_separation = finite(r.min_separation);
      e.min_threat_clearance = finite(r.min_threat_clearance);
      e.mission_time_s = finite(r.mission_time_s);
      e.wall_time_s = finite(r.wall_time_s);
      if (scenario_file.empty()) {
        scenario_file = r.scenario_source;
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
    const auto text = [](const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); };
    Json j = {{"run", e.run}, {"scenario", text(e.scenario)}, {"seed", orNull(e.seed)}, {"uavs", orNull(e.uavs)},
              {"threats", orNull(e.threats)}, {"popups", orNull(e.popups)}, {"uav_count", orNull(e.uav_count)},
              {"arrived", orNull(e.arrived)}, {"entries", orNull(e.entries)}, {"collisions", orNull(e.collisions)},
              {"min_separation", orNull(e.min_separation)},
              {"min_threat_clearance", orNull(e.min_threat_clearance)},
              {"mission_time_s", orNull(e.mission_time_s)}, {"wall_time_s", orNull(e.wall_time_s)},
              {"success", e.success}, {"exit_code", orNull(e.exit_code)},
              {"generator_exit_code", orNull(e.generator_exit_code)}, {"report", e.have_report},
              {"reason", text(e.reason)}};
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

  const auto d1 = [](double v) { return SvgNumber(v, 1); }; // the legend's and the titles' one decimal
  SvgWriter s;
  s.openPicture(kWidth, kHeight);
  const std::string title = "Campaign: minimum separation against swarm size (" + std::to_string(c.successes) + "/" +
                            std::to_string(c.entries.size()) + " succeeded)";
  s.title(title);
  s.rect({0, 0}, {0, 0}, {kWidth, 0}, {kHeight, 0}, "fill=\"#fafafa\"");
  s.text(d1(kWidth / 2), {30, 0}, title, "font-size=\"16\" font-weight=\"bold\" text-anchor=\"middle\"");
  s.rect(d1(kLeft), d1(kTop), d1(kPlotW), d1(kPlotH), "fill=\"#ffffff\" stroke=\"#333333\"");

  // Grid, ticks and labels.
  s.raw("<g id=\"axes\" font-size=\"12\" fill=\"#333333\">\n");
  std::vector<double> xticks; // 1, 2, 5, 10, 20, 50, ... inside the axis
  for (double decade = 1.0; decade <= 1e6; decade *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double l = std::log10(m * decade);
      if (l >= lxmin && l <= lxmax) {
        xticks.push_back(m * decade);
      }
    }
  }
  constexpr const char* kGrid = "stroke=\"#e6e6e6\"";
  constexpr const char* kTick = "stroke=\"#333333\"";
  for (const double v : xticks) {
    const double x = X(v);
    s.line(x, kTop, x, kTop + kPlotH, kGrid);
    s.line(x, kTop + kPlotH, x, kTop + kPlotH + 5, kTick);
    s.text(x, kTop + kPlotH + 19, fx(v, 0), "text-anchor=\"middle\"");
  }
  const auto ny = static_cast<long>(std::llround(ymax / ystep));
  for (long i = 0; i <= ny; ++i) {
    const double v = i * ystep;
    const double y = Y(v);
    if (i > 0 && i < ny) {
      s.line(kLeft, y, kLeft + kPlotW, y, kGrid);
    }
    s.line(kLeft - 5, y, kLeft, y, kTick);
    s.text(kLeft - 8, y + 4, fx(v, ydec), "text-anchor=\"end\"");
  }
  s.text(d1(kLeft + kPlotW / 2), d1(kTop + kPlotH + 44), "swarm size N [UAVs] (log scale)",
         "font-size=\"13\" text-anchor=\"middle\"");
  const double ylx = kLeft - 60.0, yly = kTop + kPlotH / 2;
  s.text(d1(ylx), d1(yly), "minimum separation [m]",
         "font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 " + fx(ylx, 1) + " " + fx(yly, 1) + ")\"");
  s.raw("</g>\n");

  // The collision radius.
  const std::string dashed = std::string("stroke=\"") + kLine + "\" stroke-width=\"1.5\" stroke-dasharray=\"6,4\"";
  const double yc = Y(c.collision_radius);
  s.raw("<g id=\"collision-radius\">\n");
  s.line(kLeft, yc, kLeft + kPlotW, yc, dashed);
  s.text(kLeft + kPlotW - 4, yc - 5, "collision radius " + fx(c.collision_radius, 2) + " m",
         std::string("font-size=\"11\" text-anchor=\"end\" fill=\"") + kLine + "\"");
  s.raw("</g>\n");

  // One marker per entry; runs of one swarm size side by side.
  std::map<int, int> per_size, placed;
  for (const auto& e : c.entries) {
    ++per_size[e.uavs.value_or(0)];
  }
  s.raw("<g id=\"dots\">\n");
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
    const std::string paint = fill + " stroke=\"" + colour + "\" stroke-width=\"1.5\"";
    std::string tip = e.run + ": N=" + intText(e.uavs) + ", seed " + intText(e.seed) +
                      (e.popups && *e.popups > 0 ? ", " + std::to_string(*e.popups) + " pop-ups" : std::string()) +
                      ", min separation " +
                      fx(e.min_separation, 2) + " m, " + (e.success ? "success" : "FAILED: " + e.reason);
    if (e.success) {
      s.raw("<circle class=\"" + cls + "\" cx=\"" + s.num(x) + "\" cy=\"" + s.num(y) + "\" r=\"5\" " + paint + ">");
    } else {
      s.raw("<polygon class=\"" + cls + "\" points=\"" + s.num(x) + "," + s.num(y - 6.5) + " " + s.num(x + 6) + "," +
            s.num(y + 4) + " " + s.num(x - 6) + "," + s.num(y + 4) + "\" " + paint + ">");
    }
    s.raw("<title>" + xmlEscape(tip) + "</title>" + (e.success ? "</circle>\n" : "</polygon>\n"));
  }
  s.raw("</g>\n");

  // Legend: a symbol and its label at lx + 22 on one line.
  const double lx = kLeft + kPlotW + 30.0;
  double ly = kTop + 14.0;
  const auto row = [&](const std::string& symbol, const std::string& label) {
    s.raw(symbol + s.textTag(d1(lx + 22), d1(ly), label, "") + "\n");
  };
  s.raw("<g id=\"legend\" font-size=\"12\">\n");
  s.text(d1(lx), d1(ly), "Legend", "font-size=\"13\" font-weight=\"bold\"");
  ly += 22.0;
  row(s.circleTag(d1(lx + 8), d1(ly - 4), {5, 0}, std::string("fill=\"") + kOk + "\""), "success");
  ly += 20.0;
  row(s.polygonTag({{d1(lx + 8), d1(ly - 10.5)}, {d1(lx + 14), d1(ly)}, {d1(lx + 2), d1(ly)}},
                   std::string("fill=\"") + kFail + "\""),
      "failure");
  ly += 20.0;
  row(s.circleTag(d1(lx + 8), d1(ly - 4), {5, 0}, "fill=\"#ffffff\" stroke=\"#555555\" stroke-width=\"1.5\""),
      "hollow: no min separation");
  ly += 15.0;
  row("", "(no report, or 1 UAV), on the axis");
  ly += 20.0;
  row(s.lineTag(d1(lx), d1(ly - 4), d1(lx + 16), d1(ly - 4), dashed), "collision radius");
  ly += 26.0;
  s.text(d1(lx), d1(ly), successLine(c), "");
  s.raw("</g>\n");
  s.close();
  return std::move(s.str());
}

void writeCampaign(const std::string& dir, const Campaign& c) {
  const fs::path root(dir.empty() ? "." : dir);
  ensureDirectory(root);
  writeFile(root / "campaign.json", campaignJson(c));
  writeFile(root / "campaign.md", campaignMarkdown(c));
  writeFile(root / "campaign.svg", campaignSvg(c));
}

} // namespace swarmnet::tools
