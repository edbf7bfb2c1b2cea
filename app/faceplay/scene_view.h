// scene_view.h — the player's 3D view, without GLFW or ImGui, so tests drive it with render::NullRenderer:
//   * the evaluator lifecycle: vertex buffers after the rig changed, the FrameEvaluator after the rig, the
//     representation or the device changed (evaluator_device.h), framing on request (F);
//   * the error-fallback policy: an exception from building or running a CUDA evaluator switches the app to the
//     CPU (once, --device cpu from then on); one from a CPU evaluation switches to the dense reference (once);
//     when dense fails too, evaluation stops until another rig is opened. Each failure is reported once (popup);
//   * one frame: quantities.configure → evaluate x into the mesh → quantities.update (evaluateInto), then one clear
//     and one draw of the mesh in the view rectangle (viewLayout), styled by the shown quantity.
// The window (app_window.cpp) calls update() and draw() once per frame; the headless renderer uses evaluateInto
// and sceneDrawOptions.
#pragma once
#include <Eigen/Core>
#include <memory>

#include "app/faceplay/direct_manipulation.h"
#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/manipulation_markers.h"
#include "app/faceplay/mesh_quantity.h"
#include "render/renderer.h"

namespace fplay::app {

struct AppContext;

/// One frame into the mesh: quantities.configure(ev), ev.evaluate(x, mesh, t) with the skeleton pose (null: rest;
/// PlayerSession::skinPose), quantities.update(ev, mesh).
void evaluateInto(FrameEvaluator& evaluator, const Eigen::VectorXf& x, render::VertexSink& mesh,
                  MeshQuantities& quantities, FrameTimings& timings, const core::SkinPose* skinPose = nullptr);
/// `base` with the shown quantity's style (scalar colouring) applied.
render::DrawOptions sceneDrawOptions(const render::DrawOptions& base, const MeshQuantities& quantities);

// [SECTION] layout — in window units (scaled to framebuffer pixels on HiDPI); panels' sizes are in app_context.h
constexpr float kPanelGap = 12.0f;       ///< space between a side panel or the timeline and the 3D view
constexpr float kMenuBarHeight = 24.0f;  ///< the main menu bar above the 3D view

/// Framebuffer pixels and window units of one frame (they differ on HiDPI displays).
struct FrameSize {
  int fbWidth = 1, fbHeight = 1, winWidth = 1, winHeight = 1;
};

/// What DirectManipulation needs to turn cursor positions into rays: viewLayout(size) and the HiDPI scale.
PickView pickView(const FrameSize& size);

/// The 3D view's rectangle in framebuffer pixels: between the side panels (kLeftColumnWidth, kRightColumnWidth)
/// and above the timeline (kTimelineHeight), each + kPanelGap, below the menu bar; the whole framebuffer when
/// that would leave a quarter of its width or height or less.
render::Viewport viewLayout(const FrameSize& size);

class SceneView {
 public:
  /// Evaluator lifecycle, framing request and this frame's evaluation with the fallback policy (header). Fills
  /// the evaluation stages of `timings`.
  void update(AppContext& c, render::Renderer& renderer, FrameTimings& timings);
  /// Clears the framebuffer and draws the mesh, then the manipulation's markers (manipulation_markers.h), into
  /// viewLayout(size); fills timings.draw.
  void draw(AppContext& c, render::Renderer& renderer, const FrameSize& size, FrameTimings& timings);
  /// The mesh's buffers (null before the first update); the view's height in pixels after the last draw.
  const render::MeshBuffers* mesh() const { return mesh_.get(); }
  render::MeshBuffers* mesh() { return mesh_.get(); }
  int viewHeight() const { return viewHeight_; }
  /// Frees the buffers (before the GL context goes).
  void release() {
    mesh_.reset();
    markers_.release();
  }

 private:
  void rebuildEvaluator(AppContext& c, bool& creatingCuda);
  void fallBack(AppContext& c, const std::exception& e, bool onCuda);

  std::unique_ptr<render::MeshBuffers> mesh_;
  ManipulationMarkers markers_;
  bool evaluationStopped_ = false;  ///< dense failed too: nothing is evaluated until another rig is opened
  int viewHeight_ = 1;
};

}  // namespace fplay::app
