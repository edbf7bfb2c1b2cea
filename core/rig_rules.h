// rig_rules.h — the secondary activation w = f(x) of the paper's section 4.1.
//
// For target j with rule r_j:
//   Primary(c)            w_j = x_c
//   InBetween(c, w0)      w_j = h(x_c), a hat on the sorted keys of control c: {0, w0's of c's in-betweens, 1}.
//                         With neighbours a < w0 < b:  h = (x-a)/(w0-a) on [a,w0], (b-x)/(b-w0) on [w0,b], else 0.
//                         The column stores S_w0 - w0·B_c (the sculpted in-between minus the linear blend), so
//                         n + B_c x + Σ h_i (S_i - w0_i B_c) interpolates the keys piecewise-linearly, as Maya's
//                         in-between targets do.
//   Corrective(d_1..d_m)  w_j = Π_i w_{d_i}   (m >= 2; drivers are Primary or InBetween targets)
// Controls are used as given (no clamping): values outside [0,1] extrapolate primaries; hats are 0 outside [a,b].
#pragma once
#include <Eigen/Core>

#include "core/rig.h"

namespace fplay::core {

/// w = f(x). x: nControls values (finite, else InvalidInput naming the control); returns nTargets weights.
/// Cost O(T + Σ|drivers|).
Eigen::VectorXf activate(const RigRules& rules, const Eigen::VectorXf& x);

/// Same, writing into w (resized). For the per-frame path; no allocation when w has the right size.
void activate(const RigRules& rules, const Eigen::VectorXf& x, Eigen::VectorXf& w);

/// Checks rule well-formedness (control/driver ranges, 0 < w0 < 1, no duplicate w0 per control, drivers are not
/// correctives); throws InvalidInput naming `where`, the target index/name and the value.
void validateRules(const RigRules& rules, const std::vector<std::string>& targetNames, const std::string& where);

}  // namespace fplay::core
