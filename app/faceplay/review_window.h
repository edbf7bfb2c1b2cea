// review_window.h — `faceplay --review RIG A B ... --out results.csv` / `--resume results.csv`: the blind A/B review
// in a GLFW window (docs/review.md): the review screen (review_screen.h) with its ImGui overlay, the GLFW input
// mapped to its keys and drags, and --script replay (review_script.h).
#pragma once
#include <ostream>

#include "app/faceplay/app_options.h"

namespace fplay::app {

/// Opens the session and the window and runs until the reviewer quits, closes the window or the script ends. One
/// line per saved answer and a closing line (complete, or how to continue) go to `out`. Returns 0; 1 when the
/// session or the window cannot be opened or an evaluation stopped the review (message to `err`); 3 when a script
/// event failed. options.review must be set.
int runReviewWindow(const AppOptions& options, std::ostream& out, std::ostream& err);

}  // namespace fplay::app
