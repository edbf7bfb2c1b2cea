// hss_flat_gpu.cu — the two launches of the flat HSS product (gpu/hss_flat_gpu.h; CPU reference core::flatMatvec).
#include "gpu/hss_flat_gpu.h"

#include <algorithm>
#include <vector>

#include "core/error.h"
#include "gpu/cuda_check.h"

namespace fplay::gpu {

namespace {

constexpr int kStrip = 32, kWarps = 8, kThreads = kStrip * kWarps;

/// This warp's share of Σ_{c in [c0, c1)} M(r, c) x(c), columns c0 + warp, c0 + warp + 8, ...; x(c) = xs[c - xOff].
__device__ __forceinline__ float stripDot(const float* __restrict__ M, long long ld, int r, int c0, int c1,
                                          const float* x, int xOff, int warp) {
  float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
  int c = c0 + warp;
  for (; c + 3 * kWarps < c1; c += 4 * kWarps) {
    const float m0 = __ldg(M + r + static_cast<long long>(c) * ld);
    const float m1 = __ldg(M + r + static_cast<long long>(c + kWarps) * ld);
    const float m2 = __ldg(M + r + static_cast<long long>(c + 2 * kWarps) * ld);
    const float m3 = __ldg(M + r + static_cast<long long>(c + 3 * kWarps) * ld);
    a0 = fmaf(m0, x[c - xOff], a0);
    a1 = fmaf(m1, x[c + kWarps - xOff], a1);
    a2 = fmaf(m2, x[c + 2 * kWarps - xOff], a2);
    a3 = fmaf(m3, x[c + 3 * kWarps - xOff], a3);
  }
  for (; c < c1; c += kWarps) a0 = fmaf(__ldg(M + r + static_cast<long long>(c) * ld), x[c - xOff], a0);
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
__global__ void couplingKernel(const float* __restrict__ F, int fRows, int nCols, int chunkCols,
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
__global__ void leafKernel(const int2* __restrict__ items, const int4* __restrict__ leaves,
                           const int4* __restrict__ leafData, const float* __restrict__ arena,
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
  d_arena_ = upload(Hf.arena);
  d_F_ = uploadBuffer(Hf.F.data(), static_cast<std::size_t>(Hf.F.size()));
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
  return "flat HSS, " + std::to_string(fRows_) + " coupling rows, " + std::to_string(chunks_) + " column chunks of " +
         std::to_string(chunkCols_) + ", " + std::to_string(nItems_) + " leaf strips";
}

void HssFlatGpu::apply(const float* d_w, float* d_out, const float* d_base) {
  if (fRows_ > 0 && nCols_ > 0) {
    const dim3 grid((fRows_ + kStrip - 1) / kStrip, chunks_);
    couplingKernel<<<grid, kThreads, chunkCols_ * sizeof(float), stream_>>>(d_F_.data(), fRows_, nCols_, chunkCols_,
                                                                           d_w, d_q_.data(), d_fPart_.data());
    FPLAY_CUDA_CHECK_LAUNCH();
  }
  if (nItems_ > 0) {
    leafKernel<<<nItems_, kThreads, maxLeafShared_ * sizeof(float), stream_>>>(
        d_items_.data(), d_leaves_.data(), d_leafData_.data(), d_arena_.data(), d_fPart_.data(), fRows_,
        fRows_ > 0 ? chunks_ : 0, d_w, d_q_.data(), d_p_.data(), d_base, d_out);
    FPLAY_CUDA_CHECK_LAUNCH();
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
