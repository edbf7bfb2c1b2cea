// hss_gpu.h — o = base + P·H·Q·w on a CUDA device (paper 3.3, eq. 2), and the dense baseline o = base + B·w.
//
// CPU reference: core/hss_matvec.h (upSweep / downSweep) through core/hss_operator.h; tests/gpu/hss_gpu_test.cpp
// compares the two on random H (dense and banded bases, trees deeper than log2 T) and random w.
//
//   upSweep   (levels L..1, one or two launches per level: tiled dense nodes, banded nodes):
//             leaf g_k = V_kᵀ (Q w)(c_k);  inner g_p = V_pᵀ [g_a; g_b]
//   downSweep (levels 0..L-1, one launch per level):  [f_a; f_b] = U_p f_p + [B01 g_b; B10 g_a]   (U_root f = 0)
//   leaves    (one launch):  o(P r_k) = base(P r_k) + D_k (Q w)(c_k) + U_k f_k
// Work decomposition (paper 3.3: nodes of a level are independent): a node with dense generators is cut into
// tiles — down-sweep / leaves: 32-row strips of its output, the block's 8 warps splitting the columns (a warp reads
// 32 consecutive floats of a column-major generator: coalesced); up-sweep: 8 output columns per block, one warp
// each — so the few large nodes near the root still spread over many SMs. A banded basis G = H_1···H_n [I; 0]
// (core/banded_householder.h) is applied by one block per node in shared memory, one reflector after the other
// (n dependent steps: the paper's memory-versus-speed trade-off), unless expandBanded uploads its dense G.
// Q is applied by gathering w through q in the leaf kernels, P by scattering the leaves' rows through p.
//
// The ~2L + 1 launches of one product are captured once into a CUDA graph per (w, out, base) pointer triple and
// replayed (launch gaps of ~2-4 us per kernel would otherwise dominate a ~30 us product).
//
// Memory: the arena (HssMatrix::storageBytes() minus p, q) + node tables + g and f buffers; one upload.
#pragma once
#include <cuda_runtime.h>

#include <cstddef>
#include <memory>
#include <string>

#include "core/hss_matrix.h"

namespace fplay::gpu {

/// Uploads an HssMatrix once; apply() runs the sweeps on the device. Not thread-safe (one stream, one graph).
class HssGpu {
 public:
  /// Throws std::runtime_error (CUDA failure, naming the call) or InvalidInput (H.validate()). expandBanded: upload
  /// every banded basis as its dense m x n G instead (same product; the device holds the unbanded size, and the
  /// sweeps skip the sequential reflector chains — the banded form is for the file and host memory).
  explicit HssGpu(const core::HssMatrix& H, bool expandBanded = false);
  ~HssGpu();
  HssGpu(const HssGpu&) = delete;
  HssGpu& operator=(const HssGpu&) = delete;

  int nRows() const;           ///< 3V
  int nCols() const;           ///< T
  bool banded() const;         ///< any banded basis (as stored in H, also when expanded)
  std::size_t deviceBytes() const;  ///< device memory held (arena + tables + sweep buffers)

  /// out = base + P·H·Q·w, all device pointers (w: T floats, out and base: 3V floats, base may be null = 0; out
  /// must not alias w or base). Enqueued on stream(); returns before completion. Replays a cached CUDA graph when
  /// the pointers match an earlier call.
  void apply(const float* dW, float* dOut, const float* dBase = nullptr);
  /// Same, from host w into host out (copies, runs, synchronizes). For tests and tools.
  void applyHost(const float* w, float* out, const float* base = nullptr);

  cudaStream_t stream() const;
  void synchronize() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Dense baseline out = base + B·w on the device: one thread per row, column-major B read coalesced, w in shared
/// memory (fplay_bench_gpu_matvec also times cuBLAS SGEMV; this kernel measured a little faster on an H100, and it
/// keeps cuBLAS's ~0.5 GB of libraries out of the player). B: 3V x T column-major (host), uploaded once. Throws
/// std::invalid_argument for negative sizes, std::runtime_error for CUDA failures.
class DenseGpu {
 public:
  DenseGpu(const float* B, int rows, int cols);
  ~DenseGpu();
  DenseGpu(const DenseGpu&) = delete;
  DenseGpu& operator=(const DenseGpu&) = delete;
  int nRows() const;
  int nCols() const;
  void apply(const float* dW, float* dOut, const float* dBase = nullptr);
  void applyHost(const float* w, float* out, const float* base = nullptr);
  cudaStream_t stream() const;
  void synchronize() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::gpu
