// script_player.cpp — script events → actions, input and state dumps (script_player.h).
#include "app/faceplay/script_player.h"

#include <algorithm>
#include <cctype>

#include "app/faceplay/app_context.h"
#include "app/faceplay/viewport_input.h"
#include "core/error.h"
#include "core/file_io.h"

namespace fplay::app {

namespace {

void dumpState(AppContext& c, const std::string& path) {
  nlohmann::ordered_json j;
  j["time"] = c.session.playback().time();
  j["playing"] = c.session.playback().playing();
  j["clip"] = c.session.clip() ? c.session.clip()->name : "";
  j["representation"] = core::representationName(c.session.representation());
  j["device"] = c.evaluator ? c.evaluator->device() : "";
  j["fps"] = c.ui.stats.fps;
  j["frames_shown"] = c.session.playback().framesShown();
  j["frames_dropped"] = c.session.playback().framesDropped();
  j["undo_steps"] = c.session.history().size();
  j["wireframe"] = c.ui.draw.wireframe;
  for (std::size_t i = 0; i < c.quantities.size(); ++i) j[c.quantities[i].key()] = c.quantities[i].shown();
  j["camera"] = {{"distance", c.camera.distance}, {"yaw", c.camera.yaw}, {"pitch", c.camera.pitch}};
  nlohmann::ordered_json x = nlohmann::ordered_json::object();
  for (int i = 0; i < c.session.rig().nControls(); ++i) x[c.session.rig().rules.controls[i]] = c.session.controls()[i];
  j["controls"] = x;
  j["errors"] = std::vector<std::string>(c.ui.errors.begin(), c.ui.errors.end());
  core::writeFileAtomic(path, j.dump(2) + "\n");
}

/// toggle "what": wireframe, a quantity's key, or symmetry.
void toggle(AppContext& c, const std::string& what) {
  if (what == "wireframe") {
    c.ui.draw.wireframe = !c.ui.draw.wireframe;
  } else if (what == "symmetry") {
    c.session.symmetryLock = !c.session.symmetryLock;
  } else if (MeshQuantity* q = c.quantities.find(what)) {
    c.quantities.toggle(*q);
  } else {
    std::vector<std::string> valid = c.quantities.keys();
    valid.insert(valid.begin(), "wireframe");
    std::string list;
    for (std::size_t i = 0; i < valid.size(); ++i) list += (i ? ", " : "") + valid[i];
    reportError(c, "script: toggle: expected " + list + " or symmetry, got \"" + what + "\"");
  }
}

}  // namespace

void runScriptEvent(AppContext& c, ViewportInput& input, int viewHeight, const ScriptEvent& e) {
  const auto& a = e.args;
  const std::string& d = e.action;
  auto str = [&](const char* k) { return a[k].get<std::string>(); };
  try {
    if (d == "set_slider") actionSetSlider(c, str("control"), a["value"].get<float>());
    else if (d == "play") { if (c.session.clip() && !c.session.playback().playing()) c.session.playback().play(); }
    else if (d == "pause") c.session.playback().pause();
    else if (d == "seek") c.session.seek(a["time"].get<double>());
    else if (d == "step") c.session.step(a["frames"].get<int>());
    else if (d == "key") actionKey(c);
    else if (d == "delete_key") actionDeleteKey(c);
    else if (d == "undo") actionUndo(c);
    else if (d == "redo") actionRedo(c);
    else if (d == "save_pose") actionSavePose(c, str("path"));
    else if (d == "load_pose") actionLoadPose(c, str("path"));
    else if (d == "import_clip") actionImportClip(c, str("path"));
    else if (d == "export_clip") actionExportClip(c, str("path"));
    else if (d == "open_rig") actionOpenRig(c, str("path"), a.value("hss", std::string()));
    else if (d == "set_repr") {
      try {  // an unknown name is reported like the action's own errors
        actionSetRepresentation(c, core::parseRepresentation(str("name")));
      } catch (const InvalidInput& bad) {
        reportError(c, bad.what());
      }
    }
    else if (d == "frame") c.ui.frameRequested = true;
    else if (d == "toggle") toggle(c, str("what"));
    else if (d == "screenshot") c.ui.screenshotPath = str("path");
    else if (d == "dump_state") dumpState(c, str("path"));
    else if (d == "mouse_drag") {
      const std::string b = str("button");
      const MouseButton mb = b == "middle" ? MouseButton::Middle : b == "right" ? MouseButton::Right : MouseButton::Left;
      Modifiers m;
      m.alt = a.value("alt", false);
      const double x0 = a["from"][0], y0 = a["from"][1], x1 = a["to"][0], y1 = a["to"][1];
      const int steps = std::max(1, a.value("steps", 10));
      input.press(mb, m, x0, y0, false);
      for (int i = 1; i <= steps; ++i) input.move(c, x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps, viewHeight);
      input.release(mb);
    } else if (d == "scroll") input.scroll(c, a["notches"].get<double>(), false);
    else if (d == "press_key") {
      const std::string k = str("key");
      Modifiers m;
      m.ctrl = a.value("ctrl", false);
      m.shift = a.value("shift", false);
      int code = k.size() == 1 ? std::toupper(static_cast<unsigned char>(k[0])) : 0;
      if (k == "Space") code = ' ';
      if (k == "Left") code = ViewportInput::KeyLeft;
      if (k == "Right") code = ViewportInput::KeyRight;
      if (k == "Escape") code = ViewportInput::KeyEscape;
      if (!input.key(c, code, m)) reportError(c, "script: press_key: no binding for \"" + k + "\"");
    } else if (d == "quit") c.ui.quit = true;
  } catch (const std::exception& ex) {
    reportError(c, "script event \"" + d + "\" at t=" + std::to_string(e.t) + ": " + ex.what());
  }
}

void ScriptPlayer::runDue(AppContext& c, ViewportInput& input, int viewHeight, double elapsed) {
  while (next_ < events_.size() && events_[next_].t <= elapsed) runScriptEvent(c, input, viewHeight, events_[next_++]);
  if (!events_.empty() && next_ == events_.size() && ++framesAfterLast_ > 2) c.ui.quit = true;
}

}  // namespace fplay::app
