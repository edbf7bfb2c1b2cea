// frame_pipeline.h — the whole frame from x on a CUDA device, replayed as one CUDA graph (issue 11 item 2):
//
//   d_x ← x                         one copy of C floats from pinned host memory: the only host → device traffic
//   w = f(x), T = T(x)              ActivationGpu (core/activation_table.h: in-betweens, correctives, the jaw's [L | t])
//   p = n + M w                     a DeviceOperator (HssGpu, HssFlatGpu or DenseGpu; base = FrameGpu::neutral())
//   o_v = p_v + s_v (T p_v − p_v)   FrameGpu::jawLbs reading T from device memory (written by the activation kernel)
//   N = normals(o)                  FrameGpu::normals
//
// o and N go to caller-given device pointers: the GL VBOs mapped through CUDA–GL interop, or device buffers when
// headless. The launches of one frame are captured once per (o, N) pointer pair into a CUDA graph and replayed;
// the operator's launches are enqueued directly inside the capture (DeviceOperator::enqueue), not as its own graph.
// CPU reference: core::evaluateFrame (core/rig_eval.h) on the same rig and the representation's CPU operator;
// tests/gpu/frame_pipeline_test.cpp compares w (bit-identical), o and N (relative error < 1e-5).
//
// Cost per frame: 4C bytes host → device, then the activation (reads the table and x), the operator's product,
// LBS (28 B per vertex) and normals (FrameGpu's costs); 5 + (the operator's launch count) kernels in one graph
// launch. Device memory beyond the parts': 4C (x) + 4T (w) + 52 (T) + 12V (p) bytes.
// Not thread-safe; everything runs on the operator's stream.
#pragma once
#include <cuda_runtime.h>

#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/rig.h"

namespace fplay::core {
struct JawAffineF;
}

namespace fplay::gpu {

class DeviceOperator;
class FrameGpu;

struct FramePipelineOptions {
  bool useGraph = true;  ///< capture the frame into a CUDA graph (false: the launches are enqueued every frame)
  int graphCache = 4;    ///< (o, N) pointer pairs whose graphs are kept (GL interop maps the same VBOs each frame)
  std::string describe() const;
};

class FramePipeline {
 public:
  /// rig: its rules and jaw are compiled to an activation table, n / triangles / skin uploaded (FrameGpu). M: the
  /// representation's device operator (3V x T for the rig's V and T). Throws InvalidInput (sizes that do not
  /// match the rig, bad options) or std::runtime_error (CUDA failure naming the call).
  FramePipeline(const core::Rig& rig, std::unique_ptr<DeviceOperator> M,
                const FramePipelineOptions& options = FramePipelineOptions());
  ~FramePipeline();
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  int nControls() const;
  int nTargets() const;
  int nVertices() const;
  std::size_t deviceBytes() const;  ///< the operator's, the frame constants' and the per-frame buffers'
  std::string describe() const;     ///< "<operator>; graph" or "; launches"
  cudaStream_t stream() const;
  DeviceOperator& op();

  /// Events recorded between the stages of one frame (created by the caller, with timing): start | x uploaded |
  /// w, T computed | p = n + M w | o = LBS | N.
  struct StageEvents {
    cudaEvent_t start, uploaded, weights, matvec, lbs, normals;
  };

  /// Enqueues one frame: x (C host floats, finite — checked here, naming the control) → d_o, d_N (3V device
  /// floats each, not overlapping). Returns before the device finishes; x is copied to pinned memory first, so the
  /// caller may reuse it at once. A second call waits for the previous frame's copy of x before overwriting it.
  /// With stages: the same launches enqueued one by one with the events between them (no graph), to time each
  /// stage (the player samples it every few frames).
  void evaluate(const Eigen::VectorXf& x, float* d_o, float* d_N, const StageEvents* stages = nullptr);
  /// w = f(x), T(x) and p = n + M w of the last frame (device, valid until the next evaluate).
  const float* d_weights() const;
  const core::JawAffineF* d_jaw() const;
  const float* d_p() const;
  /// The frame constants (neutral, skin, triangles): for work beside the pipeline (the heatmap's reference frame).
  FrameGpu& frame();
  /// Waits for the enqueued frames.
  void synchronize() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::gpu
