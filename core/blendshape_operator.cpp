// blendshape_operator.cpp — default batched apply and row extraction for BlendshapeOperator.
#include "core/blendshape_operator.h"

#include "core/error.h"

namespace fplay::core {

void BlendshapeOperator::applyBatch(const float* W, int k, float* D) const {
  if (k < 0) throw InvalidInput("applyBatch: k: expected >= 0, got " + std::to_string(k));
  for (int i = 0; i < k; ++i) apply(W + static_cast<std::size_t>(i) * nCols(), D + static_cast<std::size_t>(i) * nRows());
}

Eigen::MatrixXf BlendshapeOperator::vertexRows(const std::vector<int>& vertices) const {
  const Eigen::Index nv = nRows() / 3;
  for (int v : vertices)
    if (v < 0 || v >= nv)
      throw InvalidInput("vertexRows: vertex index: expected 0.." + std::to_string(nv - 1) + ", got " + std::to_string(v));
  Eigen::MatrixXf out(3 * static_cast<Eigen::Index>(vertices.size()), nCols());
  Eigen::VectorXf e = Eigen::VectorXf::Zero(nCols());
  Eigen::VectorXf d(nRows());
  for (Eigen::Index j = 0; j < nCols(); ++j) {
    e.setZero();
    e[j] = 1.0f;
    apply(e.data(), d.data());
    for (std::size_t i = 0; i < vertices.size(); ++i) out.block<3, 1>(3 * i, j) = d.segment<3>(3 * vertices[i]);
  }
  return out;
}

}  // namespace fplay::core
