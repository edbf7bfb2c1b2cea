// script.h — timed input events replayed in the real windowed app (`faceplay --script events.json`), so tests can
// drive the UI under Xvfb. File: {"events": [{"t": 0.5, "do": "<action>", ...args}, ...]}, t = seconds since the
// window opened (wall clock; an event runs on the first frame at or after t; events must be in time order).
// Actions (args):
//   set_slider (control, value)    play    pause    seek (time)    step (frames)    key    delete_key    undo    redo
//   save_pose (path)    load_pose (path)    import_clip (path)    export_clip (path)    open_rig (path[, hss])
//   set_repr (name)    toggle (what: "wireframe" | "heatmap" | "symmetry")    frame
//   screenshot (path: PNG of the whole window, UI included, as this frame draws it)    dump_state (path: JSON with time, playing,
//   representation, controls, fps, dropped frames, error messages, the clip's keys / length / fps / interpolation,
//   unsaved flags, open popups, the quit question and the restore offer)
//   mouse_drag (button: "left"|"middle"|"right", from: [x,y], to: [x,y], alt: bool, steps: int)
//   scroll (notches)    press_key (key: "F", "Space", "Left", "Right", "K", "Escape", "Q", ctrl/shift: bool)
//   quit (at once, unsaved work or not)    request_quit (as File > Quit: asks when something is unsaved)
//   answer (button: "save" | "discard" | "cancel" for the quit question, "restore" | "discard" for the restore
//   offer)    new_clip (length, fps)    set_clip_length (length)    move_key (key, time)    copy_key (key)
//   paste_key    set_interpolation (name: "step" | "linear" | "cubic")    set_ease (frames)
//   export_clip_only (path: .glb / .gltf / .csv)    drop (path: as a file dropped on the window)
//   open_menu (name: "File", "Edit", "View", "Representation", "Help")    show_help (page: "shortcuts" | "howto")
//   next_frame (the events due after it wait for the next frame, so they see this one drawn: a slow frame may
//   otherwise run several events before drawing)
// Direct manipulation (direct_manipulation.h; a drag's goals are solved on the following frames, latest first):
//   pick (at: [x,y] window pixels, through the ray cast | vertex: index)   starts dragging that vertex
//   drag (to: [x,y] pixels on the drag plane | goal: [x,y,z] mesh units | by: [dx,dy,dz] from the click position;
//         steps: int, motion events from the last one, for "to")
//   release    pin (at: [x,y] | vertex: index; toggles)    set_manipulation (alpha, beta, mu, influence: numbers)
// In the review window (faceplay --review; review_script.h): review_answer (answer, confidence[, comment])
//   review_comment (text), and press_key / mouse_drag / scroll / frame / screenshot / dump_state / quit.
// The app quits one frame after the last event (or at "quit").
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fplay::app {

struct ScriptEvent {
  double t = 0.0;
  std::string action;
  nlohmann::json args;  ///< the whole event object
};

/// Parses and validates (JSON depth and numeric ranges before parsing (json_guard.h), times >= 0 and non-decreasing,
/// known action, required args present with the right type, integer args integral). Throws
/// FileError("<path>: event 3 (\"set_slider\"): \"value\": expected a number, got \"x\"").
/// loadScript resolves every "path" / "hss" argument inside the script's folder (confined_path.h: relative, no "..",
/// no symlink out, no FIFO or device), so a script names files beside it: {"do": "screenshot", "path": "ui.png"}.
std::vector<ScriptEvent> loadScript(const std::string& path);
/// Same from text; with a baseDir the paths are confined to it as loadScript does, without one (scripts built in
/// memory by the caller) they are kept as written.
std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& where, const std::string& baseDir = "");

}  // namespace fplay::app
