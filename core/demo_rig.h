// demo_rig.h — the embedded procedural demo rig: generated deterministically by FacePlay's own code, no data files.
// A head of >= 20,000 vertices, >= 40 localized FACS-style primaries with _L/_R pairs, in-betweens, >= 100
// correctives, an LBS jaw, and a demo clip that exercises them. `faceplay` with no arguments opens it.
#pragma once
#include "core/rig.h"

namespace fplay::core {

struct DemoRigOptions {
  int resolution = 1;  ///< 1 = default size (>= 20k vertices); 0 = a small version for fast tests (~2k vertices)
};

/// Same options → bit-identical rig. rig.synthetic = true.
Rig makeDemoRig(const DemoRigOptions& options = DemoRigOptions());

}  // namespace fplay::core
