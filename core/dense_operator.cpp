// dense_operator.cpp — the dense GEMV reference operator (dense_operator.h).
#include "core/dense_operator.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/finite.h"

namespace fplay::core {

DenseOperator::DenseOperator(std::shared_ptr<const Eigen::MatrixXf> B) : B_(std::move(B)) {
  if (!B_) throw InvalidInput("DenseOperator: B: expected a matrix, got nullptr");
  if (B_->rows() % 3 != 0)
    throw InvalidInput("DenseOperator: B: expected a multiple of 3 rows (3V), got " + std::to_string(B_->rows()));
  if (!allFinite(*B_)) {
    for (Eigen::Index j = 0; j < B_->cols(); ++j)
      for (Eigen::Index r = 0; r < B_->rows(); ++r)
        if (!std::isfinite((*B_)(r, j))) {
          std::ostringstream os;
          os << "DenseOperator: B: expected finite values, got " << (*B_)(r, j) << " at row " << r << ", column " << j;
          throw InvalidInput(os.str());
        }
  }
}

void DenseOperator::apply(const float* w, float* d) const {
  const Eigen::MatrixXf& B = *B_;
  const Eigen::Index R = B.rows(), T = B.cols();
  Eigen::Map<const Eigen::VectorXf> wm(w, T);
  // Row blocks of 4096 (a multiple of 3 and of the SIMD width) so threads write disjoint parts of d.
  constexpr Eigen::Index kBlock = 4096 * 3;
  const Eigen::Index nBlocks = (R + kBlock - 1) / kBlock;
  if (nBlocks <= 1) {
    Eigen::Map<Eigen::VectorXf>(d, R).noalias() = B * wm;
    return;
  }
#pragma omp parallel for schedule(static)
  for (Eigen::Index b = 0; b < nBlocks; ++b) {
    const Eigen::Index r0 = b * kBlock, n = std::min(kBlock, R - r0);
    Eigen::Map<Eigen::VectorXf>(d + r0, n).noalias() = B.middleRows(r0, n) * wm;
  }
}

void DenseOperator::applyBatch(const float* W, int k, float* D) const {
  if (k < 0) throw InvalidInput("DenseOperator::applyBatch: k: expected >= 0, got " + std::to_string(k));
  const Eigen::MatrixXf& B = *B_;
  Eigen::Map<const Eigen::MatrixXf> Wm(W, B.cols(), k);
  Eigen::Map<Eigen::MatrixXf>(D, B.rows(), k).noalias() = B * Wm;
}

Eigen::MatrixXf DenseOperator::vertexRows(const std::vector<int>& vertices) const {
  const Eigen::MatrixXf& B = *B_;
  const Eigen::Index nv = B.rows() / 3;
  Eigen::MatrixXf out(3 * static_cast<Eigen::Index>(vertices.size()), B.cols());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const int v = vertices[i];
    if (v < 0 || v >= nv)
      throw InvalidInput("DenseOperator::vertexRows: vertex " + std::to_string(i) + ": expected 0.." +
                         std::to_string(nv - 1) + ", got " + std::to_string(v));
    out.middleRows(3 * static_cast<Eigen::Index>(i), 3) = B.middleRows(3 * static_cast<Eigen::Index>(v), 3);
  }
  return out;
}

std::unique_ptr<BlendshapeOperator> makeDenseOperator(const Eigen::MatrixXf& B) {
  return std::make_unique<DenseOperator>(std::make_shared<const Eigen::MatrixXf>(B));
}

std::unique_ptr<BlendshapeOperator> makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf> B) {
  return std::make_unique<DenseOperator>(std::move(B));
}

}  // namespace fplay::core
