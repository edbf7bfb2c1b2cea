// hss_gpu.cu — HSS sweeps and the dense baseline on the device (formulas: hss_gpu.h; CPU reference:
// core/hss_matvec.cpp). Index: [node table] [kernels] [HssGpu] [DenseGpu]
#include "gpu/hss_gpu.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/hss_matvec.h"
#include "gpu/cuda_check.h"


namespace fplay::gpu {

// ---- [node table] ---------------------------------------------------------------------------------------------

namespace {
enum : int { kUBanded = 1, kVBanded = 2, kHasU = 4, kHasV = 8 };

/// One node as the kernels read it (arena offsets in floats; -1 = absent).
struct GNode {
  int row0, nRows, col0, nCols;
  int ku, kv;              ///< this node's ranks
  int kuA, kuB, kvA, kvB;  ///< children's ranks (inner nodes)
  int gOff, fOff;          ///< this node's g / f offsets (nodes with a parent)
  int gChild, fChild;      ///< offsets of child 0's g / f (child 1's follow)
  int uRows, vRows;        ///< rows of U (leaf: nRows, inner: kuA + kuB) and of V (leaf: nCols, inner: kvA + kvB)
  int flags;
  long long D, U, Utau, V, Vtau, B01, B10;
};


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

/// Σ_c M[r + c·ld] x[c] for c < n (x in shared): unrolled so 8 independent loads are in flight.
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

// Node-per-block kernels for the nodes whose basis is banded (the launch plan sends only those here): the basis is
// applied in shared memory one reflector after the other; the dense parts of such a node (couplings, D) follow.

/// Up-sweep, banded V_k: g_k = V_kᵀ (leaf: (Q w)(c_k), inner: [g_a; g_b]). Dynamic shared: vRows floats.
__global__ void upBandedKernel(const GNode* __restrict__ nodes, const int* __restrict__ ids,
                               const float* __restrict__ arena, const float* __restrict__ w,
                               const int* __restrict__ q, float* __restrict__ g) {
  extern __shared__ float sh[];
  __shared__ float red[32];
  const GNode n = nodes[ids[blockIdx.x]];
  const int m = n.vRows;
  const bool leaf = n.gChild < 0;
  for (int i = threadIdx.x; i < m; i += blockDim.x) sh[i] = leaf ? w[q[n.col0 + i]] : g[n.gChild + i];
  __syncthreads();
  bandedApplyTShared(m, n.kv, arena + n.V, arena + n.Vtau, sh, red);
  for (int j = threadIdx.x; j < n.kv; j += blockDim.x) g[n.gOff + j] = sh[j];
}

/// Down-sweep, banded U_p: [f_a; f_b] = G_p f_p + [B01 g_b; B10 g_a]. Dynamic shared: mu + kvA + kvB floats.
__global__ void downBandedKernel(const GNode* __restrict__ nodes, const int* __restrict__ ids,
                                 const float* __restrict__ arena, const float* __restrict__ g, float* __restrict__ f) {
  extern __shared__ float sh[];
  __shared__ float red[32];
  const GNode n = nodes[ids[blockIdx.x]];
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
__global__ void leafBandedKernel(const GNode* __restrict__ nodes, const int* __restrict__ ids,
                                 const float* __restrict__ arena, const float* __restrict__ w,
                                 const int* __restrict__ q, const int* __restrict__ p, const float* __restrict__ f,
                                 const float* __restrict__ base, float* __restrict__ out) {
  extern __shared__ float sh[];
  __shared__ float red[32];
  const GNode n = nodes[ids[blockIdx.x]];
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
// 8 output columns)); the block's 8 warps split the generator's columns and reduce in shared memory. A lane reads
// M(r, c) with r = strip row (32 consecutive floats of a column-major generator per warp load: coalesced) and keeps
// 4 independent loads in flight, so even the few large nodes near the root spread over many SMs.
constexpr int kStrip = 32, kWarps = 8, kTileThreads = kStrip * kWarps;

/// This warp's share of Σ_c M(r, c) x[c] (columns c = warp, warp + 8, ...). x in global memory (broadcast reads).
__device__ __forceinline__ float stripDot(const float* __restrict__ M, long long ld, int r, int n,
                                          const float* __restrict__ x, int warp) {
  float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
  int c = warp;
  for (; c + 3 * kWarps < n; c += 4 * kWarps) {
    const float m0 = __ldg(M + r + static_cast<long long>(c) * ld);
    const float m1 = __ldg(M + r + static_cast<long long>(c + kWarps) * ld);
    const float m2 = __ldg(M + r + static_cast<long long>(c + 2 * kWarps) * ld);
    const float m3 = __ldg(M + r + static_cast<long long>(c + 3 * kWarps) * ld);
    a0 = fmaf(m0, __ldg(x + c), a0);
    a1 = fmaf(m1, __ldg(x + c + kWarps), a1);
    a2 = fmaf(m2, __ldg(x + c + 2 * kWarps), a2);
    a3 = fmaf(m3, __ldg(x + c + 3 * kWarps), a3);
  }
  for (; c < n; c += kWarps) a0 = fmaf(__ldg(M + r + static_cast<long long>(c) * ld), __ldg(x + c), a0);
  return (a0 + a1) + (a2 + a3);
}

/// Sum of the 8 warps' partials for this lane's row; valid in warp 0.
__device__ __forceinline__ float stripReduce(float acc, float (*part)[kStrip]) {
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  part[warp][lane] = acc;
  __syncthreads();
  float s = 0.0f;
  if (warp == 0)
#pragma unroll
    for (int k = 0; k < kWarps; ++k) s += part[k][lane];
  return s;
}

/// Up-sweep, dense V: item (node, group) computes g_k[j] for j = 8·group + warp.
__global__ void upTiledKernel(const int2* __restrict__ items, const GNode* __restrict__ nodes,
                              const float* __restrict__ arena, const float* __restrict__ w,
                              const int* __restrict__ q, float* __restrict__ g) {
  const int2 it = items[blockIdx.x];
  const GNode& n = nodes[it.x];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int j = it.y * kWarps + warp;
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
__global__ void downTiledKernel(const int2* __restrict__ items, const GNode* __restrict__ nodes,
                                const float* __restrict__ arena, const float* __restrict__ g, float* __restrict__ f) {
  __shared__ float part[kWarps][kStrip];
  const int2 it = items[blockIdx.x];
  const GNode& n = nodes[it.x];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int mu = n.kuA + n.kuB, r = it.y * kStrip + lane;
  float acc = 0.0f;
  if (r < mu) {
    if (n.flags & kHasU) acc = stripDot(arena + n.U, mu, r, n.ku, f + n.fOff, warp);
    if (r < n.kuA)
      acc += stripDot(arena + n.B01, n.kuA, r, n.kvB, g + n.gChild + n.kvA, warp);  // B01 g_b
    else
      acc += stripDot(arena + n.B10, n.kuB, r - n.kuA, n.kvA, g + n.gChild, warp);  // B10 g_a
  }
  const float sum = stripReduce(acc, part);
  if (warp == 0 && r < mu) f[n.fChild + r] = sum;
}

/// Leaves with dense (or no) U: item (leaf, strip): out(P r) = base(P r) + U_k f_k + D_k (Q w)(c_k), rows of the strip.
__global__ void leafTiledKernel(const int2* __restrict__ items, const GNode* __restrict__ nodes,
                                const float* __restrict__ arena, const float* __restrict__ w,
                                const int* __restrict__ q, const int* __restrict__ p, const float* __restrict__ f,
                                const float* __restrict__ base, float* __restrict__ out) {
  __shared__ float part[kWarps][kStrip];
  const int2 it = items[blockIdx.x];
  const GNode& n = nodes[it.x];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const int m = n.nRows, r = it.y * kStrip + lane;
  float acc = 0.0f;
  if (r < m) {
    if (n.flags & kHasU) acc = stripDot(arena + n.U, m, r, n.ku, f + n.fOff, warp);
    const float* D = arena + n.D;
    for (int c = warp; c < n.nCols; c += kWarps)
      acc = fmaf(__ldg(D + r + static_cast<long long>(c) * m), __ldg(w + q[n.col0 + c]), acc);
  }
  const float sum = stripReduce(acc, part);
  if (warp == 0 && r < m) {
    const long long o = 3LL * p[n.row0 / 3 + r / 3] + r % 3;
    out[o] = base ? base[o] + sum : sum;
  }
}

__global__ void denseGemvKernel(const float* __restrict__ B, int rows, int cols, const float* __restrict__ w,
                                const float* __restrict__ base, float* __restrict__ out) {
  extern __shared__ float ws[];
  for (int j = threadIdx.x; j < cols; j += blockDim.x) ws[j] = w[j];
  __syncthreads();
  const int r = blockIdx.x * blockDim.x + threadIdx.x;
  if (r >= rows) return;
  const float acc = rowDot(B, rows, r, cols, ws);
  out[r] = base ? base[r] + acc : acc;
}

std::size_t floats(std::size_t n) { return n * sizeof(float); }
}  // namespace

// ---- [HssGpu] -------------------------------------------------------------------------------------------------

/// One launch of the product: a kernel over either tiled items or whole nodes (banded bases), with its shared memory.
struct Launch {
  enum Kind { UpTiled, UpBanded, DownTiled, DownBanded, LeafTiled, LeafBanded } kind;
  int first = 0, count = 0;  ///< into items (tiled) or ids (banded)
  int threads = 0;
  std::size_t shared = 0;
};

struct HssGpu::Impl {
  int nRows = 0, nCols = 0;
  bool banded = false;
  std::size_t bytes = 0;
  float* arena = nullptr;
  GNode* nodes = nullptr;
  int* ids = nullptr;     ///< node ids of the banded launches
  int2* items = nullptr;  ///< (node, strip / group) of the tiled launches
  int* p = nullptr;
  int* q = nullptr;
  float* g = nullptr;
  float* f = nullptr;
  std::vector<Launch> launches;  ///< in order: up-sweep levels L..1, down-sweep levels 0..L-1, leaves
  cudaStream_t stream = nullptr;
  struct Cached {
    const float* w;
    float* out;
    const float* base;
    cudaGraphExec_t exec;
  };
  std::vector<Cached> graphs;

  void enqueue(const float* dW, float* dOut, const float* dBase) {
    for (const Launch& L : launches) {
      const int2* it = items + L.first;
      const int* id = ids + L.first;
      switch (L.kind) {
        case Launch::UpTiled:
          upTiledKernel<<<L.count, kTileThreads, 0, stream>>>(it, nodes, arena, dW, q, g);
          break;
        case Launch::UpBanded:
          upBandedKernel<<<L.count, L.threads, L.shared, stream>>>(nodes, id, arena, dW, q, g);
          break;
        case Launch::DownTiled:
          downTiledKernel<<<L.count, kTileThreads, 0, stream>>>(it, nodes, arena, g, f);
          break;
        case Launch::DownBanded:
          downBandedKernel<<<L.count, L.threads, L.shared, stream>>>(nodes, id, arena, g, f);
          break;
        case Launch::LeafTiled:
          leafTiledKernel<<<L.count, kTileThreads, 0, stream>>>(it, nodes, arena, dW, q, p, f, dBase, dOut);
          break;
        case Launch::LeafBanded:
          leafBandedKernel<<<L.count, L.threads, L.shared, stream>>>(nodes, id, arena, dW, q, p, f, dBase, dOut);
          break;
      }
      FPLAY_CUDA_CHECK_LAUNCH();
    }
  }

  ~Impl() {
    for (Cached& c : graphs) cudaGraphExecDestroy(c.exec);
    cudaFree(arena);
    cudaFree(nodes);
    cudaFree(ids);
    cudaFree(items);
    cudaFree(p);
    cudaFree(q);
    cudaFree(g);
    cudaFree(f);
    if (stream) cudaStreamDestroy(stream);
  }
};

HssGpu::HssGpu(const core::HssMatrix& H, bool expandBanded) : impl_(std::make_unique<Impl>()) {
  H.validate();
  Impl& s = *impl_;
  s.nRows = H.nRows;
  s.nCols = H.nCols;
  const core::HssSweepPlan plan = core::makeSweepPlan(H);
  std::vector<GNode> table(H.nodes.size());
  std::vector<float> extra;  ///< dense copies of banded bases (expandBanded), appended after the arena
  for (std::size_t k = 0; k < H.nodes.size(); ++k) {
    const core::HssNode& n = H.nodes[k];
    GNode& d = table[k];
    d = GNode{};
    d.row0 = n.row0;
    d.nRows = n.nRows;
    d.col0 = n.col0;
    d.nCols = n.nCols;
    d.ku = n.ku();
    d.kv = n.kv();
    d.gOff = plan.gOffset[k];
    d.fOff = plan.fOffset[k];
    d.gChild = d.fChild = -1;
    d.D = d.U = d.Utau = d.V = d.Vtau = d.B01 = d.B10 = -1;
    const bool root = n.parent < 0;
    if (n.isLeaf()) {
      d.D = static_cast<long long>(n.D.offset);
    } else {
      const core::HssNode& a = H.node(n.child[0]);
      const core::HssNode& b = H.node(n.child[1]);
      d.kuA = a.ku();
      d.kuB = b.ku();
      d.kvA = a.kv();
      d.kvB = b.kv();
      d.gChild = plan.gOffset[static_cast<std::size_t>(n.child[0])];
      d.fChild = plan.fOffset[static_cast<std::size_t>(n.child[0])];
      d.B01 = static_cast<long long>(n.B01.offset);
      d.B10 = static_cast<long long>(n.B10.offset);
    }
    // expandBanded: a banded basis is uploaded as its dense G (m x n, the same matrix the sweeps apply)
    auto expand = [&](core::Basis which) {
      const Eigen::MatrixXf G = core::basisDense(H, static_cast<int>(k), which);
      const long long off = static_cast<long long>(H.arenaFloats() + extra.size());
      extra.insert(extra.end(), G.data(), G.data() + G.size());
      return off;
    };
    // one basis (U or V) into the table: dense, banded, or banded expanded to its dense G
    auto basis = [&](core::Basis which, int rank, int hasFlag, int bandedFlag, long long& off, long long& tauOff, int& rows) {
      const bool isBanded = n.banded(which);
      const core::BandedBlock& bb = n.bandedForm(which);
      const core::Block& db = n.dense(which);
      if (root || rank <= 0) return;
      d.flags |= hasFlag;
      if (isBanded && expandBanded) {
        off = expand(which);
        rows = bb.m;
      } else if (isBanded) {
        d.flags |= bandedFlag;
        off = static_cast<long long>(bb.v.offset);
        tauOff = static_cast<long long>(bb.tau.offset);
        rows = bb.m;
      } else {
        off = static_cast<long long>(db.offset);
        rows = db.rows;
      }
    };
    basis(core::Basis::U, d.ku, kHasU, kUBanded, d.U, d.Utau, d.uRows);
    basis(core::Basis::V, d.kv, kHasV, kVBanded, d.V, d.Vtau, d.vRows);
    s.banded = s.banded || n.uBanded || n.vBanded;
  }
  // launches: per level, the tiled items of the dense generators and the whole nodes with banded ones
  std::vector<int> ids;
  std::vector<int2> items;
  std::size_t maxShared = 0;
  const int L = H.nLevels() - 1;
  auto addTiled = [&](Launch::Kind kind, const std::vector<int>& lev, auto tilesOf) {
    Launch ln{kind, static_cast<int>(items.size()), 0, kTileThreads, 0};
    for (int id : lev)
      for (int t = 0, nt = tilesOf(table[static_cast<std::size_t>(id)]); t < nt; ++t) items.push_back(make_int2(id, t));
    ln.count = static_cast<int>(items.size()) - ln.first;
    if (ln.count) s.launches.push_back(ln);
  };
  auto addBanded = [&](Launch::Kind kind, const std::vector<int>& lev, auto sharedOf, auto widthOf) {
    Launch ln{kind, static_cast<int>(ids.size()), 0, 32, 0};
    int width = 0;
    for (int id : lev) {
      ids.push_back(id);
      const GNode& d = table[static_cast<std::size_t>(id)];
      ln.shared = std::max(ln.shared, floats(static_cast<std::size_t>(sharedOf(d))));
      width = std::max(width, widthOf(d));
    }
    ln.count = static_cast<int>(ids.size()) - ln.first;
    // threads: enough for one pass over the widest reflector / row range, 32..256 (a small block keeps the
    // reflector chain's barriers cheap)
    ln.threads = std::min(256, std::max(32, (width + 31) / 32 * 32));
    maxShared = std::max(maxShared, ln.shared);
    if (ln.count) s.launches.push_back(ln);
  };
  auto split = [&](int l, auto isBanded) {
    std::pair<std::vector<int>, std::vector<int>> out;
    for (int id : H.levels[static_cast<std::size_t>(l)])
      (isBanded(table[static_cast<std::size_t>(id)]) ? out.second : out.first).push_back(id);
    return out;
  };
  for (int l = L; l >= 1; --l) {  // up-sweep
    const auto [dense, band] = split(l, [](const GNode& d) { return (d.flags & kVBanded) != 0; });
    addTiled(Launch::UpTiled, dense, [](const GNode& d) { return (d.flags & kHasV) ? (d.kv + kWarps - 1) / kWarps : 0; });
    addBanded(Launch::UpBanded, band, [](const GNode& d) { return d.vRows; }, [](const GNode& d) { return d.vRows - d.kv; });
  }
  for (int l = 0; l < L; ++l) {  // down-sweep of the inner nodes
    const auto [dense, band] = split(l, [](const GNode& d) { return (d.flags & kUBanded) != 0; });
    addTiled(Launch::DownTiled, dense, [](const GNode& d) { return (d.kuA + d.kuB + kStrip - 1) / kStrip; });
    addBanded(Launch::DownBanded, band, [](const GNode& d) { return d.kuA + d.kuB + d.kvA + d.kvB; },
              [](const GNode& d) { return d.kuA + d.kuB; });
  }
  {  // leaves
    const auto [dense, band] = split(L, [](const GNode& d) { return (d.flags & kUBanded) != 0; });
    addTiled(Launch::LeafTiled, dense, [](const GNode& d) { return (d.nRows + kStrip - 1) / kStrip; });
    addBanded(Launch::LeafBanded, band, [](const GNode& d) { return d.uRows + d.nCols; },
              [](const GNode& d) { return d.nRows; });
  }
  if (maxShared > 48 * 1024) {
    const int bytes = static_cast<int>(maxShared);
    FPLAY_CUDA_CHECK(cudaFuncSetAttribute(upBandedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, bytes));
    FPLAY_CUDA_CHECK(cudaFuncSetAttribute(downBandedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, bytes));
    FPLAY_CUDA_CHECK(cudaFuncSetAttribute(leafBandedKernel, cudaFuncAttributeMaxDynamicSharedMemorySize, bytes));
  }
  FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&s.stream, cudaStreamNonBlocking));
  auto upload = [&](auto*& dst, const auto* src, std::size_t count) {
    using T = std::remove_reference_t<decltype(*dst)>;
    const std::size_t b = std::max<std::size_t>(count, 1) * sizeof(T);
    FPLAY_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&dst), b));
    if (count) FPLAY_CUDA_CHECK(cudaMemcpy(dst, src, count * sizeof(T), cudaMemcpyHostToDevice));
    s.bytes += b;
  };
  {
    std::vector<float> all;
    const float* src = H.arena();
    if (!extra.empty()) {
      all.assign(H.arena(), H.arena() + H.arenaFloats());
      all.insert(all.end(), extra.begin(), extra.end());
      src = all.data();
    }
    upload(s.arena, src, H.arenaFloats() + extra.size());
  }
  upload(s.nodes, table.data(), table.size());
  upload(s.ids, ids.data(), ids.size());
  upload(s.items, items.data(), items.size());
  upload(s.p, H.p.data(), H.p.size());
  upload(s.q, H.q.data(), H.q.size());
  const std::vector<float> zg(static_cast<std::size_t>(std::max(plan.gSize, 1)), 0.0f);
  const std::vector<float> zf(static_cast<std::size_t>(std::max(plan.fSize, 1)), 0.0f);
  upload(s.g, zg.data(), zg.size());
  upload(s.f, zf.data(), zf.size());
}

HssGpu::~HssGpu() = default;
int HssGpu::nRows() const { return impl_->nRows; }
int HssGpu::nCols() const { return impl_->nCols; }
bool HssGpu::banded() const { return impl_->banded; }
std::size_t HssGpu::deviceBytes() const { return impl_->bytes; }
cudaStream_t HssGpu::stream() const { return impl_->stream; }
void HssGpu::synchronize() const { FPLAY_CUDA_CHECK(cudaStreamSynchronize(impl_->stream)); }

void HssGpu::apply(const float* dW, float* dOut, const float* dBase) {
  Impl& s = *impl_;
  for (const Impl::Cached& c : s.graphs)
    if (c.w == dW && c.out == dOut && c.base == dBase) {
      FPLAY_CUDA_CHECK(cudaGraphLaunch(c.exec, s.stream));
      return;
    }
  cudaGraph_t graph = nullptr;
  FPLAY_CUDA_CHECK(cudaStreamBeginCapture(s.stream, cudaStreamCaptureModeThreadLocal));
  try {
    s.enqueue(dW, dOut, dBase);
  } catch (...) {
    cudaStreamEndCapture(s.stream, &graph);
    if (graph) cudaGraphDestroy(graph);
    throw;
  }
  FPLAY_CUDA_CHECK(cudaStreamEndCapture(s.stream, &graph));
  cudaGraphExec_t exec = nullptr;
  const cudaError_t e = cudaGraphInstantiate(&exec, graph, 0);
  cudaGraphDestroy(graph);
  FPLAY_CUDA_CHECK(e);
  if (s.graphs.size() >= 4) {  // a few pointer sets (double-buffered callers); the oldest goes
    FPLAY_CUDA_CHECK(cudaGraphExecDestroy(s.graphs.front().exec));
    s.graphs.erase(s.graphs.begin());
  }
  s.graphs.push_back({dW, dOut, dBase, exec});
  FPLAY_CUDA_CHECK(cudaGraphLaunch(exec, s.stream));
}

namespace {
/// Host wrapper shared by HssGpu and DenseGpu: copy w (and base) in, run `run` on the device copies, copy out,
/// synchronize. Frees its buffers on every path.
void applyHostVia(int nRows, int nCols, cudaStream_t stream, const float* w, float* out, const float* base,
                  const std::function<void(const float*, float*, const float*)>& run) {
  const std::size_t T = static_cast<std::size_t>(nCols), R = static_cast<std::size_t>(nRows);
  struct Buffers {
    float *w = nullptr, *out = nullptr, *base = nullptr;
    ~Buffers() {
      cudaFree(w);
      cudaFree(out);
      cudaFree(base);
    }
  } d;
  FPLAY_CUDA_CHECK(cudaMalloc(&d.w, floats(std::max<std::size_t>(T, 1))));
  FPLAY_CUDA_CHECK(cudaMalloc(&d.out, floats(std::max<std::size_t>(R, 1))));
  if (base) FPLAY_CUDA_CHECK(cudaMalloc(&d.base, floats(std::max<std::size_t>(R, 1))));
  FPLAY_CUDA_CHECK(cudaMemcpyAsync(d.w, w, floats(T), cudaMemcpyHostToDevice, stream));
  if (base) FPLAY_CUDA_CHECK(cudaMemcpyAsync(d.base, base, floats(R), cudaMemcpyHostToDevice, stream));
  run(d.w, d.out, d.base);
  FPLAY_CUDA_CHECK(cudaMemcpyAsync(out, d.out, floats(R), cudaMemcpyDeviceToHost, stream));
  FPLAY_CUDA_CHECK(cudaStreamSynchronize(stream));
}
}  // namespace

void HssGpu::applyHost(const float* w, float* out, const float* base) {
  // a fresh pointer triple each call: launch the kernels directly instead of capturing a graph for it
  Impl& s = *impl_;
  applyHostVia(s.nRows, s.nCols, s.stream, w, out, base,
               [&](const float* dW, float* dOut, const float* dBase) { s.enqueue(dW, dOut, dBase); });
}

// ---- [DenseGpu] -----------------------------------------------------------------------------------------------

struct DenseGpu::Impl {
  int rows = 0, cols = 0;
  float* B = nullptr;
  cudaStream_t stream = nullptr;
  ~Impl() {
    cudaFree(B);
    if (stream) cudaStreamDestroy(stream);
  }
};

DenseGpu::DenseGpu(const float* B, int rows, int cols) : impl_(std::make_unique<Impl>()) {
  if (rows < 0 || cols < 0)
    throw std::invalid_argument("DenseGpu: matrix size: expected rows, cols >= 0, got " + std::to_string(rows) + " x " +
                                std::to_string(cols));
  Impl& s = *impl_;
  s.rows = rows;
  s.cols = cols;
  FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&s.stream, cudaStreamNonBlocking));
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  FPLAY_CUDA_CHECK(cudaMalloc(&s.B, floats(std::max<std::size_t>(n, 1))));
  if (n) FPLAY_CUDA_CHECK(cudaMemcpy(s.B, B, floats(n), cudaMemcpyHostToDevice));
}

DenseGpu::~DenseGpu() = default;
int DenseGpu::nRows() const { return impl_->rows; }
int DenseGpu::nCols() const { return impl_->cols; }
cudaStream_t DenseGpu::stream() const { return impl_->stream; }
void DenseGpu::synchronize() const { FPLAY_CUDA_CHECK(cudaStreamSynchronize(impl_->stream)); }

void DenseGpu::apply(const float* dW, float* dOut, const float* dBase) {
  Impl& s = *impl_;
  if (s.rows == 0) return;
  const int threads = 256, blocks = (s.rows + threads - 1) / threads;
  denseGemvKernel<<<blocks, threads, floats(static_cast<std::size_t>(std::max(s.cols, 1))), s.stream>>>(
      s.B, s.rows, s.cols, dW, dBase, dOut);
  FPLAY_CUDA_CHECK_LAUNCH();
}

void DenseGpu::applyHost(const float* w, float* out, const float* base) {
  applyHostVia(impl_->rows, impl_->cols, impl_->stream, w, out, base,
               [&](const float* dW, float* dOut, const float* dBase) { apply(dW, dOut, dBase); });
}

}  // namespace fplay::gpu
