// frame_difference.h — how far apart two representations put each vertex in one frame: the number behind the
// review's per-trial max vertex error and the fidelity report's per-pose error (docs/review.md).
//
//   o_M(x) = LBS_jaw(n + M f(x), x)          (rig_eval.h's frame without the normals)
//   e_v    = ‖o_A(x)_v − o_B(x)_v‖₂          per vertex, mesh units
//
// This is exactly what the player's heatmap shows when B is dense (frame_evaluator.h). Cost: one f(x), two
// applies (A and B), two LBS passes, O(V) for the norms.
#pragma once
#include <Eigen/Core>

#include "core/blendshape_operator.h"
#include "core/rig.h"

namespace fplay::core {

/// e (V values). x: nControls finite values; A and B: 3V x T. InvalidInput naming the operator or x on a size
/// mismatch.
Eigen::VectorXf frameDifference(const Rig& rig, const BlendshapeOperator& A, const BlendshapeOperator& B,
                                const Eigen::VectorXf& x);

}  // namespace fplay::core
