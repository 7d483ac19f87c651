#pragma once
// The SVG toolkit the report's pictures share (private to simworld/src/report): colours, world
// boxes and frames, the Svg element writer (the common SvgWriter and the pictures' own elements)
// and metre axes. The figures (figures.cpp, layers.cpp) and the HTML report's charts (html.cpp)
// draw with it.
#include "swarmnet/geometry.hpp"
#include "swarmnet/svg_writer.hpp"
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

/// The common SvgWriter (swarmnet/svg_writer.hpp) with the pictures' own elements: text of a
/// font size, polylines of world points through a Frame, arrowheads and stars.
class Svg : public SvgWriter {
 public:
  using SvgWriter::polygon;
  using SvgWriter::polyline;
  using SvgWriter::text;

  void text(double x, double y, const std::string& s, int size, const std::string& extra = "") {
    text(x, y, s, "font-size=\"" + std::to_string(size) + "\"" + (extra.empty() ? "" : " " + extra));
  }
  /// Polyline of world points; non-finite points are skipped.
  void polyline(const Frame& f, const std::vector<Vec2>& pts, const std::string& style) {
    std::vector<std::pair<double, double>> px;
    px.reserve(pts.size());
    for (const Vec2& p : pts) {
      if (isFinite(p)) {
        px.emplace_back(f.X(p.x()), f.Y(p.y()));
      }
    }
    polyline(px, style);
  }
  /// Arrowhead centred at (cx, cy) px pointing along (dx, dy) px, `size` px long.
  void arrow(double cx, double cy, double dx, double dy, double size, const std::string& style) {
    const double n = std::hypot(dx, dy);
    if (!(n > 0.0)) {
      return;
    }
    const double ux = dx / n * 0.5 * size;
    const double uy = dy / n * 0.5 * size;
    polygon({{cx + ux, cy + uy}, {cx - ux - 0.7 * uy, cy - uy + 0.7 * ux}, {cx - ux + 0.7 * uy, cy - uy - 0.7 * ux}},
            style);
  }
  /// Five-pointed star centred at (cx, cy) px.
  void star(double cx, double cy, double r, const std::string& style) {
    std::vector<std::pair<double, double>> pts;
    for (int k = 0; k < 10; ++k) {
      const double a = -kPi / 2.0 + k * kPi / 5.0;
      const double rr = (k % 2 == 0) ? r : 0.45 * r;
      pts.emplace_back(cx + rr * std::cos(a), cy + rr * std::sin(a));
    }
    polygon(pts, style);
  }
};

/// Frame, grid, tick labels every `label_every` ticks, axis titles, and a clip path `clip_id`.
void drawAxes(Svg& svg, const Frame& f, const std::string& clip_id, int label_every,
              int font_size);

} // namespace swarmnet::world::report_detail
