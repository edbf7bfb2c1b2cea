// skeletal_clip_test.cpp — skeletal_clip.h's sampling turned into joint matrices (skin.h), against matrices computed
// by hand from glTF 2.0 Appendix C: STEP translation, LINEAR rotation as a slerp (not a normalized lerp: the two
// differ by ~1° at a quarter of a 90° arc), CUBICSPLINE scale with its (t_{k+1} − t_k)-scaled tangents; clamping
// before the first and after the last key; validate's errors.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "core/skeletal_clip.h"
#include "core/skin.h"

using namespace fplay;
using Catch::Contains;

namespace {

/// One joint at the origin (identity rest, identity inverse bind): K = T(t) R(q) S(s) of the sampled TRS.
core::Skin oneJoint() {
  core::Skin s;
  s.name = "one";
  s.nodes = {core::SkinNode{"j", -1, {}}};
  s.joints = {0};
  s.inverseBind = {Eigen::Matrix4f::Identity()};
  return s;
}

core::NodeTrack track(core::NodePath path, core::Interpolation interp, std::vector<double> times,
                      const Eigen::MatrixXf& values) {
  core::NodeTrack t;
  t.node = 0;
  t.path = path;
  t.keys.channels = path == core::NodePath::Rotation ? std::vector<std::string>{"x", "y", "z", "w"}
                                                      : std::vector<std::string>{"x", "y", "z"};
  t.keys.interpolation = interp;
  t.keys.times = std::move(times);
  t.keys.values = values;
  return t;
}

/// The clip: translation STEP (0,0,0) at 0 → (1,2,3) at 1; rotation LINEAR 0 → 90° about +z over [0, 1];
/// scale CUBICSPLINE 1 → 3 (uniform) over [0, 2], out-tangent 0.5 at key 0, in-tangent −1 at key 1.
core::SkeletalClip clip() {
  core::SkeletalClip c;
  c.name = "trs";
  Eigen::MatrixXf tv(2, 3);
  tv << 0, 0, 0, 1, 2, 3;
  Eigen::MatrixXf rv(2, 4);
  const float h = std::sqrt(0.5f);
  rv << 0, 0, 0, 1, 0, 0, h, h;  // (x, y, z, w): identity, then 90° about +z
  Eigen::MatrixXf sv(2, 3);
  sv << 1, 1, 1, 3, 3, 3;
  core::NodeTrack s = track(core::NodePath::Scale, core::Interpolation::CubicSpline, {0.0, 2.0}, sv);
  s.keys.inTangents = Eigen::MatrixXf::Zero(2, 3);
  s.keys.outTangents = Eigen::MatrixXf::Zero(2, 3);
  s.keys.outTangents.row(0).setConstant(0.5f);
  s.keys.inTangents.row(1).setConstant(-1.0f);
  c.tracks = {track(core::NodePath::Translation, core::Interpolation::Step, {0.0, 1.0}, tv),
              track(core::NodePath::Rotation, core::Interpolation::Linear, {0.0, 1.0}, rv), s};
  return c;
}

/// K as the 3 x 4 of T(t) Rz(angle) S(scale), written out by hand.
Eigen::Matrix<float, 3, 4> handK(const Eigen::Vector3f& t, double angle, double scale) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix<float, 3, 4> K;
  K << float(c * scale), float(-s * scale), 0.0f, t.x(),  //
      float(s * scale), float(c * scale), 0.0f, t.y(),    //
      0.0f, 0.0f, float(scale), t.z();
  return K;
}

Eigen::Matrix<float, 3, 4> sampledK(const core::Skin& skin, const core::SkeletalClip& c, double t) {
  core::JointMatrices K;
  core::jointMatrices(skin, core::sampleSkinPose(skin, c, t), K);
  return Eigen::Map<const Eigen::Matrix<float, 3, 4, Eigen::RowMajor>>(K.row(0).data());
}

/// Hermite with td-scaled tangents (glTF Appendix C) for the scale track: v0 = 1, b0 = 0.5, v1 = 3, a1 = −1, td = 2.
double cubicScale(double s) {
  const double s2 = s * s, s3 = s2 * s, td = 2.0;
  return (2 * s3 - 3 * s2 + 1) * 1.0 + td * (s3 - 2 * s2 + s) * 0.5 + (-2 * s3 + 3 * s2) * 3.0 + td * (s3 - s2) * -1.0;
}

}  // namespace

TEST_CASE("skeletal_clip: STEP / LINEAR slerp / CUBICSPLINE sample into the hand-computed joint matrix", "[core]") {
  const core::Skin skin = oneJoint();
  const core::SkeletalClip c = clip();
  REQUIRE_NOTHROW(c.validate(skin, "t"));
  REQUIRE(c.startTime() == 0.0);
  REQUIRE(c.endTime() == 2.0);
  const double pi = std::acos(-1.0);
  // t = 0.25: STEP holds (0,0,0); slerp a quarter of the way: 22.5°; scale at s = 0.125
  REQUIRE(sampledK(skin, c, 0.25).isApprox(handK({0, 0, 0}, pi / 8, cubicScale(0.125)), 1e-5f));
  // t = 0.5: 45°; scale at s = 0.25 is 1.546875 (worked by hand: 0.84375 + 0.140625 + 0.46875 + 0.09375)
  REQUIRE(cubicScale(0.25) == 1.546875);
  REQUIRE(sampledK(skin, c, 0.5).isApprox(handK({0, 0, 0}, pi / 4, 1.546875), 1e-5f));
  // t = 1: STEP jumps to its second key; the rotation reached 90°
  REQUIRE(sampledK(skin, c, 1.0).isApprox(handK({1, 2, 3}, pi / 2, cubicScale(0.5)), 1e-5f));
  // after every last key: the last values; before the first: the first
  REQUIRE(sampledK(skin, c, 5.0).isApprox(handK({1, 2, 3}, pi / 2, 3.0), 1e-5f));
  REQUIRE(sampledK(skin, c, -1.0).isApprox(handK({0, 0, 0}, 0.0, 1.0), 1e-5f));
  // a normalized lerp would be off by ~1° at t = 0.25: the slerp is what is checked
  const double nlerpAngle = 2.0 * std::atan2(0.25 * std::sqrt(0.5), 0.75 + 0.25 * std::sqrt(0.5));
  REQUIRE(std::abs(nlerpAngle - pi / 8) > 0.01);
  REQUIRE_FALSE(sampledK(skin, c, 0.25).isApprox(handK({0, 0, 0}, nlerpAngle, cubicScale(0.125)), 1e-5f));
}

TEST_CASE("skeletal_clip: a CUBICSPLINE rotation is normalized; STEP rotations hold", "[core]") {
  const core::Skin skin = oneJoint();
  core::SkeletalClip c;
  c.name = "r";
  Eigen::MatrixXf rv(2, 4);
  rv << 0, 0, 0, 1, 0, 0, 1, 0;  // identity → 180° about +z
  core::NodeTrack r = track(core::NodePath::Rotation, core::Interpolation::CubicSpline, {0.0, 1.0}, rv);
  r.keys.inTangents = Eigen::MatrixXf::Zero(2, 4);
  r.keys.outTangents = Eigen::MatrixXf::Zero(2, 4);
  c.tracks = {r};
  const core::SkinPose p = core::sampleSkinPose(skin, c, 0.5);
  REQUIRE(std::abs(p[0].r.norm() - 1.0f) < 1e-6f);
  REQUIRE(p[0].r.angularDistance(Eigen::Quaternionf(Eigen::AngleAxisf(float(std::acos(-1.0) / 2), Eigen::Vector3f::UnitZ()))) < 1e-5f);
  c.tracks[0].keys.interpolation = core::Interpolation::Step;
  c.tracks[0].keys.inTangents.resize(0, 0);
  c.tracks[0].keys.outTangents.resize(0, 0);
  REQUIRE(core::sampleSkinPose(skin, c, 0.99)[0].r.angularDistance(Eigen::Quaternionf::Identity()) == 0.0f);
}

TEST_CASE("skeletal_clip: validate names the clip, the track and the node", "[core]") {
  const core::Skin skin = oneJoint();
  core::SkeletalClip c = clip();
  SECTION("a node outside the skin") {
    c.tracks[1].node = 3;
    REQUIRE_THROWS_WITH(c.validate(skin, "f.glb"), Contains("f.glb: skeletal clip \"trs\": track 1: node 3 out of range [0, 1)"));
  }
  SECTION("a rotation with 3 components") {
    c.tracks[1].keys.channels.pop_back();
    c.tracks[1].keys.values.conservativeResize(2, 3);
    REQUIRE_THROWS_WITH(c.validate(skin, "f.glb"), Contains("track 1 (rotation): expected 4 components, got 3"));
  }
  SECTION("no tracks") {
    c.tracks.clear();
    REQUIRE_THROWS_WITH(c.validate(skin, "f.glb"), Contains("expected at least one track, got none"));
  }
}
