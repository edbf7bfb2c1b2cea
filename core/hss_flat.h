// hss_flat.h — HSS with the top of the tree flattened into one coupling matrix per leaf: the two-launch form of the
// HSS product for the GPU and for contended CPUs (docs/hss.md, "Flat form"; issue 11's "storing non-nested bases
// for the top of the tree").
//
// The down-sweep (hss_matvec.h) is linear in x: every leaf's f_k = F_k x, where F_k (ku_k x T) collects the sibling
// couplings B01 / B10 of all its ancestors seen through the transfer chains and the V bases. So
//   y(r_k) = D_k x(c_k) + U_k f_k,   f = F x,   F = [F_1; ...; F_K]  ((Σ_k ku_k) x T, permuted columns)
//   d = P · y,  x = Q w                                  (P, Q as in hss_matrix.h)
// which is two dependent steps instead of 2L + 1: one dense product f = F x, then the leaves. F is exact for the
// HSS matrix (the same H, rounded once more into floats), built by running the sweeps on the T unit vectors.
// Storage: the leaves' D_k and U_k (banded U_k expanded to dense) plus F; compared with nested bases it trades the
// transfers, couplings and V bases for F, and wins when Σ ku_k · T is below them (measured: docs/benchmarks.md).
// Cost of apply: 2 flops per stored float; two parallel loops (F rows, then leaves), no per-node barriers.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/hss_matrix.h"

namespace fplay::core {

/// One leaf of the flat form: its permuted rows / columns, its rank, and where D_k, U_k and f_k live.
struct HssFlatLeaf {
  int row0 = 0, nRows = 0;  ///< scalar rows of the permuted matrix (multiples of 3)
  int col0 = 0, nCols = 0;  ///< permuted columns
  int ku = 0;               ///< rank of U_k (rows of F_k)
  int fOffset = 0;          ///< first row of F_k in F
  std::size_t D = 0;        ///< arena offset of D_k (nRows x nCols, column-major)
  std::size_t U = 0;        ///< arena offset of U_k (nRows x ku, column-major)
};

struct HssFlat {
  int nRows = 0, nCols = 0;
  std::vector<int> p, q;           ///< as HssMatrix::p / q
  std::vector<HssFlatLeaf> leaves;
  int fRows = 0;                   ///< Σ ku_k
  std::vector<float> arena;        ///< every D_k and U_k
  Eigen::MatrixXf F;               ///< fRows x nCols, column-major
  float tau = 0.0f;                ///< the τ of the HssMatrix it came from

  /// Floats stored (D, U, F) · 4 + (|p| + |q|) · 4, counted as HssMatrix::storageBytes counts.
  std::size_t storageBytes() const;
};

/// The flat form of H (dense or banded bases). Cost: the sweeps on T unit vectors, in batches (O(storage · T)
/// flops; seconds on the paper-scale rig).
HssFlat flattenHss(const HssMatrix& H);

/// y = H x in permuted coordinates through the flat form: x nCols floats, y nRows floats (overwritten).
/// f: scratch of fRows floats. Parallel over F's rows, then over leaves (OpenMP).
void flatMatvec(const HssFlat& Hf, const float* x, float* f, float* y, const int* rowMap = nullptr);

/// BlendshapeOperator d = P·(flat H)·Q·w. name() "hss-flat". Shares Hf.
std::unique_ptr<BlendshapeOperator> makeHssFlatOperator(std::shared_ptr<const HssFlat> Hf);

}  // namespace fplay::core
