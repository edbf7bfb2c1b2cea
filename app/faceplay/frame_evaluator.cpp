// frame_evaluator.cpp — the CPU evaluator: core::evaluateFrame, then one copy into the mapped vertex buffers.
#include "app/faceplay/frame_evaluator.h"

#include <cstring>

#include "core/error.h"
#include "core/stopwatch.h"

namespace fplay::app {

namespace {
/// Whether `pose` (null: the rest pose) is `cached` (empty: the rest pose), value for value.
bool samePose(const core::SkinPose* pose, const core::SkinPose& cached) {
  if (!pose) return cached.empty();
  if (pose->size() != cached.size()) return false;
  for (std::size_t i = 0; i < cached.size(); ++i) {
    const core::NodePose &a = (*pose)[i], &b = cached[i];
    if (a.t != b.t || a.s != b.s || a.r.coeffs() != b.r.coeffs()) return false;
  }
  return true;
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
  return "CPU (OpenMP, up to " + std::to_string(threads_.maxThreads()) + " threads, " +
         std::to_string(threads_.current()) + " now)";
}

const core::Positions* CpuFrameEvaluator::framePositions(const Eigen::VectorXf& x, const core::SkinPose* pose) const {
  if (!frameValid_ || x.size() != frameX_.size() || x != frameX_ || !samePose(pose, framePose_)) return nullptr;
  return &frame_.positions;
}

void CpuFrameEvaluator::evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& t) {
  if (sink.nVertices() != rig_.nVertices())
    throw InvalidInput("CpuFrameEvaluator: sink: expected " + std::to_string(rig_.nVertices()) + " vertices, got " +
                       std::to_string(sink.nVertices()));
  frameValid_ = false;  // until evaluateFrame returns
  core::runThreaded(threads_, [&] { core::evaluateFrame(rig_, M_, x, frame_, skinPose()); });
  frameX_ = x;
  framePose_ = skinPose() ? *skinPose() : core::SkinPose{};
  frameValid_ = true;
  t.weights = frame_.timings.weights;
  t.matvec = frame_.timings.matvec;
  t.lbs = frame_.timings.lbs;
  t.normals = frame_.timings.normals;

  t.heatmap = 0.0;
  core::Stopwatch sw;
  if (heatmap_) {  // o_ref from the frame's own w: positions only, again only when x or the skin pose changed
    const core::SkinPose* pose = skinPose();
    if (!refValid_ || x != refX_ || !samePose(pose, refPose_)) {
      core::evaluatePositions(rig_, *reference_, x, frame_.w, oRef_, nullptr, pose);
      refX_ = x;
      refPose_ = pose ? *pose : core::SkinPose{};
      refValid_ = true;
      ++refEvaluations_;
    }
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
