// frame_difference.cpp — per-vertex distance between two representations' frames (frame_difference.h).
#include "core/frame_difference.h"

#include <string>

#include "core/error.h"
#include "core/jaw.h"
#include "core/rig_rules.h"

namespace fplay::core {
namespace {

Positions framePositions(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& w,
                         const Eigen::VectorXf& x) {
  const Eigen::Index m = rig.B.rows(), T = rig.B.cols();
  if (M.nRows() != m || M.nCols() != T)
    throw InvalidInput("frameDifference: operator " + M.name() + ": expected " + std::to_string(m) + " x " +
                       std::to_string(T) + " (the rig's B), got " + std::to_string(M.nRows()) + " x " +
                       std::to_string(M.nCols()));
  Positions P(rig.nVertices(), 3);
  M.apply(w.data(), P.data());  // row-major V x 3 = xyz-interleaved, B's row layout
  P += rig.n;
  applyJawLbs(rig.jaw, x, P);
  return P;
}

}  // namespace

Eigen::VectorXf frameDifference(const Rig& rig, const BlendshapeOperator& A, const BlendshapeOperator& B,
                                const Eigen::VectorXf& x) {
  if (x.size() != rig.nControls())
    throw InvalidInput("frameDifference: x: expected " + std::to_string(rig.nControls()) + " controls, got " +
                       std::to_string(x.size()));
  const Eigen::VectorXf w = activate(rig.rules, x);
  const Positions PA = framePositions(rig, A, w, x), PB = framePositions(rig, B, w, x);
  return (PA - PB).rowwise().norm();
}

}  // namespace fplay::core
