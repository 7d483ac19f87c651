// report.html: the run on one self-contained page (inline CSS and SVG, no script, nothing from the
// network), for a person: the outcome first, then the pictures, the metrics over time, the tables.
#include "swarmnet/world/report.hpp"

#include "report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace swarmnet::world {
namespace {

using namespace report_detail;

std::string esc(const std::string& s) { return xmlEscape(s); }

/// A number with `decimals`, or "–" when it does not exist (not finite, or < 0 for a "never").
std::string num(double v, int decimals) { return std::isfinite(v) ? fx(v, decimals) : "&#8211;"; }
std::string timeOr(double t, int decimals = 2) { return t >= 0.0 ? num(t, decimals) : "&#8211;"; }

constexpr const char* kCss = R"(
body{margin:0;background:#f3f4f6;color:#1f2328;font:14px/1.45 "DejaVu Sans",Arial,sans-serif}
header{background:#fff;border-bottom:1px solid #d8dde3;padding:18px 28px}
h1{margin:0;font-size:24px}
.sub{color:#59636e;font-size:13px;margin-top:2px}
.verdict{display:inline-block;margin-top:10px;padding:3px 12px;border-radius:14px;color:#fff;font-weight:bold}
.verdict.ok{background:#2e7d32}.verdict.fail{background:#c62828}
.why{margin-left:8px;color:#59636e}
.cards{display:flex;flex-wrap:wrap;gap:10px;margin-top:14px}
.card{background:#f8f9fb;border:1px solid #e1e4e8;border-radius:8px;padding:8px 14px;min-width:120px}
.card .v{font-size:20px;font-weight:bold}.card .k{font-size:12px;color:#59636e}
.card.bad .v{color:#c62828}
main{padding:18px 28px}
section{background:#fff;border:1px solid #e1e4e8;border-radius:8px;padding:12px 18px;margin-bottom:18px}
h2{font-size:17px;margin:2px 0 12px}
figure{margin:0 0 12px;overflow-x:auto}
figure svg{max-width:100%;height:auto}
.plots{display:flex;flex-wrap:wrap;gap:14px}
.plots svg{border:1px solid #eceff2;border-radius:6px;background:#fff}
table{border-collapse:collapse;font-size:13px;margin-bottom:8px}
th,td{padding:3px 10px;border-bottom:1px solid #eceff2;text-align:right;white-space:nowrap}
th{background:#f3f4f6}
.l{text-align:left}
.none{color:#8c959f;font-style:italic;text-align:left}
.sw{display:inline-block;width:10px;height:10px;border-radius:2px;margin-right:5px}
.st-arrived{color:#2e7d32}.st-lost{color:#c62828}.st-absent{color:#8c959f}
footer{color:#8c959f;font-size:12px;padding:0 28px 24px}
)";

// ---------------------------------------------------------------------------------------------
// Embedding the pictures

/// `svg` (a whole document as trajectorySvg or snapshotsSvg wrote it) for inline use in HTML: no
/// XML namespace attribute (HTML knows <svg>; it would be the page's one http:// text), and every
/// id and url(#id) prefixed with `prefix` so that two pictures' ids do not collide. Text in the
/// picture is escaped, so ` id="` and `url(#` occur only as markup.
std::string inlineSvg(std::string svg, const std::string& prefix) {
  const std::string ns = " xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"";
  if (const std::size_t p = svg.find(ns); p != std::string::npos) {
    svg.erase(p, ns.size());
  }
  const auto replaceAll = [&svg](const std::string& from, const std::string& to) {
    for (std::size_t p = svg.find(from); p != std::string::npos; p = svg.find(from, p + to.size())) {
      svg.replace(p, from.size(), to);
    }
  };
  replaceAll(" id=\"", " id=\"" + prefix);
  replaceAll("url(#", "url(#" + prefix);
  return svg;
}

// ---------------------------------------------------------------------------------------------
// Charts of the timeline

/// One line of a chart: y[i] at the timeline's t[i]; a non-finite y is not drawn.
struct Line {
  std::string label;
  std::string colour;
  std::vector<double> y;
  bool step = false; ///< a count: drawn as steps
};

struct Chart {
  std::string id;       ///< the <svg>'s id
  std::string title;
  std::string y_label;
  double y_min = std::numeric_limits<double>::quiet_NaN(); ///< NaN: from the data
  double y_max = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, std::string>> refs; ///< reference lines (value, label)
  bool join_gaps = false; ///< true: a missing value is skipped (not sampled), not a break
  std::vector<Line> lines;
};

/// Indices of the points to draw: all up to `max_points`, else the first min and max of each
/// bucket of consecutive samples (and one not-finite index per bucket, which breaks the line),
/// in index order. Deterministic, and keeps the spikes a plain stride would drop.
std::vector<std::size_t> decimate(const std::vector<double>& y, std::size_t max_points) {
  std::vector<std::size_t> out;
  const std::size_t n = y.size();
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back(i);
    }
    return out;
  }
  const std::size_t per = (n + max_points / 2 - 1) / (max_points / 2); // two points per bucket
  for (std::size_t b = 0; b < n; b += per) {
    const std::size_t e = std::min(n, b + per);
    std::size_t lo = n, hi = n, gap = n;
    for (std::size_t i = b; i < e; ++i) {
      if (!std::isfinite(y[i])) {
        gap = gap == n ? i : gap;
        continue;
      }
      lo = (lo == n || y[i] < y[lo]) ? i : lo;
      hi = (hi == n || y[i] > y[hi]) ? i : hi;
    }
    std::vector<std::size_t> keep;
    for (const std::size_t i : {lo, hi, gap}) {
      if (i != n) {
        keep.push_back(i);
      }
    }
    std::sort(keep.begin(), keep.end());
    keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
    out.insert(out.end(), keep.begin(), keep.end());
  }
  return out;
}

/// Tick label decimals for a tick spacing.
int decimalsFor(double step) { return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9)); }

/// A small line chart over the run's time: axes with ticks and labels, reference lines dashed,
/// a legend when it has several lines.
std::string lineChart(const Chart& c, const std::vector<double>& t) {
  constexpr double kW = 440.0, kH = 230.0;                             // [px]
  constexpr double kLeft = 58.0, kRight = 14.0, kTop = 30.0, kBottom = 40.0; // [px]
  const double pw = kW - kLeft - kRight;
  const double ph = kH - kTop - kBottom;

  double t_max = 0.0;
  for (const double v : t) {
    t_max = std::isfinite(v) ? std::max(t_max, v) : t_max;
  }
  t_max = t_max > 0.0 ? t_max : 1.0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Line& l : c.lines) {
    for (const double v : l.y) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  for (const auto& r : c.refs) {
    lo = std::min(lo, r.first);
    hi = std::max(hi, r.first);
  }
  if (!(lo <= hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  lo = std::isfinite(c.y_min) ? c.y_min : lo;
  hi = std::isfinite(c.y_max) ? c.y_max : hi;
  if (hi - lo < 1e-9) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double ys = niceStep(hi - lo, 4.0);
  if (!std::isfinite(c.y_min)) {
    lo = std::floor(lo / ys) * ys;
  }
  if (!std::isfinite(c.y_max)) {
    hi = std::ceil(hi / ys) * ys;
  }
  const double xs = niceStep(t_max, 6.0);
  const double x_hi = std::ceil(t_max / xs - 1e-9) * xs;
  const auto X = [&](double v) { return kLeft + v / x_hi * pw; };
  const auto Y = [&](double v) { return kTop + (hi - v) / (hi - lo) * ph; };

  Svg svg;
  svg.raw("<svg id=\"" + c.id + "\" class=\"plot\" width=\"" + fx(kW, 0) + "\" height=\"" + fx(kH, 0) +
          "\" viewBox=\"0 0 " + fx(kW, 0) + " " + fx(kH, 0) +
          "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n");
  svg.title(c.title);
  svg.raw("<defs><clipPath id=\"clip-" + c.id + "\"><rect x=\"" + fx(kLeft) + "\" y=\"" + fx(kTop) +
          "\" width=\"" + fx(pw) + "\" height=\"" + fx(ph) + "\"/></clipPath></defs>\n");
  svg.text(kLeft, 18.0, c.title, 13, "font-weight=\"bold\"");
  // Grid and ticks.
  svg.raw("<g class=\"axes\" stroke=\"#e6e6e6\" stroke-width=\"0.7\">\n");
  for (long i = 0; lo + i * ys <= hi + 1e-9 * ys; ++i) {
    svg.line(kLeft, Y(lo + i * ys), kLeft + pw, Y(lo + i * ys), "");
  }
  for (long i = 0; i * xs <= x_hi + 1e-9 * xs; ++i) {
    svg.line(X(i * xs), kTop, X(i * xs), kTop + ph, "");
  }
  svg.raw("</g>\n<g fill=\"#333333\">\n");
  for (long i = 0; lo + i * ys <= hi + 1e-9 * ys; ++i) {
    svg.text(kLeft - 6.0, Y(lo + i * ys) + 4.0, fx(lo + i * ys, decimalsFor(ys)), 11, "text-anchor=\"end\"");
  }
  for (long i = 0; i * xs <= x_hi + 1e-9 * xs; ++i) {
    svg.text(X(i * xs), kTop + ph + 15.0, fx(i * xs, decimalsFor(xs)), 11, "text-anchor=\"middle\"");
  }
  svg.text(kLeft + 0.5 * pw, kH - 6.0, "t [s]", 11, "text-anchor=\"middle\"");
  const double ylx = 14.0, yly = kTop + 0.5 * ph;
  svg.text(ylx, yly, c.y_label, 11,
           "text-anchor=\"middle\" transform=\"rotate(-90 " + fx(ylx) + " " + fx(yly) + ")\"");
  svg.raw("</g>\n");
  svg.rect(kLeft, kTop, pw, ph, "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"");

  svg.raw("<g clip-path=\"url(#clip-" + c.id + ")\">\n");
  for (const auto& [value, label] : c.refs) {
    svg.line(kLeft, Y(value), kLeft + pw, Y(value),
             "class=\"ref\" stroke=\"#c62828\" stroke-width=\"1\" stroke-dasharray=\"5,3\"");
    svg.text(kLeft + pw - 4.0, Y(value) - 4.0, label, 10, "text-anchor=\"end\" fill=\"#c62828\"");
  }
  for (const Line& l : c.lines) {
    std::vector<std::pair<double, double>> run;
    const auto flush = [&] {
      if (!run.empty()) {
        svg.polyline(run, "class=\"series\" stroke=\"" + l.colour +
                                "\" stroke-width=\"1.6\" stroke-linejoin=\"round\" data-series=\"" +
                                esc(l.label) + "\"");
        run.clear();
      }
    };
    for (const std::size_t i : decimate(l.y, kHtmlPlotPoints)) {
      if (i >= t.size() || !std::isfinite(t[i]) || !std::isfinite(l.y[i])) {
        if (!c.join_gaps) {
          flush();
        }
        continue;
      }
      if (l.step && !run.empty()) {
        run.emplace_back(X(t[i]), run.back().second);
      }
      run.emplace_back(X(t[i]), Y(l.y[i]));
    }
    flush();
  }
  svg.raw("</g>\n");
  if (c.lines.size() > 1) {
    double lx = kLeft + pw - 8.0;
    for (auto it = c.lines.rbegin(); it != c.lines.rend(); ++it) {
      const double w = 22.0 + 7.0 * static_cast<double>(it->label.size());
      lx -= w;
      svg.line(lx, kTop + 12.0, lx + 14.0, kTop + 12.0, "stroke=\"" + it->colour + "\" stroke-width=\"2\"");
      svg.text(lx + 18.0, kTop + 16.0, it->label, 11, "");
    }
  }
  svg.close();
  return std::move(svg.str());
}

std::vector<double> column(const std::vector<TimelineSample>& tl, double TimelineSample::*m) {
  std::vector<double> out;
  out.reserve(tl.size());
  for (const TimelineSample& s : tl) {
    out.push_back(s.*m);
  }
  return out;
}

std::vector<double> countColumn(const std::vector<TimelineSample>& tl, std::uint32_t TimelineSample::*m) {
  std::vector<double> out;
  out.reserve(tl.size());
  for (const TimelineSample& s : tl) {
    out.push_back(static_cast<double>(s.*m));
  }
  return out;
}

std::string charts(const RunReport& r, const SceneGeometry& scene) {
  const auto& tl = r.timeline;
  const std::vector<double> t = column(tl, &TimelineSample::t);
  const auto one = [&](std::string id, std::string title, std::string unit, double TimelineSample::*m,
                       std::string colour) {
    Chart c;
    c.id = std::move(id);
    c.title = std::move(title);
    c.y_label = std::move(unit);
    c.lines.push_back({c.title, std::move(colour), column(tl, m), false});
    return c;
  };
  std::vector<Chart> all;
  Chart order = one("plot-order", "Order", "order [-]", &TimelineSample::order, "#1565c0");
  const auto& ov = order.lines[0].y;
  const bool negative = std::any_of(ov.begin(), ov.end(), [](double v) { return v < 0.0; });
  order.y_min = negative ? -1.0 : 0.0;
  order.y_max = 1.05; // room above 1, where the line mostly is, so that the frame does not hide it
  all.push_back(order);
  for (auto [id, title, m, colour] :
       {std::make_tuple("plot-safety", "Safety", &TimelineSample::safety, "#2e7d32"),
        std::make_tuple("plot-union", "Union", &TimelineSample::union_, "#6a1b9a"),
        std::make_tuple("plot-connectivity", "Algebraic connectivity", &TimelineSample::connectivity, "#00838f")}) {
    Chart c = one(id, title, "[-]", m, colour);
    c.y_min = 0.0;
    c.y_max = 1.05;
    c.join_gaps = true; // connectivity: not sampled at every tick of a large swarm
    all.push_back(c);
  }
  Chart sep = one("plot-min-separation", "Min separation", "[m]", &TimelineSample::min_separation, "#ef6c00");
  sep.y_min = 0.0;
  if (scene.collision_radius > 0.0) {
    sep.refs.emplace_back(scene.collision_radius, "collision radius " + fx(scene.collision_radius, 2) + " m");
  }
  all.push_back(sep);
  Chart clear = one("plot-min-clearance", "Min threat clearance", "[m]", &TimelineSample::min_clearance, "#ad1457");
  clear.refs.emplace_back(0.0, "threat edge");
  all.push_back(clear);
  Chart arrivals;
  arrivals.id = "plot-arrivals";
  arrivals.title = "Arrivals";
  arrivals.y_label = "UAVs";
  arrivals.y_min = 0.0;
  arrivals.y_max = 1.05 * std::max(1.0, static_cast<double>(r.uav_count));
  arrivals.lines.push_back({"arrived", "#2e7d32", countColumn(tl, &TimelineSample::arrived), true});
  arrivals.lines.push_back({"flying", "#1565c0", countColumn(tl, &TimelineSample::active), true});
  arrivals.lines.push_back({"intervening (safety filter)", "#c62828", countColumn(tl, &TimelineSample::intervening), true});
  all.push_back(arrivals);

  std::string out = "<div class=\"plots\">\n";
  for (const Chart& c : all) {
    out += lineChart(c, t);
  }
  return out + "</div>\n";
}

// ---------------------------------------------------------------------------------------------
// Header and tables

std::string card(const std::string& id, const std::string& key, const std::string& value, bool bad = false) {
  return "<div class=\"card" + std::string(bad ? " bad" : "") + "\" id=\"" + id + "\"><div class=\"v\">" + value +
         "</div><div class=\"k\">" + esc(key) + "</div></div>\n";
}

std::string header(const RunReport& r) {
  const std::string name = r.scenario.empty() ? std::string("run") : r.scenario;
  std::string h = "<header>\n<h1 id=\"scenario\">" + esc(name) + "</h1>\n";
  h += "<div class=\"sub\">" + esc(r.scenario_source) + " &#183; <span id=\"mode\">" + esc(r.mode) + "</span> clock";
  if (r.route.present) {
    h += " &#183; route mode " + esc(r.route.mode) + ", k = " + num(r.route.k, 2);
  }
  h += "</div>\n";
  h += std::string("<div class=\"verdict ") + (r.success ? "ok" : "fail") + "\"><span id=\"success\">" +
       (r.success ? "SUCCEEDED" : "FAILED") + "</span></div><span class=\"why\" id=\"end-reason\">" +
       esc(r.end_reason) + "</span>\n";
  h += "<div class=\"cards\">\n";
  h += card("arrivals", "arrived", std::to_string(r.arrived_count) + " / " + std::to_string(r.uav_count),
            r.arrived_count < r.uav_count);
  h += card("mission-time", "mission time [s]", num(r.mission_time_s, 2));
  h += card("threat-entries", "threat entries", std::to_string(r.threat_entries_total), r.threat_entries_total > 0);
  h += card("collisions", "collisions", std::to_string(r.collisions), r.collisions > 0);
  h += card("min-separation", "min separation [m]", num(r.min_separation, 2));
  h += card("min-clearance", "min threat clearance [m]", num(r.min_threat_clearance, 2),
            std::isfinite(r.min_threat_clearance) && r.min_threat_clearance < 0.0);
  if (r.route.present) {
    h += card("route-length", "route length [m]", num(r.route.length, 1));
  }
  h += card("route-versions", "route versions", std::to_string(r.routes.size()));
  h += card("wall-time", "wall time [s]", num(r.wall_time_s, 2));
  if (r.dropped_samples > 0) {
    h += card("dropped", "dropped samples", std::to_string(r.dropped_samples), true);
  }
  const SafetyRecord& f = r.safety_filter;
  h += card("safety-filter", "safety filter: ticks changed (UAVs)",
            f.enabled ? std::to_string(f.ticks_changed) + " (" + std::to_string(f.uavs_changed) + ")" : std::string("off"));
  if (f.enabled) {
    h += card("safety-change", "filter |Δu| max / sum [m/s²]", num(f.change_max, 2) + " / " + num(f.change_sum, 1));
    h += card("safety-relaxed", "filter relaxations (threats)",
              std::to_string(f.ticks_relaxed) + " (" + std::to_string(f.ticks_relaxed_threats) + ")", f.ticks_relaxed_threats > 0);
  }
  return h + "</div>\n</header>\n";
}

/// A table with `id`, its header cells and rows (already <tr>...</tr>); "none" when no row.
std::string table(const std::string& id, const std::vector<std::string>& heads, const std::vector<std::string>& rows) {
  std::string out = "<table id=\"" + id + "\">\n<tr>";
  for (std::size_t i = 0; i < heads.size(); ++i) {
    out += std::string(i == 0 ? "<th class=\"l\">" : "<th>") + esc(heads[i]) + "</th>";
  }
  out += "</tr>\n";
  if (rows.empty()) {
    out += "<tr><td class=\"none\" colspan=\"" + std::to_string(heads.size()) + "\">none</td></tr>\n";
  }
  for (const std::string& row : rows) {
    out += row;
  }
  return out + "</table>\n";
}

std::string cells(const std::vector<std::string>& values, const std::string& attributes = "") {
  std::string out = "<tr" + (attributes.empty() ? std::string() : " " + attributes) + ">";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += std::string(i == 0 ? "<td class=\"l\">" : "<td>") + values[i] + "</td>";
  }
  return out + "</tr>\n";
}

std::string uavLabel(std::uint32_t id) {
  return std::string("<span class=\"sw\" style=\"background:") + uavColour(id) + "\"></span>U" + std::to_string(id);
}

std::string routeTables(const RunReport& r) {
  std::vector<std::string> rows;
  for (const RouteVersionRecord& v : r.routes) {
    const bool flown = r.route.present && v.version == r.route.version;
    rows.push_back(cells({std::to_string(v.version) + (flown ? " (flown last)" : ""), std::to_string(v.picture_version),
                          esc(v.reason), num(v.t, 2), std::to_string(v.tick), num(v.length, 1), num(v.cost, 2),
                          std::to_string(v.waypoints.size())},
                         "data-route-version=\"" + std::to_string(v.version) + "\""));
  }
  std::string out = table("routes", {"version", "picture", "reason", "t [s]", "tick", "length [m]", "cost", "waypoints"}, rows);
  rows.clear();
  for (const ReplanRecord& p : r.replans) {
    rows.push_back(cells({std::to_string(p.picture_version), esc(p.reason), num(p.t, 2), std::to_string(p.tick),
                          p.route_version != 0 ? std::to_string(p.route_version) : "&#8211;", timeOr(p.t_flown),
                          p.latency_ticks >= 0 ? std::to_string(p.latency_ticks) : "&#8211;",
                          timeOr(p.latency_wall_ms, 1)}));
  }
  out += "<h2>Replans</h2>\n";
  return out + table("replans", {"picture", "reason", "t [s]", "tick", "route version", "flown at [s]",
                                 "latency [ticks]", "latency [ms]"}, rows);
}

std::string uavTable(const RunReport& r) {
  std::vector<std::string> rows;
  for (const UavRecord& u : r.uavs) {
    rows.push_back(cells({uavLabel(u.id), "<span class=\"st-" + esc(u.status) + "\">" + esc(u.status) + "</span>",
                          timeOr(u.arrival_time_s), num(u.path_length, 1), std::to_string(u.threat_entries),
                          timeOr(u.lost_time_s), u.loss_reason.empty() ? "&#8211;" : esc(u.loss_reason),
                          std::to_string(u.safety_filter.ticks_changed), num(u.safety_filter.change_max, 2),
                          std::to_string(u.safety_filter.ticks_relaxed)},
                         "data-uav=\"" + std::to_string(u.id) + "\""));
  }
  return table("uavs", {"UAV", "status", "arrival [s]", "path length [m]", "threat entries", "lost at [s]", "why",
                        "filter ticks", "filter max |Δu| [m/s²]", "filter relaxed"}, rows);
}

std::string eventTables(const RunReport& r) {
  std::vector<std::string> rows;
  for (const FaultRecord& f : r.faults) {
    rows.push_back(cells({esc(toString(f.kind)), uavLabel(f.uav_id), num(f.t_injected, 2), timeOr(f.t_detected),
                          timeOr(f.detection_delay_s, 3), esc(f.outcome)}));
  }
  std::string out = "<h2>Faults</h2>\n" +
                    table("faults", {"kind", "UAV", "injected [s]", "detected [s]", "delay [s]", "outcome"}, rows);
  rows.clear();
  for (const HitRecord& h : r.hits) {
    const std::string other = (h.kind == HitKind::Collision ? "U" : "T") + std::to_string(h.other_id);
    rows.push_back(cells({esc(toString(h.kind)), uavLabel(h.uav_id), other, num(h.t, 2),
                          "(" + num(h.position.x(), 1) + ", " + num(h.position.y(), 1) + ")", num(h.depth, 2)}));
  }
  out += "<h2>Hits</h2>\n" + table("hits", {"kind", "UAV", "with", "t [s]", "position [m]", "depth [m]"}, rows);
  if (!r.warnings.empty()) {
    out += "<h2>Warnings</h2>\n<ul id=\"warnings\">\n";
    for (const std::string& w : r.warnings) {
      out += "<li>" + esc(w) + "</li>\n";
    }
    out += "</ul>\n";
  }
  return out;
}

} // namespace

std::string reportHtml(const RunReport& report, const SceneGeometry& scene, const std::string& trajectory_svg,
                       const std::string& snapshots_svg) {
  const std::string name = report.scenario.empty() ? std::string("run") : report.scenario;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
                  "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n"
                  "<title>" + esc(name) + ": swarmnet run report</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
  h += header(report);
  h += "<main>\n";
  h += "<section id=\"figures\">\n<h2>Route and trajectories</h2>\n<figure id=\"figure-trajectories\">\n" +
       inlineSvg(trajectory_svg, "trj-") + "</figure>\n<h2>Snapshots</h2>\n<figure id=\"figure-snapshots\">\n" +
       inlineSvg(snapshots_svg, "snp-") + "</figure>\n</section>\n";
  h += "<section id=\"metrics\">\n<h2>Metrics over time</h2>\n" + charts(report, scene) + "</section>\n";
  h += "<section id=\"route-versions\">\n<h2>Route versions</h2>\n" + routeTables(report) + "</section>\n";
  h += "<section id=\"uav-outcomes\">\n<h2>UAVs</h2>\n" + uavTable(report) + "</section>\n";
  h += "<section id=\"events\">\n" + eventTables(report) + "</section>\n";
  h += "</main>\n<footer>swarmnet run report. The numbers in full: report.json and trajectories.csv in this "
       "folder.</footer>\n</body>\n</html>\n";
  return h;
}

} // namespace swarmnet::world
