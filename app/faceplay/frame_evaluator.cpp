// frame_evaluator.cpp — the CPU evaluator: core::evaluateFrame, then one copy into the mapped vertex buffers.
#include "app/faceplay/frame_evaluator.h"

#include <cstring>

#include "core/error.h"
#include "core/stopwatch.h"

namespace fplay::app {

CpuFrameEvaluator::CpuFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M,
                                     const core::BlendshapeOperator* reference)
    : rig_(rig), M_(M), reference_(reference) {
  if (M.nRows() != 3 * rig.nVertices() || M.nCols() != rig.nTargets())
    throw InvalidInput("CpuFrameEvaluator: operator \"" + M.name() + "\": expected " +
                       std::to_string(3 * rig.nVertices()) + " x " + std::to_string(rig.nTargets()) + ", got " +
                       std::to_string(M.nRows()) + " x " + std::to_string(M.nCols()));
}

std::string CpuFrameEvaluator::device() const {
  return "CPU (OpenMP, up to " + std::to_string(threads_.maxThreads()) + " threads, " +
         std::to_string(threads_.current()) + " now)";
}

void CpuFrameEvaluator::evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& t) {
  if (sink.nVertices() != rig_.nVertices())
    throw InvalidInput("CpuFrameEvaluator: sink: expected " + std::to_string(rig_.nVertices()) + " vertices, got " +
                       std::to_string(sink.nVertices()));
  core::runThreaded(threads_, [&] { core::evaluateFrame(rig_, M_, x, frame_, skinPose()); });
  t.weights = frame_.timings.weights;
  t.matvec = frame_.timings.matvec;
  t.lbs = frame_.timings.lbs;
  t.normals = frame_.timings.normals;

  t.heatmap = 0.0;
  core::Stopwatch sw;
  if (heatmap_) {  // o_ref from the frame's own w: positions only
    core::evaluatePositions(rig_, *reference_, x, frame_.w, oRef_, nullptr, skinPose());
    maxError_ = core::vertexDistances(frame_.positions, oRef_, error_);
    t.heatmap = sw.lap();
  }

  sw.restart();
  const std::size_t bytes = sizeof(float) * 3 * static_cast<std::size_t>(rig_.nVertices());
  render::HostVertexView v = sink.mapHost(heatmap_);
  std::memcpy(v.positions, frame_.positions.data(), bytes);
  std::memcpy(v.normals, frame_.normals.data(), bytes);
  if (heatmap_ && v.scalars) std::memcpy(v.scalars, error_.data(), sizeof(float) * rig_.nVertices());
  sink.unmapHost();
  t.upload = sw.ms();
}

}  // namespace fplay::app
