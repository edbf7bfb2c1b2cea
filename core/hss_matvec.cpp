// hss_matvec.cpp — up/down sweeps of y = H x (dense and banded bases), batched, and row extraction.
// Index: [basis helpers] [plan] [node steps] [sweeps] [row extraction]
#include "core/hss_matvec.h"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "core/banded_householder.h"
#include "core/error.h"
#include "core/gemv_kernels.h"
#include "core/half_float.h"

namespace fplay::core {

namespace {
using MapC = Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
using MapM = Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>>;

/// A float view of block b: the arena itself for a float32 block, else b decoded into this thread's scratch `slot`
/// (0: dense blocks, 1: banded tails), valid until the next view of that slot on this thread. Half blocks are
/// small (a node's generator), so the decoded copy stays in cache while the product reads it.
Eigen::Map<const Eigen::MatrixXf> view(const HssMatrix& H, const Block& b, int slot = 0) {
  if (b.precision == Precision::F32) return H.map(b);
  thread_local std::vector<float> scratch[2];
  std::vector<float>& s = scratch[slot];
  if (s.size() < b.size()) s.resize(b.size());
  H.decodeInto(b, s.data());
  return Eigen::Map<const Eigen::MatrixXf>(s.data(), b.rows, b.cols);
}

/// Work below this many arena floats runs on one thread (the OpenMP fork costs more than it saves).
constexpr std::size_t kParallelMinFloats = 1u << 15;
/// The sweeps run the 2^kCutLevel subtrees below this level in parallel (enough for dynamic load balance on 2-16
/// threads) and the nodes above it serially.
constexpr int kCutLevel = 4;

/// Rows [r0, r1) of op(M) X into Y (overwritten, or += when accumulate) for a dense column-major M (m x n): op = N
/// takes rows r0..r1 of M, op = T columns r0..r1 of M (as rows of Mᵀ). X: n x k (op = N) or m x k (op = T), leading
/// dimension ldx; Y: the full output with leading dimension ldy (rows r0..r1 are written). k == 1: one gemv of
/// gemv_kernels.h (run-time ISA dispatch; a row's result does not depend on r0, r1); k > 1: Eigen's GEMM.
void rowsTimes(const Eigen::Map<const Eigen::MatrixXf>& M, Trans op, int r0, int r1, const float* X, int ldx, int k,
               float* Y, int ldy, bool accumulate) {
  const int outRows = op == Trans::N ? static_cast<int>(M.rows()) : static_cast<int>(M.cols());
  const int inRows = op == Trans::N ? static_cast<int>(M.cols()) : static_cast<int>(M.rows());
  if (r1 <= r0 || k == 0) return;
  MapM y(Y + r0, r1 - r0, k, Eigen::OuterStride<>(ldy));
  if (inRows == 0) {
    if (!accumulate) y.setZero();
    return;
  }
  if (k == 1) {
    const std::size_t lda = static_cast<std::size_t>(M.rows());
    if (op == Trans::N)
      gemvN(r1 - r0, inRows, M.data() + r0, lda, X, Y + r0, accumulate);
    else
      gemvT(inRows, r1 - r0, M.data() + static_cast<std::size_t>(r0) * lda, lda, X, Y + r0, accumulate);
    return;
  }
  const bool whole = r0 == 0 && r1 == outRows;
  auto product = [&](const auto& Mop) {  // Mop: the r1 - r0 rows of op(M)
    MapC x(X, inRows, k, Eigen::OuterStride<>(ldx));
    if (accumulate) y.noalias() += Mop * x; else y.noalias() = Mop * x;
  };
  if (op == Trans::N) {
    if (whole) product(M); else product(M.middleRows(r0, r1 - r0));
  } else {
    if (whole) product(M.transpose()); else product(M.middleCols(r0, r1 - r0).transpose());
  }
}

/// Rows [r0, r1) of op(M) X for block b (rowsTimes' contract), decoding only what those rows read. A float32 block,
/// or the whole range, goes through view(). A half block's share of the rows is decoded into this thread's scratch
/// `slot`: op = T reads columns r0..r1 of M (one contiguous run of the column-major block), op = N rows r0..r1 of
/// each column (one run per column). The nodes above the cut split their rows across the team, so the team decodes
/// each top block once per matvec instead of once per thread; the arena stays the only copy of the values.
void blockRowsTimes(const HssMatrix& H, const Block& b, Trans op, int r0, int r1, const float* X, int ldx, int k,
                    float* Y, int ldy, bool accumulate, int slot = 0) {
  const int outRows = op == Trans::N ? b.rows : b.cols;
  if (b.precision == Precision::F32 || (r0 == 0 && r1 == outRows) || r1 <= r0) {
    rowsTimes(view(H, b, slot), op, r0, r1, X, ldx, k, Y, ldy, accumulate);
    return;
  }
  thread_local std::vector<float> panel[2];
  std::vector<float>& s = panel[slot];
  const int share = r1 - r0;
  const std::size_t n = static_cast<std::size_t>(share) * static_cast<std::size_t>(op == Trans::N ? b.cols : b.rows);
  if (s.size() < n) s.resize(n);
  const char* halves = reinterpret_cast<const char*>(H.arena() + b.offset);  // 2 bytes per value
  const std::size_t m = static_cast<std::size_t>(b.rows);
  if (op == Trans::T) {
    decodeHalves(b.precision, halves + 2 * m * static_cast<std::size_t>(r0), n, s.data());
    rowsTimes(Eigen::Map<const Eigen::MatrixXf>(s.data(), b.rows, share), op, 0, share, X, ldx, k, Y + r0, ldy,
              accumulate);
  } else {
    for (int c = 0; c < b.cols; ++c)
      decodeHalves(b.precision, halves + 2 * (m * static_cast<std::size_t>(c) + static_cast<std::size_t>(r0)),
                   static_cast<std::size_t>(share), s.data() + static_cast<std::size_t>(c) * share);
    rowsTimes(Eigen::Map<const Eigen::MatrixXf>(s.data(), share, b.cols), op, 0, share, X, ldx, k, Y + r0, ldy,
              accumulate);
  }
}
}  // namespace

// ---- [basis helpers] ------------------------------------------------------------------------------------------

void basisApply(const HssMatrix& H, int node, Basis which, Trans op, const float* X, int ldx, int k, float* Y,
                int ldy, bool accumulate) {
  const HssNode& n = H.node(node);
  if (!n.banded(which)) {
    const Block& b = n.dense(which);
    rowsTimes(view(H, b), op, 0, op == Trans::N ? b.rows : b.cols, X, ldx, k, Y, ldy, accumulate);
    return;
  }
  const BandedBlock& b = n.bandedForm(which);
  const int outRows = op == Trans::N ? b.m : b.n;
  if (outRows == 0 || k == 0) return;
  const float* v = view(H, b.v, 1).data();
  const float* tau = H.arena() + b.tau.offset;  // taus are float32 (hss_matrix.h)
  thread_local std::vector<float> tmp;
  if (accumulate) tmp.resize(static_cast<std::size_t>(outRows));
  for (int c = 0; c < k; ++c) {
    const float* xc = X + static_cast<std::size_t>(c) * ldx;
    float* yc = Y + static_cast<std::size_t>(c) * ldy;
    float* dst = accumulate ? tmp.data() : yc;
    if (op == Trans::N)
      bandedApply(b.m, b.n, v, tau, xc, dst);
    else
      bandedApplyT(b.m, b.n, v, tau, xc, dst);
    if (accumulate)
      for (int i = 0; i < outRows; ++i) yc[i] += tmp[static_cast<std::size_t>(i)];
  }
}

Eigen::MatrixXf basisDense(const HssMatrix& H, int node, Basis which) {
  const HssNode& n = H.node(node);
  if (!n.banded(which)) return H.decode(n.dense(which));
  const BandedBlock& b = n.bandedForm(which);
  Eigen::MatrixXf I = Eigen::MatrixXf::Identity(b.n, b.n);
  Eigen::MatrixXf out(b.m, b.n);
  basisApply(H, node, which, Trans::N, I.data(), b.n, b.n, out.data(), b.m);
  return out;
}

// ---- [plan] ---------------------------------------------------------------------------------------------------

HssSweepPlan makeSweepPlan(const HssMatrix& H) {
  HssSweepPlan plan;
  const std::size_t nn = H.nodes.size();
  plan.gOffset.assign(nn, 0);
  plan.fOffset.assign(nn, 0);
  int g = 0, f = 0;
  for (std::size_t k = 0; k < nn; ++k) {
    const HssNode& n = H.nodes[k];
    if (n.isLeaf()) {
      plan.maxLeafRows = std::max(plan.maxLeafRows, n.nRows);
      continue;
    }
    const HssNode& a = H.node(n.child[0]);
    const HssNode& b = H.node(n.child[1]);
    plan.gOffset[static_cast<std::size_t>(n.child[0])] = g;
    plan.gOffset[static_cast<std::size_t>(n.child[1])] = g + a.kv();
    g += a.kv() + b.kv();
    plan.fOffset[static_cast<std::size_t>(n.child[0])] = f;
    plan.fOffset[static_cast<std::size_t>(n.child[1])] = f + a.ku();
    f += a.ku() + b.ku();
  }
  plan.gSize = g;
  plan.fSize = f;
  const int cut = std::min(kCutLevel, H.nLevels() - 1);
  for (int l = 0; l < cut; ++l)
    for (int id : H.levels[static_cast<std::size_t>(l)]) plan.top.push_back(id);
  if (H.nLevels() > 0) plan.subtrees = H.levels[static_cast<std::size_t>(cut)];
  return plan;
}

// ---- [node steps] ---------------------------------------------------------------------------------------------
// One function per sweep step, over a range of its output rows: the subtree walks ask for all rows, the nodes
// above the cut for this thread's share.

namespace {
struct SweepCtx {
  const HssMatrix& H;
  const HssSweepPlan& plan;
  const float* x;
  int k;
  float* g;
  float* f;
  float* y;
  const int* rowMap;
  int ldg, ldf;
  float* gOf(int id) const { return g + plan.gOffset[static_cast<std::size_t>(id)]; }
  float* fOf(int id) const { return f + plan.fOffset[static_cast<std::size_t>(id)]; }
};

/// Rows [r0, r1) of node id's up-sweep output g_k = V_kᵀ x(c_k) (leaf) or g_p = V_pᵀ [g_a; g_b] (inner). A banded
/// V is one reflector chain: the range that starts at row 0 computes all kv rows, any other range none.
void upRows(const SweepCtx& c, int id, int r0, int r1) {
  const HssNode& n = c.H.node(id);
  if (n.parent < 0 || n.kv() == 0 || r1 <= r0) return;  // the root has no V
  const float* in = n.isLeaf() ? c.x + n.col0 : c.gOf(n.child[0]);  // [g_a; g_b] are adjacent
  const int ldin = n.isLeaf() ? c.H.nCols : c.ldg;
  if (n.vBanded) {
    if (r0 == 0) basisApply(c.H, id, Basis::V, Trans::T, in, ldin, c.k, c.gOf(id), c.ldg);
    return;
  }
  blockRowsTimes(c.H, n.V, Trans::T, r0, r1, in, ldin, c.k, c.gOf(id), c.ldg, false);
}

/// Rows [r0, r1) of inner node id's down-sweep output [f_a; f_b] = U_p f_p + [B01 g_b; B10 g_a] (mu = ku_a + ku_b
/// rows; U_p f_p = 0 at the root and for ku_p = 0). withTransfer = false: the rows already hold U_p f_p (a banded
/// U_p, applied whole by the caller) and only the couplings are added. A banded U_p with withTransfer is applied
/// whole, so the range must then be [0, mu).
void downRows(const SweepCtx& c, int id, int r0, int r1, bool withTransfer) {
  const HssMatrix& H = c.H;
  const HssNode& n = H.node(id);
  if (r1 <= r0) return;
  const int kua = H.child(id, 0).ku();
  float* fab = c.fOf(n.child[0]);  // [f_a; f_b] are adjacent
  if (withTransfer) {
    if (n.parent < 0 || n.ku() == 0)
      MapM(fab + r0, r1 - r0, c.k, Eigen::OuterStride<>(c.ldf)).setZero();
    else if (n.uBanded)
      basisApply(H, id, Basis::U, Trans::N, c.fOf(id), c.ldf, c.k, fab, c.ldf);
    else
      blockRowsTimes(H, n.U, Trans::N, r0, r1, c.fOf(id), c.ldf, c.k, fab, c.ldf, false);
  }
  // f_a += B01 g_b on rows [0, ku_a), f_b += B10 g_a on rows [ku_a, mu)
  if (!n.B01.empty() && r0 < kua)
    blockRowsTimes(H, n.B01, Trans::N, r0, std::min(r1, kua), c.gOf(n.child[1]), c.ldg, c.k, fab, c.ldf, true);
  if (!n.B10.empty() && r1 > kua)
    blockRowsTimes(H, n.B10, Trans::N, std::max(r0, kua) - kua, r1 - kua, c.gOf(n.child[0]), c.ldg, c.k, fab + kua,
                   c.ldf, true);
}

/// Leaf k: y(r_k) = D_k x(c_k) + U_k f_k, through `scratch` (P applied on the way out when rowMap is set).
void leafRows(const SweepCtx& c, int id, std::vector<float>& scratch) {
  const HssMatrix& H = c.H;
  const HssNode& n = H.node(id);
  const int m = n.nRows, k = c.k;
  scratch.resize(static_cast<std::size_t>(m) * static_cast<std::size_t>(k));
  float* t = scratch.data();
  if (n.ku() > 0)
    basisApply(H, id, Basis::U, Trans::N, c.fOf(id), c.ldf, k, t, m);
  else
    MapM(t, m, k, Eigen::OuterStride<>(m)).setZero();
  if (!n.D.empty()) rowsTimes(view(H, n.D), Trans::N, 0, m, c.x + n.col0, H.nCols, k, t, m, true);
  const int v0 = n.row0 / 3, nv = m / 3;
  for (int col = 0; col < k; ++col) {
    float* yc = c.y + static_cast<std::size_t>(col) * static_cast<std::size_t>(H.nRows);
    const float* tc = t + static_cast<std::size_t>(col) * static_cast<std::size_t>(m);
    if (!c.rowMap) {
      std::memcpy(yc + n.row0, tc, sizeof(float) * static_cast<std::size_t>(m));
    } else {
      for (int v = 0; v < nv; ++v) {
        float* dst = yc + 3 * static_cast<std::size_t>(c.rowMap[v0 + v]);
        dst[0] = tc[3 * v];
        dst[1] = tc[3 * v + 1];
        dst[2] = tc[3 * v + 2];
      }
    }
  }
}

int downOutputRows(const HssMatrix& H, int id) { return H.child(id, 0).ku() + H.child(id, 1).ku(); }

void upSubtree(const SweepCtx& c, int id) {
  const HssNode& n = c.H.node(id);
  if (!n.isLeaf()) {
    upSubtree(c, n.child[0]);
    upSubtree(c, n.child[1]);
  }
  upRows(c, id, 0, n.kv());
}

void downSubtree(const SweepCtx& c, int id, std::vector<float>& scratch) {
  const HssNode& n = c.H.node(id);
  if (n.isLeaf()) {
    leafRows(c, id, scratch);
    return;
  }
  downRows(c, id, 0, downOutputRows(c.H, id), true);
  downSubtree(c, n.child[0], scratch);
  downSubtree(c, n.child[1], scratch);
}

// Top nodes (above the cut) are few but large (the root's couplings and the level 1-3 transfer matrices hold
// ~10% of the arena): their output rows are split across the team, one barrier per node, so no core idles there.

/// Rows [r0, r1) of n items for this thread's share (static chunks, multiples of 8 rows for SIMD alignment).
void myRows(int n, int& r0, int& r1) {
  const int t = omp_get_num_threads(), i = omp_get_thread_num();
  const int chunk = ((n + t - 1) / t + 7) / 8 * 8;
  r0 = std::min(n, i * chunk);
  r1 = std::min(n, r0 + chunk);
}
}  // namespace

// ---- [sweeps] -------------------------------------------------------------------------------------------------
// Parallel layout: the subtrees rooted at the cut level (plan.subtrees) are independent in both sweeps, so each
// sweep is ONE parallel loop over subtrees (dynamic schedule, no per-level barriers, which cost a scheduler
// slice each when cores are oversubscribed) plus a short pass over the few nodes above the cut, each split by rows
// across the team (upRows / downRows on this thread's share).

void upSweep(const HssMatrix& H, const HssSweepPlan& plan, const float* x, int k, float* g) {
  const SweepCtx c{H, plan, x, k, g, nullptr, nullptr, nullptr, std::max(plan.gSize, 1), std::max(plan.fSize, 1)};
  const bool par = H.arenaFloats() * static_cast<std::size_t>(k) >= kParallelMinFloats;
  const int ns = static_cast<int>(plan.subtrees.size());
#pragma omp parallel if (par)
  {
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < ns; ++i) upSubtree(c, plan.subtrees[static_cast<std::size_t>(i)]);
    for (auto it = plan.top.rbegin(); it != plan.top.rend(); ++it) {
      const HssNode& n = H.node(*it);
      if (n.parent < 0 || n.kv() == 0) continue;  // same for every thread: no barrier needed
      int r0 = 0, r1 = 0;
      myRows(n.kv(), r0, r1);
      upRows(c, *it, r0, r1);
#pragma omp barrier
    }
  }
}

void downSweep(const HssMatrix& H, const HssSweepPlan& plan, const float* x, const float* g, int k, float* f,
               float* y, const int* rowMap) {
  const SweepCtx c{H, plan, x, k, const_cast<float*>(g), f, y, rowMap, std::max(plan.gSize, 1), std::max(plan.fSize, 1)};
  const bool par = H.arenaFloats() * static_cast<std::size_t>(k) >= kParallelMinFloats;
  const int ns = static_cast<int>(plan.subtrees.size());
#pragma omp parallel if (par)
  {
    for (int id : plan.top) {
      const HssNode& n = H.node(id);
      const int mu = downOutputRows(H, id);
      if (mu == 0) continue;  // same for every thread
      const bool bandedTransfer = n.parent >= 0 && n.ku() > 0 && n.uBanded;
      if (bandedTransfer) {  // one reflector chain over all mu rows, before the rows are shared out
#pragma omp single
        basisApply(H, id, Basis::U, Trans::N, c.fOf(id), c.ldf, k, c.fOf(n.child[0]), c.ldf);
      }
      int r0 = 0, r1 = 0;
      myRows(mu, r0, r1);
      downRows(c, id, r0, r1, !bandedTransfer);
#pragma omp barrier
    }
    thread_local std::vector<float> scratch;
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < ns; ++i) downSubtree(c, plan.subtrees[static_cast<std::size_t>(i)], scratch);
  }
}

void hssMatvec(const HssMatrix& H, const float* x, int k, float* y) {
  if (k < 0) throw InvalidInput("hssMatvec: k: expected >= 0, got " + std::to_string(k));
  if (k == 0) return;
  const HssSweepPlan plan = makeSweepPlan(H);
  std::vector<float> g(static_cast<std::size_t>(plan.gSize) * k), f(static_cast<std::size_t>(plan.fSize) * k);
  upSweep(H, plan, x, k, g.data());
  downSweep(H, plan, x, g.data(), k, f.data(), y);
}

// ---- [row extraction] -----------------------------------------------------------------------------------------

namespace {
/// out(S, c_b) = (V̂_b Mt)ᵀ where Mt is kv_b x |S| and V̂_b is node b's full column basis.
void expandV(const HssMatrix& H, int b, const Eigen::MatrixXf& Mt, const std::vector<int>& outRows,
             Eigen::MatrixXf& out) {
  const HssNode& n = H.node(b);
  if (n.kv() == 0) return;
  const int s = static_cast<int>(Mt.cols());
  const int m = n.vBanded ? n.Vb.m : n.V.rows;
  Eigen::MatrixXf N(m, s);
  basisApply(H, b, Basis::V, Trans::N, Mt.data(), static_cast<int>(Mt.rows()), s, N.data(), m);
  if (n.isLeaf()) {
    for (int i = 0; i < s; ++i) out.block(outRows[static_cast<std::size_t>(i)], n.col0, 1, n.nCols) += N.col(i).transpose();
    return;
  }
  const int kc = H.node(n.child[0]).kv();
  expandV(H, n.child[0], N.topRows(kc), outRows, out);
  expandV(H, n.child[1], N.bottomRows(m - kc), outRows, out);
}
}  // namespace

Eigen::MatrixXf hssRows(const HssMatrix& H, const std::vector<int>& vertices) {
  const int nv = H.nRows / 3;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (vertices[i] < 0 || vertices[i] >= nv)
      throw InvalidInput("hssRows: vertices[" + std::to_string(i) + "]: expected 0.." + std::to_string(nv - 1) +
                         ", got " + std::to_string(vertices[i]));
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(vertices.size()), H.nCols);
  if (vertices.empty()) return out;
  // group the requested rows by leaf
  std::vector<std::vector<int>> byLeaf(H.nodes.size());  // indices into vertices
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const int row = 3 * vertices[i];
    int k = 0;
    while (!H.node(k).isLeaf()) {
      const HssNode& n = H.node(k);
      const HssNode& a = H.node(n.child[0]);
      k = row < a.row0 + a.nRows ? n.child[0] : n.child[1];
    }
    byLeaf[static_cast<std::size_t>(k)].push_back(static_cast<int>(i));
  }
  for (std::size_t leaf = 0; leaf < H.nodes.size(); ++leaf) {
    const std::vector<int>& sel = byLeaf[leaf];
    if (sel.empty()) continue;
    const HssNode& n = H.nodes[leaf];
    const int s = 3 * static_cast<int>(sel.size());
    std::vector<int> outRows(static_cast<std::size_t>(s));
    std::vector<int> localRows(static_cast<std::size_t>(s));
    for (std::size_t j = 0; j < sel.size(); ++j)
      for (int c = 0; c < 3; ++c) {
        outRows[3 * j + c] = 3 * sel[j] + c;
        localRows[3 * j + c] = 3 * vertices[static_cast<std::size_t>(sel[j])] + c - n.row0;
      }
    const Eigen::MatrixXf D = H.decode(n.D);
    for (int i = 0; i < s; ++i) out.block(outRows[i], n.col0, 1, n.nCols) = D.row(localRows[i]);
    if (n.parent < 0 || n.ku() == 0) continue;
    // Zt = U_kᵀ E_S: ku x s
    Eigen::MatrixXf E = Eigen::MatrixXf::Zero(n.nRows, s);
    for (int i = 0; i < s; ++i) E(localRows[i], i) = 1.0f;
    Eigen::MatrixXf Zt(n.ku(), s);
    basisApply(H, static_cast<int>(leaf), Basis::U, Trans::T, E.data(), n.nRows, s, Zt.data(), n.ku());
    int a = static_cast<int>(leaf);
    while (H.node(a).parent >= 0 && Zt.rows() > 0) {
      const int p = H.node(a).parent;
      const HssNode& pn = H.node(p);
      const bool first = pn.child[0] == a;
      const int b = first ? pn.child[1] : pn.child[0];
      const Block& Bab = first ? pn.B01 : pn.B10;
      if (!Bab.empty()) {
        const Eigen::MatrixXf Mt = H.decode(Bab).transpose() * Zt;  // kv_b x s
        expandV(H, b, Mt, outRows, out);
      }
      if (pn.parent < 0 || pn.ku() == 0) break;
      const int kua = H.node(pn.child[0]).ku();
      const int kub = H.node(pn.child[1]).ku();
      Eigen::MatrixXf X = Eigen::MatrixXf::Zero(kua + kub, s);
      X.middleRows(first ? 0 : kua, Zt.rows()) = Zt;
      Eigen::MatrixXf Zp(pn.ku(), s);
      basisApply(H, p, Basis::U, Trans::T, X.data(), kua + kub, s, Zp.data(), pn.ku());
      Zt.swap(Zp);
      a = p;
    }
  }
  return out;
}

}  // namespace fplay::core
