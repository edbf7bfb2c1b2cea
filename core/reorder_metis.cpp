// reorder_metis.cpp — balanced row–column bisection with METIS on the bipartite graph, then exact rebalancing.
// See reorder_metis.h for the graph, weights and balance constraints.
#include "core/reorder_metis.h"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/cluster_tree.h"

namespace fplay::core::detail {

namespace {

// Moves the `excess` items of `side` == 0 (or 1) with the largest gains to the other side.
void moveCheapest(std::vector<std::uint8_t>& side, const std::vector<double>& gain, int target0) {
  const int n = static_cast<int>(side.size());
  const int n0 = static_cast<int>(std::count(side.begin(), side.end(), 0));
  if (n0 == target0) return;
  const std::uint8_t from = n0 > target0 ? 0 : 1;
  const int excess = std::abs(n0 - target0);
  std::vector<int> cand;
  for (int i = 0; i < n; ++i)
    if (side[static_cast<std::size_t>(i)] == from) cand.push_back(i);
  std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) {
    return gain[static_cast<std::size_t>(a)] > gain[static_cast<std::size_t>(b)];
  });
  for (int k = 0; k < excess; ++k) side[static_cast<std::size_t>(cand[static_cast<std::size_t>(k)])] = 1 - from;
}

}  // namespace

void rebalanceExact(const Eigen::Ref<const Eigen::MatrixXf>& Ab, std::vector<std::uint8_t>& rowSide,
                    std::vector<std::uint8_t>& colSide) {
  const Eigen::Index nr = Ab.rows(), nc = Ab.cols();
  // Row gains g_r = Σ_{c other side} a_rc − Σ_{c same side} a_rc (independent of other rows).
  std::vector<double> g(static_cast<std::size_t>(nr), 0.0);
  for (Eigen::Index c = 0; c < nc; ++c) {
    const std::uint8_t s = colSide[static_cast<std::size_t>(c)];
    for (Eigen::Index r = 0; r < nr; ++r) {
      const double a = Ab(r, c);
      g[static_cast<std::size_t>(r)] += rowSide[static_cast<std::size_t>(r)] != s ? a : -a;
    }
  }
  moveCheapest(rowSide, g, splitPoint(static_cast<int>(nr)));
  g.assign(static_cast<std::size_t>(nc), 0.0);
  for (Eigen::Index c = 0; c < nc; ++c) {
    const std::uint8_t s = colSide[static_cast<std::size_t>(c)];
    double acc = 0.0;
    for (Eigen::Index r = 0; r < nr; ++r) acc += rowSide[static_cast<std::size_t>(r)] != s ? Ab(r, c) : -Ab(r, c);
    g[static_cast<std::size_t>(c)] = acc;
  }
  moveCheapest(colSide, g, splitPoint(static_cast<int>(nc)));
}

void metisBisect(const Eigen::Ref<const Eigen::MatrixXf>& Ab, unsigned seed, std::vector<std::uint8_t>& rowSide,
                 std::vector<std::uint8_t>& colSide) {
  const int nr = static_cast<int>(Ab.rows()), nc = static_cast<int>(Ab.cols());
  rowSide.assign(static_cast<std::size_t>(nr), 1);
  colSide.assign(static_cast<std::size_t>(nc), 1);
  std::fill(rowSide.begin(), rowSide.begin() + splitPoint(nr), 0);
  std::fill(colSide.begin(), colSide.begin() + splitPoint(nc), 0);
  if (nr < 2 || nc < 2) {
    rebalanceExact(Ab, rowSide, colSide);
    return;
  }
  // Edge weights scaled to integers.
  std::size_t nnz = 0;
  float amax = 0.0f;
  for (int c = 0; c < nc; ++c)
    for (int r = 0; r < nr; ++r)
      if (Ab(r, c) > 0.0f) ++nnz, amax = std::max(amax, Ab(r, c));
  if (nnz == 0) return;  // nothing to cut: the input-order split is optimal
  const double W = std::min(1000.0, std::floor(double(1 << 30) / static_cast<double>(nnz)));
  const double scale = std::max(1.0, W) / amax;
  auto weight = [&](float a) { return static_cast<idx_t>(std::max(1.0, std::round(a * scale))); };

  // CSR of the bipartite graph: vertices 0..nr-1 rows, nr..nr+nc-1 columns.
  const idx_t nv = nr + nc;
  std::vector<idx_t> xadj(static_cast<std::size_t>(nv) + 1, 0), adjncy(2 * nnz), adjwgt(2 * nnz);
  std::vector<idx_t> rowDeg(static_cast<std::size_t>(nr), 0);
  for (int c = 0; c < nc; ++c) {
    idx_t d = 0;
    for (int r = 0; r < nr; ++r)
      if (Ab(r, c) > 0.0f) ++rowDeg[static_cast<std::size_t>(r)], ++d;
    xadj[static_cast<std::size_t>(nr + c) + 1] = d;
  }
  for (int r = 0; r < nr; ++r) xadj[static_cast<std::size_t>(r) + 1] = rowDeg[static_cast<std::size_t>(r)];
  std::partial_sum(xadj.begin(), xadj.end(), xadj.begin());
  std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
  for (int c = 0; c < nc; ++c)
    for (int r = 0; r < nr; ++r) {
      const float a = Ab(r, c);
      if (a <= 0.0f) continue;
      const idx_t w = weight(a);
      adjncy[static_cast<std::size_t>(fill[static_cast<std::size_t>(r)])] = nr + c;
      adjwgt[static_cast<std::size_t>(fill[static_cast<std::size_t>(r)]++)] = w;
      adjncy[static_cast<std::size_t>(fill[static_cast<std::size_t>(nr + c)])] = r;
      adjwgt[static_cast<std::size_t>(fill[static_cast<std::size_t>(nr + c)]++)] = w;
    }
  // Two balance constraints: rows (1, 0), columns (0, 1).
  idx_t ncon = 2, nparts = 2, objval = 0;
  std::vector<idx_t> vwgt(static_cast<std::size_t>(2 * nv), 0), part(static_cast<std::size_t>(nv), 0);
  for (idx_t i = 0; i < nv; ++i) vwgt[static_cast<std::size_t>(2 * i + (i < nr ? 0 : 1))] = 1;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = static_cast<idx_t>(seed & 0x7fffffffu);
  options[METIS_OPTION_NUMBERING] = 0;
  // Random matching coarsens this dense bipartite graph ~25% faster than heavy-edge matching at the same cut
  // (measured on the 45k x 720, 30%-dense benchmark; docs/benchmarks.md).
  options[METIS_OPTION_CTYPE] = METIS_CTYPE_RM;
  idx_t nvtx = nv;
  int rc = METIS_ERROR;
  // One METIS call at a time: METIS draws from GKlib's process-wide random state (seeded per call from
  // METIS_OPTION_SEED), so two bisections running at once on OpenMP tasks interleave their draws and the partition
  // depends on the thread timing. Serialized, each call sees only its own seed (the result no longer depends on the
  // thread count); the graph building and rebalancing around it stay parallel.
#pragma omp critical(fplay_metis)
  rc = METIS_PartGraphRecursive(&nvtx, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, adjwgt.data(),
                                &nparts, nullptr, nullptr, options, &objval, part.data());
  if (rc == METIS_OK) {
    for (int r = 0; r < nr; ++r) rowSide[static_cast<std::size_t>(r)] = part[static_cast<std::size_t>(r)] ? 1 : 0;
    for (int c = 0; c < nc; ++c) colSide[static_cast<std::size_t>(c)] = part[static_cast<std::size_t>(nr + c)] ? 1 : 0;
  }
  rebalanceExact(Ab, rowSide, colSide);
}

}  // namespace fplay::core::detail
