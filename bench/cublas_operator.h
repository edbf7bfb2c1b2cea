// cublas_operator.h — the benchmarks' strongest dense baseline as a gpu::DeviceOperator: out = base + B w by
// cuBLAS SGEMV (and OUT = base 1ᵀ + B W by SGEMM for crowds), so that it runs inside the whole-frame pipeline
// (gpu/frame_pipeline.h) exactly where FacePlay's own operators run. Bench-only: the player never links cuBLAS.
#pragma once
#ifdef FPLAY_HAVE_CUBLAS
#include <cublas_v2.h>
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/device_operator.h"

namespace fplay::bench {

class CublasOperator final : public gpu::DeviceOperator {
 public:
  /// B: rows x cols column-major on the host (uploaded once).
  CublasOperator(const float* B, int rows, int cols)
      : rows_(rows), cols_(cols), dB_(gpu::uploadBuffer(B, static_cast<std::size_t>(rows) * cols)) {
    FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
    check(cublasCreate(&h_), "cublasCreate");
    check(cublasSetStream(h_, stream_), "cublasSetStream");
    check(cublasSetPointerMode(h_, CUBLAS_POINTER_MODE_HOST), "cublasSetPointerMode");
  }
  ~CublasOperator() override {
    cublasDestroy(h_);
    cudaStreamDestroy(stream_);
  }
  CublasOperator(const CublasOperator&) = delete;
  CublasOperator& operator=(const CublasOperator&) = delete;

  int nRows() const override { return rows_; }
  int nCols() const override { return cols_; }
  std::size_t deviceBytes() const override { return dB_.bytes(); }
  std::string describe() const override { return "dense (cuBLAS sgemv)"; }
  cudaStream_t stream() const override { return stream_; }

  void apply(const float* d_w, float* d_out, const float* d_base) override { enqueue(d_w, d_out, d_base); }
  void enqueue(const float* d_w, float* d_out, const float* d_base) override {
    const float one = 1.0f, zero = 0.0f;
    if (d_base)
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(d_out, d_base, sizeof(float) * rows_, cudaMemcpyDeviceToDevice, stream_));
    check(cublasSgemv(h_, CUBLAS_OP_N, rows_, cols_, &one, dB_.data(), rows_, d_w, 1, d_base ? &one : &zero, d_out, 1),
          "cublasSgemv");
  }
  /// OUT (rows x k) = base 1ᵀ + B W (W: cols x k), column-major; base may be null.
  void applyBatch(const float* d_W, int k, float* d_Out, const float* d_base) {
    const float one = 1.0f, zero = 0.0f;
    if (d_base)
      for (int c = 0; c < k; ++c)
        FPLAY_CUDA_CHECK(cudaMemcpyAsync(d_Out + static_cast<std::size_t>(c) * rows_, d_base, sizeof(float) * rows_,
                                         cudaMemcpyDeviceToDevice, stream_));
    check(cublasSgemm(h_, CUBLAS_OP_N, CUBLAS_OP_N, rows_, k, cols_, &one, dB_.data(), rows_, d_W, cols_,
                      d_base ? &one : &zero, d_Out, rows_),
          "cublasSgemm");
  }

 private:
  static void check(cublasStatus_t st, const char* call) {
    if (st != CUBLAS_STATUS_SUCCESS) throw std::runtime_error(std::string(call) + " failed: status " + std::to_string(st));
  }
  int rows_, cols_;
  gpu::DeviceBuffer<float> dB_;
  cudaStream_t stream_ = nullptr;
  cublasHandle_t h_ = nullptr;
};

}  // namespace fplay::bench
#endif
