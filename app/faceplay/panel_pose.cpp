// panel_pose.cpp — pose save / load ({"version":1,"rig":...,"controls":{...}}, written atomically).
#include <imgui.h>

#include <cstring>

#include "app/faceplay/app_context.h"

namespace fplay::app {

void drawPosePanel(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 306, vp->WorkPos.y + vp->WorkSize.y - 214),
                          ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(300, 0), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Pose")) {
    ImGui::End();
    return;
  }
  static char path[1024] = {};
  if (!path[0]) std::strncpy(path, c.ui.lastPosePath.c_str(), sizeof path - 1);
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##posepath", path, sizeof path);
  if (ImGui::Button("Save pose")) actionSavePose(c, path);
  ImGui::SameLine();
  if (ImGui::Button("Load pose")) actionLoadPose(c, path);
  int nonzero = 0;
  for (int i = 0; i < c.session.controls().size(); ++i) nonzero += c.session.controls()[i] != 0.0f;
  ImGui::Text("%d of %d controls non-zero", nonzero, static_cast<int>(c.session.controls().size()));
  ImGui::End();
}

}  // namespace fplay::app
