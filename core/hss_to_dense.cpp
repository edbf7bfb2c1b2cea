// hss_to_dense.cpp — assembles the dense H from its generators, recursively over the tree (reference path).
#include "core/hss_to_dense.h"

#include "core/hss_matvec.h"

namespace fplay::core {

Eigen::MatrixXf hssFullBasis(const HssMatrix& H, int node, Basis which) {
  const HssNode& n = H.node(node);
  const Eigen::MatrixXf M = basisDense(H, node, which);
  if (n.isLeaf()) return M;
  const Eigen::MatrixXf A = hssFullBasis(H, n.child[0], which);
  const Eigen::MatrixXf B = hssFullBasis(H, n.child[1], which);
  Eigen::MatrixXf out(A.rows() + B.rows(), M.cols());
  out.topRows(A.rows()) = A * M.topRows(A.cols());
  out.bottomRows(B.rows()) = B * M.bottomRows(B.cols());
  return out;
}

namespace {
void assemble(const HssMatrix& H, int k, Eigen::MatrixXf& out) {
  const HssNode& n = H.node(k);
  if (n.isLeaf()) {
    out.block(n.row0, n.col0, n.nRows, n.nCols) = H.decode(n.D);
    return;
  }
  const HssNode& a = H.node(n.child[0]);
  const HssNode& b = H.node(n.child[1]);
  assemble(H, n.child[0], out);
  assemble(H, n.child[1], out);
  const Eigen::MatrixXf Ua = hssFullBasis(H, n.child[0], Basis::U), Ub = hssFullBasis(H, n.child[1], Basis::U);
  const Eigen::MatrixXf Va = hssFullBasis(H, n.child[0], Basis::V), Vb = hssFullBasis(H, n.child[1], Basis::V);
  out.block(a.row0, b.col0, a.nRows, b.nCols) = Ua * H.decode(n.B01) * Vb.transpose();
  out.block(b.row0, a.col0, b.nRows, a.nCols) = Ub * H.decode(n.B10) * Va.transpose();
}
}  // namespace

Eigen::MatrixXf hssToDense(const HssMatrix& H) {
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(H.nRows, H.nCols);
  if (!H.nodes.empty()) assemble(H, 0, out);
  return out;
}

Eigen::MatrixXf hssToDenseOriginal(const HssMatrix& H) {
  const Eigen::MatrixXf Hp = hssToDense(H);
  Eigen::MatrixXf out(H.nRows, H.nCols);
  for (int j = 0; j < H.nCols; ++j)
    for (int i = 0; i < H.nRows / 3; ++i)
      out.block<3, 1>(3 * H.p[static_cast<std::size_t>(i)], H.q[static_cast<std::size_t>(j)]) = Hp.block<3, 1>(3 * i, j);
  return out;
}

}  // namespace fplay::core
