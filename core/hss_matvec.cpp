// hss_matvec.cpp — up/down sweeps of y = H x (dense and banded bases), batched, and row extraction.
// Index: [basis helpers] [plan] [sweeps] [row extraction]
#include "core/hss_matvec.h"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "core/banded_householder.h"
#include "core/error.h"

namespace fplay::core {

namespace {
using MapC = Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
using MapM = Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>>;

const Block& denseBasis(const HssNode& n, char which) { return which == 'U' ? n.U : n.V; }
const BandedBlock& bandedBasis(const HssNode& n, char which) { return which == 'U' ? n.Ub : n.Vb; }
bool isBanded(const HssNode& n, char which) { return which == 'U' ? n.uBanded : n.vBanded; }

/// Work below this many arena floats runs on one thread (the OpenMP fork costs more than it saves).
constexpr std::size_t kParallelMinFloats = 1u << 15;
/// The sweeps run the 2^kCutLevel subtrees below this level in parallel (enough for dynamic load balance on 2-16
/// threads) and the nodes above it serially.
constexpr int kCutLevel = 4;
}  // namespace

// ---- [basis helpers] ------------------------------------------------------------------------------------------

void basisApply(const HssMatrix& H, int node, char which, const float* X, int ldx, int k, float* Y, int ldy,
                bool accumulate) {
  const HssNode& n = H.node(node);
  if (!isBanded(n, which)) {
    const Block& b = denseBasis(n, which);
    if (b.rows == 0 || k == 0) return;
    MapM y(Y, b.rows, k, Eigen::OuterStride<>(ldy));
    if (b.cols == 0) {
      if (!accumulate) y.setZero();
      return;
    }
    const Eigen::Map<const Eigen::MatrixXf> m = H.map(b);
    MapC x(X, b.cols, k, Eigen::OuterStride<>(ldx));
    if (k == 1) {
      Eigen::Map<Eigen::VectorXf> yv(Y, b.rows);
      Eigen::Map<const Eigen::VectorXf> xv(X, b.cols);
      if (accumulate) yv.noalias() += m * xv; else yv.noalias() = m * xv;
    } else {
      if (accumulate) y.noalias() += m * x; else y.noalias() = m * x;
    }
    return;
  }
  const BandedBlock& b = bandedBasis(n, which);
  if (b.m == 0 || k == 0) return;
  const float* v = H.arena() + b.v.offset;
  const float* tau = H.arena() + b.tau.offset;
  if (!accumulate) {
    for (int c = 0; c < k; ++c)
      bandedApply(b.m, b.n, v, tau, X + static_cast<std::size_t>(c) * ldx, Y + static_cast<std::size_t>(c) * ldy);
    return;
  }
  thread_local std::vector<float> tmp;
  tmp.resize(static_cast<std::size_t>(b.m));
  for (int c = 0; c < k; ++c) {
    bandedApply(b.m, b.n, v, tau, X + static_cast<std::size_t>(c) * ldx, tmp.data());
    float* yc = Y + static_cast<std::size_t>(c) * ldy;
    for (int i = 0; i < b.m; ++i) yc[i] += tmp[static_cast<std::size_t>(i)];
  }
}

void basisApplyT(const HssMatrix& H, int node, char which, const float* X, int ldx, int k, float* Y, int ldy,
                 bool accumulate) {
  const HssNode& n = H.node(node);
  if (!isBanded(n, which)) {
    const Block& b = denseBasis(n, which);
    if (b.cols == 0 || k == 0) return;
    MapM y(Y, b.cols, k, Eigen::OuterStride<>(ldy));
    if (b.rows == 0) {
      if (!accumulate) y.setZero();
      return;
    }
    const Eigen::Map<const Eigen::MatrixXf> m = H.map(b);
    MapC x(X, b.rows, k, Eigen::OuterStride<>(ldx));
    if (k == 1) {
      Eigen::Map<Eigen::VectorXf> yv(Y, b.cols);
      Eigen::Map<const Eigen::VectorXf> xv(X, b.rows);
      if (accumulate) yv.noalias() += m.transpose() * xv; else yv.noalias() = m.transpose() * xv;
    } else {
      if (accumulate) y.noalias() += m.transpose() * x; else y.noalias() = m.transpose() * x;
    }
    return;
  }
  const BandedBlock& b = bandedBasis(n, which);
  if (b.n == 0 || k == 0) return;
  const float* v = H.arena() + b.v.offset;
  const float* tau = H.arena() + b.tau.offset;
  thread_local std::vector<float> tmp;
  tmp.resize(static_cast<std::size_t>(b.n));
  for (int c = 0; c < k; ++c) {
    float* yc = Y + static_cast<std::size_t>(c) * ldy;
    bandedApplyT(b.m, b.n, v, tau, X + static_cast<std::size_t>(c) * ldx, accumulate ? tmp.data() : yc);
    if (accumulate)
      for (int i = 0; i < b.n; ++i) yc[i] += tmp[static_cast<std::size_t>(i)];
  }
}

Eigen::MatrixXf basisDense(const HssMatrix& H, int node, char which) {
  const HssNode& n = H.node(node);
  if (!isBanded(n, which)) return H.map(denseBasis(n, which));
  const BandedBlock& b = bandedBasis(n, which);
  Eigen::MatrixXf I = Eigen::MatrixXf::Identity(b.n, b.n);
  Eigen::MatrixXf out(b.m, b.n);
  basisApply(H, node, which, I.data(), b.n, b.n, out.data(), b.m);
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

// ---- [sweeps] -------------------------------------------------------------------------------------------------
// Parallel layout: the subtrees rooted at the cut level (plan.subtrees) are independent in both sweeps, so each
// sweep is ONE parallel loop over subtrees (dynamic schedule, no per-level barriers, which cost a scheduler
// slice each when cores are oversubscribed) plus a short serial pass over the few nodes above the cut.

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
};

void upNode(const SweepCtx& c, int id) {
  const HssNode& n = c.H.node(id);
  if (n.parent < 0 || n.kv() == 0) return;
  float* gk = c.g + c.plan.gOffset[static_cast<std::size_t>(id)];
  if (n.isLeaf())
    basisApplyT(c.H, id, 'V', c.x + n.col0, c.H.nCols, c.k, gk, c.ldg);
  else
    basisApplyT(c.H, id, 'V', c.g + c.plan.gOffset[static_cast<std::size_t>(n.child[0])], c.ldg, c.k, gk, c.ldg);
}

void upSubtree(const SweepCtx& c, int id) {
  const HssNode& n = c.H.node(id);
  if (!n.isLeaf()) {
    upSubtree(c, n.child[0]);
    upSubtree(c, n.child[1]);
  }
  upNode(c, id);
}

void downNode(const SweepCtx& c, int id, std::vector<float>& scratch) {
  const HssMatrix& H = c.H;
  const int k = c.k, ldf = c.ldf, ldg = c.ldg;
  const HssNode& n = H.node(id);
  if (!n.isLeaf()) {
    const int ia = n.child[0], ib = n.child[1];
    const HssNode& a = H.node(ia);
    const HssNode& b = H.node(ib);
    float* fa = c.f + c.plan.fOffset[static_cast<std::size_t>(ia)];
    float* fb = c.f + c.plan.fOffset[static_cast<std::size_t>(ib)];
    const int mu = a.ku() + b.ku();
    if (mu == 0) return;
    if (n.parent < 0 || n.ku() == 0)
      MapM(fa, mu, k, Eigen::OuterStride<>(ldf)).setZero();
    else
      basisApply(H, id, 'U', c.f + c.plan.fOffset[static_cast<std::size_t>(id)], ldf, k, fa, ldf);
    const float* ga = c.g + c.plan.gOffset[static_cast<std::size_t>(ia)];
    const float* gb = c.g + c.plan.gOffset[static_cast<std::size_t>(ib)];
    if (!n.B01.empty()) {
      if (k == 1)
        Eigen::Map<Eigen::VectorXf>(fa, a.ku()).noalias() += H.map(n.B01) * Eigen::Map<const Eigen::VectorXf>(gb, b.kv());
      else
        MapM(fa, a.ku(), k, Eigen::OuterStride<>(ldf)).noalias() +=
            H.map(n.B01) * MapC(gb, b.kv(), k, Eigen::OuterStride<>(ldg));
    }
    if (!n.B10.empty()) {
      if (k == 1)
        Eigen::Map<Eigen::VectorXf>(fb, b.ku()).noalias() += H.map(n.B10) * Eigen::Map<const Eigen::VectorXf>(ga, a.kv());
      else
        MapM(fb, b.ku(), k, Eigen::OuterStride<>(ldf)).noalias() +=
            H.map(n.B10) * MapC(ga, a.kv(), k, Eigen::OuterStride<>(ldg));
    }
    return;
  }
  // leaf: y(r_k) = D_k x(c_k) + U_k f_k
  const int m = n.nRows;
  scratch.resize(static_cast<std::size_t>(m) * static_cast<std::size_t>(k));
  float* t = scratch.data();
  MapM tm(t, m, k, Eigen::OuterStride<>(m));
  if (n.ku() > 0)
    basisApply(H, id, 'U', c.f + c.plan.fOffset[static_cast<std::size_t>(id)], ldf, k, t, m);
  else
    tm.setZero();
  if (!n.D.empty()) {
    if (k == 1)
      Eigen::Map<Eigen::VectorXf>(t, m).noalias() += H.map(n.D) * Eigen::Map<const Eigen::VectorXf>(c.x + n.col0, n.nCols);
    else
      tm.noalias() += H.map(n.D) * MapC(c.x + n.col0, n.nCols, k, Eigen::OuterStride<>(H.nCols));
  }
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

void downSubtree(const SweepCtx& c, int id, std::vector<float>& scratch) {
  downNode(c, id, scratch);
  const HssNode& n = c.H.node(id);
  if (!n.isLeaf()) {
    downSubtree(c, n.child[0], scratch);
    downSubtree(c, n.child[1], scratch);
  }
}
}  // namespace

// Top nodes (above the cut) are few but large (the root's couplings and the level 1-3 transfer matrices hold
// ~10% of the arena): their output rows are split across the team, one omp-for per node, so no core idles there.
namespace {
/// Rows [r0, r1) of n items for this thread's share (static chunks, multiples of 8 rows for SIMD alignment).
void myRows(int n, int& r0, int& r1) {
  const int t = omp_get_num_threads(), i = omp_get_thread_num();
  const int chunk = ((n + t - 1) / t + 7) / 8 * 8;
  r0 = std::min(n, i * chunk);
  r1 = std::min(n, r0 + chunk);
}

/// Y(r0:r1, :) (+)= M(r0:r1, :) X for a dense column-major M (m x n).
void rowsTimes(const Eigen::Map<const Eigen::MatrixXf>& M, int r0, int r1, const float* X, int ldx, int k, float* Y,
               int ldy, bool accumulate) {
  if (r1 <= r0) return;
  MapM y(Y + r0, r1 - r0, k, Eigen::OuterStride<>(ldy));
  if (M.cols() == 0) {
    if (!accumulate) y.setZero();
    return;
  }
  MapC x(X, M.cols(), k, Eigen::OuterStride<>(ldx));
  if (accumulate) y.noalias() += M.middleRows(r0, r1 - r0) * x; else y.noalias() = M.middleRows(r0, r1 - r0) * x;
}

/// Inside a parallel region: the up-sweep step of top node `id`, g_p = V_pᵀ [g_a; g_b], split by output row.
void upNodeShared(const SweepCtx& c, int id) {
  const HssNode& n = c.H.node(id);
  if (n.parent < 0 || n.kv() == 0) return;
  if (n.vBanded) {
#pragma omp single
    upNode(c, id);
    return;
  }
  int r0 = 0, r1 = 0;
  myRows(n.kv(), r0, r1);
  if (r1 > r0) {
    const Eigen::Map<const Eigen::MatrixXf> Vt = c.H.map(n.V);
    const float* gab = c.g + c.plan.gOffset[static_cast<std::size_t>(n.child[0])];
    float* gk = c.g + c.plan.gOffset[static_cast<std::size_t>(id)];
    MapM(gk + r0, r1 - r0, c.k, Eigen::OuterStride<>(c.ldg)).noalias() =
        Vt.middleCols(r0, r1 - r0).transpose() * MapC(gab, Vt.rows(), c.k, Eigen::OuterStride<>(c.ldg));
  }
#pragma omp barrier
}

/// Inside a parallel region: the down-sweep step of top (inner) node `id`, split by output row of [f_a; f_b].
void downNodeShared(const SweepCtx& c, int id) {
  const HssMatrix& H = c.H;
  const HssNode& n = H.node(id);
  const int ia = n.child[0], ib = n.child[1];
  const HssNode& a = H.node(ia);
  const HssNode& b = H.node(ib);
  const int kua = a.ku(), mu = kua + b.ku();
  if (mu == 0) return;
  float* fab = c.f + c.plan.fOffset[static_cast<std::size_t>(ia)];  // [f_a; f_b] are adjacent
  const float* fp = c.f + c.plan.fOffset[static_cast<std::size_t>(id)];
  const bool noU = n.parent < 0 || n.ku() == 0;
  if (!noU && n.uBanded) {
#pragma omp single
    basisApply(H, id, 'U', fp, c.ldf, c.k, fab, c.ldf);
  }
  int r0 = 0, r1 = 0;
  myRows(mu, r0, r1);
  if (r1 > r0) {
    if (noU)
      MapM(fab + r0, r1 - r0, c.k, Eigen::OuterStride<>(c.ldf)).setZero();
    else if (!n.uBanded)
      rowsTimes(H.map(n.U), r0, r1, fp, c.ldf, c.k, fab, c.ldf, false);
    // f_a += B01 g_b on rows [0, ku_a), f_b += B10 g_a on rows [ku_a, mu)
    const float* ga = c.g + c.plan.gOffset[static_cast<std::size_t>(ia)];
    const float* gb = c.g + c.plan.gOffset[static_cast<std::size_t>(ib)];
    if (!n.B01.empty() && r0 < kua)
      rowsTimes(H.map(n.B01), r0, std::min(r1, kua), gb, c.ldg, c.k, fab, c.ldf, true);
    if (!n.B10.empty() && r1 > kua)
      rowsTimes(H.map(n.B10), std::max(r0, kua) - kua, r1 - kua, ga, c.ldg, c.k, fab + kua, c.ldf, true);
  }
#pragma omp barrier
}
}  // namespace

void upSweep(const HssMatrix& H, const HssSweepPlan& plan, const float* x, int k, float* g) {
  const SweepCtx c{H, plan, x, k, g, nullptr, nullptr, nullptr, std::max(plan.gSize, 1), std::max(plan.fSize, 1)};
  const bool par = H.arenaFloats() * static_cast<std::size_t>(k) >= kParallelMinFloats;
  const int ns = static_cast<int>(plan.subtrees.size());
#pragma omp parallel if (par)
  {
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < ns; ++i) upSubtree(c, plan.subtrees[static_cast<std::size_t>(i)]);
    for (auto it = plan.top.rbegin(); it != plan.top.rend(); ++it) upNodeShared(c, *it);
  }
}

void downSweep(const HssMatrix& H, const HssSweepPlan& plan, const float* x, const float* g, int k, float* f,
               float* y, const int* rowMap) {
  const SweepCtx c{H, plan, x, k, const_cast<float*>(g), f, y, rowMap, std::max(plan.gSize, 1), std::max(plan.fSize, 1)};
  const bool par = H.arenaFloats() * static_cast<std::size_t>(k) >= kParallelMinFloats;
  const int ns = static_cast<int>(plan.subtrees.size());
#pragma omp parallel if (par)
  {
    for (int id : plan.top) downNodeShared(c, id);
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
  basisApply(H, b, 'V', Mt.data(), static_cast<int>(Mt.rows()), s, N.data(), m);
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
    const Eigen::Map<const Eigen::MatrixXf> D = H.map(n.D);
    for (int i = 0; i < s; ++i) out.block(outRows[i], n.col0, 1, n.nCols) = D.row(localRows[i]);
    if (n.parent < 0 || n.ku() == 0) continue;
    // Zt = U_kᵀ E_S: ku x s
    Eigen::MatrixXf E = Eigen::MatrixXf::Zero(n.nRows, s);
    for (int i = 0; i < s; ++i) E(localRows[i], i) = 1.0f;
    Eigen::MatrixXf Zt(n.ku(), s);
    basisApplyT(H, static_cast<int>(leaf), 'U', E.data(), n.nRows, s, Zt.data(), n.ku());
    int a = static_cast<int>(leaf);
    while (H.node(a).parent >= 0 && Zt.rows() > 0) {
      const int p = H.node(a).parent;
      const HssNode& pn = H.node(p);
      const bool first = pn.child[0] == a;
      const int b = first ? pn.child[1] : pn.child[0];
      const Block& Bab = first ? pn.B01 : pn.B10;
      if (!Bab.empty()) {
        const Eigen::MatrixXf Mt = H.map(Bab).transpose() * Zt;  // kv_b x s
        expandV(H, b, Mt, outRows, out);
      }
      if (pn.parent < 0 || pn.ku() == 0) break;
      const int kua = H.node(pn.child[0]).ku();
      const int kub = H.node(pn.child[1]).ku();
      Eigen::MatrixXf X = Eigen::MatrixXf::Zero(kua + kub, s);
      X.middleRows(first ? 0 : kua, Zt.rows()) = Zt;
      Eigen::MatrixXf Zp(pn.ku(), s);
      basisApplyT(H, p, 'U', X.data(), kua + kub, s, Zp.data(), pn.ku());
      Zt.swap(Zp);
      a = p;
    }
  }
  return out;
}

}  // namespace fplay::core
