// identity_targets.cpp — identityModesAsTargets (identity_targets.h).
#include "core/identity_targets.h"

#include "core/error.h"
#include "core/rig_rules.h"
#include "core/text.h"

namespace fplay::core {

Rig identityModesAsTargets(Rig rig) {
  const Eigen::Index T = rig.B.cols(), K = rig.identity.I.cols();
  if (K == 0) return rig;
  for (const std::string& name : rig.identity.names)
    if (rig.targetIndex(name) >= 0 || rig.controlIndex(name) >= 0)
      throw InvalidInput("identityModesAsTargets: rig " + quoted(rig.name) + ": identity mode " + quoted(name) +
                         " is already a target or control name");
  Eigen::MatrixXf B(rig.B.rows(), T + K);
  B << rig.B, rig.identity.I;
  rig.B = std::move(B);
  for (const std::string& name : rig.identity.names) {
    TargetRule r;
    r.kind = TargetKind::Primary;
    r.control = rig.rules.nControls();
    rig.rules.controls.push_back(name);
    rig.rules.targets.push_back(r);
    rig.targetNames.push_back(name);
  }
  rig.identity = IdentityBasis();
  rig.name += "-identities";
  rig.validate(rig.name);
  return rig;
}

}  // namespace fplay::core
