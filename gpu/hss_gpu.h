// hss_gpu.h — o = base + P·H·Q·w on a CUDA device (paper 3.3, eq. 2): HssGpu, a DeviceOperator (device_operator.h).
//
// CPU reference: core/hss_matvec.h (upSweep / downSweep) through core/hss_operator.h; tests/gpu/hss_gpu_test.cpp
// compares the two on random H (dense and banded bases, trees deeper than log2 T, one vertex, odd sizes) and random
// w. The launch plan is plain C++ (gpu/hss_gpu_plan.h) and is tested without a GPU (tests/core/hss_gpu_plan_test).
//
//   upSweep   (levels L..1, one or two launches per level: tiled dense nodes, banded nodes):
//             leaf g_k = V_kᵀ (Q w)(c_k);  inner g_p = V_pᵀ [g_a; g_b]
//   downSweep (levels 0..L-1, one or two launches per level):  [f_a; f_b] = U_p f_p + [B01 g_b; B10 g_a]  (U_root f = 0)
//   leaves    (one or two launches):  o(P r_k) = base(P r_k) + D_k (Q w)(c_k) + U_k f_k
// Work decomposition (paper 3.3: nodes of a level are independent): a node with dense generators is cut into
// tiles — down-sweep / leaves: 32-row strips of its output, the block's HssGpuOptions::tileWarps warps splitting
// the columns (a warp reads 32 consecutive floats of a column-major generator: coalesced); up-sweep: tileWarps
// output columns per block, one warp each — so the few large nodes near the root still spread over many SMs. A
// banded basis G = H_1···H_n [I; 0] (core/banded_householder.h) is applied by one block per node in shared memory,
// one reflector after the other (n dependent steps: the paper's memory-versus-speed trade-off), unless
// HssGpuOptions::expandBanded uploads its dense G. Q is applied by gathering w through q in the leaf kernels, P by
// scattering the leaves' rows through p.
//
// The ~2L + 1 launches of one product are captured once into a CUDA graph per (w, out, base) pointer triple and
// replayed (launch gaps of ~2-4 us per kernel would otherwise dominate a ~30 us product); HssGpuOptions::graphCache
// triples are kept.
//
// Memory: the arena (HssMatrix::storageBytes() minus p, q; plus the dense G of expanded bases) + node table + work
// items + p, q + the g and f buffers; uploaded once.
#pragma once
#include <cuda_runtime.h>

#include <cstddef>
#include <memory>
#include <string>

#include "core/hss_matrix.h"
#include "gpu/device_operator.h"
#include "gpu/hss_gpu_plan.h"

namespace fplay::gpu {

/// Uploads an HssMatrix once; apply() runs the sweeps on the device. Not thread-safe (one stream, its graphs).
class HssGpu final : public DeviceOperator {
 public:
  /// Throws InvalidInput (H.validate(), bad options, a banded node beyond the device's shared memory) or
  /// std::runtime_error (CUDA failure, naming the call). The plan is logged by describe().
  explicit HssGpu(const core::HssMatrix& H, const HssGpuOptions& options = HssGpuOptions());
  ~HssGpu() override;
  HssGpu(const HssGpu&) = delete;
  HssGpu& operator=(const HssGpu&) = delete;

  int nRows() const override;               ///< 3V
  int nCols() const override;               ///< T
  bool banded() const;                      ///< any banded basis (as stored in H, also when expanded)
  std::size_t deviceBytes() const override; ///< device memory held (arena + tables + sweep buffers)
  const HssGpuOptions& options() const;
  const HssGpuPlan& plan() const;
  /// "hss (banded bases) on the device: <options>; <plan>".
  std::string describe() const override;
  cudaStream_t stream() const override;

  /// out = base + P·H·Q·w, all device pointers (see DeviceOperator). Replays a cached CUDA graph when the pointers
  /// match an earlier call (options().graphCache > 0).
  void apply(const float* d_w, float* d_out, const float* d_base = nullptr) override;
  /// The launches of apply() without the graph (see DeviceOperator::enqueue).
  void enqueue(const float* d_w, float* d_out, const float* d_base) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fplay::gpu
