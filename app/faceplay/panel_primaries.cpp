// panel_primaries.cpp — the primary control sliders: search box, groups (face region or name prefix), reset, and
// the L/R symmetry lock (an edit of "x_L" also sets "x_R"). A drag is one undo step (recorded when it starts).
#include <imgui.h>

#include <cctype>
#include <map>

#include "app/faceplay/app_context.h"
#include "core/face_regions.h"
#include "core/text.h"

namespace fplay::app {

namespace {
std::string namePrefix(const std::string& n) {
  std::size_t i = 0;
  while (i < n.size() && std::islower(static_cast<unsigned char>(n[i]))) ++i;
  return i == 0 ? n.substr(0, 1) : n.substr(0, i);
}
bool matches(const std::string& name, const char* query) {
  return !query[0] || core::toLower(name).find(core::toLower(query)) != std::string::npos;
}
}  // namespace

void drawPrimariesPanel(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top = layoutTop();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + 6, top), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(kLeftColumnWidth, vp->Pos.y + vp->Size.y - top - kTimelineHeight - 12),
                           ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Primaries")) {
    ImGui::End();
    return;
  }
  PlayerSession& s = c.session;
  const core::Rig& rig = s.rig();
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##search", "search controls", c.ui.search, sizeof c.ui.search);
  tip("Show only the controls whose name contains this text (\"smile\", \"blink\", \"_L\").");
  ImGui::Checkbox("L/R lock", &s.symmetryLock);
  tip("Moving a _L control moves its _R partner too (and the other way round).");
  ImGui::SameLine();
  ImGui::Checkbox("by region", &c.ui.groupByRegion);
  tip("Group the sliders by face region (eyes, nose, mouth...); off: by name prefix.");
  ImGui::SameLine();
  if (ImGui::Button("Reset")) s.resetControls();
  tip("Every slider back to 0 (undoable).");

  std::map<std::string, std::vector<int>> groups;
  for (int i = 0; i < rig.nControls(); ++i) {
    const std::string& n = rig.rules.controls[i];
    if (!matches(n, c.ui.search)) continue;
    groups[c.ui.groupByRegion ? core::toString(core::targetRegion(n)) : namePrefix(n)].push_back(i);
  }
  ImGui::Separator();
  ImGui::BeginChild("sliders");
  for (const auto& [group, controls] : groups) {
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    const std::string header = group + " (" + std::to_string(controls.size()) + ")";
    if (!ImGui::CollapsingHeader(header.c_str())) continue;
    for (int i : controls) {
      float v = s.controls()[i];
      ImGui::PushID(i);
      ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
      const bool changed = ImGui::SliderFloat(rig.rules.controls[i].c_str(), &v, 0.0f, 1.0f, "%.3f");
      if (ImGui::IsItemActivated()) s.beginEdit("slider " + rig.rules.controls[i]);
      if (changed) s.setControl(i, v);
      if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) s.setControl(i, 0.0f);
      tip("Drag to set this control (0 = rest, 1 = full). Double-click: back to 0. Ctrl+click: type a value.");
      ImGui::PopID();
    }
  }
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace fplay::app
