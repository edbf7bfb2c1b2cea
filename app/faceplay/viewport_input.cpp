// viewport_input.cpp — mouse drags → OrbitCamera, shortcuts → actions.
#include "app/faceplay/viewport_input.h"

namespace fplay::app {

void ViewportInput::press(AppContext& c, MouseButton b, Modifiers m, double x, double y, bool overUi) {
  if (camera_.active() || manipulating_) return;
  if (b == MouseButton::Left && !m.alt && !overUi && c.manipulation.press(c, x, y, m.shift, m.ctrl)) {
    manipulating_ = true;
    return;
  }
  // a plain RMB drag does nothing in the player (the review screen's dollies)
  const CameraDrag::Kind d = CameraDrag::forPress(b, m.alt, overUi, CameraDrag::Kind::None);
  if (d != CameraDrag::Kind::None) camera_.begin(d, b, x, y);
}

void ViewportInput::release(AppContext& c, MouseButton b) {
  if (manipulating_ && b == MouseButton::Left) {
    c.manipulation.release(c);
    manipulating_ = false;
    return;
  }
  camera_.end(b);
}

void ViewportInput::move(AppContext& c, double x, double y, int viewportHeight) {
  camera_.move(c.camera, x, y, viewportHeight);
  if (manipulating_) c.manipulation.move(c, x, y);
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
