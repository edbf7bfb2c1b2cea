// rig_eval.h — the CPU reference of one frame: o = LBS_skin(LBS_jaw(n + M f(x))), then per-vertex normals, as one
// result.
//   w = f(x)                (rig_rules.h)
//   d = M w                 (any BlendshapeOperator: dense, sparse, HSS, ...)
//   p = n + d               (V x 3)
//   o = LBS_jaw(p, x)       (jaw.h)
//   o = LBS_skin(o, K)      (skin.h; only for a rig with a Skin: K_j = G_node(j) · IBM_j of the frame's skeleton
//                            pose — a skeletal clip sampled at t (skeletal_clip.h), else the rest pose)
//   N = normalize(Σ_faces area-weighted face normals)   (mesh_topology.h, vertexNormals)
// evaluateFrame fills a Frame {w, o, N, timings} (geometry-central's result struct: nothing is kept in hidden
// state); evaluatePositions is the positions-only evaluation of a reference frame from weights already known
// (the heatmap's o_ref = LBS_jaw(n + B w)), and vertexDistances the heatmap itself, e_v = ‖o_v − o_ref,v‖₂.
// The GPU path (gpu/) mirrors every stage; its tests compare against these.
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

/// One evaluated frame.
struct Frame {
  Eigen::VectorXf w;    ///< T target weights f(x)
  Positions positions;  ///< o, V x 3
  Positions normals;    ///< N, V x 3
  JointMatrices K;      ///< the skin's J joint matrices of this frame (0 rows for a rig without a Skin)
  EvalTimings timings;  ///< of the evaluation that filled this frame (lbs: jaw and skin)
};

/// Evaluates one frame into `frame`, reusing its storage (no allocation after the first frame of a size).
/// x: nControls finite values. skinPose: one NodePose per rig.skin.nodes (sampleSkinPose), or null for the rest
/// pose; ignored for a rig without a Skin. Throws InvalidInput when M is not 3V x T of the rig, x or skinPose has the
/// wrong size, and what f(x) throws (a non-finite control, naming it). Cost: f(x) O(T) + one M.apply + O(V) LBS
/// (+ O(nodes) joint matrices and O(V) skin LBS) + O(V + F) normals.
void evaluateFrame(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, Frame& frame,
                   const SkinPose* skinPose = nullptr);
/// One-shot form of the above.
Frame evaluateFrame(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x,
                    const SkinPose* skinPose = nullptr);

/// Positions only, for weights w = f(x) already computed: o = LBS_skin(LBS_jaw(n + M w, x)) into `positions`
/// (resized to V x 3; skinPose as for evaluateFrame). No f(x), no normals: a reference frame next to one
/// evaluateFrame computed (CpuFrameEvaluator's heatmap). Throws InvalidInput for a mismatched M, x, w (T values) or
/// skinPose. timings (optional): matvec and lbs; weights and normals 0.
void evaluatePositions(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, const Eigen::VectorXf& w,
                       Positions& positions, EvalTimings* timings = nullptr, const SkinPose* skinPose = nullptr);

/// The error heatmap: e_v = ‖o_v − r_v‖₂ (mesh units) for every vertex into e (resized to V); returns max_v e_v
/// (0 for V = 0; a NaN e_v never wins). o, r: V x 3 (InvalidInput when their sizes differ). CPU reference of
/// gpu::FrameGpu::vertexDistances.
float vertexDistances(const Positions& o, const Positions& r, Eigen::VectorXf& e);

}  // namespace fplay::core
