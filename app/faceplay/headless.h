// headless.h — `faceplay --headless`: one offscreen render through EGL (no window, no X server) to a PNG, and
// `--bench-frames N`, which evaluates and draws N frames of the rig's clip and prints per-stage times.
#pragma once
#include <ostream>

#include "app/faceplay/app_options.h"
#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/player_session.h"
#include "render/camera.h"

namespace fplay::app {

/// Runs the headless path; returns the process exit code (0 ok, 1 on an error, whose message goes to err).
int runHeadless(const AppOptions& options, std::ostream& out, std::ostream& err);

/// The controls the headless render (and the window at startup) shows: --pose file, else --clip at --time (default
/// its midpoint), else the rig's first clip at --time / its midpoint, else all zeros. Loads the clip into the
/// session. Unknown pose names / unmapped clip channels are reported to `err` as warnings.
void applyStartupPose(const AppOptions& options, PlayerSession& session, std::ostream& err);

/// The camera framing used for headless renders: the neutral's bounding box, front view.
render::OrbitCamera defaultCamera(const core::Rig& rig);

/// Per-stage statistics of a benchmark run.
struct StageStats {
  double median = 0, mean = 0;
};
StageStats stageStats(std::vector<double> samplesMs);

}  // namespace fplay::app
