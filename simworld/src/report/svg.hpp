#pragma once
// The SVG toolkit the report's pictures share (private to simworld/src/report): colours, world
// boxes and frames, the Svg element writer, the document's opening tag and metre axes. The
// figures (figures.cpp) and the HTML report's charts (html.cpp) draw with it.
#include "swarmnet/geometry.hpp"
#include "swarmnet/output_util.hpp"
#include "report/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet::world::report_detail {

inline constexpr double kPi = 3.14159265358979323846;

/// One colour per UAV (id 1 -> first). Avoids the threat red and the route blue.
const char* uavColour(std::uint32_t id);

inline constexpr const char* kThreatFill = "#e53935";
inline constexpr const char* kThreatStroke = "#b71c1c";
inline constexpr const char* kRouteColour = "#0d47a1";
inline constexpr const char* kVoronoiColour = "#8a8a8a";
inline constexpr const char* kAddedFill = "#8e24aa";   // threats that events added
inline constexpr const char* kAddedStroke = "#4a148c";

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
  /// Polyline of pixel points (x, y); the caller has left out what must not be drawn.
  void polylinePx(const std::vector<std::pair<double, double>>& pts, const std::string& style) {
    out_ += "<polyline points=\"";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      out_ += (i == 0 ? "" : " ") + fx(pts[i].first) + "," + fx(pts[i].second);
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

/// `<svg ...>` of a width x height px picture (rounded up), with its font.
std::string svgOpen(double width, double height);

/// Frame, grid, tick labels every `label_every` ticks, axis titles, and a clip path `clip_id`.
void drawAxes(Svg& svg, const Frame& f, const std::string& clip_id, int label_every,
              int font_size);

} // namespace swarmnet::world::report_detail
