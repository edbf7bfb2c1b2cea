// script_player.h — replays a parsed --script (script.h) in the window: each frame runs the events whose time has
// come, through the same action functions as the widgets (app_context.h) and the same ViewportInput as the mouse,
// and asks the app to quit a few frames after the last event. GLFW-free, so tests drive it with an AppContext.
#pragma once
#include <cstddef>
#include <vector>

#include "app/faceplay/script.h"

namespace fplay::app {

struct AppContext;
class ViewportInput;

class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptEvent> events) : events_(std::move(events)) {}
  bool empty() const { return events_.empty(); }
  /// Runs every event with t <= elapsed seconds not run yet; an event's failure goes to the error popup (it never
  /// throws). Sets c.ui.quit on the third call that finds every event run (the one running the last event counts):
  /// the window draws a few frames after a script's last event. viewHeight: pixels, for pan drags.
  /// Runs every event due at `elapsed` (in order), up to a "next_frame" event.
  void runDue(AppContext& c, ViewportInput& input, int viewHeight, double elapsed);

 private:
  std::vector<ScriptEvent> events_;
  std::size_t next_ = 0;
  int framesAfterLast_ = 0;
};

/// Runs one event now (what runDue does for each).
void runScriptEvent(AppContext& c, ViewportInput& input, int viewHeight, const ScriptEvent& e);

}  // namespace fplay::app
