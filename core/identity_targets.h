// identity_targets.h — a rig's identity modes as ordinary targets of B: ICT-FaceKit's expressions + identities
// (57 + 100 = 157 real columns), the third rig of the compression tables (`facepack import --identities-as-targets`,
// bench/compression_bench.cpp, bench/block_ranks.cpp --identities).
#pragma once
#include "core/rig.h"

namespace fplay::core {

/// The rig with its K identity modes appended to B as primary targets (B' = [B I], 3V x (T + K)), each driven by a
/// new control named like the mode; the identity basis is emptied and the name gets "-identities" (so
/// "ICT-FaceKit-identities" keeps ICT's known unit, mesh_unit.h). Jaw, clips and the other rules are kept. Used for
/// ICT-FaceKit's "expressions + identities" rig (57 + 100 = 157 real columns; `facepack import
/// --identities-as-targets`, the compression benchmark). InvalidInput when a mode name is already a target or
/// control name.
Rig identityModesAsTargets(Rig rig);

}  // namespace fplay::core
