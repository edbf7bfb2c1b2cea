// skin_test.cpp — skin.h: joint matrices K_j = G_node(j) · IBM_j over a node hierarchy with a non-joint root, LBS
// o_v = Σ_k w_vk K_{j_vk} p_v (expected values composed independently with Eigen::Affine3f), the rest pose leaving
// the neutral in place, Skin::validate's errors; skeletal_clip.h's sampling (LINEAR slerp, STEP); and
// core::evaluateFrame applying the skin after the blendshapes (rig_eval.h).
#include <catch2/catch.hpp>

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/rig_eval.h"
#include "core/skeletal_clip.h"
#include "core/skin.h"
#include "gltf_corpus.h"

using namespace fplay;
using Catch::Contains;

namespace {

/// The head joint's world matrix of makeSkinnedTestRig with the head rotated by `headAngle` about +y, composed
/// from the rig's description (not from NodePose::matrix).
Eigen::Affine3f headWorld(float headAngle) {
  return Eigen::Affine3f(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ())) *
         Eigen::Translation3f(0, 0.5f, 0) * Eigen::Translation3f(0, 0.75f, 0) *
         Eigen::Affine3f(Eigen::AngleAxisf(headAngle, Eigen::Vector3f::UnitY()));
}
Eigen::Affine3f headRest() { return headWorld(0.0f); }

}  // namespace

TEST_CASE("skin: the rest pose keeps the neutral; a turned head moves its vertices about the head joint", "[core]") {
  const core::Rig rig = test::makeSkinnedTestRig();
  REQUIRE_NOTHROW(rig.validate("skinned"));
  const core::Skin& s = rig.skin;
  core::JointMatrices K;
  core::jointMatrices(s, core::restPose(s), K);
  REQUIRE(K.rows() == 2);
  core::Positions P = rig.n;
  core::applySkinLbs(s, K, P);
  REQUIRE((P - rig.n).cwiseAbs().maxCoeff() < 1e-5f);

  core::SkinPose pose = core::restPose(s);
  pose[2].r = Eigen::Quaternionf(Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitY()));
  core::jointMatrices(s, pose, K);
  P = rig.n;
  core::applySkinLbs(s, K, P);
  const Eigen::Affine3f H = headWorld(0.4f) * headRest().inverse();  // bind space → posed, for the head joint
  for (int v = 0; v < rig.nVertices(); ++v) {
    CAPTURE(v);
    const Eigen::Vector3f p = rig.n.row(v).transpose();
    const float h = s.vertexWeights(v, 1);
    const Eigen::Vector3f expect = (1.0f - h) * p + h * (H * p);  // the neck joint is at rest: K_neck = I
    REQUIRE((P.row(v).transpose() - expect).norm() < 1e-5f);
  }
  // some vertices are fully on the head, some on the neck: the case separates them
  REQUIRE(s.vertexWeights.col(1).maxCoeff() == 1.0f);
  REQUIRE(s.vertexWeights.col(1).minCoeff() == 0.0f);
}

TEST_CASE("skin: a vertex with all weights 0 stays where it is", "[core]") {
  core::Rig rig = test::makeSkinnedTestRig();
  rig.skin.vertexWeights.row(0).setZero();
  core::SkinPose pose = core::restPose(rig.skin);
  pose[1].t = Eigen::Vector3f(3, 4, 5);
  core::JointMatrices K;
  core::jointMatrices(rig.skin, pose, K);
  core::Positions P = rig.n;
  core::applySkinLbs(rig.skin, K, P);
  REQUIRE(P.row(0) == rig.n.row(0));
  REQUIRE((P.row(1) - rig.n.row(1)).norm() > 1.0f);
}

TEST_CASE("skin: validate names the skin, the vertex and the value", "[core]") {
  core::Rig rig = test::makeSkinnedTestRig();
  SECTION("weights that do not sum to 1") {
    rig.skin.vertexWeights(3, 0) = 0.25f;
    REQUIRE_THROWS_WITH(rig.validate("r"), Contains("r: skin \"body\": vertex 3: weights sum to"));
  }
  SECTION("a joint index out of range") {
    rig.skin.vertexJoints(5, 2) = 7;
    REQUIRE_THROWS_WITH(rig.validate("r"), Contains("r: skin \"body\": vertex 5: joint 7 out of range [0, 2)"));
  }
  SECTION("a parent after its child") {
    rig.skin.nodes[0].parent = 2;
    REQUIRE_THROWS_WITH(rig.validate("r"), Contains("is not an earlier node"));
  }
  SECTION("a pose of the wrong size") {
    core::JointMatrices K;
    REQUIRE_THROWS_WITH(core::jointMatrices(rig.skin, core::SkinPose(2), K),
                        "jointMatrices: expected a pose of 3 nodes, got 2");
  }
}

TEST_CASE("skeletal_clip: LINEAR rotations slerp, STEP translations hold, other nodes keep their rest", "[core]") {
  const core::Rig rig = test::makeSkinnedTestRig();
  const core::SkeletalClip& c = rig.skeletalClips.at(0);
  REQUIRE(c.startTime() == 0.0);
  REQUIRE(c.endTime() == 1.0);
  const core::SkinPose p = core::sampleSkinPose(rig.skin, c, 0.25);
  // halfway between 0 and 0.6 rad about +y
  const Eigen::Quaternionf expect(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()));
  REQUIRE(p[2].r.angularDistance(expect) < 1e-5f);
  REQUIRE(p[1].t == Eigen::Vector3f(0, 0.5f, 0));  // STEP: the first key until t = 0.75
  REQUIRE(core::sampleSkinPose(rig.skin, c, 0.8)[1].t == Eigen::Vector3f(0.25f, 0.5f, 0));
  REQUIRE(p[0].r.angularDistance(rig.skin.nodes[0].rest.r) == 0.0f);
}

TEST_CASE("rig_eval: evaluateFrame applies the skin after the blendshapes and the jaw", "[core]") {
  const core::Rig rig = test::makeSkinnedTestRig();
  const core::DenseOperator M(std::make_shared<const Eigen::MatrixXf>(rig.B));
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  x(0) = 0.7f;
  const core::SkinPose pose = core::sampleSkinPose(rig.skin, rig.skeletalClips[0], 0.5);
  const core::Frame f = core::evaluateFrame(rig, M, x, &pose);
  // reference: n + B f(x), then LBS with the same pose
  core::Positions p = rig.n;
  const Eigen::VectorXf w = core::activate(rig.rules, x);
  const Eigen::VectorXf d = rig.B * w;
  for (int v = 0; v < rig.nVertices(); ++v)
    for (int k = 0; k < 3; ++k) p(v, k) += d(3 * v + k);
  core::JointMatrices K;
  core::jointMatrices(rig.skin, pose, K);
  core::applySkinLbs(rig.skin, K, p);
  REQUIRE((f.positions - p).cwiseAbs().maxCoeff() < 1e-5f);
  REQUIRE(f.K == K);
  // the pose moved something (the head turned by 0.6 rad)
  core::Positions rest = rig.n;
  for (int v = 0; v < rig.nVertices(); ++v)
    for (int k = 0; k < 3; ++k) rest(v, k) += d(3 * v + k);
  REQUIRE((f.positions - rest).cwiseAbs().maxCoeff() > 0.05f);
  // no pose: the rest pose, which leaves n + B f(x) in place
  REQUIRE((core::evaluateFrame(rig, M, x).positions - rest).cwiseAbs().maxCoeff() < 1e-5f);
  const core::SkinPose wrong(1);
  REQUIRE_THROWS_AS(core::evaluateFrame(rig, M, x, &wrong), InvalidInput);
}

TEST_CASE("skin: decomposeTrs inverts NodePose::matrix, mirrors with s_x < 0, and flags shear and zero scale",
          "[core]") {
  core::NodePose p;
  p.t = Eigen::Vector3f(1.5f, -2.0f, 0.25f);
  p.r = Eigen::Quaternionf(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()));
  p.s = Eigen::Vector3f(2.0f, 0.5f, 3.0f);
  for (const float sx : {2.0f, -2.0f}) {  // -2: a mirror (det < 0), carried by s_x
    CAPTURE(sx);
    p.s.x() = sx;
    bool exact = false;
    const core::NodePose q = core::decomposeTrs(p.matrix().cast<double>(), &exact);
    REQUIRE(exact);
    REQUIRE((q.t - p.t).norm() < 1e-6f);
    REQUIRE((q.s - p.s).norm() < 1e-5f);
    REQUIRE(q.s.x() == Approx(sx));
    REQUIRE((q.matrix() - p.matrix()).cwiseAbs().maxCoeff() < 1e-5f);
  }
  Eigen::Matrix4d shear = Eigen::Matrix4d::Identity();
  shear(0, 1) = 0.5;
  bool exact = true;
  core::decomposeTrs(shear, &exact);
  REQUIRE_FALSE(exact);  // no T · R · S: the writer keeps such geometry in world space
  Eigen::Matrix4d flat = Eigen::Matrix4d::Identity();
  flat(2, 2) = 0.0;
  exact = true;
  const core::NodePose z = core::decomposeTrs(flat, &exact);
  REQUIRE_FALSE(exact);
  REQUIRE(z.s == Eigen::Vector3f(1, 1, 0));  // the reader keeps the zero scale (a collapsed node)
  REQUIRE(std::abs(z.r.w()) == Approx(1.0f));
}
