// frame_evaluator.cpp — the CPU evaluator: core::evaluateFrame, then one copy into the mapped vertex buffers.
#include "app/faceplay/frame_evaluator.h"

#include <omp.h>

#include <chrono>
#include <cstring>

#include "core/error.h"
#include "core/rig_rules.h"

namespace fplay::app {

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

CpuFrameEvaluator::CpuFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M,
                                     const core::BlendshapeOperator* reference)
    : rig_(rig), M_(M), reference_(reference) {
  if (M.nRows() != 3 * rig.nVertices() || M.nCols() != rig.nTargets())
    throw InvalidInput("CpuFrameEvaluator: operator \"" + M.name() + "\": expected " +
                       std::to_string(3 * rig.nVertices()) + " x " + std::to_string(rig.nTargets()) + ", got " +
                       std::to_string(M.nRows()) + " x " + std::to_string(M.nCols()));
}

std::string CpuFrameEvaluator::device() const {
  return "CPU (OpenMP, " + std::to_string(omp_get_max_threads()) + " threads)";
}

void CpuFrameEvaluator::evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& t) {
  if (sink.nVertices() != rig_.nVertices())
    throw InvalidInput("CpuFrameEvaluator: sink: expected " + std::to_string(rig_.nVertices()) + " vertices, got " +
                       std::to_string(sink.nVertices()));
  core::EvalTimings et;
  core::evaluateFrame(rig_, M_, x, P_, N_, &et);
  t.weights = et.weights;
  t.matvec = et.matvec;
  t.lbs = et.lbs;
  t.normals = et.normals;
  core::activate(rig_.rules, x, w_);  // O(T): the secondaries panel's live activations

  t.heatmap = 0.0;
  const auto th = std::chrono::steady_clock::now();
  Eigen::VectorXf err;
  if (heatmap_) {
    core::evaluateFrame(rig_, *reference_, x, Pref_, Nref_, nullptr);
    err = (P_ - Pref_).rowwise().norm();
    maxError_ = err.size() ? err.maxCoeff() : 0.0f;
    t.heatmap = msSince(th);
  }

  const auto tu = std::chrono::steady_clock::now();
  const std::size_t bytes = sizeof(float) * 3 * static_cast<std::size_t>(rig_.nVertices());
  render::HostVertexView v = sink.mapHost(heatmap_);
  std::memcpy(v.positions, P_.data(), bytes);
  std::memcpy(v.normals, N_.data(), bytes);
  if (heatmap_ && v.scalars) std::memcpy(v.scalars, err.data(), sizeof(float) * rig_.nVertices());
  sink.unmapHost();
  t.upload = msSince(tu);
}

}  // namespace fplay::app
