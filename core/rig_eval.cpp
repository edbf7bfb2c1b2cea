// rig_eval.cpp — CPU reference of one frame (rig_eval.h): w = f(x), d = M w, p = n + d, o = LBS_jaw(p), normals.
#include "core/rig_eval.h"

#include <chrono>

#include "core/error.h"
#include "core/jaw.h"
#include "core/rig_rules.h"

namespace fplay::core {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
}  // namespace

void evaluateFrame(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& x, Positions& positions,
                   Positions& normals, EvalTimings* timings) {
  const Eigen::Index V = rig.nVertices();
  if (M.nRows() != 3 * V || M.nCols() != rig.nTargets())
    throw InvalidInput("evaluateFrame: operator '" + M.name() + "': expected " + std::to_string(3 * V) + " x " +
                       std::to_string(rig.nTargets()) + " (3V x T of rig '" + rig.name + "'), got " +
                       std::to_string(M.nRows()) + " x " + std::to_string(M.nCols()));
  if (x.size() != rig.nControls())
    throw InvalidInput("evaluateFrame: x: expected " + std::to_string(rig.nControls()) + " control values, got " +
                       std::to_string(x.size()));
  thread_local Eigen::VectorXf w;

  auto t0 = Clock::now();
  activate(rig.rules, x, w);
  const double tWeights = msSince(t0);

  t0 = Clock::now();
  positions.resize(V, 3);
  // Positions is row-major V x 3: its storage is the xyz-interleaved 3V vector d, B's row layout.
  M.apply(w.data(), positions.data());
  positions += rig.n;
  const double tMatvec = msSince(t0);

  t0 = Clock::now();
  applyJawLbs(rig.jaw, x, positions);
  const double tLbs = msSince(t0);

  t0 = Clock::now();
  vertexNormals(positions, rig.triangles, normals);
  const double tNormals = msSince(t0);

  if (timings) *timings = EvalTimings{tWeights, tMatvec, tLbs, tNormals};
}

}  // namespace fplay::core
