// hss_flat_gpu.h — o = base + P·H·Q·w on a CUDA device through the flat HSS form (core/hss_flat.h): two launches
// instead of the nested form's 2L + 1 (gpu/hss_gpu.h), so the product is not bound by the launch chain.
//
//   launch 1 (coupling):  f_part[c] = F(:, chunk c) · (Q w)(chunk c)     grid: (F row strips) x (column chunks)
//   launch 2 (leaves):    f_k = Σ_c f_part[c](rows of leaf k)           (each block, into shared memory)
//                         o(P r) = base(P r) + D_k (Q w)(c_k) + U_k f_k  one block per (leaf, 32-row strip)
// Both launches are tiles of 32 rows (one per lane) by 8 warps that split the columns, reading column-major
// generators 32 consecutive floats per warp load (coalesced), 4 loads in flight per lane; the column chunks of
// launch 1 give F's few rows enough blocks to fill the device. No atomics: results are identical run to run.
// CPU reference: core::flatMatvec (and the nested sweeps it equals); tests/gpu/hss_flat_gpu_test.cpp.
// Device memory: the flat arena (D_k, U_k) + F + p, q + chunks · fRows floats of partials.
#pragma once
#include <cuda_runtime.h>

#include <cstddef>
#include <string>

#include "core/hss_flat.h"
#include "gpu/device_buffer.h"

namespace fplay::gpu {

struct HssFlatGpuOptions {
  /// Storage of D_k, U_k and F on the device (converted at upload, round to nearest); products accumulate in fp32.
  enum class Precision { Fp32, Fp16, Bf16 };
  int chunks = 0;  ///< column chunks of launch 1; 0 = enough blocks for ~4 per SM (from the device's SM count)
  Precision precision = Precision::Fp32;
  static const char* precisionName(Precision p) {
    return p == Precision::Fp16 ? "fp16" : (p == Precision::Bf16 ? "bf16" : "fp32");
  }
  std::string describe() const {
    return "chunks " + (chunks ? std::to_string(chunks) : std::string("auto")) + ", " + precisionName(precision);
  }
};

/// The arguments of the two launches (internal to hss_flat_gpu.cu; here so the header names its members once).
struct HssFlatGpuLaunch {
  const void* F = nullptr;
  const void* arena = nullptr;
  int fRows = 0, nCols = 0, chunks = 1, chunkCols = 0, nItems = 0, leafShared = 1;
  const int2* items = nullptr;
  const int4* leaves = nullptr;
  const int4* leafData = nullptr;
  float* fPart = nullptr;
  const float* w = nullptr;
  const int* q = nullptr;
  const int* p = nullptr;
  const float* base = nullptr;
  float* out = nullptr;
};

/// The extra arguments of the batched launches.
struct HssFlatGpuBatch {
  int k = 0, nRows = 0, nItems = 0;
  float* Xq = nullptr;  ///< T x k row-major: W gathered through q
  float* FX = nullptr;  ///< fRows x k row-major
  const int2* items = nullptr;
};

class HssFlatGpu {
 public:
  /// Uploads Hf once. Throws InvalidInput (bad options, inconsistent Hf) or std::runtime_error (CUDA failure).
  explicit HssFlatGpu(const core::HssFlat& Hf, const HssFlatGpuOptions& options = HssFlatGpuOptions());
  ~HssFlatGpu();
  HssFlatGpu(const HssFlatGpu&) = delete;
  HssFlatGpu& operator=(const HssFlatGpu&) = delete;

  int nRows() const { return nRows_; }
  int nCols() const { return nCols_; }
  int chunks() const { return chunks_; }
  std::size_t deviceBytes() const;
  std::string describe() const;

  /// d_out = d_base + P·H·Q·d_w (device pointers; d_base may be null = 0; d_out must not alias d_w or d_base).
  /// Enqueued on stream(); returns before completion.
  void apply(const float* d_w, float* d_out, const float* d_base = nullptr);
  /// Crowds: d_out (3V x k, column-major) = d_base + P·H·Q·d_W for k weight vectors d_W (T x k, column-major) at
  /// once, as two register-tiled GEMMs (F·Xq, then [D_k | U_k]·[Xq; FX] per leaf) after a gather of W through q.
  /// d_base: one 3V column added to every output column (the neutral), or null. Scratch (T·k + fRows·k floats) grows on first use of a larger k. On stream().
  void applyBatch(const float* d_W, int k, float* d_out, const float* d_base = nullptr);
  /// Same from host arrays (copies, runs, synchronizes). Tests and tools.
  void applyHost(const float* w, float* out, const float* base = nullptr);
  cudaStream_t stream() const { return stream_; }
  void synchronize() const;

 private:
  int nRows_ = 0, nCols_ = 0, fRows_ = 0, chunks_ = 1, chunkCols_ = 0, nItems_ = 0, maxLeafShared_ = 1;
  cudaStream_t stream_ = nullptr;
  HssFlatGpuOptions::Precision precision_ = HssFlatGpuOptions::Precision::Fp32;
  DeviceBuffer<unsigned char> d_arena_, d_F_;  ///< D_k, U_k and F in the storage precision
  DeviceBuffer<float> d_fPart_;
  DeviceBuffer<int> d_p_, d_q_;
  DeviceBuffer<int4> d_leaves_;  ///< (row0, nRows, col0, nCols) per leaf
  DeviceBuffer<int4> d_leafData_;  ///< (ku, fOffset, D offset, U offset) per leaf (offsets < 2^31 floats)
  DeviceBuffer<int2> d_items_;   ///< (leaf, strip) of launch 2
  DeviceBuffer<int2> d_batchItems_;  ///< (leaf, 64-row tile) of the batched leaf GEMM
  int nBatchItems_ = 0;
  DeviceBuffer<float> d_Xq_, d_FX_;  ///< batched scratch
  HssFlatGpuLaunch launchArgs(const float* d_w, float* d_out, const float* d_base);
};

}  // namespace fplay::gpu
