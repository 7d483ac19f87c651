#pragma once
// A finished run, read back from its folder (report.json and trajectories.csv, as swarm-world and
// swarm-sim write them) into the view's model, so that swarm-view --replay serves the page the live
// run had, with every frame for the time slider.
#include "swarmnet/view/run_view.hpp"

#include <cstddef>
#include <string>

namespace swarmnet::view {

/// Frames a replay keeps at most: a longer run keeps every k-th tick (and the last).
inline constexpr std::size_t kMaxReplayFrames = 4000;

/// Reads DIR/report.json and DIR/trajectories.csv. Throws std::runtime_error naming the file, the
/// line or key, and what is wrong (a missing file, a bad number, a key of the wrong type).
RunView loadRun(const std::string& dir, std::size_t max_frames = kMaxReplayFrames);

} // namespace swarmnet::view
