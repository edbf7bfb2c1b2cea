// row_dot.cuh — Σ_c M(r, c) x(c) for one row of a column-major matrix against a vector in shared memory: the one
// row-dot loop of DenseGpu's kernel (dense_gpu.cu), the banded HSS kernels' dense parts (hss_gpu.cu) and the flat
// HSS kernels' warp-strided strips (hss_flat_gpu.cu). M is stored as float, __half or __nv_bfloat16 (loadValue);
// the sum is fp32. Device code only.
//
//   rowDot<kInFlight, kSums>(M, ld, r, c0, c1, step, x, xOff) = Σ_{c = c0, c0 + step, … < c1} M[r + c·ld] · x[c − xOff]
//
// kInFlight independent loads per iteration; load u goes into partial sum u % kSums; the tail (fewer than
// kInFlight columns left) into partial 0; the partials are added pairwise ((s0 + s1) + (s2 + s3) for four).
#pragma once
#include <cuda_bf16.h>
#include <cuda_fp16.h>
#include <cuda_runtime.h>

namespace fplay::gpu {

/// A stored matrix value as float (read through the read-only cache).
__device__ __forceinline__ float loadValue(const float* p) { return __ldg(p); }
__device__ __forceinline__ float loadValue(const __half* p) { return __half2float(__ldg(p)); }
__device__ __forceinline__ float loadValue(const __nv_bfloat16* p) { return __bfloat162float(__ldg(p)); }

template <int kInFlight, int kSums, class S>
__device__ __forceinline__ float rowDot(const S* __restrict__ M, long long ld, int r, int c0, int c1, int step,
                                        const float* x, int xOff) {
  static_assert(kInFlight % kSums == 0 && (kSums & (kSums - 1)) == 0,
                "rowDot: kSums a power of two dividing kInFlight");
  float s[kSums];
#pragma unroll
  for (int i = 0; i < kSums; ++i) s[i] = 0.0f;
  int c = c0;
  for (; c + (kInFlight - 1) * step < c1; c += kInFlight * step) {
    float t[kInFlight];
#pragma unroll
    for (int u = 0; u < kInFlight; ++u) t[u] = loadValue(M + r + static_cast<long long>(c + u * step) * ld);
#pragma unroll
    for (int u = 0; u < kInFlight; ++u) s[u % kSums] = fmaf(t[u], x[c + u * step - xOff], s[u % kSums]);
  }
  for (; c < c1; c += step) s[0] = fmaf(loadValue(M + r + static_cast<long long>(c) * ld), x[c - xOff], s[0]);
#pragma unroll
  for (int h = 1; h < kSums; h *= 2)
#pragma unroll
    for (int i = 0; i < kSums; i += 2 * h) s[i] += s[i + h];
  return s[0];
}

/// One thread's whole row, 8 loads in flight, two partial sums: Σ_{c < n} M[r + c·ld] x[c] (dense and HSS kernels).
template <class S>
__device__ __forceinline__ float rowDot(const S* __restrict__ M, long long ld, int r, int n, const float* x) {
  return rowDot<8, 2>(M, ld, r, 0, n, 1, x, 0);
}

}  // namespace fplay::gpu
