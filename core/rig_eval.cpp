// rig_eval.cpp — CPU reference of one frame (rig_eval.h): w = f(x), d = M w, p = n + d, o = LBS_jaw(p), normals;
// the positions-only reference and the per-vertex distances of the heatmap.
#include "core/rig_eval.h"

#include <cmath>

#include "core/error.h"
#include "core/jaw.h"
#include "core/rig_rules.h"
#include "core/stopwatch.h"

namespace fplay::core {

namespace {
void requireShapes(const char* where, const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x) {
  const Eigen::Index V = rig.nVertices();
  if (M.nRows() != 3 * V || M.nCols() != rig.nTargets())
    throw InvalidInput(std::string(where) + ": operator '" + M.name() + "': expected " + std::to_string(3 * V) +
                       " x " + std::to_string(rig.nTargets()) + " (3V x T of rig '" + rig.name + "'), got " +
                       std::to_string(M.nRows()) + " x " + std::to_string(M.nCols()));
  if (x.size() != rig.nControls())
    throw InvalidInput(std::string(where) + ": x: expected " + std::to_string(rig.nControls()) +
                       " control values, got " + std::to_string(x.size()));
}

/// o = LBS_skin(LBS_jaw(n + M w)): the matvec and LBS stages shared by evaluateFrame and evaluatePositions.
/// K: scratch for the skin's joint matrices.
void positionsFromWeights(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x,
                          const Eigen::VectorXf& w, Positions& positions, EvalTimings& t, const SkinPose* skinPose,
                          JointMatrices& K) {
  Stopwatch sw;
  positions.resize(rig.nVertices(), 3);
  // Positions is row-major V x 3: its storage is the xyz-interleaved 3V vector d, B's row layout.
  M.apply(w.data(), positions.data());
  positions += rig.n;
  t.matvec = sw.lap();
  applyJawLbs(rig.jaw, x, positions);
  if (rig.skin.present()) {
    if (!skinPose) {  // the rest pose, in per-thread scratch: no SkinPose allocated per frame
      thread_local SkinPose rest;
      rest.resize(rig.skin.nodes.size());
      for (std::size_t i = 0; i < rest.size(); ++i) rest[i] = rig.skin.nodes[i].rest;
      skinPose = &rest;
    }
    jointMatrices(rig.skin, *skinPose, K);
    applySkinLbs(rig.skin, K, positions);
  } else {
    K.resize(0, 12);
  }
  t.lbs = sw.lap();
}
}  // namespace

void evaluateFrame(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, Frame& frame,
                   const SkinPose* skinPose) {
  requireShapes("evaluateFrame", rig, M, x);
  EvalTimings t;
  Stopwatch sw;
  activate(rig.rules, x, frame.w);
  t.weights = sw.ms();
  positionsFromWeights(rig, M, x, frame.w, frame.positions, t, skinPose, frame.K);
  sw.restart();
  vertexNormals(frame.positions, rig.triangles, frame.normals);
  t.normals = sw.ms();
  frame.timings = t;
}

Frame evaluateFrame(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, const SkinPose* skinPose) {
  Frame frame;
  evaluateFrame(rig, M, x, frame, skinPose);
  return frame;
}

void evaluatePositions(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, const Eigen::VectorXf& w,
                       Positions& positions, EvalTimings* timings, const SkinPose* skinPose) {
  requireShapes("evaluatePositions", rig, M, x);
  if (w.size() != rig.nTargets())
    throw InvalidInput("evaluatePositions: w: expected " + std::to_string(rig.nTargets()) + " target weights, got " +
                       std::to_string(w.size()));
  EvalTimings t;
  thread_local JointMatrices K;  // scratch of every call on this thread (the heatmap's reference, each frame)
  positionsFromWeights(rig, M, x, w, positions, t, skinPose, K);
  if (timings) *timings = t;
}

float vertexDistances(const Positions& o, const Positions& r, Eigen::VectorXf& e) {
  if (o.rows() != r.rows())
    throw InvalidInput("vertexDistances: reference: expected " + std::to_string(o.rows()) + " x 3 positions, got " +
                       std::to_string(r.rows()) + " x 3");
  e = (o - r).rowwise().norm();  // sqrt((dx² + dy²) + dz²) per vertex
  float maxE = 0.0f;
  for (Eigen::Index v = 0; v < e.size(); ++v)  // isnan first: an ordered comparison with NaN raises FE_INVALID
    if (!std::isnan(e[v]) && e[v] > maxE) maxE = e[v];
  return maxE;
}

}  // namespace fplay::core
