// matrix_rig.h — a Rig around a given delta matrix B (3V x T) for the core tests that need only B: zero neutral,
// no triangles, targets named alternately eyeBlink_j / mouthSmile_j (so face_regions.h finds two regions), every
// target its own primary control.
#pragma once
#include <Eigen/Core>
#include <string>

#include "core/rig.h"
#include "core/rig_rules.h"

namespace fplay::test {

inline core::Rig matrixRig(const Eigen::MatrixXf& B, const std::string& name = "matrix") {
  core::Rig rig;
  rig.name = name;
  rig.n = core::Positions::Zero(B.rows() / 3, 3);
  rig.triangles.resize(0, 3);
  rig.B = B;
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    rig.targetNames.push_back(j % 2 ? "mouthSmile_" + std::to_string(j) : "eyeBlink_" + std::to_string(j));
  rig.rules = core::allPrimaryRules(rig.targetNames);
  return rig;
}

}  // namespace fplay::test
