// review_view_test.cpp — app/faceplay/review_view.h on render::NullRenderer (no GL, no display): the layout keeps
// both views the same size between the top bar and the answer panel; every evaluate() fills both sides' meshes with
// their own operator's frame; draw() puts First left and Second right (flip: the side shown) with one camera and one
// set of draw options; the two operands keep their meshes across trials, whichever side they are on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

#include "app/faceplay/review_view.h"
#include "core/rig_eval.h"
#include "render/null_renderer.h"
#include "review_test_fixture.h"
#include "review_test_script.h"

using namespace fplay;
using app::ReviewSide;

namespace {

using test::reviewOptions;

const render::NullMesh& nullMesh(const render::MeshBuffers* m) {
  REQUIRE(m);
  return dynamic_cast<const render::NullMesh&>(*m);
}

/// The positions the side's operator gives for x, through the CPU reference.
std::vector<float> expected(app::ReviewSession& s, ReviewSide side, const Eigen::VectorXf& x) {
  const core::Positions P = core::evaluateFrame(s.rig(), s.op(side), x).positions;
  return std::vector<float>(P.data(), P.data() + P.size());
}

}  // namespace

TEST_CASE("review_view: layout gives two equal views between the bars, inside the window, apart", "[app]") {
  const app::FrameSize size{1280, 800, 1280, 800};
  const app::ReviewLayout l = app::reviewLayout(size, core::ReviewMode::SideBySide);
  REQUIRE(l.nViews == 2);
  const render::Viewport &a = l.views[0], &b = l.views[1];
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  REQUIRE(a.y == b.y);
  REQUIRE(a.x >= 0);
  REQUIRE(a.x + a.width < b.x);                   // the left view ends before the right one starts
  REQUIRE(b.x + b.width <= size.fbWidth);
  REQUIRE(a.y >= int(app::kReviewPanelHeight));   // above the answer panel (GL: origin lower left)
  REQUIRE(a.y + a.height <= size.fbHeight - int(app::kReviewTopBarHeight));  // below the top bar
  REQUIRE(a.width > 500);
  REQUIRE(a.height > 500);
  // flip: one view of the same size, centred
  const app::ReviewLayout f = app::reviewLayout(size, core::ReviewMode::Flip);
  REQUIRE(f.nViews == 1);
  REQUIRE(f.views[0].width == a.width);
  REQUIRE(f.views[0].height == a.height);
  REQUIRE(f.views[0].x + f.views[0].width / 2 == Approx(size.fbWidth / 2).margin(1));
  // HiDPI: framebuffer pixels twice the window units: the bars scale with it
  const app::ReviewLayout h = app::reviewLayout({2560, 1600, 1280, 800}, core::ReviewMode::SideBySide);
  REQUIRE(h.views[0].y == 2 * a.y);
  REQUIRE(h.views[0].height == Approx(2 * a.height).margin(2));
  // a tiny window still gets views of at least one pixel
  const app::ReviewLayout t = app::reviewLayout({20, 20, 20, 20}, core::ReviewMode::SideBySide);
  REQUIRE(t.views[0].width >= 1);
  REQUIRE(t.views[0].height >= 1);
}

TEST_CASE("review_view: both sides are evaluated every frame, then drawn with one camera, First left", "[app]") {
  const std::string dir = test::tmpDir("review_view_draw");
  app::ReviewSession s(test::reviewFixture().rig,
                       reviewOptions(dir + "/r.csv", 4, 4, core::ReviewMode::SideBySide));
  render::NullRenderer r;
  app::ReviewView v("cpu");
  REQUIRE(v.mesh(s, ReviewSide::First) == nullptr);
  const app::FrameSize size{1280, 800, 1280, 800};
  v.draw(s, r, size, ReviewSide::First);  // before any evaluate: the clear only
  REQUIRE(r.clears() == 1);
  REQUIRE(r.draws().empty());

  std::map<std::string, const render::MeshBuffers*> meshOf;  // per operand ("dense", "hss-banded")
  for (int trial = 1; trial <= 4; ++trial) {
    CAPTURE(trial);
    r.forget();
    const Eigen::VectorXf x = s.controls(0.0);
    v.evaluate(s, r, x);
    const render::NullMesh& first = nullMesh(v.mesh(s, ReviewSide::First));
    const render::NullMesh& second = nullMesh(v.mesh(s, ReviewSide::Second));
    REQUIRE(&first != &second);
    REQUIRE(first.positions() == expected(s, ReviewSide::First, x));
    REQUIRE(second.positions() == expected(s, ReviewSide::Second, x));
    REQUIRE(first.positions() != second.positions());  // dense and the coarse blob do differ
    auto zero = [](const std::vector<float>& v) { return std::all_of(v.begin(), v.end(), [](float e) { return e == 0.0f; }); };
    REQUIRE(zero(first.scalars()));  // no heatmap written
    REQUIRE(zero(second.scalars()));
    // the operands keep their meshes: a side's mesh is its operand's, wherever the plan puts it
    for (ReviewSide side : {ReviewSide::First, ReviewSide::Second}) {
      const render::MeshBuffers*& m = meshOf[s.representation(side)];
      if (!m) m = v.mesh(s, side);
      REQUIRE(v.mesh(s, side) == m);
    }
    v.draw(s, r, size, ReviewSide::First);
    REQUIRE(r.clears() == 1);
    REQUIRE(r.draws().size() == 2);
    const auto& L = r.draws()[0];
    const auto& R = r.draws()[1];
    const app::ReviewLayout l = app::reviewLayout(size, core::ReviewMode::SideBySide);
    REQUIRE(L.mesh == &first);
    REQUIRE(R.mesh == &second);
    REQUIRE((L.viewport.x == l.views[0].x && L.viewport.width == l.views[0].width));
    REQUIRE((R.viewport.x == l.views[1].x && R.viewport.width == l.views[1].width));
    // one camera, one style: nothing but the mesh differs between the two draws
    REQUIRE(L.camera.target == R.camera.target);
    REQUIRE(L.camera.distance == R.camera.distance);
    REQUIRE(L.camera.yaw == R.camera.yaw);
    REQUIRE(L.camera.pitch == R.camera.pitch);
    REQUIRE_FALSE(L.options.wireframe);
    REQUIRE_FALSE(L.options.scalars);
    REQUIRE_FALSE(R.options.scalars);
    REQUIRE(L.options.baseColor == R.options.baseColor);
    REQUIRE(L.options.background == R.options.background);
    const test::ScriptedAnswer a = test::scriptedAnswer(trial);
    s.answer(a.answer, a.confidence, a.seconds, a.comment);
  }
  // the plan put A on each side at least once over 4 trials (2 and 2), so both orders were checked above
  int aFirst = 0;
  for (const auto& row : s.rows()) aFirst += row.aFirst;
  REQUIRE(aFirst == 2);

  REQUIRE(meshOf.size() == 2);
  v.release();
}

TEST_CASE("review_view: flip draws only the side shown, in the one centred view", "[app]") {
  const std::string dir = test::tmpDir("review_view_flip");
  app::ReviewSession s(test::reviewFixture().rig, reviewOptions(dir + "/r.csv", 9, 2, core::ReviewMode::Flip));
  render::NullRenderer r;
  app::ReviewView v("cpu");
  const app::FrameSize size{1000, 700, 1000, 700};
  v.evaluate(s, r, s.controls(0.0));
  const app::ReviewLayout l = app::reviewLayout(size, core::ReviewMode::Flip);
  for (ReviewSide shown : {ReviewSide::First, ReviewSide::Second}) {
    r.forget();
    v.draw(s, r, size, shown);
    REQUIRE(r.draws().size() == 1);
    REQUIRE(r.draws()[0].mesh == v.mesh(s, shown));
    REQUIRE(r.draws()[0].viewport.x == l.views[0].x);
    REQUIRE(r.draws()[0].viewport.width == l.views[0].width);
  }
  // --device cuda: both views run on one device, so a representation without a CUDA path is refused (or, in a
  // build without CUDA, CUDA itself is)
  app::ReviewView cuda("cuda");
  app::ReviewOptions o = reviewOptions(dir + "/c.csv", 9, 2, core::ReviewMode::Flip);
  o.b = "vblock";
  app::ReviewSession sv(test::reviewFixture().rig, o);
  REQUIRE_THROWS(cuda.evaluate(sv, r, sv.controls(0.0)));
}
