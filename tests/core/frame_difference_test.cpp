// frame_difference_test.cpp — core/frame_difference.h: zero for the same operator, the hand-computable difference
// of a perturbed B with the jaw's rotation applied to it, and size checks.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/demo_rig.h"
#include "core/dense_operator.h"
#include "core/error.h"
#include "core/frame_difference.h"

using namespace fplay;
using Catch::Detail::Approx;

TEST_CASE("frame_difference: same operator gives zero, a perturbed column gives its displacement", "[core]") {
  core::DemoRigOptions o;
  o.resolution = 0;
  const core::Rig rig = core::makeDemoRig(o);
  auto A = core::makeDenseOperator(std::make_shared<const Eigen::MatrixXf>(rig.B));
  Eigen::MatrixXf B2 = rig.B;
  const int j = 0;
  int v = rig.nVertices() / 2;  // a vertex the jaw does not move, so LBS leaves the difference as it is
  while (rig.jaw.present && rig.jaw.skinWeights[v] != 0.0f) ++v;
  REQUIRE(rig.rules.targets[j].kind == core::TargetKind::Primary);
  const int c = rig.rules.targets[j].control;
  B2.block<3, 1>(3 * v, j) += Eigen::Vector3f(0.3f, -0.4f, 0.0f);  // length 0.5 at weight 1
  auto B = core::makeDenseOperator(std::make_shared<const Eigen::MatrixXf>(B2));

  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  x[c] = 0.5f;
  REQUIRE(core::frameDifference(rig, *A, *A, x).maxCoeff() == 0.0f);
  Eigen::VectorXf e = core::frameDifference(rig, *A, *B, x);
  REQUIRE(e.size() == rig.nVertices());
  REQUIRE(e[v] == Approx(0.25f).epsilon(1e-5));  // 0.5 · ‖(0.3, −0.4, 0)‖
  e[v] = 0.0f;
  REQUIRE(e.maxCoeff() == 0.0f);  // no other vertex moved
}

TEST_CASE("frame_difference: bad sizes are refused", "[core]") {
  core::DemoRigOptions o;
  o.resolution = 0;
  const core::Rig rig = core::makeDemoRig(o);
  auto A = core::makeDenseOperator(std::make_shared<const Eigen::MatrixXf>(rig.B));
  auto small = core::makeDenseOperator(std::make_shared<const Eigen::MatrixXf>(Eigen::MatrixXf::Zero(3, rig.nTargets())));
  const Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  REQUIRE_THROWS_WITH(core::frameDifference(rig, *A, *small, x), Catch::Contains("operator dense: expected"));
  REQUIRE_THROWS_WITH(core::frameDifference(rig, *A, *A, Eigen::VectorXf::Zero(2)), Catch::Contains("x: expected"));
}
