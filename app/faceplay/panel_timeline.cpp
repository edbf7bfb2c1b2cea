// panel_timeline.cpp — the timeline: clip choice, play / pause, loop, speed, frame step, scrub bar with key
// markers, key the current pose at the playhead, delete the key there, import / export.
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "app/faceplay/app_context.h"

namespace fplay::app {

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
  const core::Clip* clip = s.clip();
  ImGui::SetNextItemWidth(220);
  if (ImGui::BeginCombo("clip", clip ? clip->name.c_str() : "(none)")) {
    if (ImGui::Selectable("(none)", !clip)) s.setActiveClip(-1);
    for (int i = 0; i < static_cast<int>(clips.size()); ++i) {
      ImGui::PushID(i);
      if (ImGui::Selectable(clips[i].name().c_str(), i == s.activeClip())) s.setActiveClip(i);
      ImGui::PopID();
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Button("Import...")) c.ui.pathAction = PathAction::ImportClip;
  ImGui::SameLine();
  ImGui::BeginDisabled(!clip);
  if (ImGui::Button("Export glTF...")) c.ui.pathAction = PathAction::ExportClip;
  ImGui::EndDisabled();

  ImGui::BeginDisabled(!clip);
  if (ImGui::Button("|<")) s.seek(p.start());
  ImGui::SameLine();
  if (ImGui::Button("<")) s.step(-1);
  ImGui::SameLine();
  if (ImGui::Button(p.playing() ? "Pause" : "Play", ImVec2(60, 0))) actionTogglePlay(c);
  ImGui::SameLine();
  if (ImGui::Button(">")) s.step(1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) s.seek(p.end());
  ImGui::SameLine();
  ImGui::Checkbox("loop", &p.loop);
  ImGui::SameLine();
  float speed = float(p.speed);
  ImGui::SetNextItemWidth(90);
  if (ImGui::SliderFloat("speed", &speed, 0.1f, 4.0f, "%.2fx")) p.speed = speed;
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Key (K)")) actionKey(c);
  ImGui::SameLine();
  ImGui::BeginDisabled(!clip);
  if (ImGui::Button("Delete key")) actionDeleteKey(c);
  ImGui::EndDisabled();

  if (clip) {
    float t = float(p.time());
    ImGui::SetNextItemWidth(-1);
    char fmt[64];
    std::snprintf(fmt, sizeof fmt, "%%.3f s / %.3f s", p.end());
    if (ImGui::SliderFloat("##scrub", &t, float(p.start()), float(std::max(p.end(), p.start() + 1e-6)), fmt))
      s.seek(t);
    // key markers under the scrub bar
    const ImVec2 r0 = ImGui::GetItemRectMin(), r1 = ImGui::GetItemRectMax();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const double len = std::max(p.end() - p.start(), 1e-9);
    const int stride = std::max(1, clip->nKeys() / 400);
    for (int k = 0; k < clip->nKeys(); k += stride) {
      const float x = r0.x + float((clip->times[k] - p.start()) / len) * (r1.x - r0.x);
      dl->AddLine(ImVec2(x, r1.y + 1), ImVec2(x, r1.y + 7), IM_COL32(255, 200, 80, 200));
    }
    ImGui::Dummy(ImVec2(0, 8));
    ImGui::Text("%d keys, %d channels, %.3f .. %.3f s   frame %lld   %s", clip->nKeys(), clip->nChannels(),
                clip->startTime(), clip->endTime(), static_cast<long long>(p.time() * p.targetFps + 0.5),
                p.playing() ? "playing" : "paused");
  } else {
    ImGui::TextDisabled("no clip: File > Import clip (Live Link Face .csv or glTF), or Key to start one");
  }
  ImGui::TextDisabled("undo: %s (Ctrl+Z)   %zu steps", s.history().canUndo() ? s.history().nextUndoLabel().c_str() : "-",
                      s.history().size());
  ImGui::End();
}

}  // namespace fplay::app
