// panel_manipulation.cpp — the "Direct manipulation" window (direct_manipulation.h): how to use it, α / β / µ and
// t, the symmetry toggle, pins, the shapes being manipulated (S(t) with importance and value — the list the paper's
// artists asked for) and the last solve.
#include <imgui.h>

#include "app/faceplay/app_context.h"

namespace fplay::app {

void drawManipulationPanel(AppContext& c) {
  // Default place: the left edge of the 3D view, below a quantity's window (the face is in the middle of the view).
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + kLeftColumnWidth + 12, layoutTop() + 110), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(188, 420), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Direct manipulation")) {
    ImGui::End();
    return;
  }
  DirectManipulation& d = c.manipulation;
  ImGui::TextWrapped("Drag a vertex to pose. Ctrl+drag: region t. Shift+click: pin. Alt+drag: camera.");
  core::ManipulationOptions& o = d.options;
  bool changed = false;
  ImGui::PushItemWidth(90);
  changed |= ImGui::InputDouble("alpha (x0)", &o.alpha, 0.05, 0.1, "%.3f");
  changed |= ImGui::InputDouble("beta (xd)", &o.beta, 0.05, 0.1, "%.3f");
  changed |= ImGui::InputDouble("mu", &o.mu, 0.0005, 0.01, "%.4f");
  float t = static_cast<float>(o.influence);
  if (ImGui::SliderFloat("t", &t, 0.0f, 1.0f, "%.2f")) {
    o.influence = t;
    changed = true;
  }
  ImGui::PopItemWidth();
  bool symmetry = c.session.symmetryLock;
  if (ImGui::Checkbox("symmetry", &symmetry)) {
    c.session.symmetryLock = symmetry;
    changed = true;
  }
  if (changed) {
    try {
      d.applyOptions(c);
    } catch (const std::exception& e) {
      reportError(c, e.what());
    }
  }
  const core::Manipulator* m = d.manipulator();
  const int nPins = m ? static_cast<int>(m->pins().size()) : 0;
  ImGui::Text("%d pin(s)", nPins);
  if (nPins > 0) {
    ImGui::SameLine();
    if (ImGui::SmallButton("clear pins")) d.clearPins(c);
  }
  if (m && m->active()) {
    ImGui::Separator();
    ImGui::TextWrapped("vertex %d%s%s", m->handleVertex(), m->drivesJaw() ? " (drives the jaw)" : "",
                       m->mirrorVertex() >= 0 ? " (+ mirror)" : "");
    const std::vector<core::ActiveShape> shapes = m->activeShapes();
    if (ImGui::BeginTable("shapes", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY,
                          ImVec2(0, 18.0f * float(std::min<std::size_t>(shapes.size(), 10) + 1)))) {
      ImGui::TableSetupColumn("shape", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableSetupColumn("c_i", ImGuiTableColumnFlags_WidthFixed, 46.0f);
      ImGui::TableSetupColumn("x_i", ImGuiTableColumnFlags_WidthFixed, 30.0f);
      ImGui::TableHeadersRow();
      for (const core::ActiveShape& s : shapes) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(s.name.c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.2g", s.importance);
        ImGui::TableNextColumn();
        ImGui::Text("%.2f", s.value);
      }
      ImGui::EndTable();
    }
  }
  if (const auto& s = d.lastSolve()) {
    ImGui::Separator();
    ImGui::TextWrapped("last solve %.2f ms, n = %d", s->ms, s->variables);
    ImGui::TextWrapped("BOBYQA %d + predictor %d evaluations", s->evaluations, s->predictorEvaluations);
    ImGui::TextWrapped("residual %.3g; goals %lld posted, %lld solved", s->residual, d.goalsPosted(), d.goalsSolved());
  }
  ImGui::End();
}

}  // namespace fplay::app
