// head_skin_test.cpp — head_skin.h: the sphere fit of an eyeball, the generated head / eye skeleton (pivots,
// weights, the jaw's slot), Live Link's head and eye rotations as its tracks: a head yaw of 30° turns the head's
// vertices by 30° about the neck pivot and leaves the neck's base in place, an eye yaw turns the eyeball about its
// centre; the skeleton and the tracks through the glTF writer and reader.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/gltf_io.h"
#include "core/head_skin.h"
#include "core/rig_eval.h"
#include "core/rig_rules.h"

using namespace fplay;
using Catch::Contains;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Points on a sphere of radius r about c (latitude-longitude, no poles twice).
void addSphere(std::vector<Eigen::Vector3f>& p, std::vector<int>& ids, const Eigen::Vector3f& c, float r) {
  for (int i = 1; i < 6; ++i)
    for (int j = 0; j < 8; ++j) {
      const double th = kPi * i / 6, ph = 2 * kPi * j / 8;
      ids.push_back(static_cast<int>(p.size()));
      p.push_back(c + r * Eigen::Vector3f(float(std::sin(th) * std::cos(ph)), float(std::cos(th)),
                                          float(std::sin(th) * std::sin(ph))));
    }
}

struct HeadRig {
  core::Rig rig;
  core::EyeVertices left, right;
  std::vector<int> head, neckBase;
};

/// Eyeballs of radius 1.2 at (±3.2, 3.6, 7.3) (ICT-like, cm), a column of "head" vertices from y = −6 up to 12 and
/// neck vertices down to y = −19; one target, no jaw unless asked.
HeadRig makeHeadRig(bool withJaw) {
  HeadRig h;
  std::vector<Eigen::Vector3f> p;
  addSphere(p, h.left.all, {3.2f, 3.6f, 7.3f}, 1.2f);
  addSphere(p, h.right.all, {-3.2f, 3.6f, 7.3f}, 1.2f);
  h.left.shell = h.left.all;
  h.right.shell = h.right.all;
  for (int i = 0; i <= 18; ++i) {
    h.head.push_back(static_cast<int>(p.size()));
    p.emplace_back(0.5f * float(i % 3), -6.0f + float(i), 9.0f - float(i % 5));
  }
  for (int i = 0; i < 4; ++i) {
    h.neckBase.push_back(static_cast<int>(p.size()));
    p.emplace_back(float(i), -19.0f, 2.0f);
  }
  core::Rig& r = h.rig;
  r.name = "head-test";
  r.n.resize(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t i = 0; i < p.size(); ++i) r.n.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  const int V = r.nVertices();
  r.triangles.resize(V - 2, 3);
  for (int t = 0; t + 2 < V; ++t) r.triangles.row(t) << t, t + 1, t + 2;
  r.targetNames = {"jawOpen"};
  r.B = Eigen::MatrixXf::Zero(3 * V, 1);
  r.rules = core::allPrimaryRules(r.targetNames);
  if (withJaw) {
    r.jaw.present = true;
    r.jaw.pivot = Eigen::Vector3f(0, -2, 1);
    r.jaw.openAngle = 0.3f;
    r.jaw.openControl = 0;
    r.jaw.skinWeights = Eigen::VectorXf::Zero(V);
    for (const int v : h.head)
      if (r.n(v, 1) < -2.0f) r.jaw.skinWeights(v) = 0.75f;
  }
  return h;
}

/// A Live Link clip with the given channels, two keys (0 and 1 s), the second row's values.
core::Clip liveLinkClip(const std::vector<std::string>& channels, const std::vector<float>& at1) {
  core::Clip c;
  c.name = "take";
  c.channels = channels;
  c.times = {0.0, 1.0};
  c.values = Eigen::MatrixXf::Zero(2, static_cast<Eigen::Index>(channels.size()));
  for (std::size_t i = 0; i < at1.size(); ++i) c.values(1, static_cast<Eigen::Index>(i)) = at1[i];
  return c;
}

core::Positions posed(const core::Rig& rig, const core::SkinPose* pose) {
  const core::DenseOperator M(std::make_shared<const Eigen::MatrixXf>(rig.B));
  return core::evaluateFrame(rig, M, Eigen::VectorXf::Zero(rig.nControls()), pose).positions;
}

}  // namespace

TEST_CASE("head_skin: the sphere fit finds an eyeball's centre; too few or coplanar vertices are refused", "[core]") {
  HeadRig h = makeHeadRig(false);
  REQUIRE((core::sphereCentre(h.rig.n, h.left.shell, "l") - Eigen::Vector3f(3.2f, 3.6f, 7.3f)).norm() < 1e-4f);
  REQUIRE_THROWS_WITH(core::sphereCentre(h.rig.n, {0, 1, 2}, "eye"), Contains("eye: sphere fit: expected at least 4"));
  REQUIRE_THROWS_WITH(core::sphereCentre(h.rig.n, {0, 1, 2, 99999}, "eye"), Contains("vertex 99999 out of range"));
  core::Positions flat = h.rig.n;
  flat.col(2).setZero();
  REQUIRE_THROWS_WITH(core::sphereCentre(flat, h.head, "eye"), Contains("lie on a plane"));
}

TEST_CASE("head_skin: Live Link head yaw 30° turns the head about the neck pivot, eyes about their centres",
          "[core]") {
  HeadRig h = makeHeadRig(true);
  core::Rig& rig = h.rig;
  rig.skin = core::makeHeadSkin(rig, h.left, h.right, "head-test");
  REQUIRE_NOTHROW(rig.validate("head-test"));
  const core::HeadEyeJoints j = core::headEyeJoints(rig.skin);
  REQUIRE(j.head == 1);
  REQUIRE(rig.skin.nodes[static_cast<std::size_t>(j.leftEye)].name == "eye_L");
  // the documented neck pivot: ½(c_L + c_R) + d (0, −1.45, −1.4), d = 6.4
  const Eigen::Vector3f q = rig.skin.nodes[1].rest.t;
  REQUIRE((q - Eigen::Vector3f(0.0f, 3.6f - 1.45f * 6.4f, 7.3f - 1.4f * 6.4f)).norm() < 1e-3f);
  // the jaw's weights are its slot's: the jaw stays the JawRig's
  const int jawSlot = rig.skin.nodeIndex("jaw");
  for (int v = 0; v < rig.nVertices(); ++v) {
    float s = 0.0f;
    for (int k = 0; k < 4; ++k) s += rig.skin.vertexJoints(v, k) == jawSlot ? rig.skin.vertexWeights(v, k) : 0.0f;
    REQUIRE(s == rig.jaw.skinWeights(v));
  }
  // the rest pose leaves the neutral
  REQUIRE((posed(rig, nullptr) - rig.n).cwiseAbs().maxCoeff() < 1e-5f);

  const float yaw = float(30.0 * kPi / 180.0), eyeYaw = 0.25f;
  const core::Clip take = liveLinkClip({"HeadYaw", "HeadPitch", "LeftEyeYaw", "EyeBlinkLeft"}, {yaw, 0.0f, eyeYaw, 1});
  std::vector<std::string> used;
  const core::SkeletalClip sc = core::headEyeTracks(take, rig.skin, &used);
  REQUIRE(sc.tracks.size() == 2);  // head and left eye; the right eye has no channel
  REQUIRE(used == std::vector<std::string>{"HeadYaw", "HeadPitch", "LeftEyeYaw"});
  REQUIRE_NOTHROW(sc.validate(rig.skin, "take"));
  const core::SkinPose pose = core::sampleSkinPose(rig.skin, sc, 1.0);
  const core::Positions o = posed(rig, &pose);
  const Eigen::AngleAxisf R(yaw, Eigen::Vector3f::UnitY());
  // vertices wholly on the head: p' = q + R (p − q), exactly 30° about the pivot
  int rigid = 0;
  for (const int v : h.head) {
    if (rig.n(v, 1) < q.y() - 0.45f * 6.4f) continue;
    ++rigid;
    const Eigen::Vector3f p = rig.n.row(v).transpose();
    CAPTURE(v);
    REQUIRE((o.row(v).transpose() - (q + R * (p - q))).norm() < 1e-4f);
    // the angle about the vertical through q
    const Eigen::Vector2f a(p.x() - q.x(), p.z() - q.z()), b(o(v, 0) - q.x(), o(v, 2) - q.z());
    if (a.norm() > 1.0f) REQUIRE(std::abs(std::atan2(a.y() * b.x() - a.x() * b.y(), a.dot(b)) - yaw) < 1e-4f);
  }
  REQUIRE(rigid > 10);
  // the neck's base stays
  for (const int v : h.neckBase) REQUIRE((o.row(v) - rig.n.row(v)).norm() < 1e-5f);
  // the right eye turns with the head; the left eye also about its own centre by the eye yaw
  const Eigen::Vector3f cL(3.2f, 3.6f, 7.3f), cR(-3.2f, 3.6f, 7.3f);
  const Eigen::AngleAxisf Re(eyeYaw, Eigen::Vector3f::UnitY());
  for (const int v : h.right.all) {
    const Eigen::Vector3f p = rig.n.row(v).transpose();
    REQUIRE((o.row(v).transpose() - (q + R * (p - q))).norm() < 1e-4f);
  }
  for (const int v : h.left.all) {
    const Eigen::Vector3f p = rig.n.row(v).transpose();
    const Eigen::Vector3f turned = q + R * (cL - q + Re * (p - cL));
    REQUIRE((o.row(v).transpose() - turned).norm() < 1e-4f);
    // its distance to the (turned) centre is kept: a rotation about the centre
    REQUIRE(std::abs((o.row(v).transpose() - (q + R * (cL - q))).norm() - (p - cL).norm()) < 1e-4f);
  }
  (void)cR;
}

TEST_CASE("head_skin: the skeleton, its weights and Live Link's tracks survive the glTF writer and reader", "[core]") {
  HeadRig h = makeHeadRig(true);
  core::Rig& rig = h.rig;
  rig.skin = core::makeHeadSkin(rig, h.left, h.right, "head-test");
  const core::Clip take = liveLinkClip({"HeadYaw", "RightEyePitch"}, {0.4f, -0.2f});
  rig.skeletalClips = {core::headEyeTracks(take, rig.skin, nullptr)};
  const core::Rig back = core::loadGltfFromMemory(core::gltfBytes(rig, true), true, "head.glb");
  REQUIRE(back.skin.nJoints() == rig.skin.nJoints());
  REQUIRE(back.jaw.present);
  REQUIRE((back.jaw.skinWeights - rig.jaw.skinWeights).cwiseAbs().maxCoeff() < 1e-6f);
  REQUIRE(core::headEyeJoints(back.skin).rightEye >= 0);
  REQUIRE(back.skeletalClips.size() == 1);
  const core::SkinPose a = core::sampleSkinPose(rig.skin, rig.skeletalClips[0], 0.7);
  const core::SkinPose b = core::sampleSkinPose(back.skin, back.skeletalClips[0], 0.7);
  REQUIRE((posed(rig, &a) - posed(back, &b)).cwiseAbs().maxCoeff() < 1e-4f);
}

TEST_CASE("head_skin: a rig with a skin already, or an eye without vertices, is refused", "[core]") {
  HeadRig h = makeHeadRig(false);
  core::EyeVertices none;
  REQUIRE_THROWS_WITH(core::makeHeadSkin(h.rig, h.left, none, "r"), Contains("r: head skin: expected vertices for both eyes"));
  h.rig.skin = core::makeHeadSkin(h.rig, h.left, h.right, "r");
  REQUIRE_THROWS_WITH(core::makeHeadSkin(h.rig, h.left, h.right, "r"), Contains("already has a skin"));
  // without head / eye joints Live Link's rotations make no tracks
  core::Skin other = h.rig.skin;
  for (auto& n : other.nodes) n.name += "_x";
  std::vector<std::string> used;
  REQUIRE(core::headEyeTracks(liveLinkClip({"HeadYaw"}, {0.1f}), other, &used).tracks.empty());
  REQUIRE(used.empty());
}
