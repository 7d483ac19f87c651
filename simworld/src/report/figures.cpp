// The pictures in the manner of the paper's figures 3 (trajectories.svg: route and trajectories)
// and 6 (snapshots.svg): the map layers of layers.hpp, the UAVs, the legends, drawn with the SVG
// toolkit of svg.hpp.
#include "swarmnet/world/report.hpp"

#include "report/layers.hpp"
#include "report/svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace swarmnet::world {

using namespace report_detail;

// -----------------------------------------------------------------------------------------------
// trajectories.svg (figure 3 style)

std::string trajectorySvg(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                          const std::string& title) {
  constexpr double kPlotPx = 760.0;   // [px] longer side of the plot area
  constexpr double kLeft = 70.0;      // [px]
  constexpr double kTop = 56.0;       // [px]
  constexpr double kBottom = 62.0;    // [px]
  constexpr double kLegendW = 190.0;  // [px]
  constexpr int kFont = 12;           // [px]

  Frame f = makeFrame(scene, samples, kPlotPx);
  f.left = kLeft;
  f.top = kTop;
  const auto tracks = byUav(samples);
  const auto ids = uavIds(scene, tracks);

  const double legend_x = f.left + f.width() + 24.0;
  const bool any_added = std::any_of(scene.threat_history.begin(), scene.threat_history.end(),
                                     [](const ThreatHistory& h) { return h.added; });
  const bool any_moving = std::any_of(scene.threat_history.begin(), scene.threat_history.end(),
                                      [](const ThreatHistory& h) { return h.track.size() >= 2; });
  const bool any_earlier = !scene.earlier_routes.empty();
  const double legend_rows = 7.0 + static_cast<double>(std::min<std::size_t>(ids.size(), 30)) +
                             (any_added ? 1.0 : 0.0) + (any_moving ? 1.0 : 0.0) +
                             (any_earlier ? 1.0 : 0.0);
  const double width = legend_x + kLegendW;
  const double height = std::max(f.top + f.height() + kBottom, f.top + 20.0 + 20.0 * legend_rows);

  Svg svg;
  svg.openPicture(width, height);
  svg.title(title);
  svg.rect(0, 0, width, height, "fill=\"#fafafa\"");
  svg.text(0.5 * width, 30.0, title, 17, "text-anchor=\"middle\" font-weight=\"bold\"");
  drawAxes(svg, f, "plot-clip", 1, kFont);

  svg.raw("<g clip-path=\"url(#plot-clip)\">\n");
  drawVoronoi(svg, f, scene.voronoi_edges);
  drawThreats(svg, f, scene.threats, true, kFont);
  drawThreatHistory(svg, f, scene, kFont);
  drawEarlierRoutes(svg, f, scene.earlier_routes, 2.5);
  drawRoute(svg, f, scene.route, 4.0, false, kFont);

  // Trajectories, one colour per UAV, with a dot at the last sample.
  svg.raw("<g id=\"trajectories\">\n");
  for (const auto& [id, track] : tracks) {
    std::vector<Vec2> pts;
    pts.reserve(track.size());
    for (const TrajectorySample* s : track) {
      pts.push_back(s->position);
    }
    svg.polyline(f, pts,
                 std::string("class=\"trajectory\" stroke=\"") + uavColour(id) +
                     "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" data-uav=\"" +
                     std::to_string(id) + "\"");
    svg.circle(f.X(pts.back().x()), f.Y(pts.back().y()), 2.6,
               std::string("fill=\"") + uavColour(id) + "\"");
  }
  svg.raw("</g>\n");

  // Waypoint numbers above the trajectories so that they stay readable.
  drawRoute(svg, f, scene.route, 0.0, true, kFont);

  // Starts: a square in the UAV's colour and its label; UAVs without a start: label at the first
  // sample.
  svg.raw("<g id=\"starts\">\n");
  for (const std::uint32_t id : ids) {
    Vec2 p;
    bool have = false;
    if (id >= 1 && id <= scene.starts.size() && isFinite(scene.starts[id - 1])) {
      p = scene.starts[id - 1];
      have = true;
      const double x = f.X(p.x());
      const double y = f.Y(p.y());
      svg.rect(x - 3.5, y - 3.5, 7.0, 7.0,
               std::string("fill=\"") + uavColour(id) + "\" stroke=\"#000000\" stroke-width=\"0.8\"");
    } else if (const auto it = tracks.find(id); it != tracks.end()) {
      p = it->second.front()->position;
      have = true;
    }
    if (have) {
      svg.text(f.X(p.x()) + 5.0, f.Y(p.y()) - 4.0, "U" + std::to_string(id), kFont - 3,
               std::string("fill=\"") + uavColour(id) +
                   "\" font-weight=\"bold\" stroke=\"#ffffff\" stroke-width=\"2\" "
                   "paint-order=\"stroke\"");
    }
  }
  svg.raw("</g>\n");
  drawTarget(svg, f, scene.target, true, kFont);
  svg.raw("</g>\n");
  svg.rect(f.left, f.top, f.width(), f.height(), "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"");

  // Legend: one row a symbol, its label at lx + 26, 20 px apart.
  double y = f.top + 14.0;
  const double lx = legend_x;
  const auto label = [&](const std::string& text) {
    svg.text(lx + 26.0, y, text, kFont);
    y += 20.0;
  };
  const auto lineRow = [&](const std::string& style, const std::string& text) {
    svg.line(lx, y - 4.0, lx + 20.0, y - 4.0, style);
    label(text);
  };
  const auto discRow = [&](const char* fill, const char* stroke, const std::string& extra, const std::string& text) {
    svg.circle(lx + 10.0, y - 4.0, 7.0,
               std::string("fill=\"") + fill + "\" fill-opacity=\"0.22\" stroke=\"" + stroke + "\"" + extra);
    label(text);
  };
  svg.raw("<g id=\"legend\" font-size=\"12\">\n");
  svg.text(lx, y, "Legend", 13, "font-weight=\"bold\"");
  y += 20.0;
  discRow(kThreatFill, kThreatStroke, "", "Threat Ti, radius r [m]");
  if (any_added) {
    discRow(kAddedFill, kAddedStroke, " stroke-dasharray=\"6,3\"", "Added threat (its times)");
  }
  if (any_moving) {
    svg.line(lx, y - 4.0, lx + 14.0, y - 4.0,
             std::string("stroke=\"") + kThreatStroke + "\" stroke-width=\"1.5\" stroke-dasharray=\"4,3\"");
    svg.circle(lx + 17.0, y - 4.0, 4.0,
               std::string("fill=\"") + kThreatFill + "\" fill-opacity=\"0.45\" stroke=\"" + kThreatStroke + "\"");
    label("Moving threat's track");
  }
  lineRow(std::string("stroke=\"") + kVoronoiColour + "\" stroke-width=\"0.9\" stroke-dasharray=\"5,3\"",
          "Voronoi edge");
  lineRow(std::string("stroke=\"") + kRouteColour + "\" stroke-width=\"4\" stroke-opacity=\"0.8\"", "Planned route");
  if (any_earlier) {
    lineRow(std::string("stroke=\"") + kRouteColour +
                "\" stroke-width=\"2.5\" stroke-opacity=\"0.35\" stroke-dasharray=\"7,4\"",
            "Earlier route versions");
  }
  svg.circle(lx + 10.0, y - 4.0, 4.5, std::string("fill=\"#ffffff\" stroke=\"") + kRouteColour + "\" stroke-width=\"2\"");
  label("Waypoint (numbered)");
  svg.rect(lx + 6.5, y - 7.5, 7.0, 7.0, "fill=\"#bbbbbb\" stroke=\"#000000\" stroke-width=\"0.8\"");
  label("Start");
  svg.star(lx + 10.0, y - 4.0, 8.0, "fill=\"#ffd600\" stroke=\"#000000\" stroke-width=\"1\"");
  svg.text(lx + 26.0, y, "Target", kFont);
  y += 24.0;
  std::size_t shown = 0;
  for (const std::uint32_t id : ids) {
    if (shown == 30) {
      svg.text(lx + 26.0, y, "... " + std::to_string(ids.size() - shown) + " more", kFont);
      break;
    }
    lineRow(std::string("stroke=\"") + uavColour(id) + "\" stroke-width=\"2\"", "U" + std::to_string(id) + " trajectory");
    ++shown;
  }
  svg.raw("</g>\n");
  svg.close();
  return std::move(svg.str());
}

// -----------------------------------------------------------------------------------------------
// snapshots.svg (figure 6 style)

std::string snapshotsSvg(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                         const std::vector<double>& times, const std::string& title) {
  constexpr double kPanelPx = 440.0;  // [px] longer side of one panel's plot area
  constexpr double kPanelLeft = 58.0; // [px] room for the y labels
  constexpr double kPanelTop = 12.0;  // [px]
  constexpr double kPanelBottom = 54.0; // [px] room for the x labels
  constexpr double kPanelRight = 30.0;  // [px] room for the last x label
  constexpr double kTitleH = 48.0;    // [px]
  constexpr double kLegendH = 40.0;   // [px]
  constexpr int kFont = 11;           // [px]

  const std::size_t n = std::max<std::size_t>(times.size(), 1);
  const std::size_t cols = n <= 3 ? n : (n == 4 ? 2 : 3);
  const std::size_t rows = (n + cols - 1) / cols;

  const Frame base = makeFrame(scene, samples, kPanelPx);
  const double cell_w = kPanelLeft + base.width() + kPanelRight;
  const double cell_h = kPanelTop + base.height() + kPanelBottom;
  const double width = std::max(static_cast<double>(cols) * cell_w, 520.0);
  const double height = kTitleH + static_cast<double>(rows) * cell_h + kLegendH;

  const auto tracks = byUav(samples);
  // The scenario's threats that the panels draw from their history, as they were at the time.
  std::vector<bool> hidden;
  for (const ThreatHistory& h : scene.threat_history) {
    if (isScenarioThreat(scene, h)) {
      hidden.resize(scene.threats.size(), false);
      hidden[h.id - 1] = true;
    }
  }

  Svg svg;
  svg.openPicture(width, height);
  svg.title(title);
  svg.rect(0, 0, width, height, "fill=\"#fafafa\"");
  svg.text(0.5 * width, 30.0, title, 17, "text-anchor=\"middle\" font-weight=\"bold\"");

  for (std::size_t k = 0; k < times.size(); ++k) {
    Frame f = base;
    f.left = static_cast<double>(k % cols) * cell_w + kPanelLeft;
    f.top = kTitleH + static_cast<double>(k / cols) * cell_h + kPanelTop;
    const std::string clip = "clip-panel-" + std::to_string(k);
    svg.raw("<g id=\"panel-" + std::to_string(k) + "\">\n");
    drawAxes(svg, f, clip, 2, kFont);

    // The panel's time: the sample time nearest the requested one.
    const double asked = times[k];
    double t_panel = asked;
    bool have_data = false;
    if (std::isfinite(asked)) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& entry : tracks) {
        for (const TrajectorySample* s : entry.second) {
          const double d = std::abs(s->t - asked);
          if (d < best) {
            best = d;
            t_panel = s->t;
            have_data = true;
          }
        }
      }
    }

    svg.raw("<g clip-path=\"url(#" + clip + ")\">\n");
    drawThreats(svg, f, scene.threats, false, kFont - 1, hidden);
    drawThreatsAt(svg, f, scene, t_panel, kFont - 1);
    drawEarlierRoutes(svg, f, scene.earlier_routes, 1.5);
    drawRoute(svg, f, scene.route, 2.5, false, kFont);
    drawTarget(svg, f, scene.target, false, kFont);
    if (have_data) {
      for (const auto& [id, track] : tracks) {
        // This UAV's sample nearest the panel time.
        const TrajectorySample* now = nullptr;
        double best = std::numeric_limits<double>::infinity();
        for (const TrajectorySample* s : track) {
          const double d = std::abs(s->t - t_panel);
          if (d < best) {
            best = d;
            now = s;
          }
        }
        if (now == nullptr || best > kSnapshotTolerance) {
          continue; // not flying at that time (absent or lost)
        }
        std::vector<Vec2> trail;
        for (const TrajectorySample* s : track) {
          if (s->t >= now->t - kSnapshotTrail && s->t <= now->t) {
            trail.push_back(s->position);
          }
        }
        const std::string colour = uavColour(id);
        if (trail.size() >= 2) {
          svg.polyline(f, trail,
                       "class=\"trail\" stroke=\"" + colour + "\" stroke-width=\"1.3\" stroke-opacity=\"0.75\" "
                       "data-uav=\"" + std::to_string(id) + "\"");
        }
        const double x = f.X(now->position.x());
        const double y = f.Y(now->position.y());
        if (isFinite(now->velocity)) {
          // Heading tick: where the UAV will be in 0.4 s at its current velocity.
          const Vec2 ahead = now->position + 0.4 * now->velocity;
          svg.line(x, y, f.X(ahead.x()), f.Y(ahead.y()),
                   "stroke=\"" + colour + "\" stroke-width=\"1.5\"");
        }
        svg.circle(x, y, 3.6, "class=\"uav\" data-uav=\"" + std::to_string(id) + "\" fill=\"" +
                                  colour + "\" stroke=\"#000000\" stroke-width=\"0.6\"");
      }
    }
    svg.raw("</g>\n");
    svg.rect(f.left, f.top, f.width(), f.height(),
             "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"");

    // The time, written in the panel's top-left corner.
    std::string label = std::isfinite(asked) ? "t = " + fx(t_panel, 1) + " s" : "t = ?";
    if (!have_data) {
      label += " (no data)";
    } else if (std::abs(t_panel - asked) > 0.05) {
      label += " (asked " + fx(asked, 1) + " s)";
    }
    svg.rect(f.left + 6.0, f.top + 6.0, 9.0 + 8.0 * static_cast<double>(label.size()), 22.0,
             "fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#999999\" stroke-width=\"0.6\"");
    svg.text(f.left + 12.0, f.top + 22.0, label, 14, "font-weight=\"bold\"");
    svg.raw("</g>\n");
  }

  // Legend along the bottom.
  const double ly = height - 0.5 * kLegendH + 4.0;
  double lx = 16.0;
  svg.raw("<g id=\"legend\">\n");
  svg.circle(lx + 7.0, ly - 4.0, 6.0,
             std::string("fill=\"") + kThreatFill + "\" fill-opacity=\"0.22\" stroke=\"" +
                 kThreatStroke + "\"");
  svg.text(lx + 18.0, ly, "Threat", kFont + 1);
  lx += 72.0;
  if (std::any_of(scene.threat_history.begin(), scene.threat_history.end(),
                  [](const ThreatHistory& h) { return h.added; })) {
    svg.circle(lx + 7.0, ly - 4.0, 6.0,
               std::string("fill=\"") + kAddedFill + "\" fill-opacity=\"0.22\" stroke=\"" +
                   kAddedStroke + "\" stroke-dasharray=\"6,3\"");
    svg.text(lx + 18.0, ly, "Added threat", kFont + 1);
    lx += 110.0;
  }
  svg.line(lx, ly - 4.0, lx + 18.0, ly - 4.0,
           std::string("stroke=\"") + kRouteColour + "\" stroke-width=\"2.5\" stroke-opacity=\"0.8\"");
  svg.text(lx + 24.0, ly, "Route", kFont + 1);
  lx += 72.0;
  if (!scene.earlier_routes.empty()) {
    svg.line(lx, ly - 4.0, lx + 18.0, ly - 4.0,
             std::string("stroke=\"") + kRouteColour +
                 "\" stroke-width=\"1.5\" stroke-opacity=\"0.35\" stroke-dasharray=\"7,4\"");
    svg.text(lx + 24.0, ly, "Earlier routes", kFont + 1);
    lx += 112.0;
  }
  svg.star(lx + 7.0, ly - 4.0, 7.0, "fill=\"#ffd600\" stroke=\"#000000\" stroke-width=\"1\"");
  svg.text(lx + 18.0, ly, "Target", kFont + 1);
  lx += 72.0;
  svg.circle(lx + 7.0, ly - 4.0, 3.6, "fill=\"#888888\" stroke=\"#000000\" stroke-width=\"0.6\"");
  svg.text(lx + 16.0, ly,
           "UAV, heading, trail of the last " + fx(kSnapshotTrail, 0) + " s:", kFont + 1);
  lx += 250.0;
  for (const auto& entry : tracks) {
    if (lx > width - 40.0) {
      break;
    }
    const std::string colour = uavColour(entry.first);
    svg.circle(lx + 4.0, ly - 4.0, 3.6, "fill=\"" + colour + "\" stroke=\"#000000\" stroke-width=\"0.6\"");
    svg.text(lx + 10.0, ly, "U" + std::to_string(entry.first), kFont, "fill=\"" + colour + "\"");
    lx += 40.0;
  }
  svg.raw("</g>\n");
  svg.close();
  return std::move(svg.str());
}

// -----------------------------------------------------------------------------------------------

std::vector<double> defaultSnapshotTimes(double mission_time_s) {
  const double t_end = mission_time_s;
  if (!std::isfinite(t_end) || t_end <= 0.0) {
    return {};
  }
  constexpr std::array<double, 3> kPaperTimes = {5.4, 9.7, 14.6}; // [s] figure 6
  std::vector<double> times;
  for (const double t : kPaperTimes) {
    if (t <= t_end) {
      times.push_back(t);
    }
  }
  const double last = times.empty() ? 0.0 : times.back();
  if (t_end - last > 1.0) {
    times.push_back(t_end);
  }
  if (times.size() < 3) {
    times = {0.25 * t_end, 0.5 * t_end, 0.75 * t_end, t_end};
  }
  return times;
}

} // namespace swarmnet::world
