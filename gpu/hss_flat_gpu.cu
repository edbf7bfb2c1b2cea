// hss_flat_gpu.cu — the two launches of the flat HSS product (gpu/hss_flat_gpu.h; CPU reference core::flatMatvec).
#include "gpu/hss_flat_gpu.h"

#include <cuda_bf16.h>
#include <cuda_fp16.h>

#include <algorithm>
#include <vector>

#include "core/error.h"
#include "gpu/cuda_check.h"

namespace fplay::gpu {

namespace {

constexpr int kStrip = 32, kWarps = 8, kThreads = kStrip * kWarps;

/// A stored generator value as float (fp32, fp16 or bf16 storage; fp32 accumulation everywhere).
__device__ __forceinline__ float loadF(const float* p) { return __ldg(p); }
__device__ __forceinline__ float loadF(const __half* p) { return __half2float(__ldg(p)); }
__device__ __forceinline__ float loadF(const __nv_bfloat16* p) { return __bfloat162float(__ldg(p)); }

/// This warp's share of Σ_{c in [c0, c1)} M(r, c) x(c), columns c0 + warp, c0 + warp + 8, ...; x(c) = xs[c - xOff].
template <class S>
__device__ __forceinline__ float stripDot(const S* __restrict__ M, long long ld, int r, int c0, int c1,
                                          const float* x, int xOff, int warp) {
  float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
  int c = c0 + warp;
  for (; c + 3 * kWarps < c1; c += 4 * kWarps) {
    const float m0 = loadF(M + r + static_cast<long long>(c) * ld);
    const float m1 = loadF(M + r + static_cast<long long>(c + kWarps) * ld);
    const float m2 = loadF(M + r + static_cast<long long>(c + 2 * kWarps) * ld);
    const float m3 = loadF(M + r + static_cast<long long>(c + 3 * kWarps) * ld);
    a0 = fmaf(m0, x[c - xOff], a0);
    a1 = fmaf(m1, x[c + kWarps - xOff], a1);
    a2 = fmaf(m2, x[c + 2 * kWarps - xOff], a2);
    a3 = fmaf(m3, x[c + 3 * kWarps - xOff], a3);
  }
  for (; c < c1; c += kWarps) a0 = fmaf(loadF(M + r + static_cast<long long>(c) * ld), x[c - xOff], a0);
  return (a0 + a1) + (a2 + a3);
}

/// Sum over the 8 warps of this lane's partial; valid in warp 0.
__device__ __forceinline__ float warpsReduce(float acc, float (*part)[kStrip]) {
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  part[warp][lane] = acc;
  __syncthreads();
  float s = 0.0f;
  if (warp == 0)
#pragma unroll
    for (int k = 0; k < kWarps; ++k) s += part[k][lane];
  return s;
}

/// Launch 1: block (strip, chunk) writes f_part[chunk][32·strip + lane] = F(r, chunk) · (Q w)(chunk).
/// Dynamic shared: chunkCols floats of (Q w).
template <class S>
__global__ void couplingKernel(const S* __restrict__ F, int fRows, int nCols, int chunkCols,
                               const float* __restrict__ w, const int* __restrict__ q, float* __restrict__ fPart) {
  extern __shared__ float xs[];
  __shared__ float part[kWarps][kStrip];
  const int c0 = blockIdx.y * chunkCols, c1 = min(nCols, c0 + chunkCols);
  for (int c = c0 + threadIdx.x; c < c1; c += blockDim.x) xs[c - c0] = __ldg(w + q[c]);
  __syncthreads();
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int r = blockIdx.x * kStrip + lane;
  const float acc = r < fRows ? stripDot(F, fRows, r, c0, c1, xs, c0, warp) : 0.0f;
  const float s = warpsReduce(acc, part);
  if (warp == 0 && r < fRows) fPart[static_cast<long long>(blockIdx.y) * fRows + r] = s;
}

/// Launch 2: block (leaf, strip): out(P r) = base(P r) + D_k (Q w)(c_k) + U_k f_k for the strip's rows.
/// Dynamic shared: nCols_k + ku_k floats ((Q w)(c_k), then f_k summed over the chunks).
template <class S>
__global__ void leafKernel(const int2* __restrict__ items, const int4* __restrict__ leaves,
                           const int4* __restrict__ leafData, const S* __restrict__ arena,
                           const float* __restrict__ fPart, int fRows, int chunks, const float* __restrict__ w,
                           const int* __restrict__ q, const int* __restrict__ p, const float* __restrict__ base,
                           float* __restrict__ out) {
  extern __shared__ float sh[];
  __shared__ float part[kWarps][kStrip];
  const int2 it = items[blockIdx.x];
  const int4 L = leaves[it.x];     // row0, nRows, col0, nCols
  const int4 Ld = leafData[it.x];  // ku, fOffset, D, U
  float* xk = sh;                  // nCols
  float* fk = sh + L.w;            // ku
  for (int c = threadIdx.x; c < L.w; c += blockDim.x) xk[c] = __ldg(w + q[L.z + c]);
  for (int i = threadIdx.x; i < Ld.x; i += blockDim.x) {
    float s = 0.0f;
    for (int c = 0; c < chunks; ++c) s += fPart[static_cast<long long>(c) * fRows + Ld.y + i];
    fk[i] = s;
  }
  __syncthreads();
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int m = L.y, r = it.y * kStrip + lane;
  float acc = 0.0f;
  if (r < m) {
    acc = stripDot(arena + Ld.z, m, r, 0, L.w, xk, 0, warp);
    acc += stripDot(arena + Ld.w, m, r, 0, Ld.x, fk, 0, warp);
  }
  const float s = warpsReduce(acc, part);
  if (warp == 0 && r < m) {
    const long long o = 3LL * p[L.x / 3 + r / 3] + r % 3;
    out[o] = base ? base[o] + s : s;
  }
}

template <class T>
DeviceBuffer<T> upload(const std::vector<T>& v) {
  return uploadBuffer(v.data(), v.size());
}

/// n floats converted to the storage type S (round to nearest), uploaded as raw bytes.
template <class S>
DeviceBuffer<unsigned char> uploadAs(const float* v, std::size_t n) {
  std::vector<S> h(n);
  for (std::size_t i = 0; i < n; ++i) h[i] = static_cast<S>(v[i]);
  return uploadBuffer(reinterpret_cast<const unsigned char*>(h.data()), n * sizeof(S));
}

DeviceBuffer<unsigned char> uploadPrecision(const float* v, std::size_t n, HssFlatGpuOptions::Precision prec) {
  switch (prec) {
    case HssFlatGpuOptions::Precision::Fp16: return uploadAs<__half>(v, n);
    case HssFlatGpuOptions::Precision::Bf16: return uploadAs<__nv_bfloat16>(v, n);
    case HssFlatGpuOptions::Precision::Fp32: break;
  }
  return uploadBuffer(reinterpret_cast<const unsigned char*>(v), n * sizeof(float));
}

template <class S>
void launchFlat(const HssFlatGpuLaunch& l, cudaStream_t stream) {
  if (l.fRows > 0 && l.nCols > 0) {
    const dim3 grid((l.fRows + kStrip - 1) / kStrip, l.chunks);
    couplingKernel<S><<<grid, kThreads, l.chunkCols * sizeof(float), stream>>>(
        static_cast<const S*>(l.F), l.fRows, l.nCols, l.chunkCols, l.w, l.q, l.fPart);
    FPLAY_CUDA_CHECK_LAUNCH();
  }
  if (l.nItems > 0) {
    leafKernel<S><<<l.nItems, kThreads, l.leafShared * sizeof(float), stream>>>(
        l.items, l.leaves, l.leafData, static_cast<const S*>(l.arena), l.fPart, l.fRows, l.fRows > 0 ? l.chunks : 0,
        l.w, l.q, l.p, l.base, l.out);
    FPLAY_CUDA_CHECK_LAUNCH();
  }
}

}  // namespace

HssFlatGpu::HssFlatGpu(const core::HssFlat& Hf, const HssFlatGpuOptions& options)
    : nRows_(Hf.nRows), nCols_(Hf.nCols), fRows_(Hf.fRows) {
  if (options.chunks < 0)
    throw InvalidInput("HssFlatGpuOptions.chunks: expected >= 0 (0 = auto), got " + std::to_string(options.chunks));
  if (Hf.arena.size() >= (std::size_t(1) << 31) || static_cast<std::size_t>(Hf.F.size()) >= (std::size_t(1) << 31))
    throw InvalidInput("HssFlatGpu: expected an arena and F below 2^31 floats, got " + std::to_string(Hf.arena.size()) +
                       " and " + std::to_string(Hf.F.size()));
  if (static_cast<int>(Hf.p.size()) * 3 != nRows_ || static_cast<int>(Hf.q.size()) != nCols_)
    throw InvalidInput("HssFlatGpu: p / q: expected " + std::to_string(nRows_ / 3) + " / " + std::to_string(nCols_) +
                       " entries, got " + std::to_string(Hf.p.size()) + " / " + std::to_string(Hf.q.size()));
  int device = 0, sms = 1;
  FPLAY_CUDA_CHECK(cudaGetDevice(&device));
  FPLAY_CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
  const int strips = std::max(1, (fRows_ + kStrip - 1) / kStrip);
  chunks_ = options.chunks ? options.chunks : std::max(1, std::min(std::max(nCols_, 1) / 16, (4 * sms + strips - 1) / strips));
  chunks_ = std::max(1, std::min(chunks_, std::max(nCols_, 1)));
  chunkCols_ = (nCols_ + chunks_ - 1) / std::max(chunks_, 1);
  chunks_ = nCols_ ? (nCols_ + chunkCols_ - 1) / chunkCols_ : 1;

  std::vector<int4> leaves, leafData;
  std::vector<int2> items;
  for (int i = 0; i < static_cast<int>(Hf.leaves.size()); ++i) {
    const core::HssFlatLeaf& L = Hf.leaves[i];
    leaves.push_back(make_int4(L.row0, L.nRows, L.col0, L.nCols));
    leafData.push_back(make_int4(L.ku, L.fOffset, static_cast<int>(L.D), static_cast<int>(L.U)));
    for (int s = 0; s * kStrip < L.nRows; ++s) items.push_back(make_int2(i, s));
    maxLeafShared_ = std::max(maxLeafShared_, L.nCols + L.ku);
  }
  nItems_ = static_cast<int>(items.size());
  precision_ = options.precision;
  d_arena_ = uploadPrecision(Hf.arena.data(), Hf.arena.size(), precision_);
  d_F_ = uploadPrecision(Hf.F.data(), static_cast<std::size_t>(Hf.F.size()), precision_);
  d_fPart_ = DeviceBuffer<float>(static_cast<std::size_t>(std::max(fRows_, 1)) * chunks_);
  d_p_ = upload(Hf.p);
  d_q_ = upload(Hf.q);
  d_leaves_ = upload(leaves);
  d_leafData_ = upload(leafData);
  d_items_ = upload(items);
  FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
}

HssFlatGpu::~HssFlatGpu() {
  if (stream_) cudaStreamDestroy(stream_);
}

std::size_t HssFlatGpu::deviceBytes() const {
  return d_arena_.bytes() + d_F_.bytes() + d_fPart_.bytes() + d_p_.bytes() + d_q_.bytes() + d_leaves_.bytes() +
         d_leafData_.bytes() + d_items_.bytes();
}

std::string HssFlatGpu::describe() const {
  return "flat HSS (" + std::string(HssFlatGpuOptions::precisionName(precision_)) + "), " + std::to_string(fRows_) + " coupling rows, " + std::to_string(chunks_) + " column chunks of " +
         std::to_string(chunkCols_) + ", " + std::to_string(nItems_) + " leaf strips";
}

void HssFlatGpu::apply(const float* d_w, float* d_out, const float* d_base) {
  HssFlatGpuLaunch l;
  l.F = d_F_.data();
  l.arena = d_arena_.data();
  l.fRows = fRows_;
  l.nCols = nCols_;
  l.chunks = chunks_;
  l.chunkCols = chunkCols_;
  l.nItems = nItems_;
  l.leafShared = maxLeafShared_;
  l.items = d_items_.data();
  l.leaves = d_leaves_.data();
  l.leafData = d_leafData_.data();
  l.fPart = d_fPart_.data();
  l.w = d_w;
  l.q = d_q_.data();
  l.p = d_p_.data();
  l.base = d_base;
  l.out = d_out;
  switch (precision_) {
    case HssFlatGpuOptions::Precision::Fp32: launchFlat<float>(l, stream_); break;
    case HssFlatGpuOptions::Precision::Fp16: launchFlat<__half>(l, stream_); break;
    case HssFlatGpuOptions::Precision::Bf16: launchFlat<__nv_bfloat16>(l, stream_); break;
  }
}

void HssFlatGpu::applyHost(const float* w, float* out, const float* base) {
  DeviceBuffer<float> d_w = uploadBuffer(w, static_cast<std::size_t>(nCols_));
  DeviceBuffer<float> d_out(static_cast<std::size_t>(nRows_));
  DeviceBuffer<float> d_base;
  if (base) d_base = uploadBuffer(base, static_cast<std::size_t>(nRows_));
  apply(d_w.data(), d_out.data(), base ? d_base.data() : nullptr);
  FPLAY_CUDA_CHECK(cudaMemcpyAsync(out, d_out.data(), d_out.bytes(), cudaMemcpyDeviceToHost, stream_));
  synchronize();
}

void HssFlatGpu::synchronize() const { FPLAY_CUDA_CHECK(cudaStreamSynchronize(stream_)); }

}  // namespace fplay::gpu
