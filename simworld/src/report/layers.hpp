#pragma once
// The map layers of the report's pictures (private to simworld/src/report, in layers.cpp): the
// plot area, and the threats, their histories, the Voronoi edges, the routes and the target as
// trajectorySvg and snapshotsSvg (figures.cpp) draw them.
#include "swarmnet/world/report.hpp"
#include "report/svg.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet::world::report_detail {

/// Finite samples of one UAV, in time order.
using Tracks = std::map<std::uint32_t, std::vector<const TrajectorySample*>>;

/// True when `h` is one of the scenario's threats, which drawThreats draws at its start.
bool isScenarioThreat(const SceneGeometry& scene, const ThreatHistory& h);

/// Plot area covering the scene and the samples with a margin, snapped to ticks, whose longer side
/// is `max_px` pixels.
Frame makeFrame(const SceneGeometry& scene, const std::vector<TrajectorySample>& samples, double max_px);

/// The scenario's threats, with their radii drawn and written (`radii`) or only their labels.
/// `hidden[i]`: threat i is not drawn (the snapshots draw it from its history instead).
void drawThreats(Svg& svg, const Frame& f, const std::vector<Threat>& threats, bool radii, int font_size,
                 const std::vector<bool>& hidden = {});

/// Figure-3 style: the threats that were not simply there for the whole run. An added one dashed
/// in its own colour, labelled with its times; a moving one as its track, faded at its start (the
/// scenario's disc, drawn by drawThreats, for the scenario's threats) and solid where it was last;
/// a removed scenario threat with the time it went.
void drawThreatHistory(Svg& svg, const Frame& f, const SceneGeometry& scene, int font_size);

/// Figure-6 style: the history's threats that exist at time t [s], where they are then, with the
/// track a moving one has come along. (drawThreats leaves the scenario's among them out.)
void drawThreatsAt(Svg& svg, const Frame& f, const SceneGeometry& scene, double t, int font_size);

/// The route versions before the current one, dashed and faded, `width` px wide.
void drawEarlierRoutes(Svg& svg, const Frame& f, const std::vector<std::vector<Vec2>>& routes, double width);

void drawVoronoi(Svg& svg, const Frame& f, const std::vector<std::pair<Vec2, Vec2>>& edges);

/// The route `width` px wide (0: not drawn), and with `numbers` its waypoints numbered.
void drawRoute(Svg& svg, const Frame& f, const std::vector<Vec2>& route, double width, bool numbers,
               int font_size);

/// The target's star, with `label` its coordinates.
void drawTarget(Svg& svg, const Frame& f, const Vec2& target, bool label, int font_size);

/// Finite samples by UAV id, each in time order (stable for equal times).
Tracks byUav(const std::vector<TrajectorySample>& samples);

/// All UAV ids of the picture: those with a start and those with samples.
std::vector<std::uint32_t> uavIds(const SceneGeometry& scene, const Tracks& tracks);

} // namespace swarmnet::world::report_detail
