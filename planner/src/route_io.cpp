#include "swarmnet/planner/route_io.hpp"

#include "swarmnet/output_util.hpp"
#include "swarmnet/svg_writer.hpp"
#include "swarmnet/planner/sweep.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmnet::planner {

namespace {

nlohmann::json points(const std::vector<Vec2>& w) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : w) {
    a.push_back({p.x(), p.y()});
  }
  return a;
}

/// A short decimal for labels (printf's %.4g, locale independent).
std::string fmt(double v, int digits = 4) { return general(v, digits); }

const char* const kColours[] = {"#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                                "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#393b79"};
const char* colour(std::size_t i) { return kColours[i % (sizeof kColours / sizeof kColours[0])]; }

/// Maps a data box onto a pixel box (y up).
struct Frame {
  double x0, y0, w, h;      ///< pixels: left, top, width, height
  double lx, ly, hx, hy;    ///< data box
  double X(double x) const { return x0 + (x - lx) / (hx - lx) * w; }
  double Y(double y) const { return y0 + h - (y - ly) / (hy - ly) * h; }
};

/// Data box grown by 5 % (and made non-empty).
void pad(double* lo, double* hi) {
  double span = *hi - *lo;
  if (!(span > 0.0)) {
    span = std::max(1.0, std::fabs(*lo));
  }
  *lo -= 0.05 * span;
  *hi += 0.05 * span;
}

} // namespace

std::string toJson(const Route& route) {
  nlohmann::json j;
  j["waypoints"] = points(route.waypoints);
  j["found"] = route.found;
  j["mode"] = toString(route.mode);
  j["k"] = route.k;
  j["length_scale"] = route.length_scale;
  j["cost"] = route.cost;
  j["length"] = route.length;
  j["fuel_cost"] = route.fuel_cost;
  j["threat_cost"] = route.threat_cost;
  j["intrusion"] = route.intrusion;
  j["min_clearance"] = route.min_clearance;
  j["closest_threat"] = route.closest_threat;
  j["exact"] = route.exact;
  if (route.constrained) {
    j["constraint"] = {{"kind", "clearance"},
                       {"clearance", route.clearance},
                       {"violation", route.violation},
                       {"satisfied", route.found && route.violation == 0.0},
                       {"graph", route.extras ? "paper+extras" : "paper"}};
  } else {
    j["constraint"] = nullptr;
  }
  j["search"] = {{"edges", route.search.edges},
                 {"exact_edges", route.search.exact_edges},
                 {"candidate_edges", route.search.candidate_edges},
                 {"summed_per_edge", route.search.summed_per_edge}};
  return j.dump(); // one line; nlohmann prints the shortest text that round-trips each double
}

std::string sweepJson(const Sweep& sweep) {
  nlohmann::json j;
  j["mode"] = toString(sweep.mode);
  j["length_scale"] = sweep.length_scale;
  j["steps"] = sweep.steps;
  nlohmann::json routes = nlohmann::json::array();
  for (const auto& e : sweep.entries) {
    const Route& r = e.route;
    routes.push_back({{"k_min", e.k_min},
                      {"k_max", e.k_max},
                      {"k_samples", e.k_samples},
                      {"length", r.length},
                      {"fuel_cost", r.fuel_cost},
                      {"threat_cost", r.threat_cost},
                      {"min_clearance", r.min_clearance},
                      {"closest_threat", r.closest_threat},
                      {"intrusion", r.intrusion},
                      {"violation", r.violation},
                      {"waypoints", points(r.waypoints)}});
  }
  j["routes"] = std::move(routes);
  return j.dump();
}

std::string sweepSvg(const Sweep& sweep, const std::vector<Threat>& threats, const std::string& title) {
  const double W = 1200, H = 560, top = 60, side = 480;
  // Numbers as an ostream of default precision printed them before: %g, 6 digits.
  SvgWriter o = SvgWriter::general(6);
  o.open(W, H, "font-family=\"sans-serif\" font-size=\"12\"", false);
  o.raw("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
  o.text(20, 28, title, "font-size=\"16\"");
  o.text(20, 46,
         "length scale s = " + fmt(sweep.length_scale) + " m, " + std::to_string(sweep.entries.size()) +
             " distinct optimal routes for k in [0, 1] (" + std::to_string(sweep.steps) + " steps, " +
             toString(sweep.mode) + " mode)",
         "fill=\"#555\"");

  // Left: the front. Threat cost on a log axis when it spans more than a decade.
  double lx = std::numeric_limits<double>::max(), hx = -lx, ly = lx, hy = -lx;
  for (const auto& e : sweep.entries) {
    lx = std::min(lx, e.route.length);
    hx = std::max(hx, e.route.length);
    ly = std::min(ly, e.route.threat_cost);
    hy = std::max(hy, e.route.threat_cost);
  }
  if (sweep.entries.empty()) {
    lx = ly = 0;
    hx = hy = 1;
  }
  const bool log_y = ly > 0.0 && hy > 10.0 * ly;
  auto yv = [&](double t) { return log_y ? std::log10(t) : t; };
  double fy0 = yv(ly), fy1 = yv(hy);
  pad(&lx, &hx);
  pad(&fy0, &fy1);
  const Frame f{80, top + 20, side, side - 60, lx, fy0, hx, fy1};
  o.rect(f.x0, f.y0, f.w, f.h, "fill=\"none\" stroke=\"#999\"");
  for (int i = 0; i <= 4; ++i) {
    const double xv = lx + (hx - lx) * i / 4.0;
    o.text(f.X(xv), f.y0 + f.h + 16, fmt(xv), "text-anchor=\"middle\"");
  }
  if (log_y) {
    for (int e = static_cast<int>(std::ceil(fy0)); e <= static_cast<int>(std::floor(fy1)); ++e) {
      o.raw("<line x1=\"" + o.num(f.x0) + "\" x2=\"" + o.num(f.x0 + f.w) + "\" y1=\"" + o.num(f.Y(e)) + "\" y2=\"" +
            o.num(f.Y(e)) + "\" stroke=\"#eee\"/>\n");
      o.text(f.x0 - 6, f.Y(e) + 4, "1e" + std::to_string(e), "text-anchor=\"end\"");
    }
  } else {
    for (int i = 0; i <= 4; ++i) {
      const double v = fy0 + (fy1 - fy0) * i / 4.0;
      o.text(f.x0 - 6, f.Y(v) + 4, fmt(v, 3), "text-anchor=\"end\"");
    }
  }
  o.text(f.x0 + f.w / 2, f.y0 + f.h + 36, "route length [m]", "text-anchor=\"middle\"");
  o.text(20, f.y0 + f.h / 2, std::string("threat cost J_threat [-]") + (log_y ? " (log)" : ""),
         "transform=\"rotate(-90 20 " + o.num(f.y0 + f.h / 2) + ")\" text-anchor=\"middle\"");
  // A polyline with its points last, each followed by a space.
  const auto polyline = [&o](const std::string& style, const std::vector<Vec2>& pts) {
    std::string text = "<polyline fill=\"none\" " + style + " points=\"";
    for (const Vec2& p : pts) {
      text += o.num(p.x()) + ',' + o.num(p.y()) + ' ';
    }
    o.raw(text + "\"/>\n");
  };
  std::vector<Vec2> front;
  for (const auto& e : sweep.entries) {
    front.emplace_back(f.X(e.route.length), f.Y(yv(e.route.threat_cost)));
  }
  polyline("stroke=\"#bbb\"", front);
  // Each point numbered, its k range in the legend (close points would overlap).
  for (std::size_t i = 0; i < sweep.entries.size(); ++i) {
    const auto& e = sweep.entries[i];
    const double x = f.X(e.route.length), y = f.Y(yv(e.route.threat_cost));
    const std::string fill = std::string("fill=\"") + colour(i) + "\"";
    o.circle(x, y, 5, fill);
    o.text(x - 8, y - 8 - 12.0 * static_cast<double>(i % 2), std::to_string(i + 1), "text-anchor=\"end\" " + fill);
    // The legend in the top right corner, where a front (falling with length) never is.
    o.text(f.x0 + f.w - 8, f.y0 + 18 + 16.0 * static_cast<double>(i),
           std::to_string(i + 1) + ": k " + fmt(e.k_min, 3) + " to " + fmt(e.k_max, 3) + ", " + fmt(e.route.length) +
               " m, J_threat " + fmt(e.route.threat_cost, 3) + ", clearance " + fmt(e.route.min_clearance, 3) + " m",
           "text-anchor=\"end\" " + fill);
  }

  // Right: the map.
  double mx0 = std::numeric_limits<double>::max(), mx1 = -mx0, my0 = mx0, my1 = -mx0;
  auto grow = [&](const Vec2& p, double r) {
    mx0 = std::min(mx0, p.x() - r);
    mx1 = std::max(mx1, p.x() + r);
    my0 = std::min(my0, p.y() - r);
    my1 = std::max(my1, p.y() + r);
  };
  for (const auto& t : threats) {
    grow(t.center, t.radius);
  }
  for (const auto& e : sweep.entries) {
    for (const auto& p : e.route.waypoints) {
      grow(p, 0);
    }
  }
  if (!(mx1 > mx0)) {
    mx0 = my0 = -1;
    mx1 = my1 = 1;
  }
  pad(&mx0, &mx1);
  pad(&my0, &my1);
  const double span = std::max(mx1 - mx0, my1 - my0); // equal scales on both axes
  const double cx = 0.5 * (mx0 + mx1), cy = 0.5 * (my0 + my1);
  const Frame m{W - side - 40, top + 20, side - 60, side - 60, cx - span / 2, cy - span / 2, cx + span / 2, cy + span / 2};
  const double px_per_m = m.w / span;
  o.rect(m.x0, m.y0, m.w, m.h, "fill=\"none\" stroke=\"#999\"");
  o.raw("<g fill=\"#d62728\" fill-opacity=\"0.25\" stroke=\"#d62728\">\n");
  for (const auto& t : threats) {
    o.circle(m.X(t.center.x()), m.Y(t.center.y()), t.radius * px_per_m, "");
  }
  o.raw("</g>\n");
  for (std::size_t i = sweep.entries.size(); i-- > 0;) {
    std::vector<Vec2> px;
    for (const auto& p : sweep.entries[i].route.waypoints) {
      px.emplace_back(m.X(p.x()), m.Y(p.y()));
    }
    polyline(std::string("stroke-width=\"2\" stroke=\"") + colour(i) + "\"", px);
  }
  if (!sweep.entries.empty() && !sweep.entries[0].route.waypoints.empty()) {
    const Vec2 s = sweep.entries[0].route.waypoints.front(), t = sweep.entries[0].route.waypoints.back();
    o.circle(m.X(s.x()), m.Y(s.y()), 4, "fill=\"black\"");
    o.text(m.X(s.x()) + 6, m.Y(s.y()) + 14, "start", "");
    o.rect(m.X(t.x()) - 4, m.Y(t.y()) - 4, 8, 8, "fill=\"black\"");
    o.text(m.X(t.x()) + 6, m.Y(t.y()) - 6, "target", "");
  }
  o.text(m.x0 + m.w / 2, m.y0 + m.h + 36, "routes over the map (threat discs red)", "text-anchor=\"middle\"");
  o.close();
  return std::move(o.str());
}

} // namespace swarmnet::planner
