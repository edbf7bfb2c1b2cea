// handle_model.h — the positions of a few mesh vertices (handles) as a function of the controls, in double
// precision, exactly as the evaluated frame computes them (rig_eval.h):
//
//   o_h(x) = LBS_jaw( n_h + B̄ f(x) )          for the handle vertices h = (h_1 .. h_k)
//   B̄      = M.vertexRows(h): the 3k rows of the ACTIVE representation M (BlendshapeOperator), never dense B
//   f(x)   = ActivationPlan over the targets whose B̄ columns are nonzero (the others cannot move a handle)
//   LBS    p ↦ p + s_h (L p + t − p), (L, t) = jawTransform(jawParameters(x)) (jaw.h, float as in the frame)
//
// Positions are stacked xyz per handle: 3k values, rows 3i..3i+2 = handle i (B's row layout).
// Direct manipulation (manipulation.h) splits the model per drag: `split(free)` separates the targets that
// depend on the free controls (re-evaluated by every objective call) from the rest (folded into one offset).
//
// Cost: construction = one vertexRows call of M (its documented cost, e.g. O(depth·rank·T) per vertex for HSS)
// + O(k T); positions(x) O(Σ factors + 3k·T').
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/activation_plan.h"
#include "core/blendshape_operator.h"
#include "core/jaw.h"
#include "core/rig.h"

namespace fplay::core {

/// The jaw transform T(x) as the frame applies it (float jawTransform, cast to double); identity when the rig has
/// no jaw. x: nControls values.
Eigen::Affine3d jawAffine(const JawRig& jaw, const Eigen::VectorXd& x);

class HandleModel {
 public:
  HandleModel() = default;
  /// Rows of M for `vertices` (0..V-1 each, else InvalidInput naming the index). M: 3V x T of this rig (else
  /// InvalidInput naming both shapes). The rig must outlive the model; M is read only here.
  HandleModel(const Rig& rig, const BlendshapeOperator& M, std::vector<int> vertices);

  int nHandles() const { return static_cast<int>(vertices_.size()); }
  const std::vector<int>& vertices() const { return vertices_; }
  /// Target indices of the nonzero columns of B̄ (ascending).
  const std::vector<int>& columns() const { return columns_; }
  /// B̄ restricted to columns(): 3k x |columns()|, double.
  const Eigen::MatrixXd& rows() const { return rows_; }
  /// n_h stacked: 3k values.
  const Eigen::VectorXd& neutral() const { return neutral_; }
  /// Jaw skin weight s_h per handle (0 without a jaw).
  const Eigen::VectorXd& skinWeights() const { return skin_; }

  /// p(x) = n_h + B̄ f(x) before the jaw: 3k values.
  Eigen::VectorXd blended(const Eigen::VectorXd& x) const;
  /// o_h(x) = LBS(p(x)): 3k values. x: nControls finite values (else InvalidInput).
  Eigen::VectorXd positions(const Eigen::VectorXd& x) const;
  /// LBS of blended positions p (3k) with jaw transform T: o_i = p_i + s_i (T p_i − p_i).
  Eigen::VectorXd skin(const Eigen::VectorXd& p, const Eigen::Affine3d& T) const;

  /// The model split by a set of free controls (free[c] != 0):
  ///   p(x) = offset(x) + varRows · w_var(x_free)
  /// where w_var = f over the targets depending on a free control, offset = n_h + constRows · w_const(x).
  struct Split {
    ActivationPlan varPlan, constPlan;
    Eigen::MatrixXd varRows;    ///< 3k x varPlan.nTargets()
    Eigen::MatrixXd constRows;  ///< 3k x constPlan.nTargets()
    Eigen::VectorXd neutral;    ///< n_h
    /// n_h + constRows · w_const(x). x: nControls values (unchecked).
    Eigen::VectorXd offset(const Eigen::VectorXd& x) const;
  };
  Split split(const std::vector<char>& free) const;

 private:
  const Rig* rig_ = nullptr;
  std::vector<int> vertices_;
  std::vector<int> columns_;
  Eigen::MatrixXd rows_;
  Eigen::VectorXd neutral_, skin_;
  ActivationPlan plan_;
};

}  // namespace fplay::core
