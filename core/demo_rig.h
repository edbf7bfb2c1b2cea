// demo_rig.h — the embedded procedural demo rig: generated deterministically by FacePlay's own code, no data files.
// A head of >= 20,000 vertices, >= 40 localized FACS-style primaries with _L/_R pairs, in-betweens, >= 100
// correctives, an LBS jaw, and a demo clip that exercises them. `faceplay` with no arguments opens it.
#pragma once
#include "core/rig.h"

namespace fplay::core {

struct DemoRigOptions {
  /// 1 = the default rig (>= 20k vertices) with its features: a mouth cut the jaw opens, eye holes and rigid coloured
  /// parts (eyeballs, teeth, mouth cavity). 0 = a small closed shell for fast tests (~2k vertices, no features, no
  /// colours: the picking, BVH-tie and corrective-choice tests are built on that shell). Intended, not a size switch.
  int resolution = 1;
};

/// Same options → bit-identical rig. rig.synthetic = true.
Rig makeDemoRig(const DemoRigOptions& options = DemoRigOptions());

}  // namespace fplay::core
