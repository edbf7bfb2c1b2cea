// headless.h — `faceplay --headless`: one offscreen render through EGL (no window, no X server) to a PNG, and
// `--bench-frames N`, which evaluates and draws N frames of the rig's clip and prints per-stage times. The start
// (rig, representation, pose) is the window's (startSession, player_session.h); framing is OrbitCamera::frame.
// With --heatmap the PNG carries the legend (render/heatmap_legend.h; --no-legend leaves it out) and stdout a line
// "heatmap: max |o - o_dense| = <mesh units> mesh units = <v> <unit>; colour scale 0..<top> <unit> (fixed|auto range)".
#pragma once
#include <ostream>
#include <vector>

#include "app/faceplay/app_options.h"

namespace fplay::app {

class ErrorHeatmap;
/// --heatmap-range and --mesh-unit into the heatmap (before MeshQuantities::setRig); the window uses it too.
void configureHeatmap(ErrorHeatmap& heat, const AppOptions& options);

/// Runs the headless path; returns the process exit code (0 ok, 1 on an error, whose message goes to err).
int runHeadless(const AppOptions& options, std::ostream& out, std::ostream& err);

/// Per-stage statistics of a benchmark run.
struct StageStats {
  double median = 0, mean = 0;
};
StageStats stageStats(std::vector<double> samplesMs);

}  // namespace fplay::app
