// frame_gpu.cu — jaw LBS, area-weighted vertex normals and the error heatmap on the device (formulas in
// gpu/frame_gpu.h; CPU references core::applyJawLbs, core::vertexNormals, core::vertexDistances). Arithmetic uses __fmul_rn / __fadd_rn / __fsub_rn in the CPU's operation
// order so that no FMA contraction changes the rounding.
#include "gpu/cuda_check.h"
#include "gpu/frame_gpu_kernels.h"

namespace fplay::gpu {

namespace {

struct Vec3 {
  float x, y, z;
};
__device__ inline Vec3 load3(const float* a, int i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
__device__ inline void store3(float* a, int i, Vec3 v) {
  a[3 * i] = v.x;
  a[3 * i + 1] = v.y;
  a[3 * i + 2] = v.z;
}
__device__ inline Vec3 sub(Vec3 a, Vec3 b) { return {__fsub_rn(a.x, b.x), __fsub_rn(a.y, b.y), __fsub_rn(a.z, b.z)}; }
__device__ inline Vec3 add(Vec3 a, Vec3 b) { return {__fadd_rn(a.x, b.x), __fadd_rn(a.y, b.y), __fadd_rn(a.z, b.z)}; }
// Eigen's cross(): (u.y v.z − u.z v.y, u.z v.x − u.x v.z, u.x v.y − u.y v.x)
__device__ inline Vec3 cross(Vec3 u, Vec3 v) {
  return {__fsub_rn(__fmul_rn(u.y, v.z), __fmul_rn(u.z, v.y)), __fsub_rn(__fmul_rn(u.z, v.x), __fmul_rn(u.x, v.z)),
          __fsub_rn(__fmul_rn(u.x, v.y), __fmul_rn(u.y, v.x))};
}
// (L p)_i = (L_i0 p_0 + L_i1 p_1) + L_i2 p_2, Eigen's order for a fixed 3x3 product
__device__ inline float row(const float* L, Vec3 p) {
  return __fadd_rn(__fadd_rn(__fmul_rn(L[0], p.x), __fmul_rn(L[1], p.y)), __fmul_rn(L[2], p.z));
}

__global__ void jawLbsKernel(const float* __restrict__ p, const float* __restrict__ s,
                             const core::JawAffineF* __restrict__ d_T, core::JawAffineF byValue, float* o, int V) {
  const int v = blockIdx.x * blockDim.x + threadIdx.x;
  if (v >= V) return;
  const core::JawAffineF& T = d_T ? *d_T : byValue;
  const Vec3 pv = load3(p, v);
  const float sv = T.identity ? 0.0f : s[v];
  if (sv == 0.0f) {  // the CPU leaves such vertices untouched (and all of them when T = I)
    if (o != p) store3(o, v, pv);
    return;
  }
  // p' = p + s (T p − p), T p = L p + t
  const Vec3 tp = {__fadd_rn(row(T.L, pv), T.t[0]), __fadd_rn(row(T.L + 3, pv), T.t[1]),
                   __fadd_rn(row(T.L + 6, pv), T.t[2])};
  const Vec3 dv = sub(tp, pv);
  store3(o, v, add(pv, Vec3{__fmul_rn(sv, dv.x), __fmul_rn(sv, dv.y), __fmul_rn(sv, dv.z)}));
}

__global__ void faceNormalsKernel(const float* __restrict__ o, const int* __restrict__ tris, int F,
                                  float* __restrict__ m) {
  const int f = blockIdx.x * blockDim.x + threadIdx.x;
  if (f >= F) return;
  const Vec3 pa = load3(o, tris[3 * f]), pb = load3(o, tris[3 * f + 1]), pc = load3(o, tris[3 * f + 2]);
  store3(m, f, cross(sub(pb, pa), sub(pc, pa)));  // length = 2·area: the sum weights by area
}

__global__ void vertexNormalsKernel(const float* __restrict__ m, const int* __restrict__ offsets,
                                    const int* __restrict__ faces, int V, float* __restrict__ N) {
  const int v = blockIdx.x * blockDim.x + threadIdx.x;
  if (v >= V) return;
  Vec3 n = {0.0f, 0.0f, 0.0f};
  for (int i = offsets[v], e = offsets[v + 1]; i < e; ++i) n = add(n, load3(m, faces[i]));
  // Eigen's norm(): sqrt((x² + y²) + z²); N /= len component-wise
  const float len = __fsqrt_rn(__fadd_rn(__fadd_rn(__fmul_rn(n.x, n.x), __fmul_rn(n.y, n.y)), __fmul_rn(n.z, n.z)));
  if (isfinite(len) && len > 0.0f)
    store3(N, v, Vec3{__fdiv_rn(n.x, len), __fdiv_rn(n.y, len), __fdiv_rn(n.z, len)});
  else
    store3(N, v, Vec3{0.0f, 0.0f, 1.0f});
}

// e_v = ‖o_v − r_v‖₂; Eigen 3.4 sums a fixed 3-vector as x² + (y² + z²) (core::vertexDistances' rowwise().norm())
__global__ void vertexDistancesKernel(const float* __restrict__ o, const float* __restrict__ r, int V,
                                      float* __restrict__ e) {
  const int v = blockIdx.x * blockDim.x + threadIdx.x;
  if (v >= V) return;
  const Vec3 d = sub(load3(o, v), load3(r, v));
  e[v] = __fsqrt_rn(__fadd_rn(__fmul_rn(d.x, d.x), __fadd_rn(__fmul_rn(d.y, d.y), __fmul_rn(d.z, d.z))));
}

constexpr int kMaxThreads = 1024;  // maxValueKernel's one block

// One block: each thread takes the max over a strided slice, then a shared-memory tree halves the block. max is
// exact, so the result does not depend on the order; fmaxf drops NaN like the CPU's `e > max` test.
__global__ void maxValueKernel(const float* __restrict__ a, int n, float* __restrict__ out) {
  __shared__ float s[kMaxThreads];
  float m = 0.0f;
  for (int i = threadIdx.x; i < n; i += blockDim.x) m = fmaxf(m, a[i]);
  s[threadIdx.x] = m;
  __syncthreads();
  for (int half = blockDim.x / 2; half > 0; half /= 2) {
    if (threadIdx.x < half) s[threadIdx.x] = fmaxf(s[threadIdx.x], s[threadIdx.x + half]);
    __syncthreads();
  }
  if (threadIdx.x == 0) *out = s[0];
}

int blocksFor(int n, int blockSize) { return (n + blockSize - 1) / blockSize; }

}  // namespace

namespace kernels {

void jawLbs(const float* p, const float* s, const core::JawAffineF* d_T, const core::JawAffineF& T, float* o, int V,
            int blockSize, cudaStream_t stream) {
  if (V <= 0) return;
  jawLbsKernel<<<blocksFor(V, blockSize), blockSize, 0, stream>>>(p, s, d_T, T, o, V);
  FPLAY_CUDA_CHECK_LAUNCH();
}

void faceNormals(const float* o, const int* tris, int F, float* m, int blockSize, cudaStream_t stream) {
  if (F <= 0) return;
  faceNormalsKernel<<<blocksFor(F, blockSize), blockSize, 0, stream>>>(o, tris, F, m);
  FPLAY_CUDA_CHECK_LAUNCH();
}

void vertexNormals(const float* m, const int* offsets, const int* faces, int V, float* N, int blockSize,
                   cudaStream_t stream) {
  if (V <= 0) return;
  vertexNormalsKernel<<<blocksFor(V, blockSize), blockSize, 0, stream>>>(m, offsets, faces, V, N);
  FPLAY_CUDA_CHECK_LAUNCH();
}

void vertexDistances(const float* o, const float* r, int V, float* e, int blockSize, cudaStream_t stream) {
  if (V <= 0) return;
  vertexDistancesKernel<<<blocksFor(V, blockSize), blockSize, 0, stream>>>(o, r, V, e);
  FPLAY_CUDA_CHECK_LAUNCH();
}

void maxValue(const float* a, int n, float* out, cudaStream_t stream) {
  maxValueKernel<<<1, kMaxThreads, 0, stream>>>(a, n < 0 ? 0 : n, out);  // n = 0 still writes *out = 0
  FPLAY_CUDA_CHECK_LAUNCH();
}

}  // namespace kernels

}  // namespace fplay::gpu
