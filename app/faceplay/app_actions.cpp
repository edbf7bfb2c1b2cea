// app_actions.cpp — the player's edits with error reporting to the UI (a bad file never replaces the current rig).
#include <cstdio>
#include <exception>

#include "app/faceplay/app_context.h"
#include "app/faceplay/file_kind.h"
#include "core/error.h"

namespace fplay::app {

void StatsState::add(const FrameTimings& t, double wallFrameMs) {
  last = t;
  if (frames++ == 0) {  // the first frame sets every average (stages and wall time alike, so they add up)
    avg = t;
    frameMs = wallFrameMs;
  } else {
    const double a = 0.1;
    auto mix = [a](double& m, double v) { m = (1 - a) * m + a * v; };
    mix(avg.weights, t.weights);
    mix(avg.matvec, t.matvec);
    mix(avg.lbs, t.lbs);
    mix(avg.normals, t.normals);
    mix(avg.upload, t.upload);
    mix(avg.heatmap, t.heatmap);
    mix(avg.draw, t.draw);
    mix(avg.imgui, t.imgui);
    mix(avg.swap, t.swap);
    mix(avg.events, t.events);
    mix(frameMs, wallFrameMs);
  }
  fps = frameMs > 0 ? 1000.0 / frameMs : 0.0;
}

void reportError(AppContext& c, const std::string& message) { c.ui.errors.push_back(message); }

namespace {
template <class F>
bool guarded(AppContext& c, F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    reportError(c, e.what());
    return false;
  }
}
}  // namespace

bool actionOpenRig(AppContext& c, const std::string& path, const std::string& hssPath) {
  return guarded(c, [&] {
    c.session.openRig(path, hssPath);
    c.rigChanged = c.evaluatorChanged = true;
    c.ui.frameRequested = true;
    c.ui.status = "opened " + (path.empty() ? std::string("demo rig") : path);
    const std::vector<std::string> unused = unusedLines(c.session.rig());
    if (!unused.empty()) {
      c.ui.listTitle = "Not used from " + path + " (" + std::to_string(unused.size()) + ")";
      c.ui.listLines = unused;
    }
  });
}

bool actionAttachBlob(AppContext& c, const std::string& path) {
  return guarded(c, [&] {
    c.session.attachBlob(path);
    c.evaluatorChanged = true;
    c.ui.status = "loaded blob " + path;
  });
}

bool actionImportClip(AppContext& c, const std::string& path) {
  return guarded(c, [&] {
    const auto unmapped = c.session.importClip(path);
    c.ui.status = "imported " + path;
    if (!unmapped.empty()) {
      c.ui.listTitle = "Unmapped channels (" + std::to_string(unmapped.size()) + ") in " + path;
      c.ui.listLines = unmapped;
    }
  });
}

bool actionSavePose(AppContext& c, const std::string& path) {
  return guarded(c, [&] {
    c.session.savePose(path);
    c.ui.lastPosePath = path;
    c.ui.status = "saved pose " + path;
  });
}

bool actionLoadPose(AppContext& c, const std::string& path) {
  return guarded(c, [&] {
    const auto unknown = c.session.loadPose(path);
    c.ui.lastPosePath = path;
    c.ui.status = "loaded pose " + path;
    if (!unknown.empty()) {
      c.ui.listTitle = "Controls not in this rig (" + std::to_string(unknown.size()) + ") in " + path;
      c.ui.listLines = unknown;
    }
  });
}

bool actionExportClip(AppContext& c, const std::string& path) {
  return guarded(c, [&] {
    c.session.exportClip(path);
    c.ui.status = "exported clip to " + path;
  });
}

bool actionExportClipOnly(AppContext& c, const std::string& path) {
  const bool ok = guarded(c, [&] {
    const std::vector<std::string> notCarried = c.session.exportClipOnly(path);
    c.ui.status = "exported clip to " + path;
    if (!notCarried.empty()) {
      c.ui.listTitle = "Controls a Live Link CSV cannot carry (" + std::to_string(notCarried.size()) + "), not in " + path;
      c.ui.listLines = notCarried;
    }
  });
  if (ok && c.ui.quitAfterSave) {  // the question's Save asked where: go on with what it was asked for
    c.ui.quitAfterSave = false;
    if (c.ui.openAfterAnswer) {
      const auto [rigPath, hss] = *c.ui.openAfterAnswer;
      c.ui.openAfterAnswer.reset();
      actionRequestOpenRig(c, rigPath, hss);
    } else {
      actionRequestQuit(c);
    }
  }
  return ok;
}

bool actionOpenFile(AppContext& c, const std::string& path) {
  OpenTarget t;
  if (!guarded(c, [&] { t = classifyFile(path); })) return false;
  switch (t.kind) {
    case FileKind::Rig: return actionRequestOpenRig(c, t.path);
    case FileKind::Blob: return actionAttachBlob(c, t.path);
    case FileKind::Clip: return actionImportClip(c, t.path);
    case FileKind::Pose: return actionLoadPose(c, t.path);
  }
  return false;
}

bool actionSetRepresentation(AppContext& c, core::Representation r) {
  return guarded(c, [&] {
    c.session.setRepresentation(r);
    c.evaluatorChanged = true;
    c.ui.status = std::string("representation ") + core::representationName(r);
  });
}

bool actionChooseRepresentation(AppContext& c, core::Representation r) {
  if (!core::traits(r).isHss || c.session.representations().built(r)) return actionSetRepresentation(c, r);
  if (c.session.build() && c.session.build()->representation() == r) return true;
  return guarded(c, [&] {
    c.session.startBuild(r);
    c.ui.status = std::string("building ") + core::representationName(r) + " in the background";
  });
}

bool pollBackgroundBuild(AppContext& c) {
  const BackgroundHssBuild* b = c.session.build();
  if (!b || !b->done()) {
    c.session.pollBuild();  // joins dropped builds that have ended
    return false;
  }
  const std::string name = b->name();
  return guarded(c, [&] {
    const std::optional<double> seconds = c.session.pollBuild();
    c.evaluatorChanged = true;
    char msg[128];
    std::snprintf(msg, sizeof msg, "representation %s (built in %.1f s)", name.c_str(), seconds.value_or(0.0));
    c.ui.status = msg;
  });
}

void actionCancelBuild(AppContext& c) {
  const BackgroundHssBuild* b = c.session.build();
  if (!b) return;
  c.ui.status = std::string("cancelled the ") + b->name() + " build";
  c.session.cancelBuild();
}

bool actionSetSlider(AppContext& c, const std::string& control, float value) {
  return guarded(c, [&] {
    const int i = c.session.rig().controlIndex(control);
    if (i < 0) throw InvalidInput("set_slider: control: expected a name of the rig, got \"" + control + "\"");
    c.session.beginEdit("slider " + control);
    c.session.setControl(i, value);
  });
}

bool actionKey(AppContext& c) {
  return guarded(c, [&] {
    const int k = c.session.keyCurrentPose();
    c.ui.status = "keyed pose at t=" + std::to_string(c.session.playback().time()) + " (key " + std::to_string(k) + ")";
  });
}

bool actionDeleteKey(AppContext& c) {
  return guarded(c, [&] {
    if (!c.session.deleteKeyAtPlayhead()) throw InvalidInput("delete key: expected a key at the playhead, got none");
    c.ui.status = "deleted key";
  });
}

void actionUndo(AppContext& c) { c.ui.status = c.session.undo() ? "undo" : "nothing to undo"; }
void actionRedo(AppContext& c) { c.ui.status = c.session.redo() ? "redo" : "nothing to redo"; }

void actionTogglePlay(AppContext& c) {
  if (c.session.clip()) c.session.togglePlay();
}

}  // namespace fplay::app
