// panel_heatmap_legend.cpp — the error heatmap's colour legend: per-vertex |o - o_dense| in mesh units, the colour
// bar of render/colormap.h (the shader uses the same map), auto range (the frame's max error) or a fixed maximum.
#include <imgui.h>

#include "app/faceplay/app_context.h"
#include "render/colormap.h"

namespace fplay::app {

void drawHeatmapLegend(AppContext& c) {
  if (!c.ui.heatmap) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + kLeftColumnWidth + 12, layoutTop()), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(250, 0), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Heatmap legend")) {
    ImGui::End();
    return;
  }
  ImGui::TextWrapped("|o - o_dense| per vertex, mesh units (%s vs dense)",
                     core::representationName(c.session.representation()));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x, h = 16;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const auto a = render::colormap(float(i) / n), b = render::colormap(float(i + 1) / n);
    dl->AddRectFilledMultiColor(ImVec2(p0.x + w * i / n, p0.y), ImVec2(p0.x + w * (i + 1) / n, p0.y + h),
                                ImColor(a[0], a[1], a[2]), ImColor(b[0], b[1], b[2]), ImColor(b[0], b[1], b[2]),
                                ImColor(a[0], a[1], a[2]));
  }
  ImGui::Dummy(ImVec2(w, h));
  ImGui::Text("0");
  ImGui::SameLine(w * 0.42f);
  ImGui::Text("%.3g", c.ui.heatMax * 0.5f);
  ImGui::SameLine(w - 50);
  ImGui::Text("%.3g", c.ui.heatMax);
  ImGui::Checkbox("auto range", &c.ui.autoHeatMax);
  if (!c.ui.autoHeatMax) ImGui::DragFloat("max", &c.ui.heatMax, c.ui.heatMax * 0.01f + 1e-7f, 1e-7f, 1e3f, "%.4g");
  if (c.evaluator) ImGui::Text("frame max %.4g", c.evaluator->maxError());
  ImGui::End();
}

}  // namespace fplay::app
