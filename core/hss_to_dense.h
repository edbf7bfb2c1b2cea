// hss_to_dense.h — the dense matrix an HssMatrix represents, assembled directly from the generators (no sweeps):
// the obviously-correct slow path the tests compare hss_matvec.h and hss_build.h against (STYLE.md §1.2).
//
//   leaf k:   H(r_k, c_k) = D_k,             Û_k = U_k,                  V̂_k = V_k
//   inner p:  H(r_a, c_b) = Û_a B01 V̂_bᵀ,    H(r_b, c_a) = Û_b B10 V̂_aᵀ,  Û_p = diag(Û_a, Û_b) U_p, V̂_p likewise
// Banded bases are materialized (G = H_1···H_n [I; 0]). Cost: O(nRows · nCols · rank) time, nRows x nCols memory.
#pragma once
#include <Eigen/Core>

#include "core/hss_matrix.h"

namespace fplay::core {

/// H in permuted coordinates: nRows x nCols.
Eigen::MatrixXf hssToDense(const HssMatrix& H);

/// P·H·Q in the original row/column order, directly comparable with the B it was built from: 3V x T.
Eigen::MatrixXf hssToDenseOriginal(const HssMatrix& H);

/// The full row basis Û_k (|r_k| x ku_k, which = Basis::U) or column basis V̂_k (|c_k| x kv_k, Basis::V) of node k.
Eigen::MatrixXf hssFullBasis(const HssMatrix& H, int node, Basis which);

}  // namespace fplay::core
