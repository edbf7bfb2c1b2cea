// skin_gpu.h — a core::Skin's linear blend skinning on a CUDA device (CPU reference: core::applySkinLbs, skin.h):
//
//   o_v = Σ_{k<4, w_vk ≠ 0} w_vk (K_{j_vk} p_v)      K_j: 3 x 4 row-major, 12 floats per joint (core::jointMatrices)
//   o_v = p_v when every w_vk is 0                   (a vertex the skin leaves unweighted)
//
// One thread per vertex, the CPU's operation order ((m0 x + m1 y) + m2 z) + m3 per row, each term w · (…) added in
// slot order, with __fmul_rn / __fadd_rn (no FMA contraction), so it rounds like the CPU reference. The skin's
// V x 4 joints and weights are uploaded once; the J x 12 joint matrices of a frame are read from device memory
// (uploadJointMatrices copies them from the host on the stream; a CUDA graph can capture the kernel with that pointer).
// Not yet wired into gpu::FramePipeline / the CUDA evaluator (they refuse skinned rigs: the player falls back to the
// CPU); tests/gpu/skin_gpu_test.cpp compares it with core::applySkinLbs. Cost: reads 44 B (p, joints, weights) and
// writes 12 B per vertex; J x 48 B of matrices per frame. Device memory: 32 V + 48 J bytes.
#pragma once
#include <cuda_runtime.h>

#include <memory>

#include "core/skin.h"

namespace fplay::gpu {

class SkinGpu {
 public:
  /// Uploads the skin's vertex joints and weights (V x 4 each). InvalidInput for a skin without joints or whose
  /// joints / weights are not V x 4 (Skin::validate is the caller's); std::runtime_error on a CUDA failure.
  explicit SkinGpu(const core::Skin& skin);
  ~SkinGpu();
  SkinGpu(const SkinGpu&) = delete;
  SkinGpu& operator=(const SkinGpu&) = delete;

  int nVertices() const;
  int nJoints() const;
  /// The device copy of the frame's joint matrices (J x 12 floats), written by uploadJointMatrices.
  const float* jointMatrices() const;
  /// Copies K (J x 12, core::jointMatrices) to the device on `stream` (asynchronous: K must stay alive until the
  /// stream reaches the copy). InvalidInput when K is not J x 12.
  void uploadJointMatrices(const core::JointMatrices& K, cudaStream_t stream);
  /// o = LBS_skin(p) with the joint matrices at d_K (J x 12 device floats). dP, dO: 3V device floats; dO may equal
  /// dP (in place: each thread reads its vertex before writing it).
  void apply(const float* dP, const float* d_K, float* dO, cudaStream_t stream) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::gpu
