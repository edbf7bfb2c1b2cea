// review_script.h — `--script` in the review window (the format of script.h): each frame runs the events whose time
// has come on the ReviewScreen, through the same functions as the keys, buttons and mouse, and asks the window to
// quit a few frames after the last event. GLFW-free, so tests drive it with a ReviewScreen on a NullRenderer.
//   review_answer (answer: left|right|cant-tell, or first|second|cant-tell in flip mode; confidence: 1..3;
//                  comment: optional) — chooses, sets the confidence and the comment, submits (the buttons' path)
//   review_comment (text) — types the comment field
//   press_key (key: Left, Right, Down, 1, 2, 3, Enter, F, Escape) — the review's keys
//   mouse_drag, scroll — the shared camera;  frame;  screenshot (path);  quit
//   dump_state (path) — JSON: phase, trial, trials, answered, results (absolute path), mode, showing (flip: 1 or 2),
//                  the form, camera, message, errors; as blind as the screen (no representation, no side)
// The player's editing events (set_slider, play, open_rig, ...) mean nothing here: each is reported as an error,
// like a failed event (the window then exits 3).
#pragma once
#include <cstddef>
#include <vector>

#include "app/faceplay/script.h"

namespace fplay::app {

class ReviewScreen;

class ReviewScriptPlayer {
 public:
  explicit ReviewScriptPlayer(std::vector<ScriptEvent> events) : events_(std::move(events)) {}
  bool empty() const { return events_.empty(); }
  /// Runs every event with t <= `now` not run yet (failures go to screen.errors, never thrown), but none while the
  /// trial on screen has not had its first frame (ReviewScreen::trialOnScreen) and none after an answer in the same
  /// call: an event acts on the trial the reviewer would see, however slow a frame is. Sets screen.quit on the third
  /// call that finds every event run, like ScriptPlayer.
  void runDue(ReviewScreen& screen, double now);

 private:
  std::vector<ScriptEvent> events_;
  std::size_t next_ = 0;
  int framesAfterLast_ = 0;
};

/// Runs one event now (what runDue does for each); `now` is the screen's clock (response times, flip).
void runReviewScriptEvent(ReviewScreen& screen, const ScriptEvent& e, double now);

}  // namespace fplay::app
