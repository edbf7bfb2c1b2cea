// camera_drag.h — the camera half of mouse navigation, one piece of code for the player's viewport
// (viewport_input.h) and the blind review screen (review_screen.h): which drag a press starts, and how each move
// turns the OrbitCamera.
//   Alt+LMB orbit, Alt+MMB pan, Alt+RMB dolly (also over a UI window); not over one: LMB orbit, MMB pan, and RMB
//   what the owner chooses (the player: nothing, its RMB stays free; the review: dolly).
//   Each move: orbit(dx, dy), pan(dx, dy, view height) or dolly(dx − dy), in pixels since the last mouse event.
#pragma once
#include "render/camera.h"

namespace fplay::app {

enum class MouseButton { Left = 0, Right = 1, Middle = 2 };

class CameraDrag {
 public:
  enum class Kind { None, Orbit, Pan, Dolly };

  /// The drag a press of b starts (the table above); `plainRight`: RMB's without Alt.
  static Kind forPress(MouseButton b, bool alt, bool overUi, Kind plainRight) {
    if (alt) return b == MouseButton::Left ? Kind::Orbit : b == MouseButton::Middle ? Kind::Pan : Kind::Dolly;
    if (overUi) return Kind::None;
    return b == MouseButton::Left ? Kind::Orbit : b == MouseButton::Middle ? Kind::Pan : plainRight;
  }

  Kind kind() const { return kind_; }
  bool active() const { return kind_ != Kind::None; }
  /// Starts a drag of `kind` held by button b at (x, y).
  void begin(Kind kind, MouseButton b, double x, double y) {
    kind_ = kind;
    button_ = b;
    lastX_ = x;
    lastY_ = y;
  }
  /// Ends the drag when b is the button that holds it; true when one ended.
  bool end(MouseButton b) {
    if (b != button_ || kind_ == Kind::None) return false;
    kind_ = Kind::None;
    return true;
  }
  /// The mouse at (x, y): the camera moves by the motion since the last event (none without a drag).
  void move(render::OrbitCamera& camera, double x, double y, int viewHeight) {
    const float dx = float(x - lastX_), dy = float(y - lastY_);
    lastX_ = x;
    lastY_ = y;
    switch (kind_) {
      case Kind::Orbit: camera.orbit(dx, dy); break;
      case Kind::Pan: camera.pan(dx, dy, viewHeight); break;
      case Kind::Dolly: camera.dolly(dx - dy); break;
      case Kind::None: break;
    }
  }

 private:
  Kind kind_ = Kind::None;
  MouseButton button_ = MouseButton::Left;
  double lastX_ = 0, lastY_ = 0;
};

}  // namespace fplay::app
