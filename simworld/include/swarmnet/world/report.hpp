#pragma once
// The run's writers: report.json and trajectories.csv (report_json.hpp, which also reads them),
// SVG pictures in the manner of the paper's figures 3 (route and trajectories) and 6
// (snapshots), report.html, the page a person reads first, and the run folder of them all.
// Plain C++, no DDS. (Implemented in simworld/src/report/: json and json_read, csv, svg (the
// toolkit), layers and figures, html, outputs.) Including this header gives the data
// (report_data.hpp) and the schema (report_json.hpp) too.
//
// In the SVG non-finite points are skipped.
#include "swarmnet/world/report_data.hpp"
#include "swarmnet/world/report_json.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace swarmnet::world {

/// Figure-3 style picture: threat discs with radii and labels, Voronoi edges, the route with
/// numbered waypoints, one coloured trajectory per UAV, starts, target, metre axes, legend, title.
/// Equal aspect ratio, north up. Samples of one UAV are drawn in time order.
std::string trajectorySvg(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                          const std::string& title);

/// [s] each panel's trail: the samples of the last kSnapshotTrail seconds before the panel time.
inline constexpr double kSnapshotTrail = 2.0;
/// [s] a UAV is drawn in a panel only when it has a sample this close to the panel time (a lost
/// UAV disappears instead of being frozen at its last position).
inline constexpr double kSnapshotTolerance = 1.0;

/// Figure-6 style picture: one panel per requested time (1x1..1x3, then 2x2, then rows of 3),
/// each with threats, route, target, the UAVs at the sample time nearest the requested time and
/// their trails, and that time written in the panel. All panels share one scale.
std::string snapshotsSvg(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples,
                         const std::vector<double>& times, const std::string& title);

/// [s] the snapshot times for a run of T = mission_time_s: the paper's 5.4, 9.7 and 14.6 s that
/// are <= T, then T itself when it is more than 1 s after the last of those. When that gives fewer
/// than 3 times, the four times T/4, T/2, 3T/4, T instead. E.g. T = 20: {5.4, 9.7, 14.6, 20};
/// T = 15: {5.4, 9.7, 14.6}; T = 12: {5.4, 9.7, 12}; T = 8: {2, 4, 6, 8}. Empty for T <= 0 or
/// non-finite T.
std::vector<double> defaultSnapshotTimes(double mission_time_s);

/// report.html: one self-contained page of the run (inline CSS and SVG, no script, no link to the
/// network): a header with the scenario, mode, outcome and the key numbers; the two pictures
/// (trajectory_svg and snapshots_svg as trajectorySvg and snapshotsSvg drew them, embedded inline
/// with their ids prefixed so that they stay unique); line charts of the timeline (order, safety,
/// union, algebraic connectivity, min separation with the collision radius, min clearance with
/// its zero line, arrivals) decimated to at most kHtmlPlotPoints points per line; the route
/// versions, replans, UAVs, faults and hits as tables ("none" when empty). Marks for machines:
/// <span id="success">, <svg id="plot-order"> (plot-safety, plot-union, plot-connectivity,
/// plot-min-separation, plot-min-clearance, plot-arrivals), <table id="uavs"> with one
/// <tr data-uav="ID"> per UAV, tables routes, replans, faults and hits. All text is escaped.
std::string reportHtml(const RunReport& report, const SceneGeometry& scene,
                       const std::string& trajectory_svg, const std::string& snapshots_svg);

/// At most this many points per line of report.html's charts (min and max of each bucket of
/// consecutive samples, so that spikes survive).
inline constexpr std::size_t kHtmlPlotPoints = 800;

/// Creates `dir` (with parents) if needed and writes report.json, trajectories.csv,
/// trajectories.svg, snapshots.svg and report.html into it. Throws std::runtime_error naming the path that
/// could not be created or written.
void writeRunOutputs(const std::string& dir, const RunReport& report, const SceneGeometry& scene,
                     const std::vector<TrajectorySample>& samples,
                     const std::vector<double>& snapshot_times);

} // namespace swarmnet::world
