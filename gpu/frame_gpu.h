// frame_gpu.h — the stages of one frame after the matvec, on a CUDA device (mirrors core/rig_eval.cpp + core/jaw.cpp;
// the matvec: gpu/device_operator.h). All arrays are float, V x 3 xyz interleaved (= core::Positions storage and
// the layout of render::VertexBuffers' position / normal VBOs):
//
//   p   = n + d                                  the matvec writes it: DeviceOperator::apply(w, p, neutral())
//   o_v = p_v + s_v (L p_v + t − p_v)            jaw LBS (jawLbs), [L | t] = core::jawTransform(core::jawParameters(
//                                                jaw, x)) computed on the host and passed as kernel arguments;
//                                                s = jaw skin weights. !jaw.present or T = identity: o = p (a copy)
//   m_f = (o_b − o_a) × (o_c − o_a)              one thread per triangle f = (a, b, c); |m_f| = 2·area(f)
//   N_v = Σ_{f ∋ v} m_f / ‖Σ_{f ∋ v} m_f‖₂       one thread per vertex, gathering over the vertex→triangle CSR
//                                                (core::vertexTriangles); (0, 0, 1) when the sum is zero or not
//                                                finite (zero-area fans)
//   e_v = ‖o_v − r_v‖₂, max_v e_v                 the error heatmap against a reference frame r (vertexDistances):
//                                                one thread per vertex, then one block reduces the maximum
//
// CPU references: core::applyJawLbs (core/jaw.h), core::vertexNormals (core/mesh_topology.h),
// core::vertexDistances (core/rig_eval.h); tests/gpu/frame_gpu_test.cpp compares them on the demo rig and on grid
// rigs. Determinism: no atomics — each N_v sums its triangles in
// increasing index, the order in which the CPU accumulates, so a frame is bit-identical from run to run. The kernels
// use __fmul_rn / __fadd_rn (no FMA contraction) in the CPU's operation order, so they round like a CPU build that
// does not contract either (x86-64 without -mfma); tests allow a small tolerance anyway.
//
// Cost per frame: jawLbs reads 16 B and writes 12 B per vertex; normals read 3 vertices and write 12 B per triangle,
// then read ~6 face normals per vertex; vertexDistances reads 24 B and writes 4 B per vertex, then reads e again. Device memory: 12V (n) + 4V (skin weights) + 12F (triangles) + 4(V+1) + 12F
// (CSR) + 12F (face-normal scratch) bytes.
#pragma once
#include <cuda_runtime.h>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>

#include "core/rig.h"
#include "gpu/frame_gpu_kernels.h"

namespace fplay::gpu {

/// core::jawTransform(jaw, core::jawParameters(jaw, x)) as [L | t] (host). Throws what jawParameters throws.
core::JawAffineF jawAffine(const core::JawRig& jaw, const Eigen::VectorXf& x);

/// Launch configuration of the frame kernels (one thread per vertex or triangle).
struct FrameGpuOptions {
  int blockSize = 256;  ///< threads per block: a multiple of 32 in [32, 1024]
  std::string describe() const { return "blockSize " + std::to_string(blockSize); }
};

/// Uploads the rig constants once; then per frame jawLbs + normals on caller-given device pointers. All work is
/// enqueued on the stream passed in and returns before completion. Not thread-safe (one face-normal scratch buffer).
class FrameGpu {
 public:
  /// n: V x 3 neutral, triangles: F x 3, jaw: skin weights uploaded when jaw.present. Throws InvalidInput (V = 0,
  /// triangle index out of range, skin weights not V long, bad options) or std::runtime_error (CUDA failure).
  FrameGpu(const core::Positions& n, const core::Triangles& triangles, const core::JawRig& jaw,
           const FrameGpuOptions& options = FrameGpuOptions());
  /// The rig's n, triangles and jaw. A rig with a skin (core::Skin, LBS after the jaw) is refused with an
  /// InvalidInput naming it: this path does not evaluate skins yet (the player falls back to the CPU under --device
  /// auto). A kernel mirroring core::applySkinLbs would take Skin::vertexJoints / vertexWeights (V x 4 each) once
  /// and core::jointMatrices' J x 12 per frame.
  explicit FrameGpu(const core::Rig& rig, const FrameGpuOptions& options = FrameGpuOptions());
  ~FrameGpu();
  FrameGpu(const FrameGpu&) = delete;
  FrameGpu& operator=(const FrameGpu&) = delete;

  int nVertices() const;
  int nTriangles() const;
  std::size_t deviceBytes() const;
  const FrameGpuOptions& options() const;
  /// The neutral n on the device (3V floats): the matvec's base, so that it writes p = n + d.
  const float* neutral() const;

  /// o = LBS_jaw(p) for the controls x (host; T is computed here). dP, dO: 3V device floats; dO may equal dP (in
  /// place), otherwise they must not overlap.
  void jawLbs(const float* dP, const Eigen::VectorXf& x, float* dO, cudaStream_t stream) const;
  void jawLbs(const float* dP, const core::JawAffineF& T, float* dO, cudaStream_t stream) const;
  /// The same with T read from device memory (d_T: one core::JawAffineF, e.g. written by ActivationGpu earlier on
  /// the same stream): nothing is computed on the host, so a CUDA graph can capture it (gpu/frame_pipeline.h).
  void jawLbs(const float* dP, const core::JawAffineF* d_T, float* dO, cudaStream_t stream) const;
  /// N = area-weighted vertex normals of o. dO, dN: 3V device floats, not overlapping.
  void normals(const float* dO, float* dN, cudaStream_t stream);
  /// The heatmap: e_v = ‖o_v − r_v‖₂ into dE (V device floats) and max_v e_v into *dMaxE (one device float; 0 for
  /// no vertex, a NaN e_v never wins). dO, dRef: 3V device floats. dE must not overlap dO or dRef.
  void vertexDistances(const float* dO, const float* dRef, float* dE, float* dMaxE, cudaStream_t stream) const;
  /// jawLbs then normals.
  void evaluate(const float* dP, const Eigen::VectorXf& x, float* dO, float* dN, cudaStream_t stream);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::gpu
