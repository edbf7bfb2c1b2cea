// offset_layer_test.cpp — eased offsets over a dense capture (offset_layer.h): exact at the edit, smooth ramp to 0
// over easeFrames, edits at the same time accumulate, bad input is refused.
#include <catch2/catch.hpp>

#include <cmath>
#include "app/faceplay/offset_layer.h"
#include "core/error.h"

using namespace fplay;

TEST_CASE("offset_layer: an edit holds at its time and eases to 0 over its frames", "[app]") {
  app::OffsetLayer layer;
  const Eigen::VectorXf current = Eigen::VectorXf::Constant(2, 0.2f);
  Eigen::VectorXf target(2);
  target << 0.8f, 0.2f;
  REQUIRE(layer.offsetTo(1.0, current, target, 6, 0.01) == 0);
  const double fps = 30.0;  // h = 6 / 30 = 0.2 s
  auto at = [&](double t) {
    Eigen::VectorXf x = current;
    layer.addTo(t, fps, x);
    return x;
  };
  REQUIRE(at(1.0).isApprox(target));
  REQUIRE(at(1.0 + 0.2)[0] == Approx(0.2f));  // back to the capture at ± h
  REQUIRE(at(1.0 - 0.25)[0] == Approx(0.2f));
  REQUIRE(at(1.1)[0] == Approx(0.2f + 0.6f * 0.5f));  // s(1/2) = 1/2
  // no one-frame pop: neighbouring frames change by much less than the whole offset
  REQUIRE(std::abs(at(1.0 + 1.0 / fps)[0] - at(1.0)[0]) < 0.1f);
  REQUIRE(at(1.0)[1] == Approx(0.2f));  // an unedited control stays
  // a second edit at the same time accumulates into the same one
  Eigen::VectorXf again = target;
  again[0] = 1.0f;
  REQUIRE(layer.offsetTo(1.0 + 0.001, at(1.001), again, 3, 0.01) == 0);
  REQUIRE(layer.edits.size() == 1);
  REQUIRE(layer.edits[0].easeFrames == 3);
  REQUIRE(at(1.0)[0] == Approx(1.0f).margin(1e-4));
  REQUIRE(layer.editNear(1.2, 0.05) == -1);
  REQUIRE_THROWS_WITH(layer.offsetTo(2.0, current, Eigen::VectorXf::Zero(3), 6, 0.01),
                      Catch::Contains("expected 2 values, got 3"));
  REQUIRE_THROWS_WITH(layer.offsetTo(2.0, current, target, 0, 0.01), Catch::Contains("expected >= 1 frame, got 0"));
}
