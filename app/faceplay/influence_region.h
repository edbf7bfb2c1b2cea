// influence_region.h — the region of influence, a quantity of the mesh (mesh_quantity.h) beside the error heatmap:
// per vertex the magnitude of the selected handle's active shapes S(t) combined, τ_v in [0, 1]
// (core::Manipulator::influenceTint, influence.h; the paper's Figure 7), drawn as the lit surface tinted red by τ
// (render::ScalarColoring::tint). DirectManipulation (direct_manipulation.h) hands it the values each frame while it
// is shown, and shows it on Ctrl+drag. Without a selected handle the tint is zero. Key "influence", shortcut I,
// View > Region of influence; its window says t, |S| and how to change it.
#pragma once
#include <Eigen/Core>

#include "app/faceplay/mesh_quantity.h"

namespace fplay::app {

class InfluenceRegion final : public MeshQuantity {
 public:
  static constexpr const char* kKey = "influence";
  const char* key() const override { return kKey; }
  const char* title() const override { return "Region of influence"; }
  char shortcut() const override { return 'I'; }
  /// τ per vertex (empty: none selected), tagged with the selection's version so the mesh is rewritten only when
  /// it changed.
  void setValues(const Eigen::VectorXf& tau, long long version);
  /// Writes τ (or zeros) into the mesh's scalars when they changed or the mesh is another one.
  void update(const FrameEvaluator& evaluator, render::VertexSink& mesh) override;
  void style(render::DrawOptions& options) const override;
  void drawUi(const AppContext& c) override;

 private:
  Eigen::VectorXf values_;
  long long version_ = -1, written_ = -2;
  const render::VertexSink* mesh_ = nullptr;
};

}  // namespace fplay::app
