// influence.h — region of influence control (paper 4.3): which primary controls a manipulation may move.
//
//   importance   c_i = ‖o_h(x[i ← hi_i]) − o_h(x[i ← lo_i])‖        (for candidate controls i; 0 for the others)
//                the displacement of the handle h when control i sweeps its range at the clicked pose x, through
//                f (in-betweens, and correctives whose other drivers are on) and the jaw LBS (handle_model.h).
//                At the rest pose and for a plain primary this is the paper's ‖B̄ column‖.
//   active set   S(t) = { i : c_i > 0 and c_i ≥ c_max · max(1 − t, ε) },  t ∈ [0, 1]
//                t = 0 keeps only argmax c (and exact ties); S grows monotonically with t. ε (minFraction) is
//                beyond the paper: shapes that move the handle less than ε·c_max are never manipulated (with a
//                compressed B every shape has some ~1e-5 noise at every vertex; ε = 0 gives the paper's S(1)).
//   tint         τ_v = ‖(M Δw_S)_v‖ / max_u ‖(M Δw_S)_u‖,  Δw_S = f(x[S ← hi]) − f(x[S ← lo])
//                the per-vertex magnitude of S's combined displacement, in [0, 1] (Figure 7's red region).
// Cost: importance 2|candidates| handle evaluations (O(T) each); tint one M.apply (the representation's matvec).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/handle_model.h"
#include "core/rig.h"

namespace fplay::core {

/// c (nControls values) for handle `handle` of `model` at pose x, sweeping each candidate control (candidates[c]
/// != 0) over [lower_c, upper_c]. x, lower, upper, candidates: nControls entries (else InvalidInput).
Eigen::VectorXd importance(const HandleModel& model, int handle, const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const std::vector<char>& candidates);

/// S(t) sorted by decreasing importance (ties by index). t in [0, 1], minFraction in [0, 1] (else InvalidInput).
std::vector<int> influenceSet(const Eigen::VectorXd& c, double t, double minFraction);

/// τ (V values in [0, 1]; all 0 when S moves nothing) for set S at pose x through representation M.
Eigen::VectorXf influenceTint(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXd& x,
                              const std::vector<int>& S, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

}  // namespace fplay::core
