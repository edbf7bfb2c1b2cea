// dense_operator.cpp — the dense GEMV reference operator (dense_operator.h).
#include "core/dense_operator.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/finite.h"
#include "core/gemv_kernels.h"

#if FPLAY_HAVE_OPENBLAS
#include <cblas.h>
extern "C" void openblas_set_num_threads(int);
#endif

namespace fplay::core {

bool denseGemvAvailable(DenseGemv g) {
#if FPLAY_HAVE_OPENBLAS
  (void)g;
  return true;
#else
  return g != DenseGemv::OpenBlas;
#endif
}

std::vector<DenseGemv> availableDenseGemvs() {
  std::vector<DenseGemv> out;
  for (const auto& e : kDenseGemvNames)
    if (denseGemvAvailable(e.value)) out.push_back(e.value);
  return out;
}

namespace {
/// d(rows) = B(rows, :) w for one row block with the chosen GEMV.
void blockGemv(DenseGemv g, const Eigen::MatrixXf& B, Eigen::Index r0, Eigen::Index n, const float* w, float* d) {
  switch (g) {
    case DenseGemv::Eigen:
      Eigen::Map<Eigen::VectorXf>(d, n).noalias() =
          B.middleRows(r0, n) * Eigen::Map<const Eigen::VectorXf>(w, B.cols());
      return;
    case DenseGemv::Kernels:
      gemvN(static_cast<int>(n), static_cast<int>(B.cols()), B.data() + r0, static_cast<std::size_t>(B.rows()), w, d);
      return;
    case DenseGemv::OpenBlas:
#if FPLAY_HAVE_OPENBLAS
      cblas_sgemv(CblasColMajor, CblasNoTrans, static_cast<int>(n), static_cast<int>(B.cols()), 1.0f, B.data() + r0,
                  static_cast<int>(B.rows()), w, 1, 0.0f, d, 1);
#endif
      return;
  }
}
}  // namespace

DenseOperator::DenseOperator(std::shared_ptr<const Eigen::MatrixXf> B, DenseGemv gemv) : B_(std::move(B)), gemv_(gemv) {
  if (!B_) throw InvalidInput("DenseOperator: B: expected a matrix, got nullptr");
  if (!denseGemvAvailable(gemv_))
    throw InvalidInput(std::string("DenseOperator: gemv: \"") + enumName(kDenseGemvNames, gemv_) +
                       "\" is not in this build (configure with OpenBLAS: libopenblas-dev)");
#if FPLAY_HAVE_OPENBLAS
  if (gemv_ == DenseGemv::OpenBlas) openblas_set_num_threads(1);  // one thread per row block: OpenMP splits them
#endif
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
  const Eigen::Index R = B.rows();
  // Row blocks of 4096 (a multiple of 3 and of the SIMD width) so threads write disjoint parts of d.
  constexpr Eigen::Index kBlock = 4096 * 3;
  const Eigen::Index nBlocks = (R + kBlock - 1) / kBlock;
  if (nBlocks <= 1) {
    blockGemv(gemv_, B, 0, R, w, d);
    return;
  }
#pragma omp parallel for schedule(static)
  for (Eigen::Index b = 0; b < nBlocks; ++b) {
    const Eigen::Index r0 = b * kBlock, n = std::min(kBlock, R - r0);
    blockGemv(gemv_, B, r0, n, w, d + r0);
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

std::unique_ptr<BlendshapeOperator> makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf> B, DenseGemv gemv) {
  return std::make_unique<DenseOperator>(std::move(B), gemv);
}

}  // namespace fplay::core
