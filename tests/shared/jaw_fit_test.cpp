// jaw_fit_test.cpp — tests core/jaw_fit.h: a synthetic hinge is recovered exactly; on ICT-FaceKit the fitted
// joint explains most of the jaw targets (residual lower than unfitted) and LBS(n + r) rebuilds the originals.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"
#include "core/jaw.h"
#include "core/jaw_fit.h"
#include "core/rig_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("jaw_fit: recovers a synthetic hinge, its skin weights and zero residual", "[shared]") {
  core::Rig rig;
  rig.name = "hinge";
  const int V = 200;
  rig.n.resize(V, 3);
  for (int v = 0; v < V; ++v) rig.n.row(v) << float(v % 10), float((v / 10) % 5), float(v / 50) - 1.0f;
  rig.triangles.resize(1, 3);
  rig.triangles << 0, 1, 2;
  const Eigen::Vector3f pivot(4.5f, 6.0f, -3.0f), axis = Eigen::Vector3f(1, 0.2f, 0).normalized();
  const float angle = 0.25f;
  Eigen::Affine3f T = Eigen::Translation3f(pivot) * Eigen::AngleAxisf(angle, axis) * Eigen::Translation3f(-pivot);
  rig.targetNames = {"jawOpen", "smile"};
  rig.B = Eigen::MatrixXf::Zero(3 * V, 2);
  for (int v = 0; v < V; ++v) {
    const float s = v < 100 ? 0.0f : 1.0f;  // lower half rigidly on the jaw
    const Eigen::Vector3f p = rig.n.row(v).transpose();
    rig.B.block<3, 1>(3 * v, 0) = s * (T * p - p);
    rig.B(3 * v + 1, 1) = v % 3 == 0 ? 0.1f : 0.0f;
  }
  rig.rules = core::allPrimaryRules(rig.targetNames);
  const Eigen::VectorXf smileBefore = rig.B.col(1);
  const core::JawFitReport rep = core::fitJaw(rig);
  REQUIRE(rep.fittedTargets == std::vector<std::string>{"jawOpen"});
  REQUIRE(rig.jaw.present);
  REQUIRE(std::abs(rig.jaw.openAngle - angle) < 1e-4f);
  REQUIRE(std::abs(std::abs(rig.jaw.openAxis.dot(axis)) - 1.0f) < 1e-5f);
  // The pivot lies on the true hinge line.
  const Eigen::Vector3f d = rig.jaw.pivot - pivot;
  REQUIRE((d - d.dot(axis) * axis).norm() < 1e-3f);
  for (int v = 0; v < V; ++v) {
    CAPTURE(v);
    if (v >= 100) REQUIRE(std::abs(rig.jaw.skinWeights[v] - 1.0f) < 1e-4f);
  }
  REQUIRE(rep.rmsBefore > 0.1f);
  REQUIRE(rep.rmsAfter < 1e-4f);
  REQUIRE(rep.maxRebuilt < 1e-4f);
  REQUIRE(rig.B.col(1) == smileBefore);
  REQUIRE(rig.jaw.openControl == rig.controlIndex("jawOpen"));
  REQUIRE(rig.jaw.leftControl == -1);

  core::Rig none = rig;
  none.targetNames = {"open", "smile"};
  none.rules = core::allPrimaryRules(none.targetNames);
  REQUIRE_THROWS_AS(core::fitJaw(none), InvalidInput);
  REQUIRE_THROWS_WITH(core::fitJaw(none), "fitJaw: rig hinge: expected a target named jawOpen, found none");
  core::JawFitOptions bad;
  bad.movingFraction = 1.5f;
  REQUIRE_THROWS_WITH(core::fitJaw(rig, bad), Catch::Contains("movingFraction: expected a value in (0, 1), got 1.5"));
}

TEST_CASE("jaw_fit: on ICT-FaceKit the fitted joint lowers the residual and LBS rebuilds the targets", "[shared]") {
  core::Rig rig = core::loadRig(test::ictModelDir());
  const core::Rig orig = rig;
  const core::JawFitReport rep = core::fitJaw(rig);
  WARN("ICT jaw fit: open " << rep.openAngle * 57.2958f << " deg; residual RMS " << rep.rmsBefore << " -> "
                            << rep.rmsAfter << " cm, max " << rep.maxBefore << " -> " << rep.maxAfter
                            << " cm; rebuilt max " << rep.maxRebuilt << " cm over " << rep.nMoving << " pairs");
  REQUIRE(rep.fittedTargets.size() == 4);
  REQUIRE(rep.rmsAfter < rep.rmsBefore);
  REQUIRE(rep.rmsAfter < 0.5f * rep.rmsBefore);
  REQUIRE(rep.maxAfter < rep.maxBefore);
  REQUIRE(rig.jaw.fitRmsError == rep.rmsAfter);
  REQUIRE(rig.jaw.fitMaxError == rep.maxAfter);
  REQUIRE(rig.jaw.openAngle > 5.0f * 3.14159f / 180.0f);
  REQUIRE(rig.jaw.openAngle < 45.0f * 3.14159f / 180.0f);
  REQUIRE(rig.jaw.skinWeights.minCoeff() >= 0.0f);
  REQUIRE(rig.jaw.skinWeights.maxCoeff() <= 1.0f);
  REQUIRE((rig.jaw.skinWeights.array() > 0.9f).count() > 1000);  // the lower jaw, teeth and tongue
  REQUIRE((rig.jaw.skinWeights.array() == 0.0f).count() > 1000); // the skull
  // Non-jaw targets untouched; each jaw target rebuilt by LBS(n + r) with jaw.h's own LBS.
  REQUIRE(rig.B.col(rig.targetIndex("mouthSmile_L")) == orig.B.col(orig.targetIndex("mouthSmile_L")));
  for (const char* name : {"jawOpen", "jawLeft", "jawRight", "jawForward"}) {
    CAPTURE(name);
    const int j = rig.targetIndex(name);
    Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
    x[rig.controlIndex(name)] = 1.0f;
    core::Positions P = rig.n;
    for (int v = 0; v < rig.nVertices(); ++v)
      for (int c = 0; c < 3; ++c) P(v, c) += rig.B(3 * v + c, j);
    core::applyJawLbs(rig.jaw, x, P);
    float maxErr = 0;
    for (int v = 0; v < rig.nVertices(); ++v)
      for (int c = 0; c < 3; ++c) maxErr = std::max(maxErr, std::abs(P(v, c) - rig.n(v, c) - orig.B(3 * v + c, j)));
    REQUIRE(maxErr < 1e-3f);
    REQUIRE(rig.B.col(j).norm() < orig.B.col(j).norm());
  }
}
