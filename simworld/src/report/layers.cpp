// The layers the two pictures draw their map with (threats, their histories, the Voronoi edges,
// the routes, the target) and the plot area both share; figures.cpp composes them into
// trajectories.svg and snapshots.svg.
#include "report/layers.hpp"

#include <algorithm>
#include <cmath>

namespace swarmnet::world::report_detail {
namespace {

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

/// Fill, stroke and dashes of a history threat's disc; `opacity` of the fill.
std::string historyDiscStyle(const ThreatHistory& h, double opacity) {
  return std::string("fill=\"") + (h.added ? kAddedFill : kThreatFill) + "\" fill-opacity=\"" +
         fx(opacity) + "\" stroke=\"" + (h.added ? kAddedStroke : kThreatStroke) +
         "\" stroke-width=\"1.2\"" + (h.added ? " stroke-dasharray=\"6,3\"" : "");
}

} // namespace

bool isScenarioThreat(const SceneGeometry& scene, const ThreatHistory& h) {
  return !h.added && h.id >= 1 && h.id <= scene.threats.size();
}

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

void drawThreats(Svg& svg, const Frame& f, const std::vector<Threat>& threats, bool radii,
                 int font_size, const std::vector<bool>& hidden) {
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

Tracks byUav(const std::vector<TrajectorySample>& samples) {
  Tracks out;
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

std::vector<std::uint32_t> uavIds(const SceneGeometry& scene, const Tracks& tracks) {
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

} // namespace swarmnet::world::report_detail
