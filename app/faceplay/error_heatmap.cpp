// error_heatmap.cpp — the error heatmap quantity: evaluator hook, range, draw style and its legend window.
#include "app/faceplay/error_heatmap.h"

#include <imgui.h>

#include <algorithm>

#include "app/faceplay/app_context.h"
#include "render/colormap.h"

namespace fplay::app {

void ErrorHeatmap::configure(FrameEvaluator& evaluator) const { evaluator.setHeatmap(shown()); }

void ErrorHeatmap::update(const FrameEvaluator& evaluator, render::VertexSink& mesh) {
  (void)mesh;  // the evaluator wrote the distances
  frameMax_ = evaluator.maxError();
  if (autoRange) max = std::max(frameMax_, 1e-6f);
}

void ErrorHeatmap::style(render::DrawOptions& options) const { options.scalars = render::ScalarColoring{max}; }

void ErrorHeatmap::drawUi(const AppContext& c) {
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
  ImGui::Text("%.3g", max * 0.5f);
  ImGui::SameLine(w - 50);
  ImGui::Text("%.3g", max);
  ImGui::Checkbox("auto range", &autoRange);
  if (!autoRange) ImGui::DragFloat("max", &max, max * 0.01f + 1e-7f, 1e-7f, 1e3f, "%.4g");
  if (c.evaluator) ImGui::Text("frame max %.4g", frameMax_);
  ImGui::End();
}

}  // namespace fplay::app
