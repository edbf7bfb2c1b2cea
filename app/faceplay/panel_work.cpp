// panel_work.cpp — no lost work: the Save / Discard / Cancel question before quitting with unsaved changes, the
// restore offer of the crash journal (recovery_journal.h), the New clip dialog, and the actions behind them.
#include <imgui.h>

#include <cstdio>

#include "app/faceplay/app_context.h"
#include "app/faceplay/clip_edit.h"
#include "core/file_io.h"

namespace fplay::app {

// [SECTION] actions

void actionRequestQuit(AppContext& c) {
  if (!c.session.unsaved()) {
    c.journal.discard();
    c.ui.quit = true;
    return;
  }
  c.ui.confirmQuit = true;
}

bool actionSaveWork(AppContext& c) {
  PlayerSession& s = c.session;
  if (s.poseEdited() && !actionSavePose(c, c.ui.lastPosePath)) return false;
  if (s.clipsEdited()) {
    if (s.clipPath().empty()) {  // never saved: ask where (the question comes back after)
      c.ui.pathAction = PathAction::ExportClipOnly;
      return false;
    }
    if (!actionExportClipOnly(c, s.clipPath())) return false;
  }
  return !s.unsaved();
}

bool actionRequestOpenRig(AppContext& c, const std::string& path, const std::string& hssPath) {
  if (!c.session.unsaved()) return actionOpenRig(c, path, hssPath);
  c.ui.openAfterAnswer = std::make_pair(path, hssPath);
  c.ui.confirmQuit = true;
  return false;
}

namespace {
/// Save done or Discard: quit, or open the rig the question was asked for.
void leaveWork(AppContext& c) {
  c.journal.discard();
  if (!c.ui.openAfterAnswer) {
    c.ui.quit = true;
    return;
  }
  const auto [path, hss] = *c.ui.openAfterAnswer;
  c.ui.openAfterAnswer.reset();
  if (actionOpenRig(c, path, hss) && !path.empty()) c.ui.recent.add(path);
}
}  // namespace

void answerQuit(AppContext& c, QuitAnswer a) {
  c.ui.confirmQuit = false;
  switch (a) {
    case QuitAnswer::Save:
      if (actionSaveWork(c)) {
        leaveWork(c);
      } else if (c.ui.pathAction == PathAction::ExportClipOnly) {
        c.ui.quitAfterSave = true;  // asked where to save the clip: go on (quit or open) once it is saved
      } else {
        c.ui.openAfterAnswer.reset();
      }
      break;
    case QuitAnswer::Discard: leaveWork(c); break;
    case QuitAnswer::Cancel:
      c.ui.status = c.ui.openAfterAnswer ? "open cancelled" : "quit cancelled";
      c.ui.openAfterAnswer.reset();
      break;
  }
}

void offerRecovery(AppContext& c) {
  if (!c.journal.on()) return;
  try {
    c.recovered = c.journal.pending(c.session);
  } catch (const std::exception& e) {
    reportError(c, std::string("crash journal not restored (kept; it is replaced after the next edit): ") + e.what());
  }
  c.journal.paused = c.recovered.has_value();
}

void answerRecovery(AppContext& c, bool restore) {
  if (!c.recovered) return;
  if (restore) {
    try {
      c.session.restoreWork(std::move(c.recovered->work));
      c.ui.status = "restored the unsaved work of the last session";
    } catch (const std::exception& e) {
      reportError(c, std::string("restore: ") + e.what());
    }
  } else {
    c.journal.discard();
    c.ui.status = "discarded the unsaved work of the last session";
  }
  c.recovered.reset();
  c.journal.paused = false;
}

void updateJournal(AppContext& c) {
  // One write per edit, not per frame of it: a slider held or a vertex dragged changes the session every frame, and
  // each write is the whole journal, fsync'd. The edit is written on the frame it ends.
  if (!c.journal.on() || ImGui::IsAnyItemActive() || c.manipulation.dragging()) return;
  try {
    c.journal.update(c.session);
  } catch (const std::exception& e) {
    reportError(c, std::string("crash journal stopped: ") + e.what());
    c.journal = RecoveryJournal();
  }
}

bool actionNewClip(AppContext& c, double length, double fps) {
  try {
    c.session.newClip("clip " + std::to_string(c.session.clips().size() + 1), length, fps);
    c.ui.status = "new clip: " + std::to_string(length) + " s at " + std::to_string(static_cast<int>(fps)) + " fps";
    return true;
  } catch (const std::exception& e) {
    reportError(c, e.what());
    return false;
  }
}

// [SECTION] dialogs

void drawWorkDialogs(AppContext& c) {
  const bool esc = escape(c);
  if (c.ui.confirmQuit && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    const PlayerSession& s = c.session;
    if (c.ui.openAfterAnswer)
      ImGui::Text("Save your changes before opening %s?",
                  c.ui.openAfterAnswer->first.empty() ? "the demo rig" : c.ui.openAfterAnswer->first.c_str());
    else
      ImGui::TextUnformatted("Save your changes before quitting?");
    if (s.poseEdited()) ImGui::BulletText("the pose (saved to %s)", c.ui.lastPosePath.c_str());
    if (s.clipsEdited())
      ImGui::BulletText("the clip keys (%s)", s.clipPath().empty() ? "you choose where" : s.clipPath().c_str());
    QuitAnswer a = QuitAnswer::Cancel;
    bool answered = esc;
    if (ImGui::Button("Save", ImVec2(100, 0))) answered = (a = QuitAnswer::Save, true);
    tip(c.ui.openAfterAnswer ? "Save the pose and the clip, then open the other rig." : "Save the pose and the clip, then quit.");
    ImGui::SameLine();
    if (ImGui::Button("Discard", ImVec2(100, 0))) answered = (a = QuitAnswer::Discard, true);
    tip(c.ui.openAfterAnswer ? "Open the other rig without saving: the changes are lost."
                             : "Quit without saving: the changes are lost.");
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) answered = (a = QuitAnswer::Cancel, true);
    tip("Keep working (Esc).");
    if (!c.ui.confirmQuit) answered = true;  // a script answered
    if (answered) {
      ImGui::CloseCurrentPopup();
      if (c.ui.confirmQuit) answerQuit(c, a);
    }
    ImGui::EndPopup();
  }

  if (c.recovered && !ImGui::IsPopupOpen("Restore unsaved work?")) ImGui::OpenPopup("Restore unsaved work?");
  if (ImGui::BeginPopupModal("Restore unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (c.recovered) {
      const PlayerSession::Work& w = c.recovered->work;
      int keys = 0;
      for (const TimelineClip& clip : w.clips) keys += clip.keys.nKeys();
      ImGui::Text("The last session of rig \"%s\" ended without saving.", c.recovered->rigName.c_str());
      ImGui::Text("Its journal holds the pose and %zu clip(s) with %d key(s).", w.clips.size(), keys);
      ImGui::TextDisabled("%s", c.journal.path().c_str());
    }
    bool done = !c.recovered;
    if (ImGui::Button("Restore", ImVec2(120, 0))) {
      answerRecovery(c, true);
      done = true;
    }
    tip("Put the unsaved pose and clips back (Ctrl+Z undoes it).");
    ImGui::SameLine();
    if (ImGui::Button("Discard", ImVec2(120, 0))) {
      answerRecovery(c, false);
      done = true;
    }
    tip("Start fresh; the journal is deleted.");
    if (done) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  if (c.ui.newClipDialog && !ImGui::IsPopupOpen("New clip")) ImGui::OpenPopup("New clip");
  if (ImGui::BeginPopupModal("New clip", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::SetNextItemWidth(120);
    ImGui::InputFloat("length (s)", &c.ui.newClipLength, 0.5f, 5.0f, "%.2f");
    tip("How long the clip is; keys past the end extend it.");
    ImGui::SetNextItemWidth(120);
    if (ImGui::BeginCombo("frame rate", std::to_string(c.ui.newClipFps).c_str())) {
      for (double r : kClipFrameRates)
        if (ImGui::Selectable(std::to_string(static_cast<int>(r)).c_str(), static_cast<int>(r) == c.ui.newClipFps))
          c.ui.newClipFps = static_cast<int>(r);
      ImGui::EndCombo();
    }
    tip("Frames per second: keys snap to frames, Left / Right step one frame, Live Link export writes one row each.");
    bool close = esc || !c.ui.newClipDialog;
    if (ImGui::Button("Create", ImVec2(100, 0))) {
      actionNewClip(c, c.ui.newClipLength, c.ui.newClipFps);
      close = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) close = true;
    if (close) {
      c.ui.newClipDialog = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace fplay::app
