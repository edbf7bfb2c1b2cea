// direct_manipulation_test.cpp — app/faceplay/direct_manipulation.h on render::NullRenderer (no GL, no display):
// a press on the face picks the vertex under the cursor; motion events post goals, each frame solves only the
// latest (stale goals dropped) and writes the pose; release makes one undo step (undo restores the pose, redo the
// drag); Alt+drag and drags off the face orbit the camera; Shift+click pins; Ctrl+drag changes t and shows the
// region of influence; script events pick / drag / release / pin / set_manipulation; options errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "app/faceplay/app_context.h"
#include "app/faceplay/influence_region.h"
#include "app/faceplay/manipulation_markers.h"
#include "app/faceplay/scene_view.h"
#include "app/faceplay/script.h"
#include "app/faceplay/script_player.h"
#include "app/faceplay/viewport_input.h"
#include "core/handle_model.h"
#include "core/manipulation.h"
#include "core/gltf_io.h"
#include "core/rig_eval.h"
#include "gltf_corpus.h"
#include "test_paths.h"
#include "render/null_renderer.h"

using namespace fplay;

namespace {

const app::FrameSize kSize{1280, 800, 1280, 800};

/// The small demo rig in an AppContext, one frame drawn on the null renderer (camera framed), the pick view set.
struct Fixture {
  app::AppContext c;
  render::NullRenderer renderer;
  app::SceneView view;
  app::ViewportInput input;
  /// path "": the small demo rig; else that rig file.
  explicit Fixture(const std::string& path = "") {
    c.session.openRig(path, "", 0);
    c.device = "cpu";
    frame();
  }
  /// One frame as the window runs it: the pick view, the manipulation's solve, the view's update and draw.
  void frame() {
    c.manipulation.setView(app::pickView(kSize));
    c.manipulation.update(c);
    app::FrameTimings t;
    view.update(c, renderer, t);
    renderer.forget();
    view.draw(c, renderer, kSize, t);
  }
  /// Window coordinates (top-left origin) of a world point.
  Eigen::Vector2d project(const Eigen::Vector3f& p) const {
    const render::Viewport vp = app::viewLayout(kSize);
    const Eigen::Vector4f q = c.camera.projection(float(vp.width) / float(vp.height)) * c.camera.view() *
                              Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
    const double nx = q.x() / q.w(), ny = q.y() / q.w();
    return {vp.x + (nx + 1) * 0.5 * vp.width, kSize.fbHeight - (vp.y + (ny + 1) * 0.5 * vp.height)};
  }
  /// A front-facing vertex that the shapes move (the mouth corner region): the vertex of largest z among those
  /// whose rows of B move by at least a third of the largest displacement of the rig.
  int movableFrontVertex() const {
    const core::Rig& rig = c.session.rig();
    Eigen::VectorXf motion(rig.nVertices());
    for (int v = 0; v < rig.nVertices(); ++v) motion[v] = rig.B.middleRows(3 * v, 3).norm();
    const float top = motion.maxCoeff();
    int best = -1;
    for (int v = 0; v < rig.nVertices(); ++v)
      if (motion[v] >= top / 3 && (best < 0 || rig.n(v, 2) > rig.n(best, 2))) best = v;
    return best;
  }
  Eigen::Vector3f position(int v) {
    return core::evaluateFrame(c.session.rig(), c.session.representations().dense(), c.session.controls())
        .positions.row(v)
        .transpose();
  }
};

}  // namespace

TEST_CASE("direct_manipulation: a press on the face picks the vertex under the cursor; off the face it orbits", "[app]") {
  Fixture f;
  const int v = f.movableFrontVertex();
  REQUIRE(v >= 0);
  const Eigen::Vector2d at = f.project(f.position(v));
  f.input.press(f.c, app::MouseButton::Left, {}, at.x(), at.y(), false);
  REQUIRE(f.c.manipulation.dragging());
  const core::Manipulator* m = f.c.manipulation.manipulator();
  REQUIRE(m);
  REQUIRE(m->active());
  // the picked vertex is the one under the cursor (or a neighbour sharing its triangle, within a pixel or two)
  const Eigen::Vector2d picked = f.project(f.position(m->handleVertex()));
  REQUIRE((picked - at).norm() < 3.0);
  f.input.release(f.c, app::MouseButton::Left);
  REQUIRE_FALSE(f.c.manipulation.dragging());
  REQUIRE(f.c.session.history().size() == 0);  // a click without a drag is no edit

  // a drag that starts off the face orbits the camera and picks nothing
  const float yaw = f.c.camera.yaw;
  f.input.press(f.c, app::MouseButton::Left, {}, 330, 40, false);
  f.input.move(f.c, 400, 40, 1);
  f.input.release(f.c, app::MouseButton::Left);
  REQUIRE_FALSE(f.c.manipulation.dragging());
  REQUIRE(f.c.camera.yaw != yaw);
}

TEST_CASE("direct_manipulation: on a turned head a press picks the vertex drawn under the cursor; the drag follows "
          "the cursor on screen", "[app]") {
  core::Rig file = test::makeSkinnedTestRig();  // joints neck, head; clip "turn": the head 0.6 rad about y at 0.5 s
  file.clips.clear();
  const std::string path = test::tmpDir("dm_turned_head") + "/head.glb";
  core::saveGltf(file, path);
  Fixture f(path);
  f.c.session.seek(0.5);
  f.frame();
  REQUIRE(f.c.session.skinPose() != nullptr);
  const core::Rig& rig = f.c.session.rig();
  const core::BlendshapeOperator& dense = f.c.session.representations().dense();
  auto drawnFrame = [&] {
    return core::evaluateFrame(rig, dense, f.c.session.controls(), f.c.session.skinPose()).positions;
  };
  const core::Positions drawn = drawnFrame();
  // the vertex (inside the view) that the turn moves furthest on screen: picking the unskinned frame, a press there
  // would find another vertex or none
  const render::Viewport vp = app::viewLayout(kSize);
  int v = -1;
  double shift = 0.0;
  for (int i = 0; i < rig.nVertices(); ++i) {
    const Eigen::Vector2d q = f.project(drawn.row(i).transpose());
    const bool inside = q.x() > vp.x + 5 && q.x() < vp.x + vp.width - 5 && q.y() > kSize.fbHeight - vp.y - vp.height + 5 &&
                        q.y() < kSize.fbHeight - vp.y - 5;
    const double s = (q - f.project(rig.n.row(i).transpose())).norm();
    if (inside && s > shift) shift = s, v = i;
  }
  REQUIRE(v >= 0);
  REQUIRE(shift > 20.0);
  // aim just inside a triangle of v, nearest v (a ray through a boundary vertex itself may graze past the mesh)
  int tri = -1;
  for (int t = 0; t < rig.nTriangles() && tri < 0; ++t)
    for (int k = 0; k < 3; ++k)
      if (rig.triangles(t, k) == v) tri = t;
  REQUIRE(tri >= 0);
  Eigen::Vector3f aim = Eigen::Vector3f::Zero();
  for (int k = 0; k < 3; ++k) {
    const int u = rig.triangles(tri, k);
    aim += (u == v ? 0.8f : 0.1f) * Eigen::Vector3f(drawn.row(u).transpose());
  }
  const Eigen::Vector2d at = f.project(aim);
  f.input.press(f.c, app::MouseButton::Left, {}, at.x(), at.y(), false);
  REQUIRE(f.c.manipulation.dragging());
  const core::Manipulator& m = *f.c.manipulation.manipulator();
  REQUIRE(m.handleVertex() == v);
  REQUIRE((f.c.manipulation.clickPosition() - drawn.row(v).transpose().cast<double>()).norm() < 1e-4);
  // a target: where the handle is DRAWN (skinned) when one of its shapes moves by 0.5 (the one that moves it most on
  // screen)
  Eigen::Vector2d target = at;
  for (const core::ActiveShape& s : m.activeShapes()) {
    Eigen::VectorXf xs = m.x0().cast<float>();
    xs[s.control] = std::min(1.0f, xs[s.control] + 0.5f);
    const Eigen::Vector3f p = core::evaluateFrame(rig, dense, xs, f.c.session.skinPose()).positions.row(v).transpose();
    const Eigen::Vector2d q = f.project(p);
    if ((q - at).norm() > (target - at).norm()) target = q;
  }
  REQUIRE((target - at).norm() > 3.0);
  for (int i = 1; i <= 8; ++i) {
    const Eigen::Vector2d p = at + (target - at) * i / 8.0;
    f.input.move(f.c, p.x(), p.y(), 1);
  }
  f.frame();
  REQUIRE(f.c.manipulation.goalsSolved() == 1);
  const Eigen::Vector3f o = drawnFrame().row(v).transpose();
  CAPTURE(at.transpose(), target.transpose(), f.project(o).transpose());
  // toward the cursor on screen (the regularizers α, β hold it back on the first event: about half way here); a goal
  // taken as rest-space would pull it off along the head turn instead
  const Eigen::Vector2d start = f.project(drawn.row(v).transpose());
  REQUIRE((f.project(o) - target).norm() < 0.6 * (start - target).norm());
  REQUIRE((f.project(o) - start).dot(target - start) > 0.3 * (target - start).squaredNorm());
  // the handle's marker is drawn on the drawn vertex
  const auto markers = app::manipulationMarkers(f.c);
  REQUIRE(markers.size() == 2);
  REQUIRE((markers[0].center - o).norm() < 1e-4f);
  f.input.release(f.c, app::MouseButton::Left);
}

TEST_CASE("direct_manipulation: every motion posts a goal, a frame solves the latest only, undo restores the pose",
          "[app]") {
  Fixture f;
  const int v = f.movableFrontVertex();
  const Eigen::Vector2d at = f.project(f.position(v));
  const Eigen::VectorXf before = f.c.session.controls();
  f.input.press(f.c, app::MouseButton::Left, {}, at.x(), at.y(), false);
  const core::Manipulator& m = *f.c.manipulation.manipulator();
  const int h = m.handleVertex();
  const Eigen::Vector3d click = m.clickPosition();
  // A reachable target: where the handle goes when one of its shapes moves by 0.5 — the one that moves it most on
  // screen (some move it mostly in depth).
  const core::HandleModel hm(f.c.session.rig(), f.c.session.representations().dense(), {h});
  Eigen::Vector2d target = at;
  for (const core::ActiveShape& s : m.activeShapes()) {
    Eigen::VectorXd xs = m.x0();
    xs[s.control] = std::min(1.0, xs[s.control] + 0.5);
    const Eigen::Vector2d q = f.project(hm.positions(xs).cast<float>());
    if ((q - at).norm() > (target - at).norm()) target = q;
  }
  REQUIRE((target - at).norm() > 3.0);
  // 8 motion events within one frame: 8 goals posted, none solved yet
  for (int i = 1; i <= 8; ++i) {
    const Eigen::Vector2d p = at + (target - at) * i / 8.0;
    f.input.move(f.c, p.x(), p.y(), 1);
  }
  REQUIRE(f.c.manipulation.goalsPosted() == 8);
  REQUIRE(f.c.manipulation.goalsSolved() == 0);
  REQUIRE(f.c.session.controls() == before);
  f.frame();
  // one solve, of the latest goal (the cursor's last position); the 7 stale goals were dropped
  REQUIRE(f.c.manipulation.goalsSolved() == 1);
  const Eigen::Vector3d goal = m.goal();
  REQUIRE((f.project(goal.cast<float>()) - target).norm() < 0.05);
  REQUIRE(f.c.session.controls() != before);
  // the handle went toward the goal, and the frame on screen agrees with the solver's handle
  const Eigen::Vector3d o = f.position(h).cast<double>();
  REQUIRE((o - m.handlePosition()).norm() < 1e-4 * (goal - click).norm() + 1e-5);
  REQUIRE((o - goal).norm() < 0.5 * (click - goal).norm());
  // a frame without motion solves nothing more
  f.frame();
  REQUIRE(f.c.manipulation.goalsSolved() == 1);
  // the drag draws the handle and its goal
  const auto markers = app::manipulationMarkers(f.c);
  REQUIRE(markers.size() == 2);
  REQUIRE(f.renderer.draws().size() == 3);  // the face, the handle, the goal

  // release: one undo step for the whole manipulation
  for (int i = 1; i <= 3; ++i) f.input.move(f.c, target.x(), target.y() + i, 1);  // solved at release
  f.input.release(f.c, app::MouseButton::Left);
  REQUIRE(f.c.manipulation.goalsSolved() == 2);
  const Eigen::VectorXf after = f.c.session.controls();
  REQUIRE(f.c.session.history().size() == 1);
  REQUIRE(f.c.session.history().nextUndoLabel() == "drag vertex " + std::to_string(h));
  app::actionUndo(f.c);
  REQUIRE(f.c.session.controls() == before);
  f.frame();  // the selection follows the undone pose
  REQUIRE(f.c.manipulation.selected());
  REQUIRE(f.c.manipulation.manipulator()->x0().cast<float>() == before);
  app::actionRedo(f.c);
  REQUIRE(f.c.session.controls() == after);
}

TEST_CASE("direct_manipulation: Alt+drag on the face orbits the camera and leaves the pose", "[app]") {
  Fixture f;
  const Eigen::Vector2d at = f.project(f.position(f.movableFrontVertex()));
  const Eigen::VectorXf before = f.c.session.controls();
  const float yaw = f.c.camera.yaw, pitch = f.c.camera.pitch;
  app::Modifiers alt;
  alt.alt = true;
  f.input.press(f.c, app::MouseButton::Left, alt, at.x(), at.y(), false);
  REQUIRE_FALSE(f.c.manipulation.dragging());
  f.input.move(f.c, at.x() + 40, at.y() + 10, 1);
  f.input.release(f.c, app::MouseButton::Left);
  f.frame();
  REQUIRE(f.c.camera.yaw != yaw);
  REQUIRE(f.c.camera.pitch != pitch);
  REQUIRE(f.c.session.controls() == before);
  REQUIRE(f.c.manipulation.goalsPosted() == 0);
  REQUIRE(f.c.session.history().size() == 0);
}

TEST_CASE("direct_manipulation: Shift+click pins and unpins; Ctrl+drag changes t and tints S(t)", "[app]") {
  Fixture f;
  const int v = f.movableFrontVertex();
  const Eigen::Vector2d at = f.project(f.position(v));
  app::Modifiers shift, ctrl;
  shift.shift = true;
  ctrl.ctrl = true;
  f.input.press(f.c, app::MouseButton::Left, shift, at.x(), at.y(), false);
  f.input.release(f.c, app::MouseButton::Left);
  const core::Manipulator& m = *f.c.manipulation.manipulator();
  REQUIRE(m.pins().size() == 1);
  const int pinned = m.pins()[0].vertex;
  f.input.press(f.c, app::MouseButton::Left, shift, at.x(), at.y(), false);
  f.input.release(f.c, app::MouseButton::Left);
  REQUIRE(m.pins().empty());

  // Ctrl+drag: selects the vertex, t follows the horizontal motion, the influence quantity is shown
  f.input.press(f.c, app::MouseButton::Left, ctrl, at.x(), at.y(), false);
  REQUIRE(f.c.manipulation.adjustingInfluence());
  REQUIRE(m.handleVertex() == pinned);
  const std::size_t all = m.activeShapes().size();
  REQUIRE(all >= 2);
  f.input.move(f.c, at.x() - 0.75 * app::kInfluencePixels, at.y(), 1);
  REQUIRE(f.c.manipulation.options.influence == Approx(0.25));
  REQUIRE(m.options().influence == Approx(0.25));
  REQUIRE(m.activeShapes().size() < all);
  f.input.move(f.c, at.x() - 2 * app::kInfluencePixels, at.y(), 1);  // clamped
  REQUIRE(f.c.manipulation.options.influence == 0.0);
  REQUIRE(m.activeShapes().size() == 1);
  f.input.release(f.c, app::MouseButton::Left);
  app::MeshQuantity* q = f.c.quantities.find(app::InfluenceRegion::kKey);
  REQUIRE(q);
  REQUIRE(q->shown());
  f.frame();
  // the mesh's scalars are the tint of S(0) (one shape), drawn as a tint
  const auto& mesh = dynamic_cast<const render::NullMesh&>(*f.view.mesh());
  const Eigen::VectorXf tau = m.influenceTint();
  REQUIRE(tau.maxCoeff() == Approx(1.0f));
  for (int i = 0; i < tau.size(); ++i) REQUIRE(mesh.scalars()[static_cast<std::size_t>(i)] == tau[i]);
  REQUIRE(f.renderer.draws()[0].options.scalars);
  REQUIRE(f.renderer.draws()[0].options.scalars->tint);
  REQUIRE(f.c.session.history().size() == 0);  // t is no edit of the pose
}

TEST_CASE("direct_manipulation: script events pick / drag / release / pin / set_manipulation", "[app]") {
  Fixture f;
  const int v = f.movableFrontVertex();
  const Eigen::Vector2d at = f.project(f.position(v));
  const auto events = app::parseScript(
      "{\"events\": [{\"t\": 0, \"do\": \"set_manipulation\", \"alpha\": 0, \"beta\": 0, \"mu\": 0},"
      " {\"t\": 0, \"do\": \"pin\", \"vertex\": 0},"
      " {\"t\": 0, \"do\": \"pick\", \"vertex\": " + std::to_string(v) + "},"
      " {\"t\": 0, \"do\": \"drag\", \"by\": [0, -0.2, 0]},"
      " {\"t\": 0, \"do\": \"release\"},"
      " {\"t\": 0, \"do\": \"pick\", \"at\": [" + std::to_string(at.x()) + ", " + std::to_string(at.y()) + "]},"
      " {\"t\": 0, \"do\": \"drag\", \"to\": [" + std::to_string(at.x()) + ", " + std::to_string(at.y() + 10) +
          "], \"steps\": 4},"
      " {\"t\": 0, \"do\": \"release\"}]}",
      "test");
  for (std::size_t i = 0; i < 5; ++i) app::runScriptEvent(f.c, f.input, 1, events[i]);
  REQUIRE(f.c.ui.errors.empty());
  const core::Manipulator& m = *f.c.manipulation.manipulator();
  REQUIRE(m.options().alpha == 0.0);
  REQUIRE(m.pins().size() == 1);
  REQUIRE(f.c.session.history().size() == 1);
  REQUIRE(f.c.manipulation.goalsSolved() == 1);
  for (std::size_t i = 5; i < events.size(); ++i) app::runScriptEvent(f.c, f.input, 1, events[i]);
  REQUIRE(f.c.ui.errors.empty());
  REQUIRE(f.c.manipulation.goalsPosted() == 5);
  REQUIRE(f.c.manipulation.goalsSolved() == 2);  // the four motion events: the last one, at release
  REQUIRE(f.c.session.history().size() == 2);

  // errors: a drag with nothing picked, a bad weight, a pick off the face, a script with two goals
  app::runScriptEvent(f.c, f.input, 1, app::parseScript("{\"events\": [{\"t\": 0, \"do\": \"drag\", \"by\": [0, 1, 0]}]}", "s")[0]);
  REQUIRE(f.c.ui.errors.size() == 1);
  REQUIRE_THAT(f.c.ui.errors.back(), Catch::Contains("no vertex is being dragged"));
  app::runScriptEvent(f.c, f.input, 1,
                      app::parseScript("{\"events\": [{\"t\": 0, \"do\": \"set_manipulation\", \"beta\": -1}]}", "s")[0]);
  REQUIRE(f.c.ui.errors.size() == 2);
  REQUIRE_THAT(f.c.ui.errors.back(), Catch::Contains("beta"));
  REQUIRE(f.c.manipulation.options.beta == 0.0);  // unchanged
  app::runScriptEvent(f.c, f.input, 1,
                      app::parseScript("{\"events\": [{\"t\": 0, \"do\": \"pick\", \"at\": [330, 40]}]}", "s")[0]);
  REQUIRE(f.c.ui.errors.size() == 3);
  REQUIRE_THAT(f.c.ui.errors.back(), Catch::Contains("no face under"));
  REQUIRE_THROWS_WITH(
      app::parseScript("{\"events\": [{\"t\": 0, \"do\": \"drag\", \"by\": [0, 1, 0], \"goal\": [0, 0, 0]}]}", "s"),
      Catch::Contains("expected exactly one of \"to\" or \"goal\" or \"by\", got 2"));
  REQUIRE_THROWS_WITH(app::parseScript("{\"events\": [{\"t\": 0, \"do\": \"pick\", \"vertex\": \"x\"}]}", "s"),
                      Catch::Contains("\"vertex\": expected a number"));
}

TEST_CASE("direct_manipulation: a representation switch and a new rig reach the manipulator", "[app]") {
  Fixture f;
  const int v = f.movableFrontVertex();
  f.c.manipulation.pickVertex(f.c, v);
  f.c.manipulation.postGoal(f.c, f.c.manipulation.manipulator()->clickPosition() + Eigen::Vector3d(0, -0.1, 0));
  REQUIRE(app::actionSetRepresentation(f.c, core::Representation::Csr));
  f.frame();  // the latest goal is solved with the csr rows
  REQUIRE(f.c.manipulation.goalsSolved() == 1);
  f.c.manipulation.release(f.c);
  REQUIRE(f.c.session.history().size() == 1);
  REQUIRE(app::actionOpenRig(f.c, ""));
  f.frame();
  f.frame();
  REQUIRE(f.c.manipulation.manipulator() == nullptr);  // dropped with the old rig; built again at the next press
  REQUIRE_FALSE(f.c.manipulation.selected());
}

TEST_CASE("direct_manipulation: an error in a press or a solve goes to the popup, never out of the input handler",
          "[app]") {
  Fixture f;
  const Eigen::Vector2d at = f.project(f.position(f.movableFrontVertex()));
  f.c.manipulation.options.alpha = -1;  // refused when the manipulator is built at the press
  const float yaw = f.c.camera.yaw;
  f.input.press(f.c, app::MouseButton::Left, {}, at.x(), at.y(), false);  // does not throw
  REQUIRE_FALSE(f.c.manipulation.dragging());
  REQUIRE(f.c.ui.errors.size() == 1);
  REQUIRE_THAT(f.c.ui.errors.back(), Catch::Contains("direct manipulation (press)") && Catch::Contains("alpha"));
  f.input.move(f.c, at.x() + 30, at.y(), 1);  // the press fell through to the camera
  f.input.release(f.c, app::MouseButton::Left);
  REQUIRE(f.c.camera.yaw != yaw);
  f.c.manipulation.options.alpha = 0.3;
  f.input.press(f.c, app::MouseButton::Left, {}, at.x(), at.y(), false);
  REQUIRE(f.c.manipulation.dragging());
  f.input.release(f.c, app::MouseButton::Left);
}
