// banded_householder.h — banded Householder representation of a subspace (Irving 2011, arXiv:1108.5822).
//
// For an m x n matrix U of full column rank (m >= n; an HSS basis is orthonormal), find reflectors and an n x n C
//   U = G C,    G = H_1 ··· H_n [I_n; 0],    H_i = I - tau_i v_i v_iᵀ,    tau_i = 2 / (v_iᵀ v_i)  (0 when v_i = e_i)
// where v_i (i = 1..n) is nonzero only in rows i .. i+m-n and v_i[i] = 1 (implicit), so G needs n(m-n) floats
// (+ n taus): the dimension of the Grassmannian Gr(n, m). G has orthonormal columns and span(G) = span(U); when U
// is orthonormal, C = Gᵀ U is orthogonal.
//
// Construction (docs/hss-reorder.md, "Banded Householder"):
//   1. Ũ = J_m U J_n (rotate by 180°: reverse rows and columns; J = exchange matrix).
//   2. LQ of the top n x n block: Ũ(0:n, :) = L Q  (via Householder QR of its transpose). W̃ = Ũ Qᵀ has
//      W̃(r, j) = 0 for r < j (its top block is L, lower triangular); the zeros are set exactly.
//   3. W = J_m W̃ J_n = U M (M = J_n Qᵀ J_n orthogonal) has W(r, j) = 0 for r > j + m - n: column j lies in rows
//      0 .. j+m-n (0-based). Householder QR of such a W, W = H_1···H_n R, yields reflectors whose support stays
//      in rows j .. j+m-n (each H_i touches only rows i..i+m-n, so the zeros below the band survive exactly).
//   4. C = Gᵀ U (the least-squares coefficient; equals R Mᵀ in exact arithmetic).
// Every step is an orthogonal transform, so the construction is backward stable. Cost: O(m n²) flops.
//
// Storage convention (matches BandedBlock in hss_matrix.h): v is an (m-n) x n column-major block; column i
// (0-based) holds v_i's entries at rows i+1 .. i+m-n (row i is the implicit 1). tau has n entries.
// Applying G or Gᵀ costs 4 n (m-n+1) flops: n dependent rank-1 steps (sequential in i).
#pragma once
#include <Eigen/Core>

#include "core/hss_matrix.h"

namespace fplay::core {

struct BandedFactor {
  Eigen::MatrixXf v;    ///< (m-n) x n reflector tails (column i: rows i+1 .. i+m-n of v_i)
  Eigen::VectorXf tau;  ///< n
  Eigen::MatrixXf C;    ///< n x n, U = G C
  int n() const { return static_cast<int>(tau.size()); }
  int m() const { return static_cast<int>(v.rows()) + n(); }
};

/// U = G C. U: m x n with m >= n, finite (else InvalidInput naming the shape / the element). Cost O(m n²).
BandedFactor bandedHouseholder(const Eigen::MatrixXf& U);

// ---- hot path (allocation-free, raw pointers into the HssMatrix arena) -------------------------------------------
/// y = G x.  x: n floats, y: m floats (overwritten; must not alias x). v: (m-n) x n column-major, tau: n.
void bandedApply(int m, int n, const float* v, const float* tau, const float* x, float* y);
/// x = Gᵀ y.  y: m floats, x: n floats. `work`: m floats of scratch (may alias y, which is then destroyed).
void bandedApplyT(int m, int n, const float* v, const float* tau, const float* y, float* x, float* work);
/// x = Gᵀ y with an internal thread-local scratch buffer (allocates only when it first grows).
void bandedApplyT(int m, int n, const float* v, const float* tau, const float* y, float* x);

// ---- Eigen-friendly wrappers --------------------------------------------------------------------------------------
/// G X: X is n x k, result m x k.
Eigen::MatrixXf bandedApply(const BandedFactor& f, const Eigen::MatrixXf& X);
/// Gᵀ Y: Y is m x k, result n x k.
Eigen::MatrixXf bandedApplyT(const BandedFactor& f, const Eigen::MatrixXf& Y);
/// The dense m x n G (tests, hss_to_dense).
Eigen::MatrixXf bandedDense(const BandedFactor& f);
/// The dense m x n G of a banded basis stored in an HssMatrix arena.
Eigen::MatrixXf bandedDense(const HssMatrix& H, const BandedBlock& b);
/// y = G x / x = Gᵀ y for a banded basis stored in an HssMatrix arena (x: b.n floats, y: b.m floats).
void bandedApply(const HssMatrix& H, const BandedBlock& b, const float* x, float* y);
void bandedApplyT(const HssMatrix& H, const BandedBlock& b, const float* y, float* x, float* work);

/// Appends f's v and tau to H's arena and returns the BandedBlock describing them (build time).
BandedBlock appendBanded(HssMatrix& H, const BandedFactor& f);

}  // namespace fplay::core
