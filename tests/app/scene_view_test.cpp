// scene_view_test.cpp — the player's 3D view on render::NullRenderer (no EGL, no display): the evaluator lifecycle
// (buffers and evaluator made on the first frame and after a rig change, framing), the view layout, the one clear
// and one draw per frame styled by the shown quantity, and the error-fallback policy (a failing evaluation switches
// to dense once, then stops until another rig is opened; each failure is reported once).
#include <catch2/catch.hpp>

#include "app/faceplay/app_context.h"
#include "app/faceplay/error_heatmap.h"
#include "app/faceplay/scene_view.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "core/rig_eval.h"
#include "render/null_renderer.h"

using namespace fplay;

namespace {
void openTiny(app::AppContext& c) {
  c.session.openRig(test::tinyRig(), "tiny");
  c.device = "cpu";
}
}  // namespace

TEST_CASE("scene_view: the first frame makes the buffers and the evaluator, evaluates x and frames the rig", "[app]") {
  app::AppContext c;
  openTiny(c);
  render::NullRenderer r;
  app::SceneView view;
  REQUIRE(view.mesh() == nullptr);
  c.session.setControl(0, 0.5f);  // jawOpen lifts vertex 1
  app::FrameTimings t;
  view.update(c, r, t);
  REQUIRE(view.mesh());
  REQUIRE(view.mesh()->nVertices() == 9);
  REQUIRE(c.evaluator);
  REQUIRE_FALSE(c.evaluator->isCuda());
  REQUIRE_FALSE(c.rigChanged);
  REQUIRE_FALSE(c.evaluatorChanged);
  REQUIRE_FALSE(c.ui.frameRequested);
  // the centre of the range box (view_framing.h): the 3x3 grid, and jawOpen lifting vertex 1 to z = 1
  REQUIRE(c.camera.target.isApprox(Eigen::Vector3f(1, 1, 0.5f)));
  const auto& mesh = dynamic_cast<const render::NullMesh&>(*view.mesh());
  const core::Positions P =
      core::evaluateFrame(c.session.rig(), c.session.representations().dense(), c.session.controls()).positions;
  for (int i = 0; i < 27; ++i) REQUIRE(mesh.positions()[i] == P.data()[i]);
  REQUIRE(mesh.positions()[3 * 1 + 2] == Approx(0.5f));

  // another representation: a new evaluator, the same buffers
  const render::MeshBuffers* before = view.mesh();
  REQUIRE(app::actionSetRepresentation(c, core::Representation::Csr));
  view.update(c, r, t);
  REQUIRE(c.evaluator->representation() == "csr");
  REQUIRE(view.mesh() == before);
  REQUIRE(mesh.mapCount() == 2);
}

TEST_CASE("scene_view: one clear and one draw per frame, in the view between the panels", "[app]") {
  app::AppContext c;
  openTiny(c);
  c.ui.draw.wireframe = true;
  render::NullRenderer r;
  app::SceneView view;
  app::FrameTimings t;
  view.update(c, r, t);
  view.draw(c, r, {1280, 800, 1280, 800}, t);
  REQUIRE(r.clears() == 1);
  REQUIRE(r.lastClearColor() == c.ui.draw.background);
  REQUIRE(r.draws().size() == 1);
  const render::NullRenderer::DrawCall& d = r.draws()[0];
  REQUIRE(d.mesh == view.mesh());
  REQUIRE(d.options.wireframe);
  REQUIRE_FALSE(d.options.scalars);  // no quantity shown: lit
  const int left = int(app::kLeftColumnWidth + app::kPanelGap), bottom = int(app::kTimelineHeight + app::kPanelGap);
  REQUIRE(d.viewport.x == left);
  REQUIRE(d.viewport.y == bottom);
  REQUIRE(d.viewport.width == 1280 - left - int(app::kRightColumnWidth + app::kPanelGap));
  REQUIRE(d.viewport.height == 800 - bottom - int(app::kMenuBarHeight));
  REQUIRE(view.viewHeight() == d.viewport.height);
  REQUIRE(t.draw >= 0.0);

  // the heatmap quantity styles the draw with its range
  app::MeshQuantity& heat = *c.quantities.find("heatmap");
  c.quantities.show(heat, true);
  r.forget();
  view.update(c, r, t);
  view.draw(c, r, {1280, 800, 1280, 800}, t);
  REQUIRE(r.draws().at(0).options.scalars);
  // the fixed default range for this rig (set when the view installed it), not the frame's error
  const auto& eh = dynamic_cast<const app::ErrorHeatmap&>(heat);
  REQUIRE(r.draws()[0].options.scalars->max == eh.max);
  REQUIRE(eh.max > 1e-6f);
  c.quantities.show(heat, true);
  dynamic_cast<app::ErrorHeatmap&>(heat).autoRange = true;
  r.forget();
  view.update(c, r, t);
  view.draw(c, r, {1280, 800, 1280, 800}, t);
  REQUIRE(r.draws()[0].options.scalars->max == 1e-6f);  // auto range, dense vs dense: no error, the range's floor
}

TEST_CASE("scene_view: layout keeps the panels' room, scales on HiDPI, and uses the whole framebuffer when small",
          "[app]") {
  const render::Viewport hi = app::viewLayout({2560, 1600, 1280, 800});
  const render::Viewport lo = app::viewLayout({1280, 800, 1280, 800});
  REQUIRE(hi.x == 2 * lo.x);
  REQUIRE(hi.y == 2 * lo.y);
  REQUIRE(hi.width == 2 * lo.width);
  const render::Viewport small = app::viewLayout({800, 400, 800, 400});
  REQUIRE(small.x == 0);
  REQUIRE(small.y == 0);
  REQUIRE(small.width == 800);
  REQUIRE(small.height == 400);
}

TEST_CASE("scene_view: a failing evaluation falls back to dense once, then stops until another rig", "[app]") {
  app::AppContext c;
  openTiny(c);
  REQUIRE(app::actionSetRepresentation(c, core::Representation::Csr));
  render::NullRenderer r;
  app::SceneView view;
  app::FrameTimings t;
  view.update(c, r, t);
  REQUIRE(c.ui.errors.empty());
  auto& mesh = dynamic_cast<render::NullMesh&>(*view.mesh());
  mesh.failMaps = true;

  view.update(c, r, t);  // csr fails → dense
  REQUIRE(c.ui.errors.size() == 1);
  REQUIRE_THAT(c.ui.errors[0], Catch::StartsWith("evaluation (csr): NullMesh::mapHost"));
  REQUIRE(c.session.representation() == core::Representation::Dense);
  REQUIRE(c.evaluatorChanged);
  REQUIRE(c.device == "cpu");

  view.update(c, r, t);  // dense fails too → evaluation stops
  REQUIRE(c.ui.errors.size() == 2);
  REQUIRE_THAT(c.ui.errors[1], Catch::StartsWith("evaluation (dense): "));
  const int maps = mesh.mapCount();
  view.update(c, r, t);
  view.update(c, r, t);
  REQUIRE(mesh.mapCount() == maps);  // nothing is evaluated, nothing more is reported
  REQUIRE(c.ui.errors.size() == 2);
  view.draw(c, r, {640, 480, 640, 480}, t);  // the view still draws what it has
  REQUIRE(r.draws().size() == 1);

  c.session.openRig(test::tinyRig(), "tiny again");  // another rig (what actionOpenRig does): new buffers,
  c.rigChanged = c.evaluatorChanged = true;          // evaluation resumes
  view.update(c, r, t);
  REQUIRE(view.mesh() != nullptr);
  REQUIRE(dynamic_cast<render::NullMesh&>(*view.mesh()).mapCount() == 1);
  REQUIRE(c.ui.errors.size() == 2);
}
