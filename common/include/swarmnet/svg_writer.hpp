#pragma once
// The SVG helper of the one output library: the document's opening and closing tags and the
// elements the three SVG writers repeat (the world's pictures and report.html's charts, the
// campaign's picture, the planner's k sweep), each number printed by output_util's formatter so
// that a picture is the same bytes in every locale. Elements are appended to one string.
#include "swarmnet/output_util.hpp"

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet {

/// A number for an attribute: with `decimals` >= 0 fixed-point with that many decimals, else as
/// the writer prints its numbers.
struct SvgNumber {
  double value = 0.0;
  int decimals = -1;
  SvgNumber(double v) : value(v) {} // NOLINT: a plain double is the usual case
  SvgNumber(double v, int d) : value(v), decimals(d) {}
};

/// Appends SVG text to a string.
class SvgWriter {
 public:
  /// Numbers fixed-point with 2 decimals (the world's and the campaign's pictures).
  SvgWriter() = default;
  /// Numbers as printf("%.*g", digits) (the planner's picture, as its ostream wrote them).
  static SvgWriter general(int digits) {
    SvgWriter w;
    w.general_digits_ = digits;
    return w;
  }

  std::string& str() { return out_; }
  SvgWriter& raw(const std::string& s) {
    out_ += s;
    return *this;
  }
  /// `n` as this writer prints numbers.
  std::string num(const SvgNumber& n) const;

  /// `<svg xmlns=...[ version="1.1"] width="W" height="H" viewBox="0 0 W H" ATTRS>`.
  void open(const SvgNumber& width, const SvgNumber& height, const std::string& attrs, bool version);
  /// The house picture's opening: version 1.1, width x height px rounded up, the house font.
  void openPicture(double width, double height);
  void close() { out_ += "</svg>\n"; }
  /// `<title>` with `s` escaped.
  void title(const std::string& s) { out_ += "<title>" + xmlEscape(s) + "</title>\n"; }

  // The elements as text (no line end), then the same appended as a line. STYLE: attributes
  // after the geometry, with a space before them when there are any.
  std::string textTag(const SvgNumber& x, const SvgNumber& y, const std::string& s, const std::string& attrs) const;
  /// A line's STYLE always has its space, also when empty (a line inside a styled <g>): the bytes
  /// the pictures always had.
  std::string lineTag(const SvgNumber& x1, const SvgNumber& y1, const SvgNumber& x2, const SvgNumber& y2,
                      const std::string& style) const;
  std::string circleTag(const SvgNumber& cx, const SvgNumber& cy, const SvgNumber& r, const std::string& style) const;
  std::string rectTag(const SvgNumber& x, const SvgNumber& y, const SvgNumber& w, const SvgNumber& h,
                      const std::string& style) const;
  /// `<polygon points="x,y x,y ..." STYLE/>`.
  std::string polygonTag(std::initializer_list<std::pair<SvgNumber, SvgNumber>> pts, const std::string& style) const;

  void text(const SvgNumber& x, const SvgNumber& y, const std::string& s, const std::string& attrs) {
    out_ += textTag(x, y, s, attrs) + "\n";
  }
  void line(const SvgNumber& x1, const SvgNumber& y1, const SvgNumber& x2, const SvgNumber& y2,
            const std::string& style) {
    out_ += lineTag(x1, y1, x2, y2, style) + "\n";
  }
  void circle(const SvgNumber& cx, const SvgNumber& cy, const SvgNumber& r, const std::string& style) {
    out_ += circleTag(cx, cy, r, style) + "\n";
  }
  void rect(const SvgNumber& x, const SvgNumber& y, const SvgNumber& w, const SvgNumber& h, const std::string& style) {
    out_ += rectTag(x, y, w, h, style) + "\n";
  }
  void polygon(std::initializer_list<std::pair<SvgNumber, SvgNumber>> pts, const std::string& style) {
    out_ += polygonTag(pts, style) + "\n";
  }
  /// `<polygon>` or `<polyline fill="none">` of pixel points (x, y), the caller having left out
  /// what must not be drawn.
  void polygon(const std::vector<std::pair<double, double>>& pts, const std::string& style);
  void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& style);

 private:
  std::string points(const std::vector<std::pair<double, double>>& pts) const;

  std::string out_;
  int general_digits_ = 0; ///< > 0: numbers as %.*g with these digits; 0: fixed, 2 decimals
};

} // namespace swarmnet
