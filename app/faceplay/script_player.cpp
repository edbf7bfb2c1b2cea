// script_player.cpp — script events → actions, input and state dumps (script_player.h).
#include "app/faceplay/script_player.h"

#include <algorithm>
#include <cctype>

#include "app/faceplay/app_context.h"
#include "app/faceplay/viewport_input.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/text.h"

namespace fplay::app {

namespace {

nlohmann::ordered_json point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

/// dump_state's "manipulation": the selection, its goal and position, pins, t, S(t), goals posted and solved.
nlohmann::ordered_json manipulationState(const AppContext& c) {
  nlohmann::ordered_json j;
  const DirectManipulation& d = c.manipulation;
  const core::Manipulator* m = d.manipulator();
  const bool on = m && m->active();
  j["handle"] = on ? m->handleVertex() : -1;
  j["mirror"] = on ? m->mirrorVertex() : -1;
  if (on) {
    j["click_position"] = point(d.clickPosition());  // the drawn (skinned) space, as scripts' goals
    j["goal"] = point(d.posed(m->handleVertex(), m->goal()));
    j["handle_position"] = point(d.posed(m->handleVertex(), m->handlePosition()));
    nlohmann::ordered_json shapes = nlohmann::ordered_json::array();
    for (const core::ActiveShape& s : m->activeShapes()) shapes.push_back(s.name);
    j["shapes"] = shapes;
  }
  nlohmann::ordered_json pins = nlohmann::ordered_json::array();
  if (m)
    for (const core::Pin& p : m->pins()) pins.push_back({{"vertex", p.vertex}, {"goal", point(d.posed(p.vertex, p.goal))}});
  j["pins"] = pins;
  j["alpha"] = d.options.alpha;
  j["beta"] = d.options.beta;
  j["mu"] = d.options.mu;
  j["influence"] = d.options.influence;
  j["goals_posted"] = d.goalsPosted();
  j["goals_solved"] = d.goalsSolved();
  return j;
}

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
  j["manipulation"] = manipulationState(c);
  j["errors"] = std::vector<std::string>(c.ui.errors.begin(), c.ui.errors.end());
  j["rig"] = c.session.rig().name;
  j["clips"] = c.session.clips().size();
  if (const TimelineClip* tc = c.session.timelineClip()) {
    j["clip_keys"] = tc->keys.times;
    j["clip_length"] = tc->length;
    j["clip_fps"] = tc->fps;
    j["clip_interpolation"] = core::enumName(core::kInterpolationNames, tc->keys.interpolation);
    j["clip_offsets"] = tc->layer.edits.size();
  }
  j["unsaved"] = c.session.unsaved();
  j["open_popups"] = c.ui.openPopups;
  j["quit_question"] = c.ui.confirmQuit;
  j["question_opens"] = c.ui.openAfterAnswer ? nlohmann::ordered_json(c.ui.openAfterAnswer->first) : nlohmann::ordered_json(nullptr);
  j["restore_offered"] = c.recovered.has_value();
  j["status"] = c.ui.status;
  core::writeFileAtomic(path, j.dump(2) + "\n");
}

/// The manipulation events (script.h): pick, drag, release, pin, set_manipulation.
void manipulationEvent(AppContext& c, ViewportInput& input, const ScriptEvent& e) {
  const auto& a = e.args;
  DirectManipulation& d = c.manipulation;
  const std::string& what = e.action;
  if (what == "pick" || what == "pin") {
    if (a.contains("vertex")) {
      const int v = a["vertex"].get<int>();
      if (what == "pick") d.pickVertex(c, v);
      else d.togglePin(c, v);
      return;
    }
    Modifiers m;
    m.shift = what == "pin";
    input.press(c, MouseButton::Left, m, a["at"][0].get<double>(), a["at"][1].get<double>(), false);
    if (what == "pin") input.release(c, MouseButton::Left);
    if (what == "pick" && !d.dragging()) {
      input.release(c, MouseButton::Left);  // it orbited instead: end that gesture
      throw InvalidInput("pick: no face under [" + a["at"][0].dump() + ", " + a["at"][1].dump() + "]");
    }
  } else if (what == "drag") {
    if (!d.dragging()) throw InvalidInput("drag: no vertex is being dragged (pick one first)");
    if (a.contains("goal")) {
      d.postGoal(c, Eigen::Vector3d(a["goal"][0].get<double>(), a["goal"][1].get<double>(), a["goal"][2].get<double>()));
    } else if (a.contains("by")) {
      d.postGoal(c, d.clickPosition() + Eigen::Vector3d(a["by"][0].get<double>(), a["by"][1].get<double>(),
                                                        a["by"][2].get<double>()));
    } else {  // mouse motion events through ViewportInput, from the last cursor position
      const Eigen::Vector2d from = d.cursor(), to(a["to"][0].get<double>(), a["to"][1].get<double>());
      const int steps = std::max(1, a.value("steps", 10));
      for (int i = 1; i <= steps; ++i) {
        const Eigen::Vector2d p = from + (to - from) * double(i) / steps;
        input.move(c, p.x(), p.y(), 1);
      }
    }
  } else if (what == "release") {
    if (d.dragging()) input.release(c, MouseButton::Left);
    if (d.dragging()) d.release(c);  // picked by vertex: no button is down
  } else if (what == "set_manipulation") {
    core::ManipulationOptions o = d.options;
    for (const auto& [name, field] : {std::pair<const char*, double*>{"alpha", &o.alpha}, {"beta", &o.beta},
                                      {"mu", &o.mu}, {"influence", &o.influence}})
      if (a.contains(name)) *field = a[name].get<double>();
    o.validate(c.session.rig().nControls());  // InvalidInput naming the field
    d.options = o;
    d.applyOptions(c);
  }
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

/// The script names of the timeline's interpolations.
core::Interpolation interpolationNamed(const std::string& name) {
  static constexpr core::EnumName<core::Interpolation> kNames[] = {
      {core::Interpolation::Step, "step"}, {core::Interpolation::Linear, "linear"},
      {core::Interpolation::CubicSpline, "cubic"}};
  return core::parseEnum(kNames, name, "script: set_interpolation: name");
}

/// answer (button): the quit question or the restore offer, whichever is on screen.
void answer(AppContext& c, const std::string& button) {
  if (c.recovered && (button == "restore" || button == "discard")) {
    answerRecovery(c, button == "restore");
  } else if (c.ui.confirmQuit && (button == "save" || button == "discard" || button == "cancel")) {
    answerQuit(c, button == "save" ? QuitAnswer::Save : button == "discard" ? QuitAnswer::Discard : QuitAnswer::Cancel);
  } else {
    reportError(c, "script: answer: expected save / discard / cancel (quit question) or restore / discard (restore "
                   "offer) while one is on screen, got " + core::quoted(button));
  }
}

}  // namespace

void runScriptEvent(AppContext& c, ViewportInput& input, int viewHeight, const ScriptEvent& e) {
  const auto& a = e.args;
  const std::string& d = e.action;
  auto str = [&](const char* k) { return a[k].get<std::string>(); };
  try {
    if (d == "set_slider") actionSetSlider(c, str("control"), a["value"].get<float>());
    else if (d == "play") { if (!c.session.playback().playing()) c.session.play(); }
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
      input.press(c, mb, m, x0, y0, false);
      for (int i = 1; i <= steps; ++i) input.move(c, x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps, viewHeight);
      input.release(c, mb);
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
    } else if (d == "pick" || d == "drag" || d == "release" || d == "pin" || d == "set_manipulation") {
      manipulationEvent(c, input, e);
    } else if (d == "quit") c.ui.quit = true;
    else if (d == "request_quit") actionRequestQuit(c);
    else if (d == "answer") answer(c, str("button"));
    else if (d == "new_clip") actionNewClip(c, a["length"].get<double>(), a["fps"].get<double>());
    else if (d == "set_clip_length") c.session.setClipLength(a["length"].get<double>());
    else if (d == "move_key") c.session.moveKey(a["key"].get<int>(), a["time"].get<double>());
    else if (d == "copy_key") c.session.copyKey(a["key"].get<int>());
    else if (d == "paste_key") { if (!c.session.pasteKey()) reportError(c, "script: paste_key: no key copied"); }
    else if (d == "set_interpolation") c.session.setInterpolation(interpolationNamed(str("name")));
    else if (d == "set_ease") c.session.easeFrames = std::max(1, a["frames"].get<int>());
    else if (d == "export_clip_only") actionExportClipOnly(c, str("path"));
    else if (d == "drop") c.ui.dropped.push_back(str("path"));
    else if (d == "open_menu") c.ui.openMenu = str("name");
    else if (d == "show_help") (str("page") == "howto" ? c.ui.showHowTo : c.ui.showHelp) = true;
    else reportError(c, "script: \"" + d + "\" needs the review window (faceplay --review)");
  } catch (const std::exception& ex) {
    reportError(c, "script event \"" + d + "\" at t=" + std::to_string(e.t) + ": " + ex.what());
  }
}

void ScriptPlayer::runDue(AppContext& c, ViewportInput& input, int viewHeight, double elapsed) {
  while (next_ < events_.size() && events_[next_].t <= elapsed) {
    const ScriptEvent& e = events_[next_++];
    if (e.action == "next_frame") break;  // the events after it see this frame drawn
    runScriptEvent(c, input, viewHeight, e);
    // Events of a later t run on a later frame, also when a slow frame makes several due at once (a loaded machine):
    // a screenshot is of its own frame, a play before a pause sees a frame played.
    if (next_ < events_.size() && events_[next_].t > e.t) break;
  }
  if (!events_.empty() && next_ == events_.size() && ++framesAfterLast_ > 2) c.ui.quit = true;
}

}  // namespace fplay::app
