// jaw.h — jaw joint transform T(x) and linear blend skinning (formulas in rig.h, JawRig).
#pragma once
#include <Eigen/Geometry>

#include "core/rig.h"

namespace fplay::core {

/// The three jaw parameters (open, side, forward) from the controls x; absent controls give 0.
Eigen::Vector3f jawParameters(const JawRig& jaw, const Eigen::VectorXf& x);

/// T for jaw parameters (open, side, forward).
Eigen::Affine3f jawTransform(const JawRig& jaw, const Eigen::Vector3f& params);

/// p_v ← (1 - s_v) p_v + s_v T p_v for all vertices (in place). No-op when !jaw.present.
void applyJawLbs(const JawRig& jaw, const Eigen::VectorXf& x, Positions& P);

}  // namespace fplay::core
