// cuda_frame_evaluator.h — FrameEvaluator on a CUDA device (docs/player.md, "Evaluation interface"); built only when
// FPLAY_HAVE_CUDA. Per frame:
//   w = f(x)                       CPU (core::activate, as CpuFrameEvaluator), copied to the device (pinned, async)
//   p = n + M w                    gpu::HssGpu (hss, hss-banded: the representation's HssMatrix) or gpu::DenseGpu
//                                  (dense: rig.B), base = the device neutral
//   o = LBS_jaw(p), N = normals(o) gpu::FrameGpu, written straight into the sink's GL VBOs through CUDA–GL interop:
//                                  glBuffers() registered once (cudaGraphicsRegisterFlagsWriteDiscard), then per frame
//                                  cudaGraphicsMapResources → ResourceGetMappedPointer → kernels → Unmap
// A sink without GL buffers (render::HostVertexSink), or GL on another device than CUDA's (Mesa llvmpipe on a GPU
// machine: registration fails), gets o and N through one device → mapHost() copy instead; transfer() says which.
// Heatmap frames run on the CPU (an internal CpuFrameEvaluator with the same operator and the dense reference);
// device() says so while the heatmap is on.
// Timings (FrameTimings): weights = host wall time of f(x); matvec / lbs / normals = cudaEvent intervals on the
// matvec's stream; upload = w's copy (event) + map/unmap or the device → host copy.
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
  /// M: the representation's CPU operator (its name; the heatmap frames). H: M's HssMatrix, required for "hss" /
  /// "hss-banded", unused for "dense" (rig.B is uploaded). reference: the dense operator for the heatmap (may be
  /// null: no heatmap). rig, M, H and reference must outlive the evaluator; rig.B and H are uploaded once here.
  /// Throws InvalidInput (representation without a CUDA path, missing H, sizes that do not match the rig) or
  /// std::runtime_error (no CUDA device, CUDA failure, naming the call).
  CudaFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M, const core::HssMatrix* H,
                     const core::BlendshapeOperator* reference);
  ~CudaFrameEvaluator() override;
  CudaFrameEvaluator(const CudaFrameEvaluator&) = delete;
  CudaFrameEvaluator& operator=(const CudaFrameEvaluator&) = delete;

  std::string representation() const override;
  /// "CUDA <device name>"; "; heatmap frames on CPU (...)" while the heatmap is on; "; host copy (<why>)" when the
  /// last frame could not use GL interop on a sink that has GL buffers.
  std::string device() const override;
  bool isCuda() const override { return true; }
  /// The GL context of the sink's buffers must be current (as for mapHost). Throws InvalidInput when x or the sink
  /// does not match the rig; std::runtime_error on a CUDA failure.
  void evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& timings) override;
  const Eigen::VectorXf& weights() const override;
  void setHeatmap(bool on) override;
  float maxError() const override;

  /// How the last frame reached the sink: "GL interop", "host copy" (+ " (<why>)" when the sink has GL buffers), or
  /// "CPU heatmap"; "" before the first frame.
  std::string transfer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::app
