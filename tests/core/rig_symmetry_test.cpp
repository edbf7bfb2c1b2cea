// rig_symmetry_test.cpp — core/rig_symmetry.h: side-swapped names (ICT _L/_R, ARKit Left/Right, prefixes), control
// pairs, the symmetry plane of the demo rig (x = 0) and of a rotated, shifted copy, the mirror map (an involution
// with zero error on the demo rig), and errors.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>

#include "core/error.h"
#include "core/rig_symmetry.h"
#include "manipulation_fixture.h"

using namespace fplay;

TEST_CASE("rig_symmetry: mirror names and control pairs", "[core]") {
  REQUIRE(core::mirrorName("eyeBlink_L") == "eyeBlink_R");
  REQUIRE(core::mirrorName("eyeBlink_R") == "eyeBlink_L");
  REQUIRE(core::mirrorName("EyeBlinkLeft") == "EyeBlinkRight");
  REQUIRE(core::mirrorName("mouthRight") == "mouthLeft");
  REQUIRE(core::mirrorName("brow_left") == "brow_right");
  REQUIRE(core::mirrorName("cheek.L") == "cheek.R");
  REQUIRE(core::mirrorName("L_lid") == "R_lid");
  REQUIRE(core::mirrorName("Right_lid") == "Left_lid");
  REQUIRE(core::mirrorName("jawOpen") == "");
  REQUIRE(core::mirrorName("_L") == "");
  const std::vector<int> m = core::mirrorControls({"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthLeft", "mouthRight", "lonely_L"});
  REQUIRE(m == std::vector<int>{0, 2, 1, 4, 3, 5});
  const core::Rig& rig = test::smallDemoRig();
  const std::vector<int> dm = core::mirrorControls(rig.rules.controls);
  int pairs = 0;
  for (int c = 0; c < rig.nControls(); ++c) {
    REQUIRE(dm[static_cast<std::size_t>(dm[static_cast<std::size_t>(c)])] == c);
    pairs += dm[static_cast<std::size_t>(c)] != c;
  }
  REQUIRE(pairs >= 40);  // 20+ _L/_R pairs, mouthLeft/Right, jawLeft/Right
  REQUIRE(dm[static_cast<std::size_t>(rig.controlIndex("jawLeft"))] == rig.controlIndex("jawRight"));
}

TEST_CASE("rig_symmetry: plane and mirror vertices of the demo rig, and of a moved copy", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const core::RigSymmetry s = core::rigSymmetry(rig);
  REQUIRE(std::abs(s.plane.normal.dot(Eigen::Vector3d::UnitX())) > 1 - 1e-9);
  REQUIRE(std::abs(s.plane.offset) < 1e-6);
  REQUIRE(s.matched == rig.nVertices());
  REQUIRE(s.rmsError < 1e-5);
  for (int v = 0; v < rig.nVertices(); ++v) {
    const int m = s.mirrorVertex[static_cast<std::size_t>(v)];
    REQUIRE(m >= 0);
    // An involution up to coincident vertices (the seam column duplicates positions).
    const int mm = s.mirrorVertex[static_cast<std::size_t>(m)];
    REQUIRE((rig.n.row(mm) - rig.n.row(v)).norm() < 1e-5f);
    REQUIRE(std::abs(rig.n(m, 0) + rig.n(v, 0)) < 1e-5f);
  }
  // Rotated and shifted: the plane moves with the mesh.
  core::Rig moved = rig;
  const Eigen::Matrix3f R = Eigen::AngleAxisf(0.4f, Eigen::Vector3f(0.3f, 1.0f, 0.2f).normalized()).toRotationMatrix();
  const Eigen::Vector3f t(2.0f, -1.0f, 0.5f);
  for (int v = 0; v < moved.nVertices(); ++v) moved.n.row(v) = (R * rig.n.row(v).transpose() + t).transpose();
  const core::RigSymmetry sm = core::rigSymmetry(moved);
  const Eigen::Vector3d expected = (R * Eigen::Vector3f::UnitX()).cast<double>();
  REQUIRE(std::abs(sm.plane.normal.dot(expected)) > 1 - 1e-6);
  REQUIRE(sm.plane.offset == Approx(sm.plane.normal.dot(t.cast<double>())).margin(1e-4));
  REQUIRE(sm.matched == moved.nVertices());
  const Eigen::Vector3d p = moved.n.row(100).transpose().cast<double>();
  REQUIRE((sm.plane.reflect(sm.plane.reflect(p)) - p).norm() < 1e-12);
  REQUIRE((sm.plane.linear() * sm.plane.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("rig_symmetry: an asymmetric part has no mirror; bad input", "[core]") {
  core::Rig rig = test::smallDemoRig();
  const int v = test::frontVertexNear(rig, 3.0f, 2.0f);
  rig.n(v, 2) += 3.0f;  // a spike on the left only
  const core::RigSymmetry s = core::rigSymmetry(rig);
  REQUIRE(s.mirrorVertex[static_cast<std::size_t>(v)] == -1);
  REQUIRE(s.matched < rig.nVertices());
  REQUIRE(s.matched > rig.nVertices() - 10);
  REQUIRE_THROWS_WITH(core::findSymmetryPlane(core::Positions::Zero(2, 3)), Catch::Contains("expected >= 3 rows, got 2"));
  core::RigSymmetryOptions o;
  o.samples = 2;
  REQUIRE_THROWS_WITH(core::rigSymmetry(rig, o), Catch::Contains("samples: expected >= 3, got 2"));
}
