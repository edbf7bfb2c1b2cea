// scene_view.cpp — the 3D view's lifecycle, fallback policy, evaluation and draw (scene_view.h).
#include "app/faceplay/scene_view.h"

#include <algorithm>

#include "app/faceplay/app_context.h"
#include "app/faceplay/evaluator_device.h"
#include "core/stopwatch.h"

namespace fplay::app {

void evaluateInto(FrameEvaluator& evaluator, const Eigen::VectorXf& x, render::VertexSink& mesh,
                  MeshQuantities& quantities, FrameTimings& timings, const core::SkinPose* skinPose) {
  quantities.configure(evaluator);
  evaluator.setSkinPose(skinPose);
  evaluator.evaluate(x, mesh, timings);
  quantities.update(evaluator, mesh);
}

render::DrawOptions sceneDrawOptions(const render::DrawOptions& base, const MeshQuantities& quantities) {
  render::DrawOptions o = base;
  o.scalars.reset();
  quantities.style(o);
  return o;
}

render::Viewport viewLayout(const FrameSize& s) {
  const float sx = float(s.fbWidth) / float(std::max(s.winWidth, 1));
  const float sy = float(s.fbHeight) / float(std::max(s.winHeight, 1));
  const int left = int((kLeftColumnWidth + kPanelGap) * sx), right = int((kRightColumnWidth + kPanelGap) * sx);
  const int bottom = int((kTimelineHeight + kPanelGap) * sy), top = int(kMenuBarHeight * sy);
  const bool roomy = s.fbWidth - left - right > s.fbWidth / 4 && s.fbHeight - bottom - top > s.fbHeight / 4;
  if (!roomy) return {0, 0, s.fbWidth, s.fbHeight};
  return {left, bottom, s.fbWidth - left - right, s.fbHeight - bottom - top};
}

PickView pickView(const FrameSize& s) {
  PickView v;
  v.viewport = viewLayout(s);
  v.pixelsPerUnitX = float(s.fbWidth) / float(std::max(s.winWidth, 1));
  v.pixelsPerUnitY = float(s.fbHeight) / float(std::max(s.winHeight, 1));
  v.fbHeight = s.fbHeight;
  return v;
}

void SceneView::rebuildEvaluator(AppContext& c, bool& creatingCuda) {
  std::string note;
  c.evaluator.reset();  // a CUDA evaluator unregisters the VBOs before another registers them
  const core::Representation r = c.session.representation();
  c.session.representations().get(r);  // a build failure is not a CUDA one
  creatingCuda = wantsCuda(c.device, r);
  c.evaluator = makeFrameEvaluator(c.device, c.session.rig(), c.session.representations(), r, &note);
  if (!note.empty()) c.ui.status = note;
  creatingCuda = false;
  c.evaluatorChanged = false;
}

void SceneView::fallBack(AppContext& c, const std::exception& e, bool onCuda) {
  const core::Representation r = c.session.representation();
  reportError(c, std::string("evaluation (") + core::representationName(r) + (onCuda ? ", CUDA" : "") + "): " +
                     e.what() + (onCuda ? " — continuing on the CPU" : ""));
  if (onCuda) {
    c.device = "cpu";
    c.evaluator.reset();
    c.evaluatorChanged = true;
  } else if (r != core::Representation::Dense) {
    c.session.setRepresentation(core::Representation::Dense);
    c.evaluatorChanged = true;
  } else {
    evaluationStopped_ = true;
  }
}

void SceneView::update(AppContext& c, render::Renderer& renderer, FrameTimings& t) {
  bool creatingCuda = false;
  try {
    if (c.rigChanged) {
      evaluationStopped_ = false;
      c.evaluator.reset();
      mesh_ = renderer.createMesh(c.session.rig().nVertices(), c.session.rig().triangles);
      c.quantities.setRig(c.session.rig());  // the heatmap's unit and default range
      render::applyRigSurface(*mesh_, c.session.rig());
      c.rigChanged = false;
      c.evaluatorChanged = true;
    }
    if (c.evaluatorChanged) rebuildEvaluator(c, creatingCuda);
    if (c.ui.frameRequested) {
      applyView(c.camera, c.ui.view, viewBounds(c.session, c.ui.frameAll));
      c.ui.frameRequested = false;
    }
    if (!evaluationStopped_ && c.evaluator) evaluateInto(*c.evaluator, c.session.controls(), *mesh_, c.quantities, t, c.session.skinPose());
  } catch (const std::exception& e) {
    // do not report the same failure every frame: see the policy in the header
    fallBack(c, e, creatingCuda || (c.evaluator && c.evaluator->isCuda()));
  }
}

void SceneView::draw(AppContext& c, render::Renderer& renderer, const FrameSize& size, FrameTimings& t) {
  const core::Stopwatch sw;
  renderer.clear(size.fbWidth, size.fbHeight, c.ui.draw.background);
  const render::Viewport vp = viewLayout(size);
  viewHeight_ = std::max(vp.height, 1);
  if (mesh_) renderer.drawMesh(*mesh_, c.camera, vp, sceneDrawOptions(c.ui.draw, c.quantities));
  if (mesh_) markers_.draw(c, renderer, vp);
  t.draw = sw.ms();
}

}  // namespace fplay::app
