// review_view.h — the two views of a blind A/B review (docs/review.md), without GLFW or ImGui, so tests run them on
// render::NullRenderer:
//   * one mesh and one FrameEvaluator per operand, made on first use and kept for the session. An operand is known
//     only by its RepresentationSet (ReviewSession::representations(side)), never as A or B. Both run on one device:
//     when only one of them would run on CUDA (evaluator_device.h), both run on the CPU (--device auto) or the view
//     refuses (--device cuda);
//   * evaluate(x): x through the First side's evaluator, then the Second's, each into its own mesh — both finished
//     before draw() clears or draws anything (CudaFrameEvaluator::evaluate returns after its device work is done:
//     it waits on its last event), so a frame costs the same whichever side is which and is drawn only when both
//     are ready;
//   * draw(): side-by-side: First in the left view, Second in the right one; flip: the side shown, in the one view.
//     One OrbitCamera for both, the same light and DrawOptions (no quantity, no wireframe), views of one size;
//   * reviewLayout(): the views' rectangles between the overlay's top bar (progress) and its bottom panel (the
//     answers), which never overlap them.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/review_session.h"
#include "app/faceplay/scene_view.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace fplay::app {

// [SECTION] layout — window units (scaled to framebuffer pixels on HiDPI), like scene_view.h's
constexpr float kReviewTopBarHeight = 44.0f;   ///< progress (and, in flip mode, which view is showing)
constexpr float kReviewPanelHeight = 156.0f;   ///< the answer panel along the bottom
constexpr float kReviewGap = 12.0f;            ///< around and between the views

struct ReviewLayout {
  /// The views in framebuffer pixels (lower-left origin): side-by-side [0] left, [1] right; flip [0] only (the
  /// size of one side-by-side view, centred).
  render::Viewport views[2];
  int nViews = 2;
};

/// The views for a window of `size` in `mode`: both the same width and height, inside the area between the top
/// bar and the answer panel (minus kReviewGap all round and between). Views are at least 1 x 1 pixels.
ReviewLayout reviewLayout(const FrameSize& size, core::ReviewMode mode);

class ReviewView {
 public:
  /// device: --device (evaluator_device.h: cpu, cuda, auto).
  explicit ReviewView(std::string device);

  /// Evaluates x through both sides' operators, First then Second, into their meshes (making each operand's mesh
  /// and evaluator on first use). Throws what building or
  /// evaluating throws, and std::runtime_error for --device cuda when one side has no CUDA path.
  void evaluate(ReviewSession& session, render::Renderer& renderer, const Eigen::VectorXf& x);
  /// Clears the framebuffer and draws the views of reviewLayout(size, mode): side-by-side both sides, flip `shown`.
  /// Draws nothing but the clear before the first evaluate().
  void draw(ReviewSession& session, render::Renderer& renderer, const FrameSize& size, ReviewSide shown);
  /// Clears the framebuffer only (the final screen).
  void clear(render::Renderer& renderer, const FrameSize& size) const;
  /// Frames the camera on the rig's neutral now (the screen's start and the F key; a drag that comes after it in
  /// the same frame is kept).
  void frameCamera(const ReviewSession& session) { camera.frame(session.rig().n); }

  /// The one camera of both views (orbit, pan, dolly move both).
  render::OrbitCamera camera;
  /// The mesh a side is drawn from (null before the first evaluate()); tests read what it holds.
  const render::MeshBuffers* mesh(ReviewSession& session, ReviewSide side) const;
  /// "cpu" when both sides run on the CPU, else what --device said; the devices (FrameEvaluator::device()) are
  /// never shown on screen.
  const std::string& device() const { return device_; }
  /// Frees the meshes and evaluators (before the GL context goes).
  void release();

 private:
  struct Operand {
    RepresentationSet* set = nullptr;  ///< the operand's identity
    std::unique_ptr<render::MeshBuffers> mesh;
    std::unique_ptr<FrameEvaluator> evaluator;
  };
  Operand& operand(ReviewSession& session, ReviewSide side, render::Renderer& renderer);
  int indexOf(const RepresentationSet* set) const;  ///< into operands_, -1 when not made yet
  void build(ReviewSession& session, render::Renderer& renderer);

  std::string device_;
  std::vector<Operand> operands_;  ///< at most two (A's and B's, in the order first seen)
  render::DrawOptions draw_;       ///< the same for both views
};

}  // namespace fplay::app
