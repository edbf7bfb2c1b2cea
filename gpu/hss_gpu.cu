// hss_gpu.cu — HssGpu: the HSS sweeps on the device (formulas: hss_gpu.h; launch plan: hss_gpu_plan.h; CPU
// reference: core/hss_matvec.cpp). Index: [kernels] [device state] [HssGpu]
#include "gpu/hss_gpu.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/hss_precision.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/row_dot.cuh"

namespace fplay::gpu {

namespace {

// ---- [kernels] ------------------------------------------------------------------------------------------------

/// Sum over the block; every thread gets the result. `red` has >= 32 floats. Contains two __syncthreads().
__device__ float blockSum(float v, float* red) {
  for (int o = 16; o > 0; o >>= 1) v += __shfl_xor_sync(0xffffffffu, v, o);
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5, nw = (blockDim.x + 31) >> 5;
  if (lane == 0) red[warp] = v;
  __syncthreads();
  float s = 0.0f;
  for (int i = 0; i < nw; ++i) s += red[i];
  __syncthreads();
  return s;
}

/// In shared y: y ← H_i y, H_i = I − tau_i v_i v_iᵀ with v_i = e_i + (tail at rows i+1 .. i+w). Block-uniform.
__device__ void reflectShared(int i, int w, const float* __restrict__ v, const float* __restrict__ tau, float* y,
                              float* red) {
  const float t = tau[i];
  if (t == 0.0f) return;  // uniform across the block
  const float* vi = v + static_cast<long long>(i) * w;
  float part = 0.0f;
  for (int r = threadIdx.x; r < w; r += blockDim.x) part += vi[r] * y[i + 1 + r];
  const float s = t * (y[i] + blockSum(part, red));
  for (int r = threadIdx.x; r < w; r += blockDim.x) y[i + 1 + r] -= s * vi[r];
  if (threadIdx.x == 0) y[i] -= s;
  __syncthreads();
}

/// In shared y (m floats): y ← H_n···H_1 y, whose first n entries are Gᵀ y (H_1 first).
__device__ void bandedApplyTShared(int m, int n, const float* __restrict__ v, const float* __restrict__ tau, float* y,
                                   float* red) {
  for (int i = 0; i < n; ++i) reflectShared(i, m - n, v, tau, y, red);
}

/// In shared y (m floats, y[0..n) = x, rest 0): y ← G x = H_1···H_n [x; 0] (H_n first).
__device__ void bandedApplyShared(int m, int n, const float* __restrict__ v, const float* __restrict__ tau, float* y,
                                  float* red) {
  for (int i = n - 1; i >= 0; --i) reflectShared(i, m - n, v, tau, y, red);
}

// Node-per-block kernels for the nodes whose basis is banded (the launch plan sends only those here): the basis is
// applied in shared memory one reflector after the other; the dense parts of such a node (couplings, D) follow.

/// Up-sweep, banded V_k: g_k = V_kᵀ (leaf: (Q w)(c_k), inner: [g_a; g_b]). Dynamic shared: vRows floats.
__global__ void upBandedKernel(const HssGpuNode* __restrict__ nodes, const int* __restrict__ ids,
                               const float* __restrict__ arena, const float* __restrict__ w,
                               const int* __restrict__ q, float* __restrict__ g) {
  extern __shared__ float sh[];
  __shared__ float red[HssGpuPlan::kReduceFloats];
  const HssGpuNode n = nodes[ids[blockIdx.x]];
  const int m = n.vRows;
  const bool leaf = n.gChild < 0;
  for (int i = threadIdx.x; i < m; i += blockDim.x) sh[i] = leaf ? w[q[n.col0 + i]] : g[n.gChild + i];
  __syncthreads();
  bandedApplyTShared(m, n.kv, arena + n.V, arena + n.Vtau, sh, red);
  for (int j = threadIdx.x; j < n.kv; j += blockDim.x) g[n.gOff + j] = sh[j];
}

/// Down-sweep, banded U_p: [f_a; f_b] = G_p f_p + [B01 g_b; B10 g_a]. Dynamic shared: mu + kvA + kvB floats.
__global__ void downBandedKernel(const HssGpuNode* __restrict__ nodes, const int* __restrict__ ids,
                                 const float* __restrict__ arena, const float* __restrict__ g, float* __restrict__ f) {
  extern __shared__ float sh[];
  __shared__ float red[HssGpuPlan::kReduceFloats];
  const HssGpuNode n = nodes[ids[blockIdx.x]];
  const int mu = n.kuA + n.kuB;
  float* y = sh;       // mu floats: [f_p; 0] → G f_p
  float* ga = y + mu;  // kvA floats, then g_b (kvB floats)
  float* gb = ga + n.kvA;
  for (int i = threadIdx.x; i < mu; i += blockDim.x) y[i] = i < n.ku ? f[n.fOff + i] : 0.0f;
  for (int i = threadIdx.x; i < n.kvA + n.kvB; i += blockDim.x) ga[i] = g[n.gChild + i];  // [g_a; g_b] adjacent
  __syncthreads();
  bandedApplyShared(mu, n.ku, arena + n.U, arena + n.Utau, y, red);
  for (int r = threadIdx.x; r < mu; r += blockDim.x)
    f[n.fChild + r] = y[r] + (r < n.kuA ? rowDot(arena + n.B01, n.kuA, r, n.kvB, gb)
                                        : rowDot(arena + n.B10, n.kuB, r - n.kuA, n.kvA, ga));
}

/// Leaves with a banded U_k: out(P r_k) = base(P r_k) + D_k (Q w)(c_k) + G_k f_k. Dynamic shared: uRows + nCols.
__global__ void leafBandedKernel(const HssGpuNode* __restrict__ nodes, const int* __restrict__ ids,
                                 const float* __restrict__ arena, const float* __restrict__ w,
                                 const int* __restrict__ q, const int* __restrict__ p, const float* __restrict__ f,
                                 const float* __restrict__ base, float* __restrict__ out) {
  extern __shared__ float sh[];
  __shared__ float red[HssGpuPlan::kReduceFloats];
  const HssGpuNode n = nodes[ids[blockIdx.x]];
  const int m = n.nRows;
  float* y = sh;             // uRows (= nRows) floats: [f_k; 0] → G f_k
  float* xk = y + n.uRows;   // (Q w)(c_k)
  for (int i = threadIdx.x; i < n.uRows; i += blockDim.x) y[i] = i < n.ku ? f[n.fOff + i] : 0.0f;
  for (int j = threadIdx.x; j < n.nCols; j += blockDim.x) xk[j] = w[q[n.col0 + j]];
  __syncthreads();
  bandedApplyShared(n.uRows, n.ku, arena + n.U, arena + n.Utau, y, red);
  for (int r = threadIdx.x; r < m; r += blockDim.x) {
    const float acc = y[r] + rowDot(arena + n.D, m, r, n.nCols, xk);
    const long long o = 3LL * p[n.row0 / 3 + r / 3] + r % 3;
    out[o] = base ? base[o] + acc : acc;
  }
}

// Tiled kernels for dense generators: one block = one (node, 32-row strip) of the output (or, up-sweep, one (node,
// Warps output columns)); the block's Warps warps (HssGpuOptions::tileWarps: 4, 8 or 16) split the generator's
// columns and reduce in shared memory. A lane reads M(r, c) with r = strip row (32 consecutive floats of a
// column-major generator per warp load: coalesced) and keeps 4 independent loads in flight, so even the few large
// nodes near the root spread over many SMs.
constexpr int kStrip = HssGpuOptions::kStripRows;

/// This warp's share of Σ_c M(r, c) x[c] (columns c = warp, warp + Warps, ...). x in global memory (broadcast
/// reads).
template <int Warps>
__device__ __forceinline__ float stripDot(const float* __restrict__ M, long long ld, int r, int n,
                                          const float* __restrict__ x, int warp) {
  float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
  int c = warp;
  for (; c + 3 * Warps < n; c += 4 * Warps) {
    const float m0 = __ldg(M + r + static_cast<long long>(c) * ld);
    const float m1 = __ldg(M + r + static_cast<long long>(c + Warps) * ld);
    const float m2 = __ldg(M + r + static_cast<long long>(c + 2 * Warps) * ld);
    const float m3 = __ldg(M + r + static_cast<long long>(c + 3 * Warps) * ld);
    a0 = fmaf(m0, __ldg(x + c), a0);
    a1 = fmaf(m1, __ldg(x + c + Warps), a1);
    a2 = fmaf(m2, __ldg(x + c + 2 * Warps), a2);
    a3 = fmaf(m3, __ldg(x + c + 3 * Warps), a3);
  }
  for (; c < n; c += Warps) a0 = fmaf(__ldg(M + r + static_cast<long long>(c) * ld), __ldg(x + c), a0);
  return (a0 + a1) + (a2 + a3);
}

/// Sum of the Warps warps' partials for this lane's row; valid in warp 0.
template <int Warps>
__device__ __forceinline__ float stripReduce(float acc, float (*part)[kStrip]) {
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  part[warp][lane] = acc;
  __syncthreads();
  float s = 0.0f;
  if (warp == 0)
#pragma unroll
    for (int k = 0; k < Warps; ++k) s += part[k][lane];
  return s;
}

/// Up-sweep, dense V: item (node, group) computes g_k[j] for j = Warps·group + warp.
template <int Warps>
__global__ void upTiledKernel(const HssGpuTile* __restrict__ items, const HssGpuNode* __restrict__ nodes,
                              const float* __restrict__ arena, const float* __restrict__ w,
                              const int* __restrict__ q, float* __restrict__ g) {
  const HssGpuTile it = items[blockIdx.x];
  const HssGpuNode& n = nodes[it.node];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int j = it.part * Warps + warp;
  if (j >= n.kv) return;
  const int m = n.vRows;
  const float* col = arena + n.V + static_cast<long long>(j) * m;
  const bool leaf = n.gChild < 0;
  const float* in = g + n.gChild;
  float a0 = 0.0f, a1 = 0.0f;
  int i = lane;
  if (leaf) {
    for (; i < m; i += 32) a0 = fmaf(__ldg(col + i), __ldg(w + q[n.col0 + i]), a0);
  } else {
    for (; i + 32 < m; i += 64) {
      a0 = fmaf(__ldg(col + i), __ldg(in + i), a0);
      a1 = fmaf(__ldg(col + i + 32), __ldg(in + i + 32), a1);
    }
    for (; i < m; i += 32) a0 = fmaf(__ldg(col + i), __ldg(in + i), a0);
  }
  float s = a0 + a1;
  for (int o = 16; o > 0; o >>= 1) s += __shfl_xor_sync(0xffffffffu, s, o);
  if (lane == 0) g[n.gOff + j] = s;
}

/// Down-sweep, dense (or no) U: item (node, strip) computes rows 32·strip + lane of [f_a; f_b].
template <int Warps>
__global__ void downTiledKernel(const HssGpuTile* __restrict__ items, const HssGpuNode* __restrict__ nodes,
                                const float* __restrict__ arena, const float* __restrict__ g, float* __restrict__ f) {
  __shared__ float part[Warps][kStrip];
  const HssGpuTile it = items[blockIdx.x];
  const HssGpuNode& n = nodes[it.node];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int mu = n.kuA + n.kuB, r = it.part * kStrip + lane;
  float acc = 0.0f;
  if (r < mu) {
    if (n.flags & HssGpuNode::kHasU) acc = stripDot<Warps>(arena + n.U, mu, r, n.ku, f + n.fOff, warp);
    if (r < n.kuA)
      acc += stripDot<Warps>(arena + n.B01, n.kuA, r, n.kvB, g + n.gChild + n.kvA, warp);  // B01 g_b
    else
      acc += stripDot<Warps>(arena + n.B10, n.kuB, r - n.kuA, n.kvA, g + n.gChild, warp);  // B10 g_a
  }
  const float sum = stripReduce<Warps>(acc, part);
  if (warp == 0 && r < mu) f[n.fChild + r] = sum;
}

/// Leaves with dense (or no) U: item (leaf, strip): out(P r) = base(P r) + U_k f_k + D_k (Q w)(c_k), rows of the strip.
template <int Warps>
__global__ void leafTiledKernel(const HssGpuTile* __restrict__ items, const HssGpuNode* __restrict__ nodes,
                                const float* __restrict__ arena, const float* __restrict__ w,
                                const int* __restrict__ q, const int* __restrict__ p, const float* __restrict__ f,
                                const float* __restrict__ base, float* __restrict__ out) {
  __shared__ float part[Warps][kStrip];
  const HssGpuTile it = items[blockIdx.x];
  const HssGpuNode& n = nodes[it.node];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int m = n.nRows, r = it.part * kStrip + lane;
  float acc = 0.0f;
  if (r < m) {
    if (n.flags & HssGpuNode::kHasU) acc = stripDot<Warps>(arena + n.U, m, r, n.ku, f + n.fOff, warp);
    const float* D = arena + n.D;
    for (int c = warp; c < n.nCols; c += Warps)
      acc = fmaf(__ldg(D + r + static_cast<long long>(c) * m), __ldg(w + q[n.col0 + c]), acc);
  }
  const float sum = stripReduce<Warps>(acc, part);
  if (warp == 0 && r < m) {
    const long long o = 3LL * p[n.row0 / 3 + r / 3] + r % 3;
    out[o] = base ? base[o] + sum : sum;
  }
}


}  // namespace

// ---- [device state] -------------------------------------------------------------------------------------------

namespace {

/// The device's shared-memory limits per block (current device).
SharedMemoryLimits sharedMemoryLimits() {
  int dev = 0, perBlock = 0, optin = 0;
  FPLAY_CUDA_CHECK(cudaGetDevice(&dev));
  FPLAY_CUDA_CHECK(cudaDeviceGetAttribute(&perBlock, cudaDevAttrMaxSharedMemoryPerBlock, dev));
  FPLAY_CUDA_CHECK(cudaDeviceGetAttribute(&optin, cudaDevAttrMaxSharedMemoryPerBlockOptin, dev));
  SharedMemoryLimits l;
  l.perBlock = static_cast<std::size_t>(perBlock);
  l.perBlockOptin = static_cast<std::size_t>(std::max(optin, perBlock));
  return l;
}

/// n host elements into a new device buffer of at least one element (kernels never see a null table).
template <class T>
DeviceBuffer<T> uploadAtLeastOne(const T* host, std::size_t n) {
  DeviceBuffer<T> d(std::max<std::size_t>(n, 1));
  if (n) FPLAY_CUDA_CHECK(cudaMemcpy(d.data(), host, n * sizeof(T), cudaMemcpyHostToDevice));
  return d;
}

/// A CUDA stream owned by its holder.
struct OwnedStream {
  cudaStream_t s = nullptr;
  OwnedStream() { FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking)); }
  ~OwnedStream() { cudaStreamDestroy(s); }
  OwnedStream(const OwnedStream&) = delete;
  OwnedStream& operator=(const OwnedStream&) = delete;
};

}  // namespace

struct HssGpu::Impl {
  int nRows = 0, nCols = 0;
  HssGpuPlan plan;  ///< host copy (the dense G of expanded bases is dropped once uploaded)
  DeviceBuffer<float> d_arena;  ///< H's arena, then the expanded bases
  DeviceBuffer<HssGpuNode> d_nodes;
  DeviceBuffer<int> d_ids;          ///< node ids of the banded launches
  DeviceBuffer<HssGpuTile> d_tiles; ///< (node, part) of the tiled launches
  DeviceBuffer<int> d_p, d_q;
  DeviceBuffer<float> d_g, d_f;     ///< sweep buffers
  OwnedStream stream;
  struct Cached {
    const float* w;
    float* out;
    const float* base;
    cudaGraphExec_t exec;
  };
  std::vector<Cached> graphs;

  ~Impl() {
    for (Cached& c : graphs) cudaGraphExecDestroy(c.exec);
  }

  /// Arena (+ expanded bases), node table, work items, p, q and zeroed g, f: one upload.
  void upload(const core::HssMatrix& H) {
    if (plan.expanded.empty()) {
      d_arena = uploadAtLeastOne(H.arena(), H.arenaFloats());
    } else {
      std::vector<float> all(H.arena(), H.arena() + H.arenaFloats());
      all.insert(all.end(), plan.expanded.begin(), plan.expanded.end());
      d_arena = uploadAtLeastOne(all.data(), all.size());
      plan.expanded = {};
    }
    d_nodes = uploadAtLeastOne(plan.nodes.data(), plan.nodes.size());
    d_ids = uploadAtLeastOne(plan.ids.data(), plan.ids.size());
    d_tiles = uploadAtLeastOne(plan.tiles.data(), plan.tiles.size());
    d_p = uploadAtLeastOne(H.p.data(), H.p.size());
    d_q = uploadAtLeastOne(H.q.data(), H.q.size());
    const std::vector<float> zg(static_cast<std::size_t>(std::max(plan.gSize, 1)), 0.0f);
    const std::vector<float> zf(static_cast<std::size_t>(std::max(plan.fSize, 1)), 0.0f);
    d_g = uploadAtLeastOne(zg.data(), zg.size());
    d_f = uploadAtLeastOne(zf.data(), zf.size());
  }

  /// Lets the banded kernels use the plan's dynamic shared memory when it exceeds the default per-block limit.
  void allowSharedMemory(const SharedMemoryLimits& limits) const {
    if (plan.maxShared + sizeof(float) * HssGpuPlan::kReduceFloats <= limits.perBlock) return;
    const int bytes = static_cast<int>(plan.maxShared);
    FPLAY_CUDA_CHECK(cudaFuncSetAttribute(upBandedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, bytes));
    FPLAY_CUDA_CHECK(cudaFuncSetAttribute(downBandedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, bytes));
    FPLAY_CUDA_CHECK(cudaFuncSetAttribute(leafBandedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, bytes));
  }

  std::size_t bytes() const {
    return d_arena.bytes() + d_nodes.bytes() + d_ids.bytes() + d_tiles.bytes() + d_p.bytes() + d_q.bytes() +
           d_g.bytes() + d_f.bytes();
  }

  /// One tiled launch with Warps warps per block.
  template <int Warps>
  void launchTiled(const HssGpuLaunch& L, const float* d_w, float* d_out, const float* d_base) {
    const HssGpuTile* it = d_tiles.data() + L.first;
    const cudaStream_t s = stream.s;
    switch (L.kind) {
      case HssGpuLaunch::Kind::UpTiled:
        upTiledKernel<Warps><<<L.count, L.threads, 0, s>>>(it, d_nodes.data(), d_arena.data(), d_w, d_q.data(), d_g.data());
        break;
      case HssGpuLaunch::Kind::DownTiled:
        downTiledKernel<Warps><<<L.count, L.threads, 0, s>>>(it, d_nodes.data(), d_arena.data(), d_g.data(), d_f.data());
        break;
      case HssGpuLaunch::Kind::LeafTiled:
        leafTiledKernel<Warps><<<L.count, L.threads, 0, s>>>(it, d_nodes.data(), d_arena.data(), d_w, d_q.data(),
                                                             d_p.data(), d_f.data(), d_base, d_out);
        break;
      default:
        break;
    }
  }

  void launchBanded(const HssGpuLaunch& L, const float* d_w, float* d_out, const float* d_base) {
    const int* id = d_ids.data() + L.first;
    const cudaStream_t s = stream.s;
    switch (L.kind) {
      case HssGpuLaunch::Kind::UpBanded:
        upBandedKernel<<<L.count, L.threads, L.shared, s>>>(d_nodes.data(), id, d_arena.data(), d_w, d_q.data(), d_g.data());
        break;
      case HssGpuLaunch::Kind::DownBanded:
        downBandedKernel<<<L.count, L.threads, L.shared, s>>>(d_nodes.data(), id, d_arena.data(), d_g.data(), d_f.data());
        break;
      case HssGpuLaunch::Kind::LeafBanded:
        leafBandedKernel<<<L.count, L.threads, L.shared, s>>>(d_nodes.data(), id, d_arena.data(), d_w, d_q.data(),
                                                              d_p.data(), d_f.data(), d_base, d_out);
        break;
      default:
        break;
    }
  }

  /// The launches of one product, in the plan's order, on the stream.
  void enqueue(const float* d_w, float* d_out, const float* d_base) {
    for (const HssGpuLaunch& L : plan.launches) {
      if (!L.tiled())
        launchBanded(L, d_w, d_out, d_base);
      else if (plan.options.tileWarps == 4)
        launchTiled<4>(L, d_w, d_out, d_base);
      else if (plan.options.tileWarps == 16)
        launchTiled<16>(L, d_w, d_out, d_base);
      else
        launchTiled<8>(L, d_w, d_out, d_base);
      FPLAY_CUDA_CHECK_LAUNCH();
    }
  }
};

// ---- [HssGpu] -------------------------------------------------------------------------------------------------

HssGpu::HssGpu(const core::HssMatrix& Hin, const HssGpuOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  // fp16 / bf16 blocks (core/hss_precision.h) run as their exact float32 values: the device sweeps read float32
  // arenas. A native half path for the nested sweeps is not written yet (the flat form has one: hss_flat_gpu.h).
  std::optional<core::HssMatrix> decoded;  // only for a matrix with half blocks: no copy of a float32 one
  if (Hin.anyHalf()) decoded = core::decodedToFp32(Hin);
  const core::HssMatrix& H = decoded ? *decoded : Hin;
  const SharedMemoryLimits limits = sharedMemoryLimits();
  s.plan = makeHssGpuPlan(H, options, limits);  // validates H and the options
  s.nRows = H.nRows;
  s.nCols = H.nCols;
  s.allowSharedMemory(limits);
  s.upload(H);
}

HssGpu::~HssGpu() = default;
int HssGpu::nRows() const { return impl_->nRows; }
int HssGpu::nCols() const { return impl_->nCols; }
bool HssGpu::banded() const { return impl_->plan.banded; }
std::size_t HssGpu::deviceBytes() const { return impl_->bytes(); }
const HssGpuOptions& HssGpu::options() const { return impl_->plan.options; }
const HssGpuPlan& HssGpu::plan() const { return impl_->plan; }
cudaStream_t HssGpu::stream() const { return impl_->stream.s; }

std::string HssGpu::describe() const {
  const HssGpuPlan& p = impl_->plan;
  const std::string bases = !p.banded ? "" : p.options.expandBanded ? " (banded bases, expanded)" : " (banded bases)";
  return "hss" + bases + " on the device: " + p.options.describe() + "; " + p.describe();
}

void HssGpu::enqueue(const float* d_w, float* d_out, const float* d_base) {
  // a fresh pointer triple: launch the kernels directly instead of capturing a graph for it
  impl_->enqueue(d_w, d_out, d_base);
}

void HssGpu::apply(const float* d_w, float* d_out, const float* d_base) {
  Impl& s = *impl_;
  const std::size_t cacheSize = static_cast<std::size_t>(s.plan.options.graphCache);
  if (cacheSize == 0) {
    s.enqueue(d_w, d_out, d_base);
    return;
  }
  for (const Impl::Cached& c : s.graphs)
    if (c.w == d_w && c.out == d_out && c.base == d_base) {
      FPLAY_CUDA_CHECK(cudaGraphLaunch(c.exec, s.stream.s));
      return;
    }
  cudaGraph_t graph = nullptr;
  FPLAY_CUDA_CHECK(cudaStreamBeginCapture(s.stream.s, cudaStreamCaptureModeThreadLocal));
  try {
    s.enqueue(d_w, d_out, d_base);
  } catch (...) {
    cudaStreamEndCapture(s.stream.s, &graph);
    if (graph) cudaGraphDestroy(graph);
    throw;
  }
  FPLAY_CUDA_CHECK(cudaStreamEndCapture(s.stream.s, &graph));
  cudaGraphExec_t exec = nullptr;
  const cudaError_t e = cudaGraphInstantiate(&exec, graph, 0);
  cudaGraphDestroy(graph);
  FPLAY_CUDA_CHECK(e);
  if (s.graphs.size() >= cacheSize) {  // a few pointer sets (double-buffered callers); the oldest goes
    FPLAY_CUDA_CHECK(cudaGraphExecDestroy(s.graphs.front().exec));
    s.graphs.erase(s.graphs.begin());
  }
  s.graphs.push_back({d_w, d_out, d_base, exec});
  FPLAY_CUDA_CHECK(cudaGraphLaunch(exec, s.stream.s));
}

}  // namespace fplay::gpu
