// error_heatmap.cpp — the error heatmap quantity: evaluator hook, unit and range, draw style and its legend window.
#include "app/faceplay/error_heatmap.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/faceplay/app_context.h"
#include "render/heatmap_legend.h"

namespace fplay::app {

namespace {
/// The window's legend canvas: canvas pixels → screen pixels from `origin` in the window's draw list.
class ImGuiLegendCanvas final : public render::LegendCanvas {
 public:
  ImGuiLegendCanvas(ImDrawList* list, ImVec2 origin) : list_(list), origin_(origin) {}
  void fillRect(int x0, int y0, int x1, int y1, std::array<std::uint8_t, 3> rgb, float alpha) override {
    list_->AddRectFilled(ImVec2(origin_.x + static_cast<float>(x0), origin_.y + static_cast<float>(y0)),
                         ImVec2(origin_.x + static_cast<float>(x1), origin_.y + static_cast<float>(y1)),
                         IM_COL32(rgb[0], rgb[1], rgb[2], static_cast<int>(std::lround(255.0f * alpha))));
  }

 private:
  ImDrawList* list_;
  ImVec2 origin_;
};
}  // namespace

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
  ImGui::TextWrapped("%s", windowCaption().c_str());  // the title is painted below, once
  tip(unit_.source.c_str());
  // the same legend as headless PNGs (render/heatmap_legend.h), painted into the window's draw list
  const float top = toReadout(max);
  const int w = std::max(static_cast<int>(ImGui::GetContentRegionAvail().x), 96);
  const int rows = render::heatmapLegendRows(w), canvasH = std::max(64, rows);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  ImGuiLegendCanvas canvas(ImGui::GetWindowDrawList(), ImVec2(at.x, at.y - static_cast<float>(canvasH - rows)));
  if (std::isfinite(top) && top > 0.0f)
    render::paintHeatmapLegend(canvas, w, canvasH, top, unit_.name, legendTitle(core::representationName(c.session.representation())));
  ImGui::Dummy(ImVec2(static_cast<float>(w), static_cast<float>(rows)));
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
