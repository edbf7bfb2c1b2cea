// clip_binding_test.cpp — tests core/clip_binding.h: the channel → control name matching, sampleControls, the one
// clip → control-clip conversion in both layouts (a file's driven controls; every control, linear), and
// controlIndices.
#include <catch2/catch.hpp>

#include "core/clip_binding.h"
#include "core/error.h"

using namespace fplay;

namespace {

/// Channels that exercise every matching rule (see the first test).
core::Clip bindingClip() {
  core::Clip clip;
  clip.channels = {"EyeBlinkLeft", "JawOpen", "BrowInnerUp", "HeadYaw", "MouthSmileRight", "TongueOut", "custom"};
  clip.times = {0.0, 1.0};
  clip.values = Eigen::MatrixXf::Zero(2, 7);
  clip.values.row(1) << 1.0f, 0.5f, 0.8f, 0.3f, 0.6f, 0.9f, 0.4f;
  return clip;
}

core::RigRules bindingRules() {
  core::RigRules rules;
  rules.controls = {"eyeBlink_L", "jawopen", "browInnerUp_L", "browInnerUp_R", "mouthSmile_R", "eyeBlink_R", "custom",
                    "headYaw"};
  return rules;
}

/// A three-control rig's rules and a CUBICSPLINE clip over two of them, plus one channel that drives nothing.
core::RigRules threeControls() {
  core::RigRules rules;
  rules.controls = {"a", "b", "c"};
  return rules;
}

core::Clip cubicClip() {
  core::Clip clip;
  clip.name = "curve";
  clip.interpolation = core::Interpolation::CubicSpline;
  clip.channels = {"c", "nothing", "A"};  // c exact, A case-insensitive → a
  clip.times = {0.0, 0.5, 2.0};
  clip.values.resize(3, 3);
  clip.values << 0.1f, 9.0f, 0.7f,  //
      0.2f, 9.0f, 0.8f,             //
      0.3f, 9.0f, 0.9f;
  clip.inTangents = Eigen::MatrixXf::Constant(3, 3, 0.5f);
  clip.outTangents = Eigen::MatrixXf::Constant(3, 3, -0.25f);
  clip.inTangents(1, 2) = 2.0f;
  return clip;
}

}  // namespace

TEST_CASE("clip_binding: binding is exact, case-insensitive, Left/Right → _L/_R, split controls, rotations unmapped", "[core]") {
  const core::Clip clip = bindingClip();
  const core::RigRules rules = bindingRules();
  const core::ClipBinding b = core::bindClip(clip, rules);
  REQUIRE(b.controlsOfChannel.size() == 7);
  CHECK(b.controlsOfChannel[0] == std::vector<int>{0});
  CHECK(b.controlsOfChannel[1] == std::vector<int>{1});
  CHECK(b.controlsOfChannel[2] == std::vector<int>{2, 3});
  CHECK(b.controlsOfChannel[3].empty());  // head rotation stays unmapped even though a control "headYaw" exists
  CHECK(b.controlsOfChannel[4] == std::vector<int>{4});
  CHECK(b.controlsOfChannel[5].empty());
  CHECK(b.controlsOfChannel[6] == std::vector<int>{6});
  CHECK(b.unmapped == std::vector<std::string>{"HeadYaw", "TongueOut"});
  CHECK(b.undriven == std::vector<std::string>{"eyeBlink_R", "headYaw"});

  const Eigen::VectorXf x = core::sampleControls(clip, b, rules.nControls(), 0.5);
  REQUIRE(x.size() == 8);
  CHECK(x[0] == Approx(0.5f));
  CHECK(x[1] == Approx(0.25f));
  CHECK(x[2] == Approx(0.4f));
  CHECK(x[3] == Approx(0.4f));
  CHECK(x[4] == Approx(0.3f));
  CHECK(x[5] == 0.0f);
  CHECK(x[6] == Approx(0.2f));
  CHECK(x[7] == 0.0f);

  // Exact match wins over case-insensitive.
  core::RigRules r2;
  r2.controls = {"jawopen", "JawOpen"};
  core::Clip c2 = clip;
  CHECK(core::bindClip(c2, r2).controlsOfChannel[1] == std::vector<int>{1});

  core::ClipBinding bad = b;
  bad.controlsOfChannel.pop_back();
  REQUIRE_THROWS_WITH(core::sampleControls(clip, bad, 8, 0.0), Catch::Contains("expected 7 channel entries") && Catch::Contains("got 6"));
  REQUIRE_THROWS_WITH(core::sampleControls(clip, b, 3, 0.0),
                      Catch::Contains("channel 2 'BrowInnerUp'") && Catch::Contains("got 3"));
}

TEST_CASE("clip_binding: when two channels drive one control, the first channel wins", "[core]") {
  core::Clip clip;
  clip.channels = {"JawOpen", "jawOpen"};  // the second matches exactly, the first case-insensitively
  clip.times = {0.0};
  clip.values.resize(1, 2);
  clip.values << 0.25f, 0.75f;
  core::RigRules rules;
  rules.controls = {"jawOpen"};
  const core::ClipBinding b = core::bindClip(clip, rules);
  REQUIRE(b.controlsOfChannel == std::vector<std::vector<int>>{{0}, {0}});
  CHECK(core::sampleControls(clip, b, 1, 0.0)[0] == 0.25f);
  const core::Clip driven = core::toControlClip(clip, b, rules);
  REQUIRE(driven.channels == std::vector<std::string>{"jawOpen"});
  CHECK(driven.values(0, 0) == 0.25f);
  CHECK(core::toControlClip(clip, b, rules, {true, true}).values(0, 0) == 0.25f);
}

TEST_CASE("clip_binding: toControlClip keeps the driven controls in channel order, with their tangents", "[core]") {
  const core::RigRules rules = threeControls();
  const core::Clip clip = cubicClip();
  const core::ClipBinding b = core::bindClip(clip, rules);
  REQUIRE(b.unmapped == std::vector<std::string>{"nothing"});
  const core::Clip out = core::toControlClip(clip, b, rules);
  CHECK(out.name == "curve");
  CHECK(out.interpolation == core::Interpolation::CubicSpline);
  REQUIRE(out.channels == std::vector<std::string>{"c", "a"});  // clip-channel order, "nothing" and b left out
  REQUIRE(out.times == clip.times);
  CHECK(out.values.col(0) == clip.values.col(0));
  CHECK(out.values.col(1) == clip.values.col(2));
  CHECK(out.inTangents.col(1) == clip.inTangents.col(2));
  CHECK(out.outTangents.col(0) == clip.outTangents.col(0));
  out.validate("control clip");
  // The conversion is exact: sampling the control clip equals sampling the source through the binding.
  for (double t : {0.0, 0.3, 0.5, 1.7, 2.0, 3.0}) {
    CAPTURE(t);
    const Eigen::VectorXf x = core::sampleControls(clip, b, 3, t), y = out.sample(t);
    CHECK(y[0] == x[2]);
    CHECK(y[1] == x[0]);
  }
  // A split control (one channel → two controls) becomes two channels with the same values.
  core::RigRules split;
  split.controls = {"cheekPuff_R", "cheekPuff_L"};
  core::Clip puff;
  puff.channels = {"CheekPuff"};
  puff.times = {0.0, 1.0};
  puff.values.resize(2, 1);
  puff.values << 0.0f, 1.0f;
  const core::Clip two = core::toControlClip(puff, core::bindClip(puff, split), split);
  REQUIRE(two.channels == std::vector<std::string>{"cheekPuff_L", "cheekPuff_R"});
  CHECK(two.values.col(0) == puff.values.col(0));
  CHECK(two.values.col(1) == puff.values.col(0));
}

TEST_CASE("clip_binding: toControlClip with every control, linear, holds each pose x at the keys", "[core]") {
  const core::RigRules rules = threeControls();
  const core::Clip clip = cubicClip();
  const core::ClipBinding b = core::bindClip(clip, rules);
  const core::Clip out = core::toControlClip(clip, b, rules, {/*allControls=*/true, /*linear=*/true});
  REQUIRE(out.channels == rules.controls);
  CHECK(out.interpolation == core::Interpolation::Linear);
  CHECK(out.inTangents.size() == 0);
  CHECK(out.outTangents.size() == 0);
  for (int k = 0; k < clip.nKeys(); ++k) {
    CAPTURE(k);
    CHECK(out.values.row(k).transpose() == core::sampleControls(clip, b, 3, clip.times[k]));
  }
  CHECK(out.values.col(1).isZero());  // b: undriven
  out.validate("control clip");
  // Every control but tangents kept; STEP stays STEP when linear.
  const core::Clip keep = core::toControlClip(clip, b, rules, {true, false});
  CHECK(keep.interpolation == core::Interpolation::CubicSpline);
  CHECK(keep.inTangents(1, 0) == 2.0f);
  CHECK(keep.inTangents.col(1).isZero());
  core::Clip step = clip;
  step.interpolation = core::Interpolation::Step;
  step.inTangents.resize(0, 0);
  step.outTangents.resize(0, 0);
  CHECK(core::toControlClip(step, b, rules, {true, true}).interpolation == core::Interpolation::Step);
}

TEST_CASE("clip_binding: toControlClip and controlIndices reject what they cannot convert", "[core]") {
  const core::RigRules rules = threeControls();
  core::Clip empty;
  empty.name = "none";
  REQUIRE_THROWS_WITH(core::toControlClip(empty, core::ClipBinding(), rules),
                      "clip \"none\": expected at least one key, got 0");
  const core::Clip clip = cubicClip();
  core::ClipBinding b = core::bindClip(clip, rules);
  b.controlsOfChannel.pop_back();
  REQUIRE_THROWS_WITH(core::toControlClip(clip, b, rules),
                      "toControlClip: binding: expected 3 channel entries (one per clip channel), got 2");
  b = core::bindClip(clip, rules);
  b.controlsOfChannel[1] = {3};
  REQUIRE_THROWS_WITH(core::toControlClip(clip, b, rules),
                      "toControlClip: channel 1 'nothing': control index expected 0..2, got 3");

  REQUIRE(core::controlIndices({"c", "a"}, rules, "x.glb") == std::vector<int>{2, 0});
  REQUIRE_THROWS_AS(core::controlIndices({"a", "d"}, rules, "x.glb: animation 0"), InvalidInput);
  REQUIRE_THROWS_WITH(core::controlIndices({"a", "d"}, rules, "x.glb: animation 0"),
                      "x.glb: animation 0: clip channel \"d\" names no rig control (controls: a, b, c)");
}
