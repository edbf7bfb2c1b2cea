// jaw_rbf.h — the jaw solved apart from the rest of the face (paper 4.1 / 4.2): a biharmonic RBF (rbf.h) from the
// position of one trained vertex in the jaw region to the three jaw parameters p = (open, side, forward)
// (jaw.h: open = x_open, side = x_left − x_right, forward = x_forward).
//
// Training (once per rig and representation): p is sampled on a grid over the jaw's range (open in its control
// bounds, side in [lo_left − hi_right, hi_left − lo_right], forward in its bounds; a parameter without a control,
// or one that does not move the trained vertex, is left out and held), and the trained vertex's position
//   q(p) = o_v(x(p)),   x(p) = the rest pose (every other control at its lower bound) with the jaw controls of p
// is computed exactly as the frame does (handle_model.h: LBS_jaw(n_v + B̄ f(x))). The RBF maps q(p_i) ↦ p_i.
// The trained vertex (unless chosen) is the one the jaw moves most: argmax_v s_v Σ_p ‖T(p_extreme) n_v − n_v‖.
//
// Runtime (solve()): a handle anywhere in the jaw region is dragged by Δ from its click position; the drag is
// transferred to the trained vertex (the paper fixes the handle on the trained vertex) and predicted as a change
// from the clicked parameters p0, so that Δ = 0 leaves the jaw exactly where it was:
//   p = clamp( p0 + R(q(p0) + Δ) − R(q(p0)) )
// Parameters back to controls (controlsOf): open → x_open, side → x_left = m + max(side, 0), x_right =
// m + max(−side, 0) with m = min(x_left, x_right) of the x being written (so x's own parameters leave it
// unchanged), forward → x_forward, each clamped to its bounds.
// Cost: training K = Π samples forward evaluations (O(T) each) + an O(K³) solve (K = 90 by default: < 1 ms);
// solve() O(K).
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/handle_model.h"
#include "core/rbf.h"
#include "core/rig.h"

namespace fplay::core {

struct JawRbfOptions {
  int openSamples = 6;      ///< grid samples of open over its range, >= 2
  int sideSamples = 5;      ///< of side, >= 2
  int forwardSamples = 3;   ///< of forward, >= 2
  int vertex = -1;          ///< the trained vertex; -1 = the vertex the jaw moves most (above)
  void validate(int nVertices) const;  ///< InvalidInput naming the field, the range and the value
};

class JawRbf {
 public:
  JawRbf() = default;
  /// Trains on `rig` through representation M. lower / upper: per-control bounds (nControls values each, lower <=
  /// upper). A rig without a jaw (or whose jaw moves no vertex) gives an untrained JawRbf (trained() false).
  JawRbf(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
         const JawRbfOptions& options = JawRbfOptions());

  bool trained() const { return rbf_.nCentres() > 0; }
  int vertex() const { return vertex_; }
  /// Which of (open, side, forward) the RBF drives (the others are held at p0).
  const std::array<bool, 3>& active() const { return active_; }
  /// Lower / upper range of each parameter.
  const Eigen::Vector3d& lower() const { return lo_; }
  const Eigen::Vector3d& upper() const { return hi_; }

  /// q(p): the trained vertex's position at jaw parameters p (exact forward model, above).
  Eigen::Vector3d position(const Eigen::Vector3d& params) const;
  /// R(q): the RBF prediction of all three parameters (inactive ones as trained: 0 or their lower bound).
  Eigen::Vector3d predict(const Eigen::Vector3d& q) const;
  /// The runtime step above: parameters after dragging a jaw-region handle by `displacement` from p0.
  Eigen::Vector3d solve(const Eigen::Vector3d& p0, const Eigen::Vector3d& displacement) const;

  /// Training samples: positions q(p_i) (K x 3) and parameters p_i (K x 3).
  const Eigen::MatrixX3d& samplePositions() const { return q_; }
  const Eigen::MatrixX3d& sampleParameters() const { return p_; }

  /// Writes the jaw controls of parameters p into x (nControls values), clamped to the bounds (rule above).
  void controlsOf(const Eigen::Vector3d& p, Eigen::VectorXd& x) const;

 private:
  const JawRig* jaw_ = nullptr;
  HandleModel model_;
  Eigen::VectorXd rest_, lower_, upper_;   ///< per control
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();
  std::array<bool, 3> active_{{false, false, false}};
  int vertex_ = -1;
  Eigen::MatrixX3d q_, p_;
  BiharmonicRbf rbf_;
};

}  // namespace fplay::core
