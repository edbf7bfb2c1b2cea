// hss_matvec.h — y = H x for an HssMatrix as an upward then a downward sweep (paper 3.3; Chandrasekaran et al.
// 2004), the CPU reference for gpu/hss_gpu.cu (HssGpu), plus the extraction of chosen rows of H without densifying.
//
// All functions here work in PERMUTED coordinates (the rows / columns of H, see hss_matrix.h); hss_operator.h adds
// P and Q. With g_k (kv_k values) and f_k (ku_k values) per node:
//   upSweep:   leaf g_k = V_kᵀ x(c_k);  inner g_p = V_pᵀ [g_a; g_b]                       (deepest level first)
//   downSweep: root f = (empty); inner p: [f_a; f_b] = U_p f_p, f_a += B01 g_b, f_b += B10 g_a   (root first)
//              leaf y(r_k) = D_k x(c_k) + U_k f_k
// A banded basis G (hss_matrix.h BandedBlock) is applied exactly where its dense U / V would be.
//
// Batched form: x is nCols x k and y is nRows x k, column-major; g and f are then (Σ kv) x k and (Σ ku) x k
// column-major, so a node's k vectors are the rows [off, off + kv) of every column (siblings are adjacent, so
// [g_a; g_b] is one strided block).
//
// Cost: ~2 flops per stored generator float per vector (the HSS storage, hss_matrix.h storageBytes()); memory
// traffic is the arena once per call. Parallelism (paper 3.3): the independent subtrees below a cut level run as
// OpenMP tasks of one parallel loop per sweep (no per-level barriers); the few large nodes above the cut split
// their output rows across the team (one barrier per node).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "core/hss_matrix.h"

namespace fplay::core {

/// Offsets of every node's g and f inside the sweep buffers. Built once per HssMatrix (cheap: O(nodes)).
/// Children of one parent are adjacent: gOffset[child(1)] = gOffset[child(0)] + kv(child(0)), same for f.
struct HssSweepPlan {
  std::vector<int> gOffset;  ///< per node, into g (kv values per vector)
  std::vector<int> fOffset;  ///< per node, into f (ku values per vector)
  int gSize = 0;             ///< Σ kv over nodes
  int fSize = 0;             ///< Σ ku over nodes
  int maxLeafRows = 0;       ///< largest leaf nRows (per-thread scratch for the leaf output)
  std::vector<int> top;      ///< nodes above the cut level, breadth-first (each split by rows across the team)
  std::vector<int> subtrees; ///< roots of the subtrees at the cut level (run in parallel, one task each)
};
HssSweepPlan makeSweepPlan(const HssMatrix& H);

/// g = the up-sweep of x. x: H.nCols x k (column-major, permuted columns), g: plan.gSize x k (overwritten).
void upSweep(const HssMatrix& H, const HssSweepPlan& plan, const float* x, int k, float* g);

/// y = H x from x and g = upSweep(x). f: plan.fSize x k scratch (overwritten). y: H.nRows x k (overwritten,
/// permuted rows). When `rowMap` is non-null, permuted vertex i is written to vertex rowMap[i] of y instead
/// (y rows 3·rowMap[i] .. +2): that applies P for free (hss_operator.h passes H.p).
void downSweep(const HssMatrix& H, const HssSweepPlan& plan, const float* x, const float* g, int k, float* f,
               float* y, const int* rowMap = nullptr);

/// y = H x in permuted coordinates (allocates the sweep buffers). x: nCols x k, y: nRows x k, column-major.
void hssMatvec(const HssMatrix& H, const float* x, int k, float* y);

/// Rows of H (permuted coordinates) for permuted vertices `vertices`: (3·|vertices|) x nCols, rows 3i..3i+2 =
/// vertex vertices[i]. Walks each vertex's leaf-to-root path (D_k row, U_k rows times the transfer chain, each
/// sibling's coupling expanded down its subtree through the V bases): O(depth · rank · nCols) per vertex, no
/// densification of H. Throws InvalidInput for an index outside 0..nRows/3-1.
Eigen::MatrixXf hssRows(const HssMatrix& H, const std::vector<int>& vertices);

// ---- basis helpers (dense or banded), shared with hss_to_dense and hss_build ----------------------------------

/// op(M) = M or Mᵀ (STRUMPACK's Trans::N / Trans::T).
enum class Trans { N, T };

/// Y = op(M) X for node `node`'s basis M (Basis::U or Basis::V, dense or banded; m x n, n = its rank). op = N: X is
/// n x k (leading dimension ldx), Y is m x k (ldy); op = T: X is m x k, Y is n x k. Y is overwritten, or
/// accumulated (Y += op(M) X). A banded basis is applied as its reflector chain (banded_householder.h).
void basisApply(const HssMatrix& H, int node, Basis which, Trans op, const float* X, int ldx, int k, float* Y,
                int ldy, bool accumulate = false);
/// The dense m x n matrix of node's U or V (materializes a banded basis). For tests and hss_to_dense.
Eigen::MatrixXf basisDense(const HssMatrix& H, int node, Basis which);

}  // namespace fplay::core
