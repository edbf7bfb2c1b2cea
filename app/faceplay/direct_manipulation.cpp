// direct_manipulation.cpp — picking, the drag gesture, the latest-goal solve per frame and the undo step
// (direct_manipulation.h).
#include "app/faceplay/direct_manipulation.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <string>

#include "app/faceplay/app_context.h"
#include "app/faceplay/influence_region.h"
#include "core/error.h"
#include "core/rig_eval.h"

namespace fplay::app {

Eigen::VectorXd DirectManipulation::pose(const AppContext& c) const { return c.session.controls().cast<double>(); }

void DirectManipulation::refreshSkin(const AppContext& c) {
  const core::Rig& rig = c.session.rig();
  if (rig.skin.present())
    core::jointMatrices(rig.skin, c.session.skinPose() ? *c.session.skinPose() : core::restPose(rig.skin), K_);
  else
    K_.resize(0, 12);
}

Eigen::Matrix<double, 3, 4> DirectManipulation::skinAt(int vertex) const {
  // A_v = Σ_k w_vk K_{j_vk}: core::applySkinLbs for one vertex (identity when unskinned: weights all 0)
  Eigen::Matrix<double, 3, 4> A = Eigen::Matrix<double, 3, 4>::Identity();
  if (!rig_ || K_.rows() == 0 || vertex < 0 || vertex >= rig_->skin.vertexWeights.rows()) return A;
  const core::Skin& skin = rig_->skin;
  A.setZero();
  double wsum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double w = skin.vertexWeights(vertex, k);
    if (w == 0.0) continue;
    const float* m = K_.row(skin.vertexJoints(vertex, k)).data();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) A(r, c) += w * double(m[4 * r + c]);
    wsum += w;
  }
  if (wsum == 0.0) A.setIdentity();
  return A;
}

Eigen::Vector3d DirectManipulation::posed(int vertex, const Eigen::Vector3d& p) const {
  const Eigen::Matrix<double, 3, 4> A = skinAt(vertex);
  return A.leftCols<3>() * p + A.col(3);
}

Eigen::Vector3d DirectManipulation::clickPosition() const {
  if (!man_ || !man_->active()) return Eigen::Vector3d::Zero();
  return posed(man_->handleVertex(), man_->clickPosition());
}

bool DirectManipulation::ensure(AppContext& c) {
  if (!c.session.rigPtr()) return false;
  if (rig_ != c.session.rigPtr()) {  // another rig: everything of the old one goes
    man_.reset();
    bvhBuilt_ = false;
    K_.resize(0, 12);
    gesture_ = Gesture::None;
    last_.reset();
    rig_ = c.session.rigPtr();
    ++version_;
  }
  const core::Representation r = c.session.representation();
  const core::BlendshapeOperator& op = c.session.representations().get(r);
  if (!man_) {
    core::ManipulationOptions o = options;
    o.symmetry = c.session.symmetryLock;
    o.validate(rig_->nControls());
    man_ = std::make_unique<core::Manipulator>(*rig_, op, o);
    representation_ = r;
  } else if (r != representation_) {
    man_->setOperator(op);
    representation_ = r;
    ++version_;
  }
  if (man_->options().symmetry != c.session.symmetryLock) applyOptions(c);
  return true;
}

void DirectManipulation::applyOptions(AppContext& c) {
  if (!man_) return;  // applied when the manipulator is built
  core::ManipulationOptions o = options;
  o.symmetry = c.session.symmetryLock;
  man_->setOptions(o);  // validates; on InvalidInput the manipulator keeps its options
  ++version_;
}

void DirectManipulation::rayAt(const render::OrbitCamera& camera, double x, double y, Eigen::Vector3f& origin,
                               Eigen::Vector3f& direction) const {
  const render::Viewport& vp = view_.viewport;
  const double fx = x * view_.pixelsPerUnitX, fy = view_.fbHeight - y * view_.pixelsPerUnitY;  // lower-left origin
  const float ndcX = float(2.0 * (fx - vp.x) / std::max(vp.width, 1) - 1.0);
  const float ndcY = float(2.0 * (fy - vp.y) / std::max(vp.height, 1) - 1.0);
  origin = camera.eye();
  direction = camera.rayDirection(ndcX, ndcY, float(vp.width) / float(std::max(vp.height, 1)));
}

std::optional<core::RayHit> DirectManipulation::pick(AppContext& c, double x, double y) {
  const render::Viewport& vp = view_.viewport;
  const double fx = x * view_.pixelsPerUnitX, fy = view_.fbHeight - y * view_.pixelsPerUnitY;
  if (fx < vp.x || fx > vp.x + vp.width || fy < vp.y || fy > vp.y + vp.height) return std::nullopt;  // off the view
  // The positions on screen: the CPU evaluator's last frame when it is the current x and skin pose; else (the CUDA
  // evaluator, or x changed since the frame was drawn) that frame evaluated here: the active representation at the
  // current x and skin pose (what every evaluator draws, the CUDA one to float rounding). Only on press: a drag
  // needs no ray cast.
  const core::Rig& rig = c.session.rig();
  const core::Positions* shown =
      c.evaluator ? c.evaluator->framePositions(c.session.controls(), c.session.skinPose()) : nullptr;
  core::Positions evaluated;
  if (!shown) {
    evaluated = core::evaluateFrame(rig, c.session.representations().get(c.session.representation()),
                                    c.session.controls(), c.session.skinPose())
                    .positions;
    shown = &evaluated;
  }
  const core::Positions& P = *shown;
  if (!bvhBuilt_) {
    bvh_ = core::MeshBvh(rig.triangles, P);
    bvhBuilt_ = true;
  } else {
    bvh_.refit(P);
  }
  Eigen::Vector3f o, d;
  rayAt(c.camera, x, y, o, d);
  return bvh_.raycast(o, d);
}

void DirectManipulation::select(AppContext& c, int vertex) {
  refreshSkin(c);  // the drawn space of this click
  man_->click(vertex, pose(c));
  poseAtSelect_ = c.session.controls();
  ++version_;
}

namespace {
/// Runs an input handler; an exception (a bad option, a failing evaluation) goes to the error popup instead of out of
/// the window's GLFW callback. Returns false then.
template <class F>
bool guarded(AppContext& c, const char* what, F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    reportError(c, std::string("direct manipulation (") + what + "): " + e.what());
    return false;
  }
}
}  // namespace

bool DirectManipulation::press(AppContext& c, double x, double y, bool shift, bool ctrl) {
  bool started = false;
  if (!guarded(c, "press", [&] { started = pressUnguarded(c, x, y, shift, ctrl); })) gesture_ = Gesture::None;
  return started;
}

bool DirectManipulation::pressUnguarded(AppContext& c, double x, double y, bool shift, bool ctrl) {
  if (gesture_ != Gesture::None || !ensure(c)) return false;
  cursor_ = {x, y};
  const std::optional<core::RayHit> hit = pick(c, x, y);
  if (ctrl) {
    if (hit && (!selected() || man_->handleVertex() != hit->vertex)) select(c, hit->vertex);
    if (!selected()) return false;
    gesture_ = Gesture::Influence;
    pressX_ = x;
    influenceAtPress_ = options.influence;
    if (MeshQuantity* q = c.quantities.find(InfluenceRegion::kKey)) c.quantities.show(*q, true);
    return true;
  }
  if (!hit) return false;
  if (shift) {
    togglePin(c, hit->vertex);
    return true;  // a click: the motion that may follow does nothing
  }
  pickVertex(c, hit->vertex);
  // The press point on the drag plane maps to the handle: the goal follows the cursor's motion from there.
  Eigen::Vector3f o, d;
  rayAt(c.camera, x, y, o, d);
  const Eigen::Vector3d h = clickPosition();  // drawn space, as the ray
  pressOffset_ = h - core::goalOnDragPlane(o.cast<double>(), d.cast<double>(), h, c.camera.forward().cast<double>());
  return true;
}

void DirectManipulation::pickVertex(AppContext& c, int vertex) {
  if (!ensure(c)) throw InvalidInput("pick: no rig is open");
  if (gesture_ != Gesture::None) release(c);
  c.session.playback().pause();  // the timeline would overwrite the pose every frame
  select(c, vertex);
  before_ = c.session.controls();
  pressOffset_.setZero();
  gesture_ = Gesture::Drag;
}

Eigen::Vector3d DirectManipulation::goalAt(const AppContext& c, double x, double y) const {
  Eigen::Vector3f o, d;
  rayAt(c.camera, x, y, o, d);
  return core::goalOnDragPlane(o.cast<double>(), d.cast<double>(), clickPosition(), c.camera.forward().cast<double>()) +
         pressOffset_;
}

void DirectManipulation::postGoal(AppContext& c, const Eigen::Vector3d& m) {
  (void)c;
  if (gesture_ != Gesture::Drag || !man_)
    throw InvalidInput("drag: no vertex is being dragged (pick one first)");
  // drawn space → rest space through the handle's skin transform at the click (rigid for a head: invertible)
  const Eigen::Matrix<double, 3, 4> A = skinAt(man_->handleVertex());
  const Eigen::Vector3d rest = A.leftCols<3>().partialPivLu().solve(m - A.col(3));
  man_->postGoal(rest);  // the latest one wins: update() solves it once, the ones it replaced are dropped
  ++posted_;
}

void DirectManipulation::move(AppContext& c, double x, double y) {
  cursor_ = {x, y};
  guarded(c, "drag", [&] {
    if (gesture_ == Gesture::Drag) {
      postGoal(c, goalAt(c, x, y));
    } else if (gesture_ == Gesture::Influence) {
      options.influence = std::clamp(influenceAtPress_ + (x - pressX_) / kInfluencePixels, 0.0, 1.0);
      man_->setInfluence(options.influence);
      ++version_;
    }
  });
}

void DirectManipulation::release(AppContext& c) {
  guarded(c, "release", [&] { releaseUnguarded(c); });
  gesture_ = Gesture::None;
}

void DirectManipulation::releaseUnguarded(AppContext& c) {
  if (gesture_ == Gesture::Drag && man_ && man_->active()) {
    update(c);  // a goal posted since the last frame is solved: the release never loses the last motion
    const Eigen::VectorXf after = c.session.controls();
    if (after != before_) {  // one undo step for the whole click–drag–release, from the pose before the click
      c.session.setControls(before_);
      c.session.beginEdit("drag vertex " + std::to_string(man_->handleVertex()));
      c.session.setControls(after);
    }
    select(c, man_->handleVertex());  // stays selected, as a fresh manipulation from the new pose
  }
  gesture_ = Gesture::None;
}

void DirectManipulation::togglePin(AppContext& c, int vertex) {
  if (!ensure(c)) throw InvalidInput("pin: no rig is open");
  for (const core::Pin& p : man_->pins())
    if (p.vertex == vertex) {
      man_->removePin(p.id);
      ++version_;
      return;
    }
  refreshSkin(c);
  man_->addPin(vertex, pose(c));
  ++version_;
}

void DirectManipulation::clearPins(AppContext& c) {
  (void)c;
  if (!man_) return;
  man_->clearPins();
  ++version_;
}

void DirectManipulation::deselect() {
  if (man_ && man_->active()) man_->release();
  gesture_ = Gesture::None;
  ++version_;
}

void DirectManipulation::update(AppContext& c) {
  if (!guarded(c, "solve", [&] { updateUnguarded(c); })) {  // reported once: the manipulation ends
    if (man_ && man_->active()) man_->release();
    gesture_ = Gesture::None;
  }
}

void DirectManipulation::updateUnguarded(AppContext& c) {
  if (man_ && rig_ != c.session.rigPtr()) {  // another rig: drop the old one's manipulator (built at the next press)
    man_.reset();
    rig_.reset();
    bvhBuilt_ = false;
    K_.resize(0, 12);
    gesture_ = Gesture::None;
    last_.reset();
    ++version_;
  }
  if (man_ && gesture_ != Gesture::Drag) refreshSkin(c);  // the markers follow a head turned by the timeline
  if (man_ && ensure(c) && man_->active()) {
    if (gesture_ != Gesture::Drag && c.session.controls() != poseAtSelect_)
      select(c, man_->handleVertex());  // the pose changed elsewhere: the selection follows it
    if (std::optional<core::SolveResult> r = man_->solvePending()) {
      ++solved_;
      last_ = r->stats;
      c.session.setControls(r->x.cast<float>());
      poseAtSelect_ = c.session.controls();
      ++version_;
    }
  }
  if (MeshQuantity* q = c.quantities.find(InfluenceRegion::kKey); q && q->shown())
    static_cast<InfluenceRegion*>(q)->setValues(tint(c), version_);
}

const Eigen::VectorXf& DirectManipulation::tint(AppContext& c) {
  (void)c;
  if (!selected()) {
    tint_.resize(0);
    tintVersion_ = version_;
  } else if (tintVersion_ != version_) {
    tint_ = man_->influenceTint();
    tintVersion_ = version_;
  }
  return tint_;
}

}  // namespace fplay::app
