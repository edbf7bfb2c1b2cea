// hss_flat.cpp — the flat (two-step) form of an HSS matrix (formulas in hss_flat.h).
#include "core/hss_flat.h"

#include <algorithm>

#include "core/error.h"
#include "core/gemv_kernels.h"
#include "core/hss_matvec.h"

namespace fplay::core {

std::size_t HssFlat::storageBytes() const {
  return (arena.size() + static_cast<std::size_t>(F.size()) + p.size() + q.size()) * 4;
}

HssFlat flattenHss(const HssMatrix& H) {
  H.validate();
  HssFlat Hf;
  Hf.nRows = H.nRows;
  Hf.nCols = H.nCols;
  Hf.p = H.p;
  Hf.q = H.q;
  Hf.tau = H.tau;
  const HssSweepPlan plan = makeSweepPlan(H);

  // Leaves in row order (the order of the permuted rows), with their D_k and dense U_k.
  std::vector<int> leafIds;
  for (int id = 0; id < static_cast<int>(H.nodes.size()); ++id)
    if (H.node(id).isLeaf()) leafIds.push_back(id);
  std::sort(leafIds.begin(), leafIds.end(), [&](int a, int b) { return H.node(a).row0 < H.node(b).row0; });
  for (int id : leafIds) {
    const HssNode& n = H.node(id);
    HssFlatLeaf L;
    L.row0 = n.row0;
    L.nRows = n.nRows;
    L.col0 = n.col0;
    L.nCols = n.nCols;
    L.ku = n.parent < 0 ? 0 : n.ku();
    L.fOffset = Hf.fRows;
    Hf.fRows += L.ku;
    L.D = Hf.arena.size();
    const Eigen::MatrixXf D = H.decode(n.D);  // half blocks decoded: the flat form is float32
    Hf.arena.insert(Hf.arena.end(), D.data(), D.data() + D.size());
    L.U = Hf.arena.size();
    if (L.ku > 0) {
      const Eigen::MatrixXf U = basisDense(H, id, Basis::U);
      FPLAY_ASSERT(U.rows() == n.nRows && U.cols() == L.ku, "flattenHss: leaf U shape");
      Hf.arena.insert(Hf.arena.end(), U.data(), U.data() + U.size());
    }
    Hf.leaves.push_back(L);
  }

  // F: the leaves' f for every unit vector e_j (the sweeps are linear in x), in batches that bound the scratch.
  const int T = H.nCols;
  Hf.F.setZero(Hf.fRows, T);
  if (Hf.fRows == 0 || T == 0) return Hf;
  const int batch = std::max(1, std::min(T, static_cast<int>((std::size_t(16) << 20) / std::max(1, H.nRows))));
  Eigen::MatrixXf X, g, f, y;
  for (int j0 = 0; j0 < T; j0 += batch) {
    const int kb = std::min(batch, T - j0);
    X.setZero(T, kb);
    for (int j = 0; j < kb; ++j) X(j0 + j, j) = 1.0f;
    g.resize(std::max(plan.gSize, 1), kb);
    f.resize(std::max(plan.fSize, 1), kb);
    y.resize(H.nRows, kb);
    upSweep(H, plan, X.data(), kb, g.data());
    downSweep(H, plan, X.data(), g.data(), kb, f.data(), y.data());
    for (std::size_t i = 0; i < leafIds.size(); ++i) {
      const HssFlatLeaf& L = Hf.leaves[i];
      if (L.ku == 0) continue;
      Hf.F.block(L.fOffset, j0, L.ku, kb) = f.block(plan.fOffset[leafIds[i]], 0, L.ku, kb);
    }
  }
  return Hf;
}

void flatMatvec(const HssFlat& Hf, const float* x, float* f, float* y, const int* rowMap) {
  constexpr int kRowBlock = 256;
  const int nBlocks = (Hf.fRows + kRowBlock - 1) / kRowBlock;
  const std::size_t ldF = static_cast<std::size_t>(std::max<Eigen::Index>(Hf.F.rows(), 1));
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int b = 0; b < nBlocks; ++b) {  // f = F x, by blocks of rows (gemv_kernels.h: split-independent rows)
      const int r0 = b * kRowBlock, nr = std::min(kRowBlock, Hf.fRows - r0);
      gemvN(nr, Hf.nCols, Hf.F.data() + r0, ldF, x, f + r0);
    }
    std::vector<float> yk;
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < static_cast<int>(Hf.leaves.size()); ++i) {  // y(r_k) = D_k x(c_k) + U_k f_k
      const HssFlatLeaf& L = Hf.leaves[i];
      yk.resize(static_cast<std::size_t>(L.nRows));
      gemvN(L.nRows, L.nCols, Hf.arena.data() + L.D, static_cast<std::size_t>(L.nRows), x + L.col0, yk.data());
      if (L.ku > 0)
        gemvN(L.nRows, L.ku, Hf.arena.data() + L.U, static_cast<std::size_t>(L.nRows), f + L.fOffset, yk.data(), true);
      for (int v = 0; v < L.nRows / 3; ++v) {
        const int pv = L.row0 / 3 + v;
        const long long o = 3LL * (rowMap ? rowMap[pv] : pv);
        y[o] = yk[3 * v];
        y[o + 1] = yk[3 * v + 1];
        y[o + 2] = yk[3 * v + 2];
      }
    }
  }
}

namespace {

class HssFlatOperator final : public BlendshapeOperator {
 public:
  explicit HssFlatOperator(std::shared_ptr<const HssFlat> Hf) : Hf_(std::move(Hf)) {}
  std::string name() const override { return "hss-flat"; }
  Eigen::Index nRows() const override { return Hf_->nRows; }
  Eigen::Index nCols() const override { return Hf_->nCols; }
  std::size_t storageBytes() const override { return Hf_->storageBytes(); }
  void apply(const float* w, float* d) const override {
    thread_local std::vector<float> x, f;  // allocation-free scratch after the first call per thread
    x.resize(Hf_->nCols);
    f.resize(std::max(Hf_->fRows, 1));
    for (int j = 0; j < Hf_->nCols; ++j) x[j] = w[Hf_->q[j]];
    flatMatvec(*Hf_, x.data(), f.data(), d, Hf_->p.data());
  }

 private:
  std::shared_ptr<const HssFlat> Hf_;
};

}  // namespace

std::unique_ptr<BlendshapeOperator> makeHssFlatOperator(std::shared_ptr<const HssFlat> Hf) {
  if (!Hf) throw InvalidInput("makeHssFlatOperator: expected a flat HSS matrix, got null");
  return std::make_unique<HssFlatOperator>(std::move(Hf));
}

}  // namespace fplay::core
