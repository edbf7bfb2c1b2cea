// app_window.h — the windowed player: GLFW window + OpenGL 3.3 core context (also on Mesa llvmpipe / Xvfb),
// Dear ImGui panels over the viewport, wall-clock playback, optional script replay (script.h).
#pragma once
#include <ostream>

#include "app/faceplay/app_options.h"

namespace fplay::app {

/// Opens the window and runs until closed (or the script ends). Returns the exit code: 0, or 1 when the window or
/// the initial rig cannot be opened (message to err), or 3 when a script left error popups behind.
int runWindow(const AppOptions& options, std::ostream& err);

}  // namespace fplay::app
