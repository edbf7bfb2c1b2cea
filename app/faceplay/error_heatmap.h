// error_heatmap.h — the error heatmap, a quantity of the mesh (mesh_quantity.h): per-vertex ‖o − o_dense‖₂ in mesh
// units between the current representation's frame and the dense reference's (both through f(x) → M w → LBS),
// written into the mesh's scalars by the evaluator (FrameEvaluator::setHeatmap), drawn on colormap.h's Turbo over
// [0, max], with its legend window ("Heatmap legend": colour bar, auto range = the frame's max error, or a fixed
// max). Key "heatmap" (scripts' toggle, dump_state, --heatmap), shortcut H, View > Error heatmap.
#pragma once
#include "app/faceplay/mesh_quantity.h"

namespace fplay::app {

class ErrorHeatmap final : public MeshQuantity {
 public:
  const char* key() const override { return "heatmap"; }
  const char* title() const override { return "Error heatmap"; }
  char shortcut() const override { return 'H'; }
  /// Asks the evaluator for the distances while shown (and to skip the reference frame while hidden).
  void configure(FrameEvaluator& evaluator) const override;
  /// Reads the frame's largest distance; with autoRange it becomes the top of the colour map (>= 1e-6).
  void update(const FrameEvaluator& evaluator, render::VertexSink& mesh) override;
  void style(render::DrawOptions& options) const override;
  void drawUi(const AppContext& c) override;

  bool autoRange = true;  ///< the legend's top follows the frame's max error
  float max = 0.01f;      ///< mesh units mapped to the top of the colour map
  float frameMax() const { return frameMax_; }

 private:
  float frameMax_ = 0.0f;
};

}  // namespace fplay::app
