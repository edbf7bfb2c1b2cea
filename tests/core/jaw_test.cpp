// jaw_test.cpp — jaw parameters, T(x) and LBS (jaw.h): identity at rest, unskinned vertices fixed, fully skinned
// vertices move rigidly, a known rotation about a pivot, translation, partial weights.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "core/jaw.h"

using namespace fplay;
using core::JawRig;
using core::Positions;

namespace {
JawRig testJaw(int V) {
  JawRig j;
  j.present = true;
  j.pivot = Eigen::Vector3f(0.0f, 1.0f, 0.0f);
  j.openAxis = Eigen::Vector3f::UnitX();
  j.sideAxis = Eigen::Vector3f::UnitY();
  j.forwardDir = Eigen::Vector3f::UnitZ();
  j.openAngle = static_cast<float>(M_PI / 2);
  j.sideAngle = 0.3f;
  j.forwardDistance = 2.0f;
  j.openControl = 0;
  j.leftControl = 1;
  j.rightControl = 2;
  j.forwardControl = 3;
  j.skinWeights = Eigen::VectorXf::Ones(V);
  return j;
}
Eigen::VectorXf controls(float open, float left, float right, float fwd) {
  Eigen::VectorXf x(4);
  x << open, left, right, fwd;
  return x;
}
}  // namespace

TEST_CASE("jaw: zero parameters give the identity and leave positions unchanged", "[core]") {
  const JawRig j = testJaw(3);
  CHECK(core::jawTransform(j, Eigen::Vector3f::Zero()).matrix().isIdentity(1e-7f));
  Positions P(3, 3);
  P << 1, 2, 3, -1, 0.5f, 2, 0, 0, 0;
  Positions Q = P;
  core::applyJawLbs(j, controls(0, 0, 0, 0), Q);
  CHECK(Q == P);
  core::applyJawLbs(j, controls(0, 0.4f, 0.4f, 0), Q);  // left == right: side = 0
  CHECK(Q.isApprox(P, 1e-6f));
}

TEST_CASE("jaw: parameters are open, left - right, forward; absent controls are 0", "[core]") {
  JawRig j = testJaw(1);
  CHECK(core::jawParameters(j, controls(0.5f, 0.2f, 0.7f, 0.1f)).isApprox(Eigen::Vector3f(0.5f, -0.5f, 0.1f)));
  j.leftControl = -1;
  j.forwardControl = -1;
  CHECK(core::jawParameters(j, controls(0.5f, 0.2f, 0.7f, 0.1f)).isApprox(Eigen::Vector3f(0.5f, -0.7f, 0.0f)));
  j.openControl = 9;
  REQUIRE_THROWS_WITH(core::jawParameters(j, controls(0, 0, 0, 0)), Catch::Contains("openControl 9") && Catch::Contains("expected < 4"));
}

TEST_CASE("jaw: a known rotation about the pivot and a forward translation", "[core]") {
  const JawRig j = testJaw(1);
  // open = 1 → 90° about +X through (0,1,0): (0,1,1) → relative (0,0,1) → (0,-1,0) → absolute (0,0,0).
  Positions P(1, 3);
  P << 0, 1, 1;
  core::applyJawLbs(j, controls(1, 0, 0, 0), P);
  CHECK((P.row(0) - Eigen::RowVector3f(0, 0, 0)).norm() < 1e-6f);
  // The pivot itself does not move under rotation.
  Positions Q(1, 3);
  Q << 0, 1, 0;
  core::applyJawLbs(j, controls(0.7f, 1, 0, 0), Q);
  CHECK((Q.row(0) - Eigen::RowVector3f(0, 1, 0)).norm() < 1e-6f);
  // forward = 0.5, distance 2, dir +Z → +1 in z.
  Positions R(1, 3);
  R << 3, 4, 5;
  core::applyJawLbs(j, controls(0, 0, 0, 0.5f), R);
  CHECK((R.row(0) - Eigen::RowVector3f(3, 4, 6)).norm() < 1e-6f);
  // side = 1 → rotation by sideAngle about +Y through the pivot: (1,1,0) → (cos a, 1, -sin a).
  Positions S(1, 3);
  S << 1, 1, 0;
  core::applyJawLbs(j, controls(0, 1, 0, 0), S);
  CHECK((S.row(0) - Eigen::RowVector3f(std::cos(0.3f), 1, -std::sin(0.3f))).norm() < 1e-6f);
  // Order: T = Translate · Rot_side · Rot_open.
  const Eigen::Vector3f params(0.5f, 0.5f, 0.5f);
  const Eigen::Affine3f T = core::jawTransform(j, params);
  const Eigen::Vector3f p(0.3f, -0.2f, 0.9f);
  auto rot = [&](const Eigen::Vector3f& axis, float a, const Eigen::Vector3f& q) -> Eigen::Vector3f {
    return Eigen::AngleAxisf(a, axis) * (q - j.pivot) + j.pivot;
  };
  const Eigen::Vector3f expect =
      rot(j.sideAxis, 0.5f * j.sideAngle, rot(j.openAxis, 0.5f * j.openAngle, p)) + 0.5f * 2.0f * j.forwardDir;
  CHECK((T * p - expect).norm() < 1e-6f);
}

TEST_CASE("jaw: weight-0 vertices stay, weight-1 vertices move rigidly, weights blend linearly", "[core]") {
  const int V = 40;
  JawRig j = testJaw(V);
  Positions P(V, 3);
  for (int v = 0; v < V; ++v) P.row(v) << std::sin(0.7f * v), std::cos(1.3f * v), 0.1f * v;
  for (int v = 0; v < V; ++v) j.skinWeights[v] = (v % 3 == 0) ? 0.0f : (v % 3 == 1 ? 1.0f : 0.5f);
  Positions Q = P;
  const Eigen::VectorXf x = controls(0.6f, 0.3f, 0.0f, 0.4f);
  core::applyJawLbs(j, x, Q);
  const Eigen::Affine3f T = core::jawTransform(j, core::jawParameters(j, x));
  double moved = 0;
  for (int v = 0; v < V; ++v) {
    const Eigen::Vector3f p = P.row(v).transpose(), q = Q.row(v).transpose();
    if (v % 3 == 0) CHECK(q == p);
    if (v % 3 == 1) CHECK((q - T * p).norm() < 1e-5f);
    if (v % 3 == 2) CHECK((q - 0.5f * (p + T * p)).norm() < 1e-5f);
    moved += (q - p).norm();
  }
  REQUIRE(moved > 1.0);  // not vacuous
  for (int a = 1; a < V; a += 3)
    for (int b = a + 3; b < V; b += 3)
      CHECK((Q.row(a) - Q.row(b)).norm() == Approx((P.row(a) - P.row(b)).norm()).epsilon(1e-5));
}

TEST_CASE("jaw: no jaw is a no-op; a wrong skin-weight count is rejected", "[core]") {
  JawRig j = testJaw(2);
  Positions P(3, 3);
  P.setOnes();
  REQUIRE_THROWS_WITH(core::applyJawLbs(j, controls(1, 0, 0, 0), P),
                      Catch::Contains("skin weights: expected 3 values") && Catch::Contains("got 2"));
  j.present = false;
  Positions Q = P;
  core::applyJawLbs(j, controls(1, 0, 0, 0), Q);
  CHECK(Q == P);
}
