// box_qp.h — min_d ½ dᵀHd + gᵀd subject to lo <= d <= hi, for small dense problems (n <= a few hundred): the step
// of the Gauss–Newton warm start in manipulation.cpp (each control within its bounds and its current linear piece).
//
// Primal active-set method from the feasible d = 0 (so lo <= 0 <= hi is required): on the free set F, the Newton
// point d_F = −H_FF⁻¹ (g + H d)_F with the active variables held; move towards it until a bound blocks (that
// variable becomes active); at the free-set optimum, release the active variable whose multiplier has the wrong
// sign the most (moving it inward lowers the objective); stop when none has. Variables with lo == hi stay fixed.
// H must be symmetric positive definite on every free set (H = JᵀJ + D with D > 0 in manipulation.cpp).
// Cost: O(n³) per iteration (an LDLᵀ of H_FF), at most 4n + 10 iterations.
#pragma once
#include <Eigen/Core>

namespace fplay::core {

/// The minimizer d (n values, within [lo, hi]). H: n x n, g, lo, hi: n values with lo <= 0 <= hi (else InvalidInput).
Eigen::VectorXd boxQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi);

}  // namespace fplay::core
