// gpu_review_view_test.cpp — the review's two views on CUDA (app/faceplay/review_view.h): with --device cuda both
// sides get a CudaFrameEvaluator of their own, and after evaluate() returns both meshes hold their operator's frame
// (the device work of both is finished before anything is drawn); with --device auto a pair where only one side
// has a CUDA path runs both on the CPU. On render::NullRenderer (host sinks: the evaluators copy through the host).
// Needs a CUDA device: fplay_tests_app_gpu exits 77 (Skipped) without one (tests/main_gpu.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "app/faceplay/review_view.h"
#include "core/rig_eval.h"
#include "render/null_renderer.h"
#include "review_test_fixture.h"

using namespace fplay;
using app::ReviewSide;

namespace {

/// max_v |mesh − CPU reference| over positions, and the mesh's size (+inf for a value not written).
double maxPositionError(app::ReviewSession& s, const app::ReviewView& v, ReviewSide side, const Eigen::VectorXf& x) {
  const auto& mesh = dynamic_cast<const render::NullMesh&>(*v.mesh(s, side));
  const core::Positions P = core::evaluateFrame(s.rig(), s.op(side), x).positions;
  double m = 0.0;
  for (Eigen::Index i = 0; i < P.size(); ++i) {
    const float got = mesh.positions()[static_cast<std::size_t>(i)];
    if (!std::isfinite(got)) return INFINITY;
    m = std::max(m, std::abs(double(got) - double(P.data()[i])));
  }
  return m;
}

}  // namespace

TEST_CASE("gpu_review_view: --device cuda evaluates both sides on the device, both finished after evaluate()",
          "[gpu]") {
  const std::string dir = test::tmpDir("gpu_review_view");
  const test::ReviewFixture& f = test::reviewFixture();
  app::ReviewSession s(f.rig, test::reviewOptions(dir + "/r.csv", 3, 4));
  render::NullRenderer r;
  app::ReviewView v("cuda");
  const double size = (f.rig->n.colwise().maxCoeff() - f.rig->n.colwise().minCoeff()).norm();
  for (int trial = 1; trial <= 4; ++trial) {
    CAPTURE(trial);
    const Eigen::VectorXf x = s.controls(0.0);
    v.evaluate(s, r, x);
    REQUIRE(v.device() == "cuda");
    for (ReviewSide side : {ReviewSide::First, ReviewSide::Second}) {
      const double e = maxPositionError(s, v, side, x);
      INFO("side " << (side == ReviewSide::First ? 1 : 2) << ": max |positions - CPU| = " << e << ", mesh size "
                   << size);
      REQUIRE(e <= 1e-5 * size);
    }
    s.answer(core::ReviewAnswer::CantTell, 1, 1.0);
  }
  v.release();

  // auto: dense runs on CUDA, vblock does not, so both run on the CPU
  app::ReviewOptions o = test::reviewOptions(dir + "/v.csv", 3, 2);
  o.b = "vblock";
  app::ReviewSession sv(f.rig, o);
  app::ReviewView va("auto");
  va.evaluate(sv, r, sv.controls(0.0));
  REQUIRE(va.device() == "cpu");
  REQUIRE(maxPositionError(sv, va, ReviewSide::First, sv.controls(0.0)) <= 1e-5 * size);
  // and --device cuda refuses the pair
  app::ReviewView vc("cuda");
  REQUIRE_THROWS_WITH(vc.evaluate(sv, r, sv.controls(0.0)), Catch::Contains("both views of a review run on one device"));
}
