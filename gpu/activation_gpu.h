// activation_gpu.h — w = f(x) and the jaw transform T(x) on the device (the first stage of the whole frame from x;
// CPU reference core::activate / core::jawTransform through core/activation_table.h, whose FPLAY_HOST_DEVICE
// functions this kernel runs: the CPU and the device execute the same float operations).
//
//   w_j = targetWeight(table, x, j)   one thread per target (correctives recompute their drivers: no passes)
//   T   = jawAffine(jaw, x)           thread 0 of block 0, written to device memory for the LBS kernel
//
// Cost per frame: one launch; reads x (4C bytes) and the table (24T + 4Σ|drivers| bytes), writes w (4T bytes) and
// T (52 bytes). Device memory: the table. Tests: tests/gpu/activation_gpu_test.cpp (bit-identical w on the demo
// rig; T to float rounding).
#pragma once
#include <cuda_runtime.h>

#include <cstddef>
#include <string>

#include "core/activation_table.h"
#include "gpu/device_buffer.h"

namespace fplay::gpu {

struct ActivationGpuOptions {
  int blockSize = 128;  ///< threads per block: a multiple of 32 in [32, 1024]
  std::string describe() const { return "blockSize " + std::to_string(blockSize); }
};

/// Uploads a compiled activation table once; evaluate() runs f(x) and T(x) on a stream. Not thread-safe.
class ActivationGpu {
 public:
  /// Throws InvalidInput (bad options) or std::runtime_error (CUDA failure, naming the call).
  explicit ActivationGpu(const core::ActivationTable& table, const ActivationGpuOptions& options = ActivationGpuOptions());

  int nControls() const { return nControls_; }
  int nTargets() const { return view_.nTargets; }
  std::size_t deviceBytes() const;

  /// d_w (nTargets floats) = f(d_x); *d_jaw = T(d_x) when d_jaw is non-null. d_x: nControls device floats (finite:
  /// the host checks x before it uploads it). Enqueued on stream; returns before completion.
  void evaluate(const float* d_x, float* d_w, core::JawAffineF* d_jaw, cudaStream_t stream) const;

 private:
  ActivationGpuOptions options_;
  int nControls_ = 0;
  DeviceBuffer<std::int32_t> d_kind_, d_control_, d_driverBegin_, d_drivers_;
  DeviceBuffer<float> d_a_, d_w0_, d_b_;
  core::ActivationView view_;  ///< pointers into the device buffers above
  core::JawTable jaw_;
};

}  // namespace fplay::gpu
