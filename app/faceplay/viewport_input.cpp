// viewport_input.cpp — mouse drags → OrbitCamera, shortcuts → actions.
#include "app/faceplay/viewport_input.h"

namespace fplay::app {

void ViewportInput::press(AppContext& c, MouseButton b, Modifiers m, double x, double y, bool overUi) {
  if (drag_ != Drag::None) return;
  Drag d = Drag::None;
  if (b == MouseButton::Left && !m.alt && !overUi && c.manipulation.press(c, x, y, m.shift, m.ctrl)) {
    d = Drag::Manipulate;
  } else if (m.alt) {
    d = b == MouseButton::Left ? Drag::Orbit : b == MouseButton::Middle ? Drag::Pan : Drag::Dolly;
  } else if (!overUi) {
    d = b == MouseButton::Left ? Drag::Orbit : b == MouseButton::Middle ? Drag::Pan : Drag::None;
  }
  if (d == Drag::None) return;
  drag_ = d;
  dragButton_ = b;
  lastX_ = x;
  lastY_ = y;
}

void ViewportInput::release(AppContext& c, MouseButton b) {
  if (b != dragButton_ || drag_ == Drag::None) return;
  if (drag_ == Drag::Manipulate) c.manipulation.release(c);
  drag_ = Drag::None;
}

void ViewportInput::move(AppContext& c, double x, double y, int viewportHeight) {
  const float dx = float(x - lastX_), dy = float(y - lastY_);
  lastX_ = x;
  lastY_ = y;
  switch (drag_) {
    case Drag::Orbit: c.camera.orbit(dx, dy); break;
    case Drag::Pan: c.camera.pan(dx, dy, viewportHeight); break;
    case Drag::Dolly: c.camera.dolly(dx - dy); break;
    case Drag::Manipulate: c.manipulation.move(c, x, y); break;
    case Drag::None: break;
  }
}

void ViewportInput::scroll(AppContext& c, double notches, bool overUi) {
  if (!overUi) c.camera.zoomWheel(float(notches));
}

bool ViewportInput::key(AppContext& c, int key, Modifiers m) {
  if (m.ctrl && (key == 'Z' || key == 'Y')) {
    if (key == 'Y' || m.shift)
      actionRedo(c);
    else
      actionUndo(c);
    return true;
  }
  if (m.ctrl && !m.alt) {
    switch (key) {
      case 'Q': actionRequestQuit(c); return true;
      case 'O': c.ui.pathAction = PathAction::OpenAny; return true;
      case 'S':
        if (!c.session.unsaved()) c.ui.status = "nothing to save";
        else if (actionSaveWork(c)) c.ui.status = "saved";
        else if (c.ui.pathAction == PathAction::None && c.session.poseEdited()) c.ui.pathAction = PathAction::SavePose;
        return true;
      default: return false;
    }
  }
  if (m.ctrl || m.alt) return false;
  switch (key) {
    case 'F': c.ui.frameRequested = true; return true;
    case 'W': c.ui.draw.wireframe = !c.ui.draw.wireframe; return true;
    case 'K': actionKey(c); return true;
    case ' ': actionTogglePlay(c); return true;
    case KeyLeft: c.session.step(-1); return true;
    case KeyRight: c.session.step(1); return true;
    case KeyEscape:  // closes the open menu or dialog; never quits (File > Quit, Ctrl+Q)
      c.ui.closePopups = true;  // menus close; an open dialog takes it as Cancel (drawPopups)
      return true;
    default:
      if (MeshQuantity* q = c.quantities.withShortcut(key)) {  // H: the error heatmap (mesh_quantity.h)
        c.quantities.toggle(*q);
        return true;
      }
      return false;
  }
}

}  // namespace fplay::app
