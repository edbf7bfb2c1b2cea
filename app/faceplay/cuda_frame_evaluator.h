// cuda_frame_evaluator.h — FrameEvaluator on a CUDA device (docs/player.md, "Evaluation interface"); built only when
// FPLAY_HAVE_CUDA. Per frame, the whole frame from x on the device (gpu::FramePipeline, one CUDA graph):
//   x                              the only host → device copy (C floats, pinned)
//   w = f(x), T = T(x)             gpu::ActivationGpu (in-betweens, correctives, the jaw's [L | t])
//   p = n + M w                    a gpu::DeviceOperator from gpu::makeDeviceOperator: HssGpu (hss, hss-banded: the
//                                  representation's HssMatrix) or DenseGpu (dense: rig.B), base = the device neutral
//   o = LBS_jaw(p), N = normals(o) gpu::FrameGpu, T read from device memory
//   heatmap (when on):             o_ref = LBS_jaw(n + B w) with gpu::DenseGpu from the device's w and T (the
//                                  reference's B, uploaded on the first heatmap frame; the dense representation's own
//                                  upload when it is the same B), e_v = ‖o_v − o_ref,v‖₂ and max_v e_v
//                                  (FrameGpu::vertexDistances) — all on the device
// The host also computes w = f(x) (core::activate, microseconds) for weights() — the panels show it — and to check x.
// o, N (and e) are written straight into the sink's GL VBOs through CUDA–GL interop (cuda_gl_interop.h). A sink
// without GL buffers (render::HostVertexSink), or GL on another device than CUDA's (Mesa llvmpipe on a GPU machine:
// registration fails), gets them through one device → mapHost() copy instead; transfer() says which.
// Every uploaded matrix is self-checked once, when it is uploaded: its device product on a fixed w must match the
// CPU operator's within 1e-4 (relative), else construction (or the first heatmap frame) throws.
// Timings (FrameTimings): every 30th frame (and the first) runs stage by stage with cudaEvents between the stages
// (weights = host f(x) + the device's f(x); matvec; lbs; normals); the graph frames between split their measured
// device time in the last sampled proportions. heatmap: its events; upload: x's copy + map/unmap or the device →
// host copy.
#pragma once
#include <memory>
#include <string>

#include "app/faceplay/frame_evaluator.h"

namespace fplay::core {
class HssMatrix;
}

namespace fplay::app {

/// The representations CudaFrameEvaluator runs: "dense", "hss", "hss-banded".
bool cudaRunsRepresentation(const std::string& name);

class CudaFrameEvaluator final : public FrameEvaluator {
 public:
  /// M: the representation's CPU operator (its name; the self-check). H: M's HssMatrix, required for "hss" /
  /// "hss-banded", unused for "dense" (rig.B is uploaded). reference: the dense operator (core::DenseOperator) for
  /// the heatmap (may be null: no heatmap). rig, M, H and reference must outlive the evaluator; rig.B or H is
  /// uploaded once here, the reference's B on the first heatmap frame. Throws InvalidInput (representation without a
  /// CUDA path, missing H, a reference that is not dense, sizes that do not match the rig) or std::runtime_error (no
  /// CUDA device, CUDA failure naming the call, self-check mismatch).
  CudaFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M, const core::HssMatrix* H,
                     const core::BlendshapeOperator* reference);
  ~CudaFrameEvaluator() override;
  CudaFrameEvaluator(const CudaFrameEvaluator&) = delete;
  CudaFrameEvaluator& operator=(const CudaFrameEvaluator&) = delete;

  std::string representation() const override;
  /// "CUDA <device name>"; "; host copy (<why>)" once GL interop has failed on a sink that has GL buffers.
  std::string device() const override;
  bool isCuda() const override { return true; }
  /// The GL context of the sink's buffers must be current (as for mapHost). Throws InvalidInput when x or the sink
  /// does not match the rig; std::runtime_error on a CUDA failure (or the reference's self-check, first heatmap
  /// frame).
  void evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& timings) override;
  const Eigen::VectorXf& weights() const override;
  void setHeatmap(bool on) override;
  float maxError() const override;

  /// How the last frame reached the sink: "GL interop", or "host copy" (+ " (<why>)" when the sink has GL buffers
  /// that CUDA could not register); "" before the first frame.
  std::string transfer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::app
