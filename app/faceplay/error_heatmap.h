// error_heatmap.h — the error heatmap, a quantity of the mesh (mesh_quantity.h): per-vertex ‖o − o_dense‖₂ between
// the current representation's frame and the dense reference's (both through f(x) → M w → LBS), written into the
// mesh's scalars by the evaluator (FrameEvaluator::setHeatmap), drawn on colormap.h's Turbo over [0, max], with its
// legend window ("Heatmap legend": colour bar and ticks in the readout unit). Key "heatmap" (scripts' toggle,
// dump_state, --heatmap), shortcut H, View > Error heatmap.
// Readout unit: millimetres when the rig's unit is known (core/mesh_unit.h: ICT-FaceKit and the demo rigs are cm;
// --mesh-unit), else mesh units. Range: fixed by default — kDefaultTopMm (0.5 mm) for a known unit, else
// kDefaultTopOfDiagonal (1e-3) of the neutral's bounding-box diagonal — so colours compare across frames and
// representations; "auto range" follows the frame's max error instead.
#pragma once
#include <optional>
#include <string>

#include "app/faceplay/mesh_quantity.h"
#include "core/mesh_unit.h"

namespace fplay::app {

class ErrorHeatmap final : public MeshQuantity {
 public:
  static constexpr float kDefaultTopMm = 0.5f;
  static constexpr float kDefaultTopOfDiagonal = 1e-3f;

  const char* key() const override { return "heatmap"; }
  const char* title() const override { return "Error heatmap"; }
  char shortcut() const override { return 'H'; }
  /// The readout unit (meshUnitOption) and max: fixedTop when set, else the default fixed top.
  void setRig(const core::Rig& rig) override;
  /// Asks the evaluator for the distances while shown (and to skip the reference frame while hidden).
  void configure(FrameEvaluator& evaluator) const override;
  /// Reads the frame's largest distance; with autoRange it becomes the top of the colour map (>= 1e-6).
  void update(const FrameEvaluator& evaluator, render::VertexSink& mesh) override;
  void style(render::DrawOptions& options) const override;
  void drawUi(const AppContext& c) override;

  bool autoRange = false;  ///< the legend's top follows the frame's max error
  float max = 0.01f;       ///< mesh units mapped to the top of the colour map
  std::optional<float> fixedTop;  ///< readout units, chosen by the user or --heatmap-range (kept for a new rig)
  std::string meshUnitOption;  ///< --mesh-unit ("" = known rigs)
  float frameMax() const { return frameMax_; }
  const core::ReportUnit& unit() const { return unit_; }
  /// Mesh units → readout units (mm or mesh units).
  float toReadout(float meshUnits) const { return static_cast<float>(meshUnits * unit_.perMeshUnit); }
  /// The legend's title: "|o - o_dense| (hss-banded vs dense)".
  static std::string legendTitle(const std::string& representation);
  /// The legend window's text line above the painted legend: "per vertex, in mm" (the title is painted once, in
  /// the legend itself: issue 12, the window showed it twice).
  std::string windowCaption() const { return "per vertex, in " + unit_.name; }

 private:
  float frameMax_ = 0.0f;
  core::ReportUnit unit_;
};

}  // namespace fplay::app
