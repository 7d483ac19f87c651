#include "swarmnet/world/report.hpp"

#include "swarmnet/output_util.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace swarmnet::world {
namespace {

using Json = nlohmann::ordered_json; // keeps the keys in the documented order

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Numbers as text, independent of the C and C++ locales.

/// Like printf("%.17g"): 17 significant digits, an exact round trip through strtod.
std::string g17(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v,
                               std::chars_format::general, 17);
  return std::string(buf.data(), r.ptr);
}

/// Fixed-point with `decimals` digits; non-finite gives "0" (callers skip such values anyway).
std::string fx(double v, int decimals = 2) {
  if (!std::isfinite(v)) {
    return "0";
  }
  if (v == 0.0) {
    v = 0.0; // no "-0"
  }
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v,
                               std::chars_format::fixed, decimals);
  std::string s(buf.data(), r.ptr);
  // "-0.00" -> "0.00"
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1);
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// JSON

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// A time where < 0 means "never".
Json timeOrNull(double t) { return (std::isfinite(t) && t >= 0.0) ? Json(t) : Json(nullptr); }

/// A tick count where < 0 means "never".
Json countOrNull(std::int64_t n) { return n >= 0 ? Json(n) : Json(nullptr); }

Json point(const Vec2& p) { return Json::array({number(p.x()), number(p.y())}); }

Json series(const MetricSeries& s) {
  Json j = Json::object();
  if (s.count() == 0) {
    j["min"] = nullptr;
    j["mean"] = nullptr;
    j["final"] = nullptr;
  } else {
    j["min"] = number(s.min());
    j["mean"] = number(s.mean());
    j["final"] = number(s.last());
  }
  return j;
}

// ---------------------------------------------------------------------------------------------
// SVG helpers

/// One colour per UAV (id 1 -> first). Avoids the threat red and the route blue.
const char* uavColour(std::uint32_t id) {
  static constexpr std::array<const char*, 12> kPalette = {
      "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
      "#bcbd22", "#000000", "#1b9e77", "#e6ab02", "#7f7f7f", "#a6cee3"};
  return kPalette[(id == 0 ? 0 : id - 1) % kPalette.size()];
}

constexpr const char* kThreatFill = "#e53935";
constexpr const char* kThreatStroke = "#b71c1c";
constexpr const char* kRouteColour = "#0d47a1";
constexpr const char* kVoronoiColour = "#8a8a8a";
constexpr const char* kAddedFill = "#8e24aa";   // threats that events added
constexpr const char* kAddedStroke = "#4a148c";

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

/// Axis-aligned box of world points [m].
struct Bounds {
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -std::numeric_limits<double>::infinity();
  double ymin = std::numeric_limits<double>::infinity();
  double ymax = -std::numeric_limits<double>::infinity();

  void add(const Vec2& p, double r = 0.0) {
    if (!isFinite(p) || !std::isfinite(r)) {
      return;
    }
    xmin = std::min(xmin, p.x() - r);
    xmax = std::max(xmax, p.x() + r);
    ymin = std::min(ymin, p.y() - r);
    ymax = std::max(ymax, p.y() + r);
  }
  bool valid() const { return xmin <= xmax && ymin <= ymax; }
};

/// World [m] -> SVG pixels, same scale in x and y, y up on screen.
struct Frame {
  double xmin = 0.0, xmax = 1.0, ymin = 0.0, ymax = 1.0; ///< [m] the plot area
  double step = 1.0;      ///< [m] tick spacing
  double scale = 1.0;     ///< [px/m]
  double left = 0.0;      ///< [px] plot area's left edge
  double top = 0.0;       ///< [px] plot area's top edge

  double X(double x) const { return left + (x - xmin) * scale; }
  double Y(double y) const { return top + (ymax - y) * scale; }
  double width() const { return (xmax - xmin) * scale; }   ///< [px]
  double height() const { return (ymax - ymin) * scale; }  ///< [px]
};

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

/// Appends SVG elements to a string.
class Svg {
 public:
  std::string& str() { return out_; }
  Svg& raw(const std::string& s) {
    out_ += s;
    return *this;
  }

  void text(double x, double y, const std::string& s, int size, const std::string& extra = "") {
    out_ += "<text x=\"" + fx(x) + "\" y=\"" + fx(y) + "\" font-size=\"" + std::to_string(size) +
            "\"" + (extra.empty() ? "" : " " + extra) + ">" + xmlEscape(s) + "</text>\n";
  }
  void line(double x1, double y1, double x2, double y2, const std::string& style) {
    out_ += "<line x1=\"" + fx(x1) + "\" y1=\"" + fx(y1) + "\" x2=\"" + fx(x2) + "\" y2=\"" +
            fx(y2) + "\" " + style + "/>\n";
  }
  void circle(double cx, double cy, double r, const std::string& style) {
    out_ += "<circle cx=\"" + fx(cx) + "\" cy=\"" + fx(cy) + "\" r=\"" + fx(r) + "\" " + style +
            "/>\n";
  }
  void rect(double x, double y, double w, double h, const std::string& style) {
    out_ += "<rect x=\"" + fx(x) + "\" y=\"" + fx(y) + "\" width=\"" + fx(w) + "\" height=\"" +
            fx(h) + "\" " + style + "/>\n";
  }
  /// Polyline of world points; non-finite points are skipped.
  void polyline(const Frame& f, const std::vector<Vec2>& pts, const std::string& style) {
    out_ += "<polyline points=\"";
    bool first = true;
    for (const Vec2& p : pts) {
      if (!isFinite(p)) {
        continue;
      }
      if (!first) {
        out_ += ' ';
      }
      out_ += fx(f.X(p.x())) + "," + fx(f.Y(p.y()));
      first = false;
    }
    out_ += "\" fill=\"none\" " + style + "/>\n";
  }
  /// Arrowhead centred at (cx, cy) px pointing along (dx, dy) px, `size` px long.
  void arrow(double cx, double cy, double dx, double dy, double size, const std::string& style) {
    const double n = std::hypot(dx, dy);
    if (!(n > 0.0)) {
      return;
    }
    const double ux = dx / n * 0.5 * size;
    const double uy = dy / n * 0.5 * size;
    out_ += "<polygon points=\"" + fx(cx + ux) + "," + fx(cy + uy) + " " + fx(cx - ux - 0.7 * uy) +
            "," + fx(cy - uy + 0.7 * ux) + " " + fx(cx - ux + 0.7 * uy) + "," + fx(cy - uy - 0.7 * ux) +
            "\" " + style + "/>\n";
  }
  /// Five-pointed star centred at (cx, cy) px.
  void star(double cx, double cy, double r, const std::string& style) {
    out_ += "<polygon points=\"";
    for (int k = 0; k < 10; ++k) {
      const double a = -kPi / 2.0 + k * kPi / 5.0;
      const double rr = (k % 2 == 0) ? r : 0.45 * r;
      if (k > 0) {
        out_ += ' ';
      }
      out_ += fx(cx + rr * std::cos(a)) + "," + fx(cy + rr * std::sin(a));
    }
    out_ += "\" " + style + "/>\n";
  }

 private:
  std::string out_;
};

std::string svgOpen(double width, double height) {
  const std::string w = fx(std::ceil(width), 0);
  const std::string h = fx(std::ceil(height), 0);
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w +
         "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h +
         "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
}

/// Frame, grid, tick labels every `label_every` ticks, axis titles, and a clip path `clip_id`.
void drawAxes(Svg& svg, const Frame& f, const std::string& clip_id, int label_every,
              int font_size) {
  svg.raw("<defs><clipPath id=\"" + clip_id + "\"><rect x=\"" + fx(f.left) + "\" y=\"" +
          fx(f.top) + "\" width=\"" + fx(f.width()) + "\" height=\"" + fx(f.height()) +
          "\"/></clipPath></defs>\n");
  svg.rect(f.left, f.top, f.width(), f.height(), "fill=\"#ffffff\" stroke=\"none\"");
  const int decimals = f.step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(f.step)));
  const auto nx = static_cast<long>(std::llround((f.xmax - f.xmin) / f.step));
  const auto ny = static_cast<long>(std::llround((f.ymax - f.ymin) / f.step));
  svg.raw("<g stroke=\"#e6e6e6\" stroke-width=\"0.7\">\n");
  for (long i = 1; i < nx; ++i) {
    const double x = f.X(f.xmin + i * f.step);
    svg.line(x, f.top, x, f.top + f.height(), "");
  }
  for (long i = 1; i < ny; ++i) {
    const double y = f.Y(f.ymin + i * f.step);
    svg.line(f.left, y, f.left + f.width(), y, "");
  }
  svg.raw("</g>\n");
  // Zero lines, when inside the view.
  if (f.xmin < 0.0 && f.xmax > 0.0) {
    svg.line(f.X(0.0), f.top, f.X(0.0), f.top + f.height(), "stroke=\"#c8c8c8\" stroke-width=\"1\"");
  }
  if (f.ymin < 0.0 && f.ymax > 0.0) {
    svg.line(f.left, f.Y(0.0), f.left + f.width(), f.Y(0.0), "stroke=\"#c8c8c8\" stroke-width=\"1\"");
  }
  svg.raw("<g stroke=\"#333333\" stroke-width=\"1\">\n");
  const double bottom = f.top + f.height();
  for (long i = 0; i <= nx; ++i) {
    const double x = f.X(f.xmin + i * f.step);
    svg.line(x, bottom, x, bottom + 4.0, "");
  }
  for (long i = 0; i <= ny; ++i) {
    const double y = f.Y(f.ymin + i * f.step);
    svg.line(f.left - 4.0, y, f.left, y, "");
  }
  svg.raw("</g>\n");
  svg.raw("<g fill=\"#333333\">\n");
  for (long i = 0; i <= nx; i += label_every) {
    const double v = f.xmin + i * f.step;
    svg.text(f.X(v), bottom + 6.0 + font_size, fx(v, decimals), font_size,
             "text-anchor=\"middle\"");
  }
  for (long i = 0; i <= ny; i += label_every) {
    const double v = f.ymin + i * f.step;
    svg.text(f.left - 7.0, f.Y(v) + 0.35 * font_size, fx(v, decimals), font_size,
             "text-anchor=\"end\"");
  }
  svg.text(f.left + 0.5 * f.width(), bottom + 2.0 * font_size + 14.0, "x [m]", font_size + 1,
           "text-anchor=\"middle\"");
  const double ylx = f.left - 3.2 * font_size - 8.0;
  const double yly = f.top + 0.5 * f.height();
  svg.text(ylx, yly, "y [m]", font_size + 1,
           "text-anchor=\"middle\" transform=\"rotate(-90 " + fx(ylx) + " " + fx(yly) + ")\"");
  svg.raw("</g>\n");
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
// report.json

std::string reportJson(const RunReport& r) {
  Json j = Json::object();
  j["scenario"] = r.scenario;
  j["scenario_source"] = r.scenario_source;
  j["mode"] = r.mode;
  j["uav_count"] = r.uav_count;
  j["arrived_count"] = r.arrived_count;
  j["mission_time_s"] = number(r.mission_time_s);
  j["wall_time_s"] = number(r.wall_time_s);
  j["threat_entries_total"] = r.threat_entries_total;
  j["collisions"] = r.collisions;
  j["min_separation"] = number(r.min_separation);
  j["min_threat_clearance"] = number(r.min_threat_clearance);

  Json metrics = Json::object();
  metrics["order"] = series(r.order);
  metrics["safety"] = series(r.safety);
  metrics["union"] = series(r.union_);
  metrics["algebraic_connectivity"] = series(r.connectivity);
  j["metrics"] = std::move(metrics);

  if (r.route.present) {
    Json route = Json::object();
    Json wps = Json::array();
    for (const Vec2& p : r.route.waypoints) {
      wps.push_back(point(p));
    }
    route["waypoints"] = std::move(wps);
    route["cost"] = number(r.route.cost);
    route["length"] = number(r.route.length);
    route["threat_cost"] = number(r.route.threat_cost);
    route["k"] = number(r.route.k);
    route["length_scale"] = number(r.route.length_scale);
    route["mode"] = r.route.mode;
    route["version"] = r.route.version;
    j["route"] = std::move(route);
  } else {
    j["route"] = nullptr;
  }

  Json routes = Json::array();
  for (const RouteVersionRecord& rv : r.routes) {
    Json jr = Json::object();
    jr["version"] = rv.version;
    jr["picture_version"] = rv.picture_version;
    jr["reason"] = rv.reason;
    jr["t"] = number(rv.t);
    jr["tick"] = rv.tick;
    jr["length"] = number(rv.length);
    jr["cost"] = number(rv.cost);
    Json wps = Json::array();
    for (const Vec2& p : rv.waypoints) {
      wps.push_back(point(p));
    }
    jr["waypoints"] = std::move(wps);
    routes.push_back(std::move(jr));
  }
  j["routes"] = std::move(routes);

  Json replans = Json::array();
  for (const ReplanRecord& rp : r.replans) {
    Json jp = Json::object();
    jp["picture_version"] = rp.picture_version;
    jp["reason"] = rp.reason;
    jp["t"] = number(rp.t);
    jp["tick"] = rp.tick;
    jp["route_version"] = rp.route_version != 0 ? Json(rp.route_version) : Json(nullptr);
    jp["t_flown"] = timeOrNull(rp.t_flown);
    jp["tick_flown"] = countOrNull(rp.tick_flown);
    jp["latency_ticks"] = countOrNull(rp.latency_ticks);
    jp["latency_wall_ms"] = timeOrNull(rp.latency_wall_ms);
    replans.push_back(std::move(jp));
  }
  j["replans"] = std::move(replans);

  Json uavs = Json::array();
  for (const UavRecord& u : r.uavs) {
    Json ju = Json::object();
    ju["id"] = u.id;
    ju["status"] = u.status;
    ju["arrived"] = u.arrived;
    ju["arrival_time_s"] = timeOrNull(u.arrival_time_s);
    ju["path_length"] = number(u.path_length);
    ju["threat_entries"] = u.threat_entries;
    ju["lost_time_s"] = timeOrNull(u.lost_time_s);
    uavs.push_back(std::move(ju));
  }
  j["uavs"] = std::move(uavs);

  Json hits = Json::array();
  for (const HitRecord& h : r.hits) {
    Json jh = Json::object();
    jh["kind"] = h.kind;
    jh["uav_id"] = h.uav_id;
    jh["other_id"] = h.other_id;
    jh["t"] = number(h.t);
    jh["position"] = point(h.position);
    jh["depth"] = number(h.depth);
    hits.push_back(std::move(jh));
  }
  j["hits"] = std::move(hits);

  Json faults = Json::array();
  for (const FaultRecord& fr : r.faults) {
    Json jf = Json::object();
    jf["kind"] = fr.kind;
    jf["uav_id"] = fr.uav_id;
    jf["t_injected"] = number(fr.t_injected);
    jf["t_detected"] = timeOrNull(fr.t_detected);
    jf["detection_delay_s"] = timeOrNull(fr.detection_delay_s);
    jf["outcome"] = fr.outcome;
    faults.push_back(std::move(jf));
  }
  j["faults"] = std::move(faults);
  j["dropped_samples"] = r.dropped_samples;

  j["success"] = r.success;
  j["end_reason"] = r.end_reason;
  j["warnings"] = r.warnings;
  // Invalid UTF-8 in a string (e.g. a file name) is replaced rather than thrown on.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// -----------------------------------------------------------------------------------------------
// trajectories.csv

void writeTrajectoriesCsv(std::ostream& out, const std::vector<TrajectorySample>& samples) {
  const auto field = [](double v) { return std::isfinite(v) ? g17(v) : std::string(); };
  std::string buf = "t,id,x,y,vx,vy\n";
  for (const TrajectorySample& s : samples) {
    buf += field(s.t);
    buf += ',';
    buf += std::to_string(s.id);
    buf += ',';
    buf += field(s.position.x());
    buf += ',';
    buf += field(s.position.y());
    buf += ',';
    buf += field(s.velocity.x());
    buf += ',';
    buf += field(s.velocity.y());
    buf += '\n';
    if (buf.size() > (1u << 16)) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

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

void writeRunOutputs(const std::string& dir, const RunReport& report, const SceneGeometry& scene,
                     const std::vector<TrajectorySample>& samples,
                     const std::vector<double>& snapshot_times) {
  namespace fs = std::filesystem;
  const fs::path root(dir.empty() ? "." : dir);
  ensureDirectory(root);
  const std::string title = report.scenario.empty() ? std::string("run") : report.scenario;
  writeFile(root / "report.json", reportJson(report));
  {
    std::ostringstream csv;
    writeTrajectoriesCsv(csv, samples);
    writeFile(root / "trajectories.csv", csv.str());
  }
  writeFile(root / "trajectories.svg",
            trajectorySvg(scene, samples, title + ": route and trajectories"));
  writeFile(root / "snapshots.svg", snapshotsSvg(scene, samples, snapshot_times,
                                                 title + ": snapshots"));
}

} // namespace swarmnet::world
