#include "swarmnet/svg_writer.hpp"

#include <cmath>

namespace swarmnet {

std::string SvgWriter::num(const SvgNumber& n) const {
  if (n.decimals >= 0) {
    return fixed(n.value, n.decimals, "0");
  }
  return general_digits_ > 0 ? swarmnet::general(n.value, general_digits_) : fixed(n.value, 2, "0");
}

void SvgWriter::open(const SvgNumber& width, const SvgNumber& height, const std::string& attrs, bool version) {
  const std::string w = num(width);
  const std::string h = num(height);
  out_ += std::string("<svg xmlns=\"http://www.w3.org/2000/svg\"") + (version ? " version=\"1.1\"" : "") +
          " width=\"" + w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\" " + attrs + ">\n";
}

void SvgWriter::openPicture(double width, double height) {
  open({std::ceil(width), 0}, {std::ceil(height), 0}, "font-family=\"DejaVu Sans, Arial, sans-serif\"", true);
}

std::string SvgWriter::textTag(const SvgNumber& x, const SvgNumber& y, const std::string& s,
                               const std::string& attrs) const {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\"" + (attrs.empty() ? "" : " " + attrs) + ">" +
         xmlEscape(s) + "</text>";
}

std::string SvgWriter::lineTag(const SvgNumber& x1, const SvgNumber& y1, const SvgNumber& x2, const SvgNumber& y2,
                               const std::string& style) const {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" + num(y2) + "\" " +
         style + "/>";
}

std::string SvgWriter::circleTag(const SvgNumber& cx, const SvgNumber& cy, const SvgNumber& r,
                                 const std::string& style) const {
  return "<circle cx=\"" + num(cx) + "\" cy=\"" + num(cy) + "\" r=\"" + num(r) + "\"" +
         (style.empty() ? "" : " " + style) + "/>";
}

std::string SvgWriter::rectTag(const SvgNumber& x, const SvgNumber& y, const SvgNumber& w, const SvgNumber& h,
                               const std::string& style) const {
  return "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" + num(h) + "\"" +
         (style.empty() ? "" : " " + style) + "/>";
}

std::string SvgWriter::polygonTag(std::initializer_list<std::pair<SvgNumber, SvgNumber>> pts,
                                  const std::string& style) const {
  std::string out = "<polygon points=\"";
  bool first = true;
  for (const auto& [x, y] : pts) {
    out += (first ? "" : " ") + num(x) + "," + num(y);
    first = false;
  }
  return out + "\"" + (style.empty() ? "" : " " + style) + "/>";
}

std::string SvgWriter::points(const std::vector<std::pair<double, double>>& pts) const {
  std::string out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out += (i == 0 ? "" : " ") + num(pts[i].first) + "," + num(pts[i].second);
  }
  return out;
}

void SvgWriter::polygon(const std::vector<std::pair<double, double>>& pts, const std::string& style) {
  out_ += "<polygon points=\"" + points(pts) + "\"" + (style.empty() ? "" : " " + style) + "/>\n";
}

void SvgWriter::polyline(const std::vector<std::pair<double, double>>& pts, const std::string& style) {
  out_ += "<polyline points=\"" + points(pts) + "\" fill=\"none\" " + style + "/>\n";
}

} // namespace swarmnet
