// panel_secondaries.cpp — secondary targets (in-betweens, correctives) listed read-only with their live weight
// w_j = f(x)_j from the last evaluated frame.
#include <imgui.h>

#include "app/faceplay/app_context.h"

namespace fplay::app {

void drawSecondariesPanel(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top = layoutTop() + 356;
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - kRightColumnWidth - 6, top), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(kRightColumnWidth, vp->Pos.y + vp->Size.y - top - 112), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Secondaries")) {
    ImGui::End();
    return;
  }
  const core::Rig& rig = c.session.rig();
  const Eigen::VectorXf* w = c.evaluator ? &c.evaluator->weights() : nullptr;
  int nInBetween = 0, nCorrective = 0, nActive = 0;
  for (const auto& r : rig.rules.targets) {
    if (r.kind == core::TargetKind::InBetween) ++nInBetween;
    if (r.kind == core::TargetKind::Corrective) ++nCorrective;
  }
  ImGui::Text("%d in-betweens, %d correctives", nInBetween, nCorrective);
  ImGui::Checkbox("active only", &c.ui.showOnlyActiveSecondaries);
  tip("List only the in-betweens and correctives your pose switches on (weight > 0).");
  ImGui::Separator();
  ImGui::BeginChild("secondaries");
  for (int j = 0; j < rig.nTargets(); ++j) {
    const core::TargetRule& r = rig.rules.targets[j];
    if (r.kind == core::TargetKind::Primary) continue;
    const float wj = w && w->size() == rig.nTargets() ? (*w)[j] : 0.0f;
    if (wj != 0.0f) ++nActive;
    if (c.ui.showOnlyActiveSecondaries && wj == 0.0f) continue;
    const char* kind = r.kind == core::TargetKind::InBetween ? "ib" : "cor";
    ImGui::ProgressBar(wj, ImVec2(90, 0));
    ImGui::SameLine();
    ImGui::Text("%s %s  %.3f", kind, rig.targetNames[j].c_str(), wj);
  }
  if (c.ui.showOnlyActiveSecondaries && nActive == 0) ImGui::TextDisabled("(no secondary is active)");
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace fplay::app
