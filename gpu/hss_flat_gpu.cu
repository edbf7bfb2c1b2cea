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


// [SECTION] batched product (crowds): k weight vectors at once, as register-tiled GEMMs
//   Xq(j, c)  = W(q[j], c)                                   gather, T x k row-major
//   FX        = F · Xq                                       fRows x k row-major
//   Out(P r, c) = Base(P r, c) + [D_k | U_k] · [Xq(c_k, :); FX(f_k, :)]   per leaf, column-major 3V x k output
// Tiles of 64 rows x 64 vectors, inner steps of 16; 256 threads, 4 x 4 outputs each (fp32 accumulation).
constexpr int kBM = 64, kBN = 64, kBK = 16, kGemmThreads = 256;

__global__ void gatherRowsKernel(const float* __restrict__ W, int T, int k, const int* __restrict__ q,
                                 float* __restrict__ Xq) {
  const long long i = blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x;
  if (i >= static_cast<long long>(T) * k) return;
  const int j = static_cast<int>(i / k), c = static_cast<int>(i % k);
  Xq[i] = W[q[j] + static_cast<long long>(c) * T];
}

/// One 64 x 64 tile of C = A1 · B1 + A2 · B2 (A column-major m x n1 / m x n2 with leading dimension m; B row-major
/// n x k with leading dimension k), rows row0.., vectors c0..; the result goes to `store(r, c, value)`.
template <class S, class Store>
__device__ __forceinline__ void gemmTile(const S* __restrict__ A1, int n1, const float* __restrict__ B1,
                                         const S* __restrict__ A2, int n2, const float* __restrict__ B2, int m,
                                         int k, int row0, int c0, Store store) {
  __shared__ float As[kBK][kBM];
  __shared__ float Bs[kBK][kBN];
  const int tid = threadIdx.x, tx = tid % 16, ty = tid / 16;
  float acc[4][4] = {};
  const int n = n1 + n2;
  for (int k0 = 0; k0 < n; k0 += kBK) {
    for (int e = tid; e < kBK * kBM; e += kGemmThreads) {  // A tile: 16 columns of 64 consecutive rows
      const int kk = e / kBM, i = e % kBM, j = k0 + kk, r = row0 + i;
      float v = 0.0f;
      if (r < m && j < n) v = j < n1 ? loadF(A1 + r + static_cast<long long>(j) * m)
                                     : loadF(A2 + r + static_cast<long long>(j - n1) * m);
      As[kk][i] = v;
    }
    for (int e = tid; e < kBK * kBN; e += kGemmThreads) {  // B tile: 16 rows of 64 consecutive vectors
      const int kk = e / kBN, c = e % kBN, j = k0 + kk, cc = c0 + c;
      float v = 0.0f;
      if (cc < k && j < n) v = j < n1 ? B1[static_cast<long long>(j) * k + cc] : B2[static_cast<long long>(j - n1) * k + cc];
      Bs[kk][c] = v;
    }
    __syncthreads();
#pragma unroll
    for (int kk = 0; kk < kBK; ++kk) {
      float a[4], b[4];
#pragma unroll
      for (int u = 0; u < 4; ++u) {
        a[u] = As[kk][ty * 4 + u];
        b[u] = Bs[kk][tx * 4 + u];
      }
#pragma unroll
      for (int u = 0; u < 4; ++u)
#pragma unroll
        for (int v = 0; v < 4; ++v) acc[u][v] = fmaf(a[u], b[v], acc[u][v]);
    }
    __syncthreads();
  }
#pragma unroll
  for (int u = 0; u < 4; ++u)
#pragma unroll
    for (int v = 0; v < 4; ++v) {
      const int r = row0 + ty * 4 + u, c = c0 + tx * 4 + v;
      if (r < m && c < k) store(r, c, acc[u][v]);
    }
}

/// FX = F · Xq: blockIdx.x = 64-row tile of F, blockIdx.y = 64-vector tile.
template <class S>
__global__ void couplingBatchKernel(const S* __restrict__ F, int fRows, int T, const float* __restrict__ Xq, int k,
                                    float* __restrict__ FX) {
  gemmTile<S>(F, T, Xq, F, 0, Xq, fRows, k, blockIdx.x * kBM, blockIdx.y * kBN,
              [&](int r, int c, float v) { FX[static_cast<long long>(r) * k + c] = v; });
}

/// Leaves: blockIdx.x = (leaf, 64-row tile) item, blockIdx.y = 64-vector tile.
template <class S>
__global__ void leafBatchKernel(const int2* __restrict__ items, const int4* __restrict__ leaves,
                                const int4* __restrict__ leafData, const S* __restrict__ arena,
                                const float* __restrict__ Xq, const float* __restrict__ FX, int k, int nRows,
                                const int* __restrict__ p, const float* __restrict__ base, float* __restrict__ out) {
  const int2 it = items[blockIdx.x];
  const int4 L = leaves[it.x], Ld = leafData[it.x];  // (row0, nRows, col0, nCols), (ku, fOffset, D, U)
  gemmTile<S>(arena + Ld.z, L.w, Xq + static_cast<long long>(L.z) * k, arena + Ld.w, Ld.x,
              FX + static_cast<long long>(Ld.y) * k, L.y, k, it.y * kBM, blockIdx.y * kBN, [&](int r, int c, float v) {
                const long long row = 3LL * p[L.x / 3 + r / 3] + r % 3;  // base is one column, added to each
                out[row + static_cast<long long>(c) * nRows] = base ? base[row] + v : v;
              });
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
  std::vector<int2> items, batchItems;
  for (int i = 0; i < static_cast<int>(Hf.leaves.size()); ++i) {
    const core::HssFlatLeaf& L = Hf.leaves[i];
    leaves.push_back(make_int4(L.row0, L.nRows, L.col0, L.nCols));
    leafData.push_back(make_int4(L.ku, L.fOffset, static_cast<int>(L.D), static_cast<int>(L.U)));
    for (int s = 0; s * kStrip < L.nRows; ++s) items.push_back(make_int2(i, s));
    maxLeafShared_ = std::max(maxLeafShared_, L.nCols + L.ku);
    for (int s = 0; s * kBM < L.nRows; ++s) batchItems.push_back(make_int2(i, s));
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
  nBatchItems_ = static_cast<int>(batchItems.size());
  d_batchItems_ = upload(batchItems);
  FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
}

HssFlatGpu::~HssFlatGpu() {
  if (stream_) cudaStreamDestroy(stream_);
}

std::size_t HssFlatGpu::deviceBytes() const {
  return d_arena_.bytes() + d_F_.bytes() + d_fPart_.bytes() + d_p_.bytes() + d_q_.bytes() + d_leaves_.bytes() +
         d_leafData_.bytes() + d_items_.bytes() + d_batchItems_.bytes() + d_Xq_.bytes() + d_FX_.bytes();
}

std::string HssFlatGpu::describe() const {
  return "flat HSS (" + std::string(HssFlatGpuOptions::precisionName(precision_)) + "), " + std::to_string(fRows_) + " coupling rows, " + std::to_string(chunks_) + " column chunks of " +
         std::to_string(chunkCols_) + ", " + std::to_string(nItems_) + " leaf strips";
}

HssFlatGpuLaunch HssFlatGpu::launchArgs(const float* d_w, float* d_out, const float* d_base) {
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
  return l;
}

void HssFlatGpu::apply(const float* d_w, float* d_out, const float* d_base) {
  const HssFlatGpuLaunch l = launchArgs(d_w, d_out, d_base);
  switch (precision_) {
    case HssFlatGpuOptions::Precision::Fp32: launchFlat<float>(l, stream_); break;
    case HssFlatGpuOptions::Precision::Fp16: launchFlat<__half>(l, stream_); break;
    case HssFlatGpuOptions::Precision::Bf16: launchFlat<__nv_bfloat16>(l, stream_); break;
  }
}

template <class S>
void launchFlatBatch(const HssFlatGpuLaunch& l, const HssFlatGpuBatch& b, cudaStream_t stream) {
  const long long n = static_cast<long long>(l.nCols) * b.k;
  if (n > 0) {
    gatherRowsKernel<<<static_cast<unsigned>((n + 255) / 256), 256, 0, stream>>>(l.w, l.nCols, b.k, l.q, b.Xq);
    FPLAY_CUDA_CHECK_LAUNCH();
  }
  const unsigned vecTiles = static_cast<unsigned>((b.k + kBN - 1) / kBN);
  if (l.fRows > 0 && l.nCols > 0) {
    couplingBatchKernel<S><<<dim3((l.fRows + kBM - 1) / kBM, vecTiles), kGemmThreads, 0, stream>>>(
        static_cast<const S*>(l.F), l.fRows, l.nCols, b.Xq, b.k, b.FX);
    FPLAY_CUDA_CHECK_LAUNCH();
  }
  if (b.nItems > 0) {
    leafBatchKernel<S><<<dim3(b.nItems, vecTiles), kGemmThreads, 0, stream>>>(
        b.items, l.leaves, l.leafData, static_cast<const S*>(l.arena), b.Xq, b.FX, b.k, b.nRows, l.p, l.base, l.out);
    FPLAY_CUDA_CHECK_LAUNCH();
  }
}

void HssFlatGpu::applyBatch(const float* d_W, int k, float* d_out, const float* d_base) {
  if (k < 0) throw InvalidInput("HssFlatGpu::applyBatch: k: expected >= 0, got " + std::to_string(k));
  if (k == 0) return;
  const std::size_t xq = static_cast<std::size_t>(std::max(nCols_, 1)) * k, fx = static_cast<std::size_t>(std::max(fRows_, 1)) * k;
  if (d_Xq_.size() < xq) d_Xq_ = DeviceBuffer<float>(xq);
  if (d_FX_.size() < fx) d_FX_ = DeviceBuffer<float>(fx);
  HssFlatGpuLaunch l = launchArgs(d_W, d_out, d_base);
  l.leaves = d_leaves_.data();
  HssFlatGpuBatch b;
  b.k = k;
  b.nRows = nRows_;
  b.Xq = d_Xq_.data();
  b.FX = d_FX_.data();
  b.items = d_batchItems_.data();
  b.nItems = nBatchItems_;
  switch (precision_) {
    case HssFlatGpuOptions::Precision::Fp32: launchFlatBatch<float>(l, b, stream_); break;
    case HssFlatGpuOptions::Precision::Fp16: launchFlatBatch<__half>(l, b, stream_); break;
    case HssFlatGpuOptions::Precision::Bf16: launchFlatBatch<__nv_bfloat16>(l, b, stream_); break;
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
