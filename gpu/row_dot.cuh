// row_dot.cuh — Σ_c M(r, c) x[c] for one row of a column-major matrix against a vector in shared memory, with 8
// independent loads in flight: the inner loop of DenseGpu's kernel (dense_gpu.cu) and of the banded HSS kernels'
// dense parts (hss_gpu.cu). Device code only.
#pragma once
#include <cuda_runtime.h>

namespace fplay::gpu {

/// Σ_c M[r + c·ld] x[c] for c < n (x in shared memory): unrolled so 8 independent loads are in flight.
__device__ __forceinline__ float rowDot(const float* __restrict__ M, long long ld, int r, int n, const float* x) {
  float a0 = 0.0f, a1 = 0.0f;
  int c = 0;
  for (; c + 8 <= n; c += 8) {
    float t[8];
#pragma unroll
    for (int u = 0; u < 8; ++u) t[u] = __ldg(M + r + (c + u) * ld);
#pragma unroll
    for (int u = 0; u < 8; u += 2) {
      a0 = fmaf(t[u], x[c + u], a0);
      a1 = fmaf(t[u + 1], x[c + u + 1], a1);
    }
  }
  for (; c < n; ++c) a0 = fmaf(__ldg(M + r + c * ld), x[c], a0);
  return a0 + a1;
}

}  // namespace fplay::gpu
