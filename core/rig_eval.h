// rig_eval.h — the CPU reference of one frame: o = LBS_jaw(n + M f(x)), then per-vertex normals.
//   w = f(x)                (rig_rules.h)
//   d = M w                 (any BlendshapeOperator: dense, sparse, HSS, ...)
//   p = n + d               (V x 3)
//   o = LBS_jaw(p, x)       (jaw.h)
//   N = normalize(Σ_faces area-weighted face normals)   (mesh_topology.h, vertexNormals)
// The GPU path (gpu/) mirrors every stage; its tests compare against this.
#pragma once
#include <Eigen/Core>

#include "core/blendshape_operator.h"
#include "core/mesh_topology.h"
#include "core/rig.h"

namespace fplay::core {

/// Per-stage wall times of one evaluation, milliseconds.
struct EvalTimings {
  double weights = 0, matvec = 0, lbs = 0, normals = 0;
};

/// Evaluates one frame into `positions` and `normals` (resized to V x 3). x: nControls finite values.
void evaluateFrame(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, Positions& positions,
                   Positions& normals, EvalTimings* timings = nullptr);

}  // namespace fplay::core
