#include "report/svg.hpp"

#include <array>

namespace swarmnet::world::report_detail {

const char* uavColour(std::uint32_t id) {
  static constexpr std::array<const char*, 12> kPalette = {
      "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf",
      "#bcbd22", "#000000", "#1b9e77", "#e6ab02", "#7f7f7f", "#a6cee3"};
  return kPalette[(id == 0 ? 0 : id - 1) % kPalette.size()];
}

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

} // namespace swarmnet::world::report_detail
