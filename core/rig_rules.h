// rig_rules.h — the rig's rules (controls x, one TargetRule per target) and the secondary activation w = f(x) of
// the paper's section 4.1.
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
#include <string>
#include <vector>

#include "core/enum_names.h"

namespace fplay::core {

enum class TargetKind { Primary, InBetween, Corrective };

/// The names the rig file (docs/rig-format.md, extras.fplay.targets[j].kind) and the reports use.
inline constexpr EnumName<TargetKind> kTargetKindNames[] = {
    {TargetKind::Primary, "primary"}, {TargetKind::InBetween, "inbetween"}, {TargetKind::Corrective, "corrective"}};

/// How one target's weight w_j is computed from the controls x (the formulas above).
struct TargetRule {
  TargetKind kind = TargetKind::Primary;
  int control = -1;           ///< Primary / InBetween: index into RigRules::controls
  float w0 = 0.5f;            ///< InBetween: the control value in (0,1) where this shape is fully on
  std::vector<int> drivers;   ///< Corrective: >= 2 target indices (Primary or InBetween), weight = product
};

/// The rig's rules: controls and one TargetRule per column of B.
struct RigRules {
  std::vector<std::string> controls;  ///< primary control names (x), e.g. "jawOpen", "eyeBlink_L"
  std::vector<TargetRule> targets;    ///< T rules, one per column of B
  int nControls() const { return static_cast<int>(controls.size()); }
  int nTargets() const { return static_cast<int>(targets.size()); }
  /// Index of the control with that exact name, or -1. O(nControls).
  int controlIndex(const std::string& name) const;
};

/// Rules for a rig whose targets are all primaries (one control per target, same names).
RigRules allPrimaryRules(const std::vector<std::string>& targetNames);

/// w = f(x). x: nControls values (finite, else InvalidInput naming the control); returns nTargets weights.
/// Cost O(T + Σ|drivers|).
Eigen::VectorXf activate(const RigRules& rules, const Eigen::VectorXf& x);

/// Same, writing into w (resized). For the per-frame path; no allocation when w has the right size.
void activate(const RigRules& rules, const Eigen::VectorXf& x, Eigen::VectorXf& w);

/// Checks rule well-formedness (control/driver ranges, 0 < w0 < 1, no duplicate w0 per control, drivers are not
/// correctives); throws InvalidInput naming `where`, the target index/name and the value.
void validateRules(const RigRules& rules, const std::vector<std::string>& targetNames, const std::string& where);

}  // namespace fplay::core
