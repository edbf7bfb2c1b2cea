// panel_pose.cpp — pose save / load ({"version":1,"rig":...,"controls":{...}}, written atomically).
#include <imgui.h>

#include <cstring>
#include <string>

#include "app/faceplay/app_context.h"

namespace fplay::app {

void drawPosePanel(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - kRightColumnWidth - 6, vp->Pos.y + vp->Size.y - 106),
                          ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(kRightColumnWidth, 100), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Pose")) {
    ImGui::End();
    return;
  }
  char* path = c.ui.posePanelPath;
  if (c.ui.posePanelShown != c.ui.lastPosePath) {  // follow saves / loads made elsewhere (menu, script)
    c.ui.posePanelShown = c.ui.lastPosePath;
    std::strncpy(path, c.ui.posePanelShown.c_str(), sizeof c.ui.posePanelPath - 1);
  }
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##posepath", path, sizeof c.ui.posePanelPath);
  tip("The pose file (.json) the buttons below save to and load from.");
  if (ImGui::Button("Save pose")) actionSavePose(c, path);
  tip("Save every slider value to the file above.");
  ImGui::SameLine();
  if (ImGui::Button("Load pose")) actionLoadPose(c, path);
  tip("Set the sliders from the file above (undoable).");
  int nonzero = 0;
  for (int i = 0; i < c.session.controls().size(); ++i) nonzero += c.session.controls()[i] != 0.0f;
  ImGui::Text("%d of %d controls non-zero", nonzero, static_cast<int>(c.session.controls().size()));
  ImGui::End();
}

}  // namespace fplay::app
