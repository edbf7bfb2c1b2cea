// panel_timeline.cpp — the timeline: clip choice, New clip, length and frame rate, play / pause, loop, speed, frame
// step, a scrub bar over the clip's length with key markers (the key at the playhead white; drag one to move the
// key; right-click for copy / paste / delete) over a ruler in seconds, interpolation, the offset layer's ease of a dense capture, key / delete key, import / export.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/faceplay/app_context.h"

namespace fplay::app {

namespace {

/// Key markers under the scrub bar [r0, r1] over [0, len]; dragging one moves its key (one undo step on release).
void drawKeyMarkers(AppContext& c, const TimelineClip& tc, ImVec2 r0, ImVec2 r1, double len) {
  PlayerSession& s = c.session;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const core::Clip& clip = tc.keys;
  const float w = r1.x - r0.x;
  const int stride = std::max(1, clip.nKeys() / 400);
  const bool editable = !tc.dense;  // a capture's keys are its frames: edits go to the layer
  // a ruler: a tick per step (1, 2, 5, 10 ... s: at most ~12 labels), labelled, under the key markers
  double stepS = 1.0;
  for (const double m : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0}) {
    stepS = m;
    if (len / m <= 12.0) break;
  }
  for (int i = 0; i * stepS <= len + 1e-9; ++i) {
    const float x = r0.x + float(i * stepS / len) * w;
    dl->AddLine(ImVec2(x, r1.y + 10), ImVec2(x, r1.y + 14), IM_COL32(170, 170, 170, 255));
    char label[32];
    std::snprintf(label, sizeof label, stepS < 1.0 ? "%.1fs" : "%.0fs", i * stepS);
    dl->AddText(ImVec2(x + 2, r1.y + 9), IM_COL32(170, 170, 170, 255), label);
  }
  const int atPlayhead = keyNear(clip, c.session.playback().time(), 0.5 / tc.fps);
  for (int k = 0; k < clip.nKeys(); k += stride) {
    const float x = r0.x + float(clip.times[k] / len) * w;
    dl->AddTriangleFilled(ImVec2(x, r1.y + 1), ImVec2(x - 4, r1.y + 9), ImVec2(x + 4, r1.y + 9),
                          k == atPlayhead ? IM_COL32(255, 255, 255, 255) : IM_COL32(255, 200, 80, 220));
    if (!editable) continue;
    ImGui::SetCursorScreenPos(ImVec2(x - 5, r1.y + 1));
    ImGui::PushID(k);
    ImGui::InvisibleButton("key", ImVec2(10, 10));
    tip("A key: drag to move it, right-click to copy, paste or delete.");
    if (ImGui::IsItemActive() && ImGui::IsMouseDragging(0, 2.0f)) {
      const double t = std::max(0.0, double(ImGui::GetIO().MousePos.x - r0.x) / w * len);
      c.ui.status = "move key to " + std::to_string(tc.snap(t)) + " s";
    }
    if (ImGui::IsItemDeactivated() && std::abs(ImGui::GetMouseDragDelta(0).x) > 2.0f) {
      const double t = std::max(0.0, double(ImGui::GetIO().MousePos.x - r0.x) / w * len);
      try {
        s.moveKey(k, t);
      } catch (const std::exception& e) {
        reportError(c, e.what());
      }
    }
    if (ImGui::BeginPopupContextItem("keymenu")) {
      if (ImGui::MenuItem("Copy key")) s.copyKey(k);
      if (ImGui::MenuItem("Go to key")) s.seek(clip.times[k]);
      if (ImGui::MenuItem("Delete key", nullptr, false, clip.nKeys() > 1)) {
        s.seek(clip.times[k]);
        actionDeleteKey(c);
      }
      ImGui::EndPopup();
    }
    ImGui::PopID();
  }
  for (const OffsetEdit& e : tc.layer.edits) {  // the offset layer: its edits and their ease spans
    const float x = r0.x + float(e.time / len) * w, h = float(e.easeFrames / tc.fps / len) * w;
    dl->AddRectFilled(ImVec2(x - h, r1.y + 10), ImVec2(x + h, r1.y + 13), IM_COL32(120, 200, 255, 120));
    dl->AddLine(ImVec2(x, r1.y + 1), ImVec2(x, r1.y + 13), IM_COL32(120, 200, 255, 255), 2.0f);
  }
}

}  // namespace

void drawTimelinePanel(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + 6, vp->Pos.y + vp->Size.y - kTimelineHeight - 6), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x - kRightColumnWidth - 18, kTimelineHeight), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Timeline")) {
    ImGui::End();
    return;
  }
  PlayerSession& s = c.session;
  Playback& p = s.playback();
  const auto& clips = s.clips();
  const TimelineClip* tc = s.timelineClip();
  const core::Clip* clip = s.clip();
  ImGui::SetNextItemWidth(180);
  if (ImGui::BeginCombo("clip", clip ? clip->name.c_str() : "(none)")) {
    if (ImGui::Selectable("(none)", !clip)) s.setActiveClip(-1);
    for (int i = 0; i < static_cast<int>(clips.size()); ++i) {
      ImGui::PushID(i);
      if (ImGui::Selectable(clips[i].name().c_str(), i == s.activeClip())) s.setActiveClip(i);
      ImGui::PopID();
    }
    ImGui::EndCombo();
  }
  tip("The clip on the timeline.");
  ImGui::SameLine();
  if (ImGui::Button("New...")) c.ui.newClipDialog = true;
  tip("A new empty clip: you set its length and frame rate.");
  ImGui::SameLine();
  if (ImGui::Button("Import...")) c.ui.pathAction = PathAction::ImportClip;
  tip("Import a Live Link Face .csv take or the clips of a .glb / .gltf file.");
  ImGui::SameLine();
  ImGui::BeginDisabled(!tc || (clip->nKeys() == 0 && tc->skeletal.tracks.empty()));
  if (ImGui::Button("Export...")) c.ui.pathAction = PathAction::ExportClipOnly;
  tip("Write this clip alone, head and eye turns included: .glb / .gltf (a glTF animation naming the rig) or .csv "
      "(Live Link Face).");
  ImGui::EndDisabled();
  if (tc) {
    ImGui::SameLine();
    float len = float(tc->length);
    ImGui::SetNextItemWidth(80);
    if (ImGui::InputFloat("length", &len, 0.0f, 0.0f, "%.2f s", ImGuiInputTextFlags_EnterReturnsTrue)) {
      try {
        s.setClipLength(len);
      } catch (const std::exception& e) {
        reportError(c, e.what());
      }
    }
    tip("The clip's length in seconds (never shorter than its last key).");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(60);
    if (ImGui::BeginCombo("fps", std::to_string(static_cast<int>(tc->fps)).c_str())) {
      for (double r : kClipFrameRates)
        if (ImGui::Selectable(std::to_string(static_cast<int>(r)).c_str(), r == tc->fps)) s.setClipFps(r);
      ImGui::EndCombo();
    }
    tip("Frames per second: keys snap to frames; Left / Right step one frame.");
    ImGui::SameLine();
    constexpr core::Interpolation kinds[] = {core::Interpolation::Step, core::Interpolation::Linear,
                                             core::Interpolation::CubicSpline};
    const char* names[] = {"step", "linear", "cubic"};
    int interp = static_cast<int>(std::find(std::begin(kinds), std::end(kinds), clip->interpolation) - kinds);
    ImGui::SetNextItemWidth(80);
    if (ImGui::Combo("interp", &interp, names, 3)) s.setInterpolation(kinds[interp]);
    tip("How this clip moves between its keys: linear, step (hold until the next key) or cubic (smooth). One "
        "choice for the whole clip, as a glTF file keeps it.");
  }

  ImGui::BeginDisabled(!clip);
  if (ImGui::Button("|<")) s.seek(0.0);
  tip("Go to the start.");
  ImGui::SameLine();
  if (ImGui::Button("<")) s.step(-1);
  tip("Previous frame (Left).");
  ImGui::SameLine();
  if (ImGui::Button(p.playing() ? "Pause" : "Play", ImVec2(60, 0))) actionTogglePlay(c);
  tip("Play / pause (Space).");
  ImGui::SameLine();
  if (ImGui::Button(">")) s.step(1);
  tip("Next frame (Right).");
  ImGui::SameLine();
  if (ImGui::Button(">|")) s.seek(tc ? tc->length : p.end());
  tip("Go to the end of the clip.");
  ImGui::SameLine();
  ImGui::Checkbox("loop", &p.loop);
  tip("Play the clip over and over.");
  ImGui::SameLine();
  float speed = float(p.speed);
  ImGui::SetNextItemWidth(90);
  if (ImGui::SliderFloat("speed", &speed, 0.1f, 4.0f, "%.2fx")) p.speed = speed;
  tip("Playback speed (1x = real time).");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Key (K)")) actionKey(c);
  tip(tc && tc->dense ? "Add an offset at the playhead that eases in and out over 'ease' frames."
                      : "Key the current pose at the playhead (starts a clip when there is none).");
  ImGui::SameLine();
  ImGui::BeginDisabled(!clip);
  if (ImGui::Button("Delete key")) actionDeleteKey(c);
  tip("Delete the key (or the offset) at the playhead.");
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.hasCopiedKey());
  if (ImGui::Button("Paste key")) s.pasteKey();
  tip("Key the copied pose at the playhead (right-click a key marker to copy one).");
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  if (tc && tc->dense) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    ImGui::InputInt("ease", &s.easeFrames);
    s.easeFrames = std::clamp(s.easeFrames, 1, 600);
    tip("Frames over which an edit of this capture eases in and out.");
    ImGui::SameLine();
    ImGui::BeginDisabled(tc->layer.empty());
    if (ImGui::Button("Bake")) s.bakeLayer();
    tip("Write the offsets into the capture's keys.");
    ImGui::SameLine();
    if (ImGui::Button("Clear")) s.clearLayer();
    tip("Remove every offset.");
    ImGui::EndDisabled();
  }

  if (tc) {
    const double len = std::max({tc->length, p.time(), 1e-6});
    float t = float(p.time());
    ImGui::SetNextItemWidth(-1);
    char fmt[64];
    std::snprintf(fmt, sizeof fmt, "%%.3f s / %.3f s", tc->length);
    if (ImGui::SliderFloat("##scrub", &t, 0.0f, float(len), fmt)) s.seek(t);
    tip("The playhead: drag to scrub over the clip. Paused, a key past the end makes the clip longer.");
    const ImVec2 r0 = ImGui::GetItemRectMin(), r1 = ImGui::GetItemRectMax();
    drawKeyMarkers(c, *tc, r0, r1, len);
    ImGui::SetCursorScreenPos(ImVec2(r0.x, r1.y + 10 + ImGui::GetTextLineHeight()));
    ImGui::Text("%d keys%s, %.3f s at %d fps   frame %lld   %s", clip->nKeys(), tc->dense ? " (capture)" : "",
                tc->length, static_cast<int>(tc->fps), static_cast<long long>(std::llround(p.time() * tc->fps)),
                p.playing() ? "playing" : "paused");
    if (!tc->layer.empty()) {
      ImGui::SameLine();
      ImGui::TextDisabled("  %zu offset(s) on the layer", tc->layer.edits.size());
    }
  } else {
    ImGui::TextDisabled("no clip: New... (length, frame rate), Import..., or pose and press K to start one");
  }
  ImGui::TextDisabled("undo: %s (Ctrl+Z)   %zu steps", s.history().canUndo() ? s.history().nextUndoLabel().c_str() : "-",
                      s.history().size());
  ImGui::End();
}

}  // namespace fplay::app
