// The pictures in the manner of the paper's figures 3 (trajectories.svg: route and trajectories)
// and 6 (snapshots.svg), drawn with the SVG toolkit of svg.hpp.
#include "swarmnet/world/report.hpp"

#include "report/svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace swarmnet::world {
namespace {

using namespace report_detail;

/// [s] A threat event at t is in effect from t - this on (as kEventTimeTolerance of the threat
/// picture): a sample time that rounds a hair below it still sees it.
constexpr double kHistoryTimeTolerance = 1.0e-9;

/// True when `h` exists at time t [s].
bool aliveAt(const ThreatHistory& h, double t) {
  return t >= h.t_appeared - kHistoryTimeTolerance &&
         (h.t_removed < 0.0 || t < h.t_removed - kHistoryTimeTolerance);
}

/// [m] The centre of `h` at time t [s]: linear between the corners of its track (exact for its
/// piecewise constant velocity), its first or last point outside them.
Vec2 centreAt(const ThreatHistory& h, double t) {
  const auto& track = h.track;
  if (t <= track.front().first) {
    return track.front().second;
  }
  for (std::size_t i = 1; i < track.size(); ++i) {
    const auto& [ta, ca] = track[i - 1];
    const auto& [tb, cb] = track[i];
    if (t <= tb) {
      return tb > ta ? Vec2(ca + (cb - ca) * ((t - ta) / (tb - ta))) : cb;
    }
  }
  return track.back().second;
}

/// True when `h` is one of the scenario's threats, which drawThreats draws at its start.
bool isScenarioThreat(const SceneGeometry& scene, const ThreatHistory& h) {
  return !h.added && h.id >= 1 && h.id <= scene.threats.size();
}

/// Plot area covering the scene and the samples with a margin, snapped to ticks, whose longer side
/// is `max_px` pixels.
Frame makeFrame(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                double max_px) {
  Bounds b;
  for (const Threat& t : scene.threats) {
    b.add(t.center, std::max(0.0, t.radius));
  }
  b.add(scene.target);
  for (const Vec2& s : scene.starts) {
    b.add(s);
  }
  for (const Vec2& p : scene.route) {
    b.add(p);
  }
  for (const auto& route : scene.earlier_routes) {
    for (const Vec2& p : route) {
      b.add(p);
    }
  }
  for (const ThreatHistory& h : scene.threat_history) {
    for (const auto& point : h.track) {
      b.add(point.second, std::max(0.0, h.radius));
    }
  }
  for (const TrajectorySample& s : samples) {
    if (std::isfinite(s.t)) {
      b.add(s.position);
    }
  }
  if (!b.valid()) {
    b.add(Vec2(-10.0, -10.0));
    b.add(Vec2(10.0, 10.0));
  }
  // At least 20 m in each direction, then a margin of 5 % + 5 m.
  const double cx = 0.5 * (b.xmin + b.xmax);
  const double cy = 0.5 * (b.ymin + b.ymax);
  const double hx = std::max(0.5 * (b.xmax - b.xmin), 10.0);
  const double hy = std::max(0.5 * (b.ymax - b.ymin), 10.0);
  const double pad = 0.05 * std::max(hx, hy) * 2.0 + 5.0;
  Frame f;
  f.step = niceStep(2.0 * std::max(hx, hy) + 2.0 * pad, 8.0);
  f.xmin = std::floor((cx - hx - pad) / f.step) * f.step;
  f.xmax = std::ceil((cx + hx + pad) / f.step) * f.step;
  f.ymin = std::floor((cy - hy - pad) / f.step) * f.step;
  f.ymax = std::ceil((cy + hy + pad) / f.step) * f.step;
  f.scale = max_px / std::max(f.xmax - f.xmin, f.ymax - f.ymin);
  return f;
}

/// `hidden[i]`: threat i is not drawn (the snapshots draw it from its history instead).
void drawThreats(Svg& svg, const Frame& f, const std::vector<Threat>& threats, bool radii,
                 int font_size, const std::vector<bool>& hidden = {}) {
  svg.raw("<g id=\"threats\">\n");
  for (std::size_t i = 0; i < threats.size(); ++i) {
    const Threat& t = threats[i];
    if (!isFinite(t.center) || !std::isfinite(t.radius) || (i < hidden.size() && hidden[i])) {
      continue;
    }
    const double cx = f.X(t.center.x());
    const double cy = f.Y(t.center.y());
    const double r = std::max(0.0, t.radius) * f.scale;
    svg.circle(cx, cy, r,
               std::string("class=\"threat\" fill=\"") + kThreatFill + "\" fill-opacity=\"0.22\" stroke=\"" +
                   kThreatStroke + "\" stroke-width=\"1.2\"");
    const std::string label = "T" + std::to_string(i + 1);
    if (radii) {
      svg.circle(cx, cy, 1.6, std::string("fill=\"") + kThreatStroke + "\"");
      // Radius drawn toward the north-east with its value, the label at the centre.
      const double a = kPi / 4.0;
      svg.line(cx, cy, cx + r * std::cos(a), cy - r * std::sin(a),
               std::string("stroke=\"") + kThreatStroke + "\" stroke-width=\"0.8\"");
      svg.text(cx, cy + font_size + 2.0, label, font_size,
               std::string("text-anchor=\"middle\" font-weight=\"bold\" fill=\"") +
                   kThreatStroke + "\"");
      svg.text(cx + 0.5 * r * std::cos(a) + 3.0, cy - 0.5 * r * std::sin(a) - 2.0,
               "r=" + fx(t.radius, t.radius == std::floor(t.radius) ? 0 : 1), font_size - 2,
               std::string("fill=\"") + kThreatStroke + "\"");
    } else {
      svg.text(cx, cy + 0.35 * font_size, label, font_size,
               std::string("text-anchor=\"middle\" fill=\"") + kThreatStroke + "\"");
    }
  }
  svg.raw("</g>\n");
}

/// Fill, stroke and dashes of a history threat's disc; `opacity` of the fill.
std::string historyDiscStyle(const ThreatHistory& h, double opacity) {
  return std::string("fill=\"") + (h.added ? kAddedFill : kThreatFill) + "\" fill-opacity=\"" +
         fx(opacity) + "\" stroke=\"" + (h.added ? kAddedStroke : kThreatStroke) +
         "\" stroke-width=\"1.2\"" + (h.added ? " stroke-dasharray=\"6,3\"" : "");
}

/// Figure-3 style: the threats that were not simply there for the whole run. An added one dashed
/// in its own colour, labelled with its times; a moving one as its track, faded at its start (the
/// scenario's disc, drawn by drawThreats, for the scenario's threats) and solid where it was last;
/// a removed scenario threat with the time it went.
void drawThreatHistory(Svg& svg, const Frame& f, const SceneGeometry& scene, int font_size) {
  if (scene.threat_history.empty()) {
    return;
  }
  const std::string halo = " stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\"";
  svg.raw("<g id=\"threat-history\">\n");
  for (const ThreatHistory& h : scene.threat_history) {
    if (h.track.empty() || !std::isfinite(h.radius)) {
      continue;
    }
    const std::string name = "T" + std::to_string(h.id);
    const std::string stroke = h.added ? kAddedStroke : kThreatStroke;
    const std::string cls = h.added ? "added-threat" : "history-threat";
    const double r = std::max(0.0, h.radius) * f.scale;
    const bool moving = h.track.size() >= 2;
    const Vec2& start = h.track.front().second;
    if (!isScenarioThreat(scene, h) && isFinite(start)) {
      svg.circle(f.X(start.x()), f.Y(start.y()), r,
                 "class=\"" + cls + "\" " + historyDiscStyle(h, moving ? 0.10 : 0.22));
    }
    if (moving) {
      std::vector<Vec2> centres;
      for (const auto& point : h.track) {
        centres.push_back(point.second);
      }
      svg.polyline(f, centres, "class=\"threat-track\" stroke=\"" + stroke +
                                   "\" stroke-width=\"1.5\" stroke-dasharray=\"4,3\"");
      for (std::size_t i = 1; i < centres.size(); ++i) {
        const Vec2& a = centres[i - 1];
        const Vec2& b = centres[i];
        if (isFinite(a) && isFinite(b) && (b - a).norm() * f.scale > 1.0) {
          const Vec2 m = 0.5 * (a + b);
          svg.arrow(f.X(m.x()), f.Y(m.y()), f.X(b.x()) - f.X(a.x()), f.Y(b.y()) - f.Y(a.y()), 9.0,
                    "class=\"threat-arrow\" fill=\"" + stroke + "\"");
        }
      }
      const auto& [t_last, end] = h.track.back();
      if (isFinite(end)) {
        const double ex = f.X(end.x());
        const double ey = f.Y(end.y());
        svg.circle(ex, ey, r, "class=\"threat-end\" " + historyDiscStyle(h, 0.45));
        svg.text(ex, ey + font_size + 2.0,
                 name + " at " + fx(t_last, 1) + " s" + (h.t_removed >= 0.0 ? ", removed" : ""),
                 font_size - 1,
                 "class=\"threat-label\" text-anchor=\"middle\" fill=\"" + stroke + "\"" + halo);
      }
    }
    if (!isFinite(start)) {
      continue;
    }
    const double cx = f.X(start.x());
    const double cy = f.Y(start.y());
    if (h.added) {
      svg.circle(cx, cy, 1.6, "fill=\"" + stroke + "\"");
      const std::string times = h.t_removed >= 0.0
                                    ? fx(h.t_appeared, 1) + "-" + fx(h.t_removed, 1) + " s"
                                    : "from " + fx(h.t_appeared, 1) + " s";
      svg.text(cx, cy + font_size + 2.0, name + " (" + times + ")", font_size,
               "class=\"threat-label\" text-anchor=\"middle\" font-weight=\"bold\" fill=\"" +
                   stroke + "\"" + halo);
    } else if (h.t_removed >= 0.0 && !moving) {
      // Under drawThreats' label of the scenario's threat (a moving one says it at its end).
      svg.text(cx, cy + 2.0 * (font_size + 2.0), "(until " + fx(h.t_removed, 1) + " s)",
               font_size - 1, "class=\"threat-label\" text-anchor=\"middle\" fill=\"" + stroke +
                                  "\"" + halo);
    }
  }
  svg.raw("</g>\n");
}

/// Figure-6 style: the history's threats that exist at time t [s], where they are then, with the
/// track a moving one has come along. (drawThreats leaves the scenario's among them out.)
void drawThreatsAt(Svg& svg, const Frame& f, const SceneGeometry& scene, double t, int font_size) {
  if (scene.threat_history.empty()) {
    return;
  }
  svg.raw("<g id=\"threat-history\">\n");
  for (const ThreatHistory& h : scene.threat_history) {
    if (h.track.empty() || !std::isfinite(h.radius) || !std::isfinite(t) || !aliveAt(h, t)) {
      continue;
    }
    const Vec2 c = centreAt(h, t);
    if (!isFinite(c)) {
      continue;
    }
    const std::string stroke = h.added ? kAddedStroke : kThreatStroke;
    if (h.track.size() >= 2 && t > h.track.front().first) {
      std::vector<Vec2> come;
      for (const auto& point : h.track) {
        if (point.first < t) {
          come.push_back(point.second);
        }
      }
      come.push_back(c);
      svg.polyline(f, come,
                   "class=\"threat-track\" stroke=\"" + stroke +
                       "\" stroke-width=\"1\" stroke-dasharray=\"3,3\" stroke-opacity=\"0.7\"");
    }
    const double cx = f.X(c.x());
    const double cy = f.Y(c.y());
    svg.circle(cx, cy, std::max(0.0, h.radius) * f.scale,
               std::string("class=\"") + (h.added ? "added-threat" : "threat") + "\" " +
                   historyDiscStyle(h, 0.22));
    svg.text(cx, cy + 0.35 * font_size, "T" + std::to_string(h.id), font_size,
             "text-anchor=\"middle\" fill=\"" + stroke + "\"");
  }
  svg.raw("</g>\n");
}

/// The route versions before the current one, dashed and faded.
void drawEarlierRoutes(Svg& svg, const Frame& f, const std::vector<std::vector<Vec2>>& routes,
                       double width) {
  if (routes.empty()) {
    return;
  }
  svg.raw("<g id=\"earlier-routes\">\n");
  for (std::size_t i = 0; i < routes.size(); ++i) {
    if (routes[i].empty()) {
      continue;
    }
    svg.polyline(f, routes[i],
                 std::string("class=\"earlier-route\" stroke=\"") + kRouteColour +
                     "\" stroke-width=\"" + fx(width, 1) +
                     "\" stroke-opacity=\"0.35\" stroke-dasharray=\"7,4\" "
                     "stroke-linejoin=\"round\" data-route=\"" + std::to_string(i + 1) + "\"");
  }
  svg.raw("</g>\n");
}

void drawVoronoi(Svg& svg, const Frame& f, const std::vector<std::pair<Vec2, Vec2>>& edges) {
  svg.raw(std::string("<g id=\"voronoi\" stroke=\"") + kVoronoiColour +
          "\" stroke-width=\"0.9\" stroke-dasharray=\"5,3\">\n");
  for (const auto& e : edges) {
    if (!isFinite(e.first) || !isFinite(e.second)) {
      continue;
    }
    svg.line(f.X(e.first.x()), f.Y(e.first.y()), f.X(e.second.x()), f.Y(e.second.y()), "");
  }
  svg.raw("</g>\n");
}

void drawRoute(Svg& svg, const Frame& f, const std::vector<Vec2>& route, double width,
               bool numbers, int font_size) {
  if (route.empty()) {
    return;
  }
  svg.raw(numbers ? "<g id=\"waypoints\">\n" : "<g id=\"route\">\n");
  if (width > 0.0) {
    svg.polyline(f, route,
                 std::string("stroke=\"") + kRouteColour + "\" stroke-width=\"" + fx(width, 1) +
                     "\" stroke-opacity=\"0.8\" stroke-linejoin=\"round\" stroke-linecap=\"round\"");
  }
  if (numbers) {
    for (std::size_t i = 0; i < route.size(); ++i) {
      if (!isFinite(route[i])) {
        continue;
      }
      const double x = f.X(route[i].x());
      const double y = f.Y(route[i].y());
      svg.circle(x, y, 4.5,
                 std::string("fill=\"#ffffff\" stroke=\"") + kRouteColour + "\" stroke-width=\"2\"");
      svg.text(x + 6.0, y - 6.0, std::to_string(i + 1), font_size,
               std::string("font-weight=\"bold\" fill=\"") + kRouteColour +
                   "\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\"");
    }
  }
  svg.raw("</g>\n");
}

void drawTarget(Svg& svg, const Frame& f, const Vec2& target, bool label, int font_size) {
  if (!isFinite(target)) {
    return;
  }
  const double x = f.X(target.x());
  const double y = f.Y(target.y());
  svg.star(x, y, 9.0, "fill=\"#ffd600\" stroke=\"#000000\" stroke-width=\"1\"");
  if (label) {
    svg.text(x, y - 13.0,
             "Target (" + fx(target.x(), 0) + ", " + fx(target.y(), 0) + ")", font_size,
             "text-anchor=\"middle\" font-weight=\"bold\" stroke=\"#ffffff\" stroke-width=\"3\" "
             "paint-order=\"stroke\"");
  }
}

/// Finite samples by UAV id, each in time order (stable for equal times).
std::map<std::uint32_t, std::vector<const TrajectorySample*>> byUav(
    const std::vector<TrajectorySample>& samples) {
  std::map<std::uint32_t, std::vector<const TrajectorySample*>> out;
  for (const TrajectorySample& s : samples) {
    if (std::isfinite(s.t) && isFinite(s.position)) {
      out[s.id].push_back(&s);
    }
  }
  for (auto& [id, v] : out) {
    std::stable_sort(v.begin(), v.end(), [](const TrajectorySample* a, const TrajectorySample* b) {
      return a->t < b->t;
    });
  }
  return out;
}

/// All UAV ids of the picture: those with a start and those with samples.
std::vector<std::uint32_t> uavIds(const SceneGeometry& scene,
                                  const std::map<std::uint32_t,
                                                 std::vector<const TrajectorySample*>>& tracks) {
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < scene.starts.size(); ++i) {
    ids.push_back(static_cast<std::uint32_t>(i + 1));
  }
  for (const auto& entry : tracks) {
    ids.push_back(entry.first);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

} // namespace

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
  svg.raw(svgOpen(width, height));
  svg.raw("<title>" + xmlEscape(title) + "</title>\n");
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

  // Legend.
  double y = f.top + 14.0;
  const double lx = legend_x;
  svg.raw("<g id=\"legend\" font-size=\"12\">\n");
  svg.text(lx, y, "Legend", 13, "font-weight=\"bold\"");
  y += 20.0;
  svg.circle(lx + 10.0, y - 4.0, 7.0,
             std::string("fill=\"") + kThreatFill + "\" fill-opacity=\"0.22\" stroke=\"" +
                 kThreatStroke + "\"");
  svg.text(lx + 26.0, y, "Threat Ti, radius r [m]", kFont);
  y += 20.0;
  if (any_added) {
    svg.circle(lx + 10.0, y - 4.0, 7.0,
               std::string("fill=\"") + kAddedFill + "\" fill-opacity=\"0.22\" stroke=\"" +
                   kAddedStroke + "\" stroke-dasharray=\"6,3\"");
    svg.text(lx + 26.0, y, "Added threat (its times)", kFont);
    y += 20.0;
  }
  if (any_moving) {
    svg.line(lx, y - 4.0, lx + 14.0, y - 4.0,
             std::string("stroke=\"") + kThreatStroke +
                 "\" stroke-width=\"1.5\" stroke-dasharray=\"4,3\"");
    svg.circle(lx + 17.0, y - 4.0, 4.0,
               std::string("fill=\"") + kThreatFill + "\" fill-opacity=\"0.45\" stroke=\"" +
                   kThreatStroke + "\"");
    svg.text(lx + 26.0, y, "Moving threat's track", kFont);
    y += 20.0;
  }
  svg.line(lx, y - 4.0, lx + 20.0, y - 4.0,
           std::string("stroke=\"") + kVoronoiColour + "\" stroke-width=\"0.9\" stroke-dasharray=\"5,3\"");
  svg.text(lx + 26.0, y, "Voronoi edge", kFont);
  y += 20.0;
  svg.line(lx, y - 4.0, lx + 20.0, y - 4.0,
           std::string("stroke=\"") + kRouteColour + "\" stroke-width=\"4\" stroke-opacity=\"0.8\"");
  svg.text(lx + 26.0, y, "Planned route", kFont);
  y += 20.0;
  if (any_earlier) {
    svg.line(lx, y - 4.0, lx + 20.0, y - 4.0,
             std::string("stroke=\"") + kRouteColour +
                 "\" stroke-width=\"2.5\" stroke-opacity=\"0.35\" stroke-dasharray=\"7,4\"");
    svg.text(lx + 26.0, y, "Earlier route versions", kFont);
    y += 20.0;
  }
  svg.circle(lx + 10.0, y - 4.0, 4.5,
             std::string("fill=\"#ffffff\" stroke=\"") + kRouteColour + "\" stroke-width=\"2\"");
  svg.text(lx + 26.0, y, "Waypoint (numbered)", kFont);
  y += 20.0;
  svg.rect(lx + 6.5, y - 7.5, 7.0, 7.0, "fill=\"#bbbbbb\" stroke=\"#000000\" stroke-width=\"0.8\"");
  svg.text(lx + 26.0, y, "Start", kFont);
  y += 20.0;
  svg.star(lx + 10.0, y - 4.0, 8.0, "fill=\"#ffd600\" stroke=\"#000000\" stroke-width=\"1\"");
  svg.text(lx + 26.0, y, "Target", kFont);
  y += 24.0;
  std::size_t shown = 0;
  for (const std::uint32_t id : ids) {
    if (shown == 30) {
      svg.text(lx + 26.0, y, "... " + std::to_string(ids.size() - shown) + " more", kFont);
      break;
    }
    svg.line(lx, y - 4.0, lx + 20.0, y - 4.0,
             std::string("stroke=\"") + uavColour(id) + "\" stroke-width=\"2\"");
    svg.text(lx + 26.0, y, "U" + std::to_string(id) + " trajectory", kFont);
    y += 20.0;
    ++shown;
  }
  svg.raw("</g>\n");
  svg.raw("</svg>\n");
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
  svg.raw(svgOpen(width, height));
  svg.raw("<title>" + xmlEscape(title) + "</title>\n");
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
  svg.raw("</svg>\n");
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
