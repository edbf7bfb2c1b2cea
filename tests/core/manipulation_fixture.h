// manipulation_fixture.h — the small demo rig (core/demo_rig.h, resolution 0: ~2k vertices, 53 controls with _L/_R
// pairs, in-betweens, correctives, an LBS jaw; mirror-symmetric in x by construction) shared by the direct-
// manipulation tests (manipulation_test, handle_model_test, influence_test, jaw_rbf_test, rig_symmetry_test,
// mesh_bvh_test), built once, and helpers to find vertices on its face.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>

#include "core/demo_rig.h"
#include "core/dense_operator.h"
#include "core/rig.h"

namespace fplay::test {

inline const core::Rig& smallDemoRig() {
  static const core::Rig rig = [] {
    core::DemoRigOptions o;
    o.resolution = 0;
    return core::makeDemoRig(o);
  }();
  return rig;
}

inline const core::BlendshapeOperator& smallDemoDense() {
  static const std::unique_ptr<core::BlendshapeOperator> M = core::makeDenseOperator(smallDemoRig().B);
  return *M;
}

/// The front-facing (z > 0) neutral vertex nearest to (x, y) in the xy plane (cm; demo rig frame: y up, +x the
/// character's left).
inline int frontVertexNear(const core::Rig& rig, float x, float y) {
  int best = -1;
  float bd = std::numeric_limits<float>::max();
  for (int v = 0; v < rig.nVertices(); ++v) {
    if (rig.n(v, 2) <= 0.0f) continue;
    const float d = std::hypot(rig.n(v, 0) - x, rig.n(v, 1) - y);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  return best;
}

/// A non-rest pose: control c at 0.2 + 0.1 sin(c) (every control on a little, within [0.1, 0.3]).
inline Eigen::VectorXd genericPose(int nControls) {
  Eigen::VectorXd x(nControls);
  for (int c = 0; c < nControls; ++c) x[c] = 0.2 + 0.1 * std::sin(static_cast<double>(c));
  return x;
}

}  // namespace fplay::test
