// The output library's common half: the number formatter (printf's results, in any locale) and
// the SVG element writer's bytes.
#include "swarmnet/output_util.hpp"
#include "swarmnet/svg_writer.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <locale>
#include <sstream>
#include <string>

using namespace swarmnet;

namespace {

std::string printfG(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

} // namespace

TEST_CASE("numbers: printf's %g and %.17g, fixed-point without -0, significant digits", "[output]") {
  CHECK(general(1234.5678, 4) == "1235");
  CHECK(general(0.000123456, 3) == "0.000123");
  CHECK(general(1e-5, 4) == "1e-05");
  CHECK(general(1200.0, 6) == "1200");
  CHECK(general(-0.0, 6) == "-0");
  for (const double v : {0.1, 2.0 / 3.0, 123456789.0, -4.5e-7, 1e300}) {
    CHECK(general(v, 4) == printfG(v, 4));
    CHECK(general(v, 6) == printfG(v, 6));
    CHECK(g17(v) == printfG(v, 17));
  }
  CHECK(g17(0.1) == "0.10000000000000001");
  CHECK(fixed(2.345, 1, "-") == "2.3");
  CHECK(fixed(-0.001, 2, "-") == "0.00");
  CHECK(fixed(-0.4, 0, "-") == "0");
  CHECK(fixed(-1.5, 2, "-") == "-1.50");
  CHECK(fixed(std::numeric_limits<double>::quiet_NaN(), 1, "-") == "-");
  CHECK(fixed(std::numeric_limits<double>::infinity(), 1, "0") == "0");
  CHECK(roundSignificant(0.123456, 4) == 0.1235);
  CHECK(roundSignificant(98765.0, 2) == 99000.0);
  CHECK(std::signbit(roundSignificant(-1e-9, 4)) == true);
  CHECK(std::signbit(roundSignificant(-0.0, 4)) == false);
}

TEST_CASE("numbers: the same text under a global locale with a decimal comma", "[output]") {
  // The planner's picture wrote its numbers through an ostream, which takes the global C++ locale.
  struct Comma : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
  };
  const std::locale before = std::locale::global(std::locale(std::locale::classic(), new Comma));
  std::ostringstream os;
  os << 0.5;
  std::locale::global(before);
  CHECK(os.str() == "0,5"); // what an ostream of the new global locale writes
  std::locale::global(std::locale(std::locale::classic(), new Comma));
  const std::string g = general(0.5, 6), f = fixed(0.5, 2, "-"), exact = g17(0.5);
  std::locale::global(before);
  CHECK(g == "0.5");
  CHECK(f == "0.50");
  CHECK(exact == "0.5");
}

TEST_CASE("SvgWriter: the elements' bytes, fixed or %g numbers", "[output]") {
  SvgWriter s;
  s.openPicture(100.2, 50.0);
  s.title("a < b");
  s.line(1, 2, 3, 4, "");
  s.circle(1, 2, 3, "");
  s.rect({0, 0}, {0, 0}, 10, 20, "fill=\"#fff\"");
  s.text({5, 1}, 6, "x & y", "");
  s.polygon({{1, 2}, {3, 4}}, "fill=\"red\"");
  s.polyline(std::vector<std::pair<double, double>>{{1, 2}, {3, 4}}, "stroke=\"blue\"");
  s.close();
  CHECK(s.str() ==
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"101\" height=\"50\" viewBox=\"0 0 101 50\" "
        "font-family=\"DejaVu Sans, Arial, sans-serif\">\n"
        "<title>a &lt; b</title>\n"
        "<line x1=\"1.00\" y1=\"2.00\" x2=\"3.00\" y2=\"4.00\" />\n"
        "<circle cx=\"1.00\" cy=\"2.00\" r=\"3.00\"/>\n"
        "<rect x=\"0\" y=\"0\" width=\"10.00\" height=\"20.00\" fill=\"#fff\"/>\n"
        "<text x=\"5.0\" y=\"6.00\">x &amp; y</text>\n"
        "<polygon points=\"1.00,2.00 3.00,4.00\" fill=\"red\"/>\n"
        "<polyline points=\"1.00,2.00 3.00,4.00\" fill=\"none\" stroke=\"blue\"/>\n"
        "</svg>\n");
  SvgWriter g = SvgWriter::general(6);
  g.open(1200, 560, "font-size=\"12\"", false);
  g.circle(1.0 / 3.0, 2, 5, "fill=\"black\"");
  CHECK(g.str() ==
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1200\" height=\"560\" viewBox=\"0 0 1200 560\" "
        "font-size=\"12\">\n"
        "<circle cx=\"0.333333\" cy=\"2\" r=\"5\" fill=\"black\"/>\n");
}
