// review_view.cpp — the two views of a blind review: per-operand meshes and evaluators, layout, draw
// (review_view.h).
#include "app/faceplay/review_view.h"

#include <algorithm>
#include <stdexcept>

#include "app/faceplay/evaluator_device.h"

namespace fplay::app {

ReviewLayout reviewLayout(const FrameSize& s, core::ReviewMode mode) {
  const float sx = float(s.fbWidth) / float(std::max(s.winWidth, 1));
  const float sy = float(s.fbHeight) / float(std::max(s.winHeight, 1));
  const int gapX = int(kReviewGap * sx), gapY = int(kReviewGap * sy);
  const int bottom = int(kReviewPanelHeight * sy) + gapY, top = int(kReviewTopBarHeight * sy) + gapY;
  const int h = std::max(s.fbHeight - bottom - top, 1);
  const int w = std::max((s.fbWidth - 3 * gapX) / 2, 1);
  ReviewLayout l;
  if (mode == core::ReviewMode::SideBySide) {
    l.views[0] = {gapX, bottom, w, h};
    l.views[1] = {s.fbWidth - gapX - w, bottom, w, h};
    l.nViews = 2;
  } else {
    l.views[0] = {std::max((s.fbWidth - w) / 2, 0), bottom, w, h};
    l.views[1] = l.views[0];
    l.nViews = 1;
  }
  return l;
}

ReviewView::ReviewView(std::string device) : device_(std::move(device)) {}

int ReviewView::indexOf(const RepresentationSet* set) const {
  for (std::size_t i = 0; i < operands_.size(); ++i)
    if (operands_[i].set == set) return static_cast<int>(i);
  return -1;
}

ReviewView::Operand& ReviewView::operand(ReviewSession& s, ReviewSide side, render::Renderer& renderer) {
  RepresentationSet* set = &s.representations(side);
  if (const int i = indexOf(set); i >= 0) return operands_[static_cast<std::size_t>(i)];
  Operand o;
  o.set = set;
  o.mesh = renderer.createMesh(s.rig().nVertices(), s.rig().triangles);
  operands_.push_back(std::move(o));
  return operands_.back();
}

void ReviewView::build(ReviewSession& s, render::Renderer& renderer) {
  for (ReviewSide side : {ReviewSide::First, ReviewSide::Second}) operand(s, side, renderer);
  auto makeAll = [&] {
    for (ReviewSide side : {ReviewSide::First, ReviewSide::Second}) {
      Operand& o = operand(s, side, renderer);
      o.evaluator.reset();  // a CUDA evaluator unregisters the VBOs before another registers them
      o.evaluator = makeFrameEvaluator(device_, s.rig(), *o.set, core::parseRepresentation(s.representation(side)));
    }
  };
  makeAll();
  if (operands_[0].evaluator->isCuda() == operands_[1].evaluator->isCuda()) return;
  if (device_ == "cuda")
    throw std::runtime_error("--device cuda: both views of a review run on one device, and only one of the two "
                             "representations runs on CUDA: use --device cpu or auto");
  device_ = "cpu";  // one side would run on the CPU: both do, so neither differs in how it was computed
  makeAll();
}

void ReviewView::evaluate(ReviewSession& s, render::Renderer& renderer, const Eigen::VectorXf& x) {
  if (operands_.size() < 2 || !operands_[0].evaluator || !operands_[1].evaluator) build(s, renderer);
  FrameTimings unused;  // timings are never shown in a review
  for (ReviewSide side : {ReviewSide::First, ReviewSide::Second}) {
    Operand& o = operand(s, side, renderer);
    o.evaluator->setHeatmap(false);
    o.evaluator->evaluate(x, *o.mesh, unused);
  }
}

void ReviewView::clear(render::Renderer& renderer, const FrameSize& size) const {
  renderer.clear(size.fbWidth, size.fbHeight, draw_.background);
}

void ReviewView::draw(ReviewSession& s, render::Renderer& renderer, const FrameSize& size, ReviewSide shown) {
  clear(renderer, size);
  const int first = indexOf(&s.representations(ReviewSide::First));
  const int second = indexOf(&s.representations(ReviewSide::Second));
  if (first < 0 || second < 0) return;
  auto meshOf = [&](int i) -> const render::MeshBuffers& { return *operands_[static_cast<std::size_t>(i)].mesh; };
  const ReviewLayout l = reviewLayout(size, s.header().mode);
  if (l.nViews == 2) {
    renderer.drawMesh(meshOf(first), camera, l.views[0], draw_);
    renderer.drawMesh(meshOf(second), camera, l.views[1], draw_);
  } else {
    renderer.drawMesh(meshOf(shown == ReviewSide::First ? first : second), camera, l.views[0], draw_);
  }
}

const render::MeshBuffers* ReviewView::mesh(ReviewSession& s, ReviewSide side) const {
  const int i = indexOf(&s.representations(side));
  return i < 0 ? nullptr : operands_[static_cast<std::size_t>(i)].mesh.get();
}

void ReviewView::release() {
  for (Operand& o : operands_) o.evaluator.reset();  // before the buffers a CUDA evaluator registered
  operands_.clear();
}

}  // namespace fplay::app
