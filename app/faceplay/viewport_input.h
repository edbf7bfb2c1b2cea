// viewport_input.h — Maya-like camera navigation, independent of GLFW so scripts and tests drive it directly:
//   Alt+LMB drag  orbit (tumble)      Alt+MMB drag  pan (track)      Alt+RMB drag  dolly      wheel  zoom
//   LMB press on the face (no Alt; Shift, Ctrl allowed)  direct manipulation (direct_manipulation.h): drag a vertex,
//                Shift+click pins, Ctrl+drag the region of influence
//   LMB drag on empty space (not over a panel)  orbit;   MMB drag  pan
//   F frame the model, W wireframe, a quantity's shortcut (H heatmap), Space play/pause, Left/Right frame step,
//   K key pose,
//   Ctrl+Z undo, Ctrl+Shift+Z (or Ctrl+Y) redo, Ctrl+S save (pose and clip), Ctrl+O open, Ctrl+Q quit (asks when
//   something is unsaved), Esc closes the open menu or dialog and never quits. The Help > Keyboard shortcuts window
//   (panel_help.cpp) lists these.
#pragma once
#include "app/faceplay/app_context.h"
#include "app/faceplay/camera_drag.h"

namespace fplay::app {

struct Modifiers {
  bool alt = false, ctrl = false, shift = false;
};

class ViewportInput {
 public:
  /// overUi: the press happened over an ImGui window (ImGuiIO::WantCaptureMouse) — plain drags are then ignored.
  void press(AppContext& c, MouseButton b, Modifiers m, double x, double y, bool overUi);
  void release(AppContext& c, MouseButton b);
  void move(AppContext& c, double x, double y, int viewportHeight);
  void scroll(AppContext& c, double notches, bool overUi);
  /// Keys by character ('F', 'W', ' ', ...) or the named constants below; returns true when handled.
  bool key(AppContext& c, int key, Modifiers m);
  enum : int { KeyLeft = 1000, KeyRight, KeyEscape };

 private:
  CameraDrag camera_;           ///< orbit / pan / dolly (camera_drag.h, shared with the review screen)
  bool manipulating_ = false;   ///< an LMB drag of direct manipulation
};

}  // namespace fplay::app
