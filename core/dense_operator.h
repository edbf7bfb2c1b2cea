// dense_operator.h — the dense reference BlendshapeOperator: d = B w with Eigen's GEMV over the full 3V x T matrix.
// Every other representation (sparse, PCA, HSS, GPU) is compared against this one.
//
//   apply:       d = B w            O(3V·T) flops, reads all 3V·T floats of B
//   applyBatch:  D = B W            Eigen GEMM, O(3V·T·k)
//   vertexRows:  rows 3v..3v+2 of B gathered directly (no unit-vector applies), O(|vertices|·T)
//   storage:     3V·T·4 bytes
// apply / applyBatch / vertexRows are const and keep no scratch state: safe to call concurrently.
// apply splits the rows into OpenMP blocks (each block an Eigen GEMV on B.middleRows) when 3V is large.
#pragma once
#include <Eigen/Core>
#include <memory>

#include "core/blendshape_operator.h"

namespace fplay::core {

class DenseOperator final : public BlendshapeOperator {
 public:
  /// Shares B (no copy). B: 3V x T, finite (checked); nullptr → InvalidInput.
  explicit DenseOperator(std::shared_ptr<const Eigen::MatrixXf> B);

  std::string name() const override { return "dense"; }
  Eigen::Index nRows() const override { return B_->rows(); }
  Eigen::Index nCols() const override { return B_->cols(); }
  std::size_t storageBytes() const override { return static_cast<std::size_t>(B_->size()) * sizeof(float); }
  void apply(const float* w, float* d) const override;
  void applyBatch(const float* W, int k, float* D) const override;
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override;

  const Eigen::MatrixXf& matrix() const { return *B_; }

 private:
  std::shared_ptr<const Eigen::MatrixXf> B_;
};

/// COPIES B (3V x T) into the operator, so the caller's matrix may go away. Throws InvalidInput when B's row count
/// is not a multiple of 3 or B holds non-finite values (naming row and column).
std::unique_ptr<BlendshapeOperator> makeDenseOperator(const Eigen::MatrixXf& B);

/// Shares B with the caller instead of copying (for large rigs held elsewhere).
std::unique_ptr<BlendshapeOperator> makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf> B);

}  // namespace fplay::core
