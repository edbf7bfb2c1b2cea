// frame_evaluator.h — evaluates one frame o = LBS_jaw(n + M f(x)) and its normals INTO a render::VertexSink, so
// the renderer draws whatever the evaluator wrote without another copy (docs/player.md, "Evaluation interface").
//   CpuFrameEvaluator   core::evaluateFrame on the CPU (one core::Frame), then writes the mapped GL buffers
//                       (VertexSink::mapHost). Its OpenMP team size is chosen per frame at run time
//                       (core/thread_choice.h: 1 thread or all, from the measured frame times), so a busy core —
//                       the renderer, the UI, another program — does not multiply the frame time.
//   CudaFrameEvaluator  (app/faceplay/cuda_frame_evaluator.h, CUDA builds) the matvec, LBS, normals and heatmap on
//                       the device, written into the sink's GL buffers through CUDA–GL interop (cuda_gl_interop.h)
// Heatmap: with a reference operator (dense B), the evaluator also writes per-vertex ‖o − o_ref‖₂ (mesh units) into
// the sink's scalars, o_ref = LBS_jaw(n + B f(x)) (core::evaluatePositions with the frame's w, core::vertexDistances).
// The CPU evaluator keeps o_ref while x and the skin pose stay the same (a paused pose, a held slider between its
// changes): only the distances are recomputed then.
#pragma once
#include <Eigen/Core>
#include <string>

#include "core/blendshape_operator.h"
#include "core/rig.h"
#include "core/rig_eval.h"
#include "core/thread_choice.h"
#include "render/vertex_sink.h"

namespace fplay::app {

/// Per-stage wall times of one displayed frame, milliseconds (the stats panel and --bench-frames print these).
struct FrameTimings {
  double weights = 0, matvec = 0, lbs = 0, normals = 0;  ///< core::EvalTimings
  double upload = 0;                                      ///< writing the sink (map + copy + unmap)
  double heatmap = 0;                                     ///< reference evaluation + distances (heatmap mode only)
  double draw = 0;                                        ///< GL draw + finish (filled by the caller)
  // the window's own stages (0 headless): with these the split adds up to the wall time between frames
  double imgui = 0;   ///< building and rendering the panels (ImGui)
  double swap = 0;    ///< buffer swap: waiting for the display (vsync) or the GL driver
  double events = 0;  ///< input events, script, dropped files, playback, build poll, screenshot, journal write
  /// evaluation + upload + heatmap + draw
  double total() const { return weights + matvec + lbs + normals + upload + heatmap + draw; }
  /// total() + the window's stages: the frame's measured time
  double frame() const { return total() + imgui + swap + events; }
};

class FrameEvaluator {
 public:
  virtual ~FrameEvaluator() = default;
  virtual std::string representation() const = 0;  ///< the operator's name(), e.g. "hss-banded"
  virtual std::string device() const = 0;  ///< "CPU (OpenMP, up to 2 threads, 2 now)" or "CUDA <device name>; ..."
  virtual bool isCuda() const = 0;                 ///< CudaFrameEvaluator (the window's fallback policy asks)
  /// x: nControls finite values. Writes sink positions + normals (+ scalars when heatmap is on). Throws InvalidInput
  /// when x or the sink's vertex count does not match the rig.
  virtual void evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& timings) = 0;
  /// Target weights w = f(x) of the last evaluate() (secondaries panel).
  virtual const Eigen::VectorXf& weights() const = 0;
  /// Heatmap on/off (needs the reference operator); maxError() is the largest distance of the last frame.
  virtual void setHeatmap(bool on) = 0;
  virtual float maxError() const = 0;
  /// The positions (V x 3, skinned) of the last frame when it was evaluated on the host at exactly x and `pose`
  /// (null: the rest pose), else null (not evaluated yet, another pose, or a device evaluator: the frame lives in
  /// GL buffers). Picking uses it to ray-cast the frame on screen without evaluating another one.
  virtual const core::Positions* framePositions(const Eigen::VectorXf& x, const core::SkinPose* pose) const {
    (void)x;
    (void)pose;
    return nullptr;
  }
  /// The skeleton pose the next evaluate() uses for a rig with a skin (PlayerSession::skinPose; copied), null for
  /// the rest pose. An evaluator without a skin path (CUDA refuses skinned rigs) never sees a skinned rig.
  void setSkinPose(const core::SkinPose* pose) {
    if (pose)
      skinPose_ = *pose;
    else
      skinPose_.clear();
  }

 protected:
  const core::SkinPose* skinPose() const { return skinPose_.empty() ? nullptr : &skinPose_; }

 private:
  core::SkinPose skinPose_;
};

class CpuFrameEvaluator final : public FrameEvaluator {
 public:
  /// rig and M (and reference, may be null: no heatmap) must outlive the evaluator.
  CpuFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M,
                    const core::BlendshapeOperator* reference);
  std::string representation() const override { return M_.name(); }
  std::string device() const override;
  bool isCuda() const override { return false; }
  void evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& timings) override;
  const Eigen::VectorXf& weights() const override { return frame_.w; }
  void setHeatmap(bool on) override { heatmap_ = on && reference_ != nullptr; }
  float maxError() const override { return maxError_; }
  const core::Positions* framePositions(const Eigen::VectorXf& x, const core::SkinPose* pose) const override;

  /// The last frame's positions / normals (V x 3), for tests.
  const core::Positions& positions() const { return frame_.positions; }
  const core::Positions& normals() const { return frame_.normals; }
  /// How many times the heatmap's reference o_ref was evaluated (tests: the cache on x and the skin pose).
  long long referenceEvaluations() const { return refEvaluations_; }
  /// The per-frame team-size choice (tests, the stats panel).
  const core::ThreadChoice& threads() const { return threads_; }

 private:
  const core::Rig& rig_;
  const core::BlendshapeOperator& M_;
  const core::BlendshapeOperator* reference_;
  bool heatmap_ = false;
  float maxError_ = 0.0f;
  core::ThreadChoice threads_;  ///< team size of evaluateFrame, chosen from the frame times
  core::Frame frame_;      ///< the last frame: w, o, N
  bool frameValid_ = false;  ///< frame_ is the frame of frameX_ and framePose_
  Eigen::VectorXf frameX_;
  core::SkinPose framePose_;  ///< empty: the rest pose
  core::Positions oRef_;   ///< o_ref, positions only (heatmap frames), kept while x and the skin pose stay
  bool refValid_ = false;  ///< oRef_ is the reference of refX_ and refPose_
  long long refEvaluations_ = 0;
  Eigen::VectorXf refX_;
  core::SkinPose refPose_;  ///< empty: the rest pose
  Eigen::VectorXf error_;  ///< e_v (heatmap frames)
};

}  // namespace fplay::app
