// clip_test.cpp — Clip::sample for STEP / LINEAR / CUBICSPLINE on hand-computed values (glTF 2.0 Appendix C),
// clamping outside the key range, and every Clip::validate error.
#include <catch2/catch.hpp>
#include <limits>

#include "core/clip.h"
#include "core/error.h"

using namespace fplay;
using core::Clip;
using core::Interpolation;

namespace {
Clip twoChannelClip(Interpolation interp) {
  Clip c;
  c.name = "test";
  c.channels = {"a", "b"};
  c.times = {0.0, 1.0, 3.0};
  c.values.resize(3, 2);
  c.values << 0.0f, 1.0f,   //
      2.0f, 0.0f,           //
      6.0f, 0.5f;
  c.interpolation = interp;
  return c;
}
}  // namespace

TEST_CASE("clip: LINEAR interpolates between neighbouring keys", "[core]") {
  const Clip c = twoChannelClip(Interpolation::Linear);
  REQUIRE_NOTHROW(c.validate("test"));
  Eigen::VectorXf v = c.sample(0.5);
  REQUIRE(v.size() == 2);
  CHECK(v[0] == Approx(1.0f));
  CHECK(v[1] == Approx(0.5f));
  v = c.sample(2.0);  // halfway between keys 1 and 2
  CHECK(v[0] == Approx(4.0f));
  CHECK(v[1] == Approx(0.25f));
  v = c.sample(1.0);  // exactly at a key
  CHECK(v[0] == Approx(2.0f));
  CHECK(v[1] == Approx(0.0f).margin(1e-7));
  CHECK(c.sample(2.5)[0] == Approx(5.0f));
}

TEST_CASE("clip: values hold before the first and after the last key", "[core]") {
  for (Interpolation interp : {Interpolation::Step, Interpolation::Linear}) {
    const Clip c = twoChannelClip(interp);
    CHECK(c.sample(-5.0) == c.values.row(0).transpose());
    CHECK(c.sample(0.0) == c.values.row(0).transpose());
    CHECK(c.sample(3.0) == c.values.row(2).transpose());
    CHECK(c.sample(100.0) == c.values.row(2).transpose());
  }
  Clip one;
  one.channels = {"a"};
  one.times = {2.0};
  one.values = Eigen::MatrixXf::Constant(1, 1, 0.7f);
  REQUIRE_NOTHROW(one.validate("one"));
  CHECK(one.sample(0.0)[0] == 0.7f);
  CHECK(one.sample(5.0)[0] == 0.7f);
  CHECK(one.duration() == 0.0);
}

TEST_CASE("clip: STEP holds each key until the next", "[core]") {
  const Clip c = twoChannelClip(Interpolation::Step);
  CHECK(c.sample(0.99)[0] == 0.0f);
  CHECK(c.sample(1.0)[0] == 2.0f);
  CHECK(c.sample(2.999)[0] == 2.0f);
  CHECK(c.sample(2.999)[1] == 0.0f);
  CHECK(c.sample(3.0)[1] == 0.5f);
}

TEST_CASE("clip: CUBICSPLINE is the glTF Hermite with td-scaled tangents", "[core]") {
  Clip c;
  c.name = "cubic";
  c.channels = {"a"};
  c.times = {0.0, 2.0};  // td = 2
  c.values.resize(2, 1);
  c.values << 0.0f, 1.0f;
  c.outTangents.resize(2, 1);
  c.outTangents << 2.0f, 0.0f;  // b_0 = 2
  c.inTangents.resize(2, 1);
  c.inTangents << 0.0f, 0.0f;  // a_1 = 0
  c.interpolation = Interpolation::CubicSpline;
  REQUIRE_NOTHROW(c.validate("cubic"));
  // s = 0.5: h00 = 0.5, h10 = td(s³ - 2s² + s) = 0.25, h01 = 0.5, h11 = td(s³ - s²) = -0.25
  // p = 0.5·0 + 0.25·2 + 0.5·1 - 0.25·0 = 1.0
  CHECK(c.sample(1.0)[0] == Approx(1.0f));
  // s = 0.25: h10 = 2(1/64 - 2/16 + 1/4) = 0.28125, h01 = -2/64 + 3/16 = 0.15625 → 0.5625 + 0.15625
  CHECK(c.sample(0.5)[0] == Approx(0.71875f));
  // Slope at t = 0+ is b_0 (2), at t = 2- is a_1 (0).
  const double h = 1e-3;
  CHECK((c.sample(h)[0] - c.sample(0.0)[0]) / h == Approx(2.0).epsilon(0.01));
  CHECK((c.sample(2.0)[0] - c.sample(2.0 - h)[0]) / h == Approx(0.0).margin(0.01));
  // In-tangent of key 1 matters.
  c.inTangents(1, 0) = 1.0f;
  CHECK(c.sample(1.0)[0] == Approx(0.75f));  // 1.0 + h11·1 = 1 - 0.25
  CHECK(c.sample(-1.0)[0] == 0.0f);
  CHECK(c.sample(9.0)[0] == 1.0f);
}

TEST_CASE("clip: validate errors name the clip, the key and the channel", "[core]") {
  const Clip good = twoChannelClip(Interpolation::Linear);
  Clip c = good;
  c.times.clear();
  c.values.resize(0, 2);
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("anim.glb") && Catch::Contains(">= 1 key"));
  c = good;
  c.channels.clear();
  c.values.resize(3, 0);
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains(">= 1 channel"));
  c = good;
  c.channels = {"a", "a"};
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("channel 1") && Catch::Contains("duplicate 'a'"));
  c = good;
  c.channels = {"a", ""};
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("channel 1: expected a name"));
  c = good;
  c.times = {0.0, 1.0, 1.0};
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("key 2") && Catch::Contains("strictly increasing"));
  c = good;
  c.times = {0.0, 2.0, 1.0};
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("key 2") && Catch::Contains("got 1"));
  c = good;
  c.times[1] = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("key 1") && Catch::Contains("NaN"));
  c = good;
  c.values.resize(2, 2);
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("values: expected 3 x 2") && Catch::Contains("got 2 x 2"));
  c = good;
  c.values(2, 1) = std::numeric_limits<float>::infinity();
  REQUIRE_THROWS_WITH(c.validate("anim.glb"),
                      Catch::Contains("key 2") && Catch::Contains("channel 1 'b'") && Catch::Contains("inf"));
  c = good;
  c.interpolation = Interpolation::CubicSpline;
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("inTangents: expected 3 x 2"));
  REQUIRE_THROWS_WITH(c.sample(0.5), Catch::Contains("CUBICSPLINE tangents"));
  c.inTangents = Eigen::MatrixXf::Zero(3, 2);
  c.outTangents = Eigen::MatrixXf::Zero(3, 2);
  c.outTangents(0, 0) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("outTangents") && Catch::Contains("key 0"));
  c = good;
  c.inTangents = Eigen::MatrixXf::Zero(3, 2);
  REQUIRE_THROWS_WITH(c.validate("anim.glb"), Catch::Contains("expected none for LINEAR"));
  REQUIRE_THROWS_WITH(good.sample(std::numeric_limits<double>::quiet_NaN()), Catch::Contains("sample time"));
}
