// dense_gpu.h — the dense baseline o = base + B·w on a CUDA device: DenseGpu, a DeviceOperator
// (device_operator.h). CPU reference: Eigen's B * w (tests/gpu/hss_gpu_test.cpp).
//
// One thread per row, column-major B read coalesced, w in shared memory. fplay_bench_gpu_matvec also times cuBLAS
// SGEMV: this kernel measured a little faster on an H100, and it keeps cuBLAS's ~0.5 GB of libraries out of the
// player. Memory: B (4·rows·cols bytes), uploaded once.
#pragma once
#include <cuda_runtime.h>

#include <cstddef>
#include <memory>
#include <string>

#include "gpu/device_operator.h"

namespace fplay::gpu {

class DenseGpu final : public DeviceOperator {
 public:
  /// B: rows x cols column-major (host), uploaded once. Throws std::invalid_argument for negative sizes,
  /// std::runtime_error for CUDA failures.
  DenseGpu(const float* B, int rows, int cols);
  ~DenseGpu() override;
  DenseGpu(const DenseGpu&) = delete;
  DenseGpu& operator=(const DenseGpu&) = delete;

  int nRows() const override;
  int nCols() const override;
  std::size_t deviceBytes() const override;
  std::string describe() const override;  ///< "dense rows x cols on the device (one thread per row)"
  cudaStream_t stream() const override;
  void apply(const float* d_w, float* d_out, const float* d_base = nullptr) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::gpu
