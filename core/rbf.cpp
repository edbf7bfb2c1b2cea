// rbf.cpp — biharmonic RBF fit and evaluation (formulas in rbf.h).
#include "core/rbf.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "core/error.h"

namespace fplay::core {

BiharmonicRbf::BiharmonicRbf(const Eigen::MatrixX3d& centres, const Eigen::MatrixXd& values) : centres_(centres) {
  const Eigen::Index K = centres.rows(), m = values.cols();
  if (K < 1) throw InvalidInput("BiharmonicRbf: centres: expected >= 1 rows, got 0");
  if (values.rows() != K)
    throw InvalidInput("BiharmonicRbf: values: expected " + std::to_string(K) + " rows (one per centre), got " +
                       std::to_string(values.rows()));
  // std::isfinite, not Eigen's allFinite (x − x raises FE_INVALID on ±inf: Debug tests trap FP exceptions)
  auto finiteRow = [](const auto& M, Eigen::Index i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (!std::isfinite(M(i, j))) return false;
    return true;
  };
  for (Eigen::Index i = 0; i < K; ++i) {
    if (!finiteRow(centres, i))
      throw InvalidInput("BiharmonicRbf: centre " + std::to_string(i) + ": expected finite coordinates");
    if (!finiteRow(values, i))
      throw InvalidInput("BiharmonicRbf: values row " + std::to_string(i) + ": expected finite values");
  }
  mean_ = centres.colwise().mean().transpose();
  const Eigen::MatrixX3d c = centres.rowwise() - mean_.transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(c, Eigen::ComputeFullV);
  const double s0 = svd.singularValues().size() > 0 ? svd.singularValues()[0] : 0.0;
  int D = 0;
  for (Eigen::Index d = 0; d < svd.singularValues().size(); ++d)
    if (s0 > 0 && svd.singularValues()[d] > 1e-6 * s0) ++D;
  axes_ = svd.matrixV().leftCols(D);
  // Distinct centres: the kernel matrix of coincident points is singular.
  for (Eigen::Index i = 0; i < K; ++i)
    for (Eigen::Index j = 0; j < i; ++j)
      if ((centres.row(i) - centres.row(j)).norm() <= 1e-12 * (1.0 + s0))
        throw InvalidInput("BiharmonicRbf: centres " + std::to_string(j) + " and " + std::to_string(i) +
                           ": expected distinct points, got the same point");
  const Eigen::Index P = 1 + D, N = K + P;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  for (Eigen::Index i = 0; i < K; ++i)
    for (Eigen::Index j = 0; j < K; ++j) A(i, j) = (centres.row(i) - centres.row(j)).norm();
  for (Eigen::Index i = 0; i < K; ++i) {
    A(i, K) = A(K, i) = 1.0;
    for (int d = 0; d < D; ++d) A(i, K + 1 + d) = A(K + 1 + d, i) = c.row(i).dot(axes_.col(d).transpose());
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(N, m);
  rhs.topRows(K) = values;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible())
    throw InvalidInput("BiharmonicRbf: " + std::to_string(K) + " centres: the interpolation system is singular (" +
                       "expected centres not all on one line with fewer than 2 points off it)");
  const Eigen::MatrixXd sol = lu.solve(rhs);
  lambda_ = sol.topRows(K);
  poly_ = sol.bottomRows(P);
}

Eigen::VectorXd BiharmonicRbf::evaluate(const Eigen::Vector3d& q) const {
  const Eigen::Index K = centres_.rows();
  if (K == 0) throw InvalidInput("BiharmonicRbf::evaluate: the interpolant is empty (default-constructed)");
  Eigen::VectorXd s = poly_.row(0).transpose();
  const Eigen::Vector3d d = q - mean_;
  for (Eigen::Index a = 0; a < axes_.cols(); ++a) s += d.dot(axes_.col(a)) * poly_.row(1 + a).transpose();
  for (Eigen::Index i = 0; i < K; ++i) s += (q - centres_.row(i).transpose()).norm() * lambda_.row(i).transpose();
  return s;
}

}  // namespace fplay::core
