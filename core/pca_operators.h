// pca_operators.h — PCA (truncated SVD) and local PCA representations of B (3V x T), the PCA / local-PCA columns
// of the paper's Table 1 (τ = 1e-2 there).
//
// PCA: A = U Σ Vᵀ (no mean is subtracted: w = 0 must give d = 0). Keep the fewest k components with
//   ‖A − A_k‖_F / ‖A‖_F = sqrt(Σ_{i>k} σ_i²) / sqrt(Σ_i σ_i²) <= τ,
// stored as A_k = U_k C_k, U_k = A V_k Σ_k⁻¹ (m x k basis), C_k = Σ_k V_kᵀ (k x T coefficients).
// Computed from the Gram matrix AᵀA (or AAᵀ when m < T) accumulated in double precision over row blocks, and a
// double symmetric eigensolver; cost O(m T min(m,T)) + O(min(m,T)³).
//
// Local PCA: the vertices are partitioned into regions (face_regions.h: eyes, nose, mouth, rest); each region's
// rows A_r get their own PCA at the same τ, so ‖B − B̂‖_F² = Σ_r ‖A_r − Â_r‖_F² <= τ² ‖B‖_F².
//
// Storage (storageBytes()): PCA 4·(m k + k T); local PCA Σ_r 4·(3V_r k_r + k_r T) + 4·V (each vertex's slot in
// its region, the index that scatters region rows back).
// apply(): O(k T + m k) (PCA), Σ_r O(k_r T + 3 V_r k_r) (local). vertexRows(vs): O(|vs| k T). Thread-safe.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/blendshape_operator.h"

namespace fplay::core {

/// A_k = U C with the rank chosen by τ (above). `relativeError` is the predicted sqrt(Σ_{i>k} σ_i²)/‖A‖_F.
struct PcaFactor {
  Eigen::MatrixXf U;            ///< m x k
  Eigen::MatrixXf C;            ///< k x T
  double relativeError = 0.0;
  int rank() const { return static_cast<int>(U.cols()); }
};

/// Truncated PCA of any m x T matrix A at tolerance τ in [0, 1) (else InvalidInput). A = 0 gives k = 0.
PcaFactor truncatedPca(const Eigen::MatrixXf& A, float tau);

/// The rank k truncatedPca(A, τ) keeps, from the Gram eigenvalues alone (no basis is formed); relativeError gets
/// the predicted ‖A − A_k‖_F/‖A‖_F when non-null. Cost O(m T min(m,T)) + O(min(m,T)³).
int pcaTruncationRank(const Eigen::MatrixXf& A, float tau, double* relativeError = nullptr);

/// PCA operator, name() "pca". B: 3V x T finite.
std::unique_ptr<BlendshapeOperator> makePcaOperator(const Eigen::MatrixXf& B, float tau = 1e-2f);

/// Local PCA operator, name() "local-pca". vertexRegion: V entries in [0, nRegions) (e.g. faceRegions()).
std::unique_ptr<BlendshapeOperator> makeLocalPcaOperator(const Eigen::MatrixXf& B, const std::vector<int>& vertexRegion,
                                                         int nRegions, float tau = 1e-2f);

/// Per-region ranks of a local PCA operator made by makeLocalPcaOperator (empty for other operators).
std::vector<int> localPcaRanks(const BlendshapeOperator& op);
/// Rank of a PCA operator made by makePcaOperator (-1 for other operators).
int pcaRank(const BlendshapeOperator& op);

}  // namespace fplay::core
