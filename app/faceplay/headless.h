// headless.h — `faceplay --headless`: one offscreen render through EGL (no window, no X server) to a PNG, and
// `--bench-frames N`, which evaluates and draws N frames of the rig's clip and prints per-stage times. The start
// (rig, representation, pose) is the window's (startSession, player_session.h); framing is OrbitCamera::frame.
#pragma once
#include <ostream>
#include <vector>

#include "app/faceplay/app_options.h"

namespace fplay::app {

/// Runs the headless path; returns the process exit code (0 ok, 1 on an error, whose message goes to err).
int runHeadless(const AppOptions& options, std::ostream& out, std::ostream& err);

/// Per-stage statistics of a benchmark run.
struct StageStats {
  double median = 0, mean = 0;
};
StageStats stageStats(std::vector<double> samplesMs);

}  // namespace fplay::app
