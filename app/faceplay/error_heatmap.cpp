// error_heatmap.cpp — the error heatmap quantity: evaluator hook, unit and range, draw style and its legend window.
#include "app/faceplay/error_heatmap.h"

#include <imgui.h>

#include <algorithm>

#include "app/faceplay/app_context.h"
#include "render/colormap.h"

namespace fplay::app {

void ErrorHeatmap::setRig(const core::Rig& rig) {
  unit_ = core::reportUnit(rig.name, meshUnitOption);
  if (fixedTop) {
    max = static_cast<float>(*fixedTop / unit_.perMeshUnit);
  } else if (unit_.known()) {
    max = static_cast<float>(kDefaultTopMm / unit_.perMeshUnit);
  } else {
    const float diagonal = rig.nVertices() > 0 ? (rig.n.colwise().maxCoeff() - rig.n.colwise().minCoeff()).norm() : 1.0f;
    max = std::max(kDefaultTopOfDiagonal * diagonal, 1e-6f);
  }
}

std::string ErrorHeatmap::legendTitle(const std::string& representation) {
  return "|o - o_dense| (" + representation + " vs dense)";
}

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
  const char* u = unit_.name.c_str();
  ImGui::TextWrapped("%s per vertex, %s", legendTitle(core::representationName(c.session.representation())).c_str(), u);
  tip(unit_.source.c_str());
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
  const float top = toReadout(max);
  ImGui::Text("0");
  ImGui::SameLine(w * 0.42f);
  ImGui::Text("%.3g", top * 0.5f);
  ImGui::SameLine(w - 70);
  ImGui::Text("%.3g %s", top, u);
  ImGui::Checkbox("auto range", &autoRange);
  tip("On: the top of the colour scale follows this frame's largest error. Off: a fixed top, so colours compare "
      "across frames and representations.");
  if (!autoRange) {
    float shownTop = top;
    if (ImGui::DragFloat("max", &shownTop, shownTop * 0.01f + 1e-7f, 1e-7f, 1e4f, "%.4g")) {
      fixedTop = shownTop;
      max = static_cast<float>(shownTop / unit_.perMeshUnit);
    }
    tip("The error shown at the top of the colour scale (red), in the readout unit. Drag to change.");
  }
  if (c.evaluator) ImGui::Text("frame max %.4g %s", toReadout(frameMax_), u);
  ImGui::End();
}

}  // namespace fplay::app
