// influence_region.cpp — the region-of-influence quantity: its scalars, tint style and window (influence_region.h).
#include "app/faceplay/influence_region.h"

#include <imgui.h>

#include <vector>

#include "app/faceplay/app_context.h"

namespace fplay::app {

void InfluenceRegion::setValues(const Eigen::VectorXf& tau, long long version) {
  if (version == version_) return;
  values_ = tau;
  version_ = version;
}

void InfluenceRegion::update(const FrameEvaluator& evaluator, render::VertexSink& mesh) {
  (void)evaluator;
  if (written_ == version_ && mesh_ == &mesh) return;  // the scalars hold these values already
  if (values_.size() == mesh.nVertices()) {
    mesh.writeScalars(values_.data());
  } else {
    const std::vector<float> zero(static_cast<std::size_t>(mesh.nVertices()), 0.0f);
    mesh.writeScalars(zero.data());
  }
  written_ = version_;
  mesh_ = &mesh;
}

void InfluenceRegion::style(render::DrawOptions& options) const {
  render::ScalarColoring s;
  s.max = 1.0f;
  s.tint = true;
  options.scalars = s;
}

void InfluenceRegion::drawUi(const AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + kLeftColumnWidth + 12, layoutTop()), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(250, 0), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Region of influence")) {
    ImGui::End();
    return;
  }
  const core::Manipulator* m = c.manipulation.manipulator();
  ImGui::Text("t = %.2f", c.manipulation.options.influence);
  if (m && m->active())
    ImGui::Text("vertex %d: %d shape(s) in S(t)", m->handleVertex(), static_cast<int>(m->activeShapes().size()));
  else
    ImGui::TextWrapped("Click a vertex to select a handle.");
  ImGui::TextWrapped("Ctrl+drag left/right changes t (red: what the shapes in S(t) move).");
  ImGui::End();
}

}  // namespace fplay::app
