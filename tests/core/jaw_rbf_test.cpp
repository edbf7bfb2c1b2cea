// jaw_rbf_test.cpp — core/jaw_rbf.h on the demo rig: the trained vertex is in the jaw region, the RBF reproduces
// its training samples, the forward model is the frame's, solve() keeps the jaw still for a zero drag and follows
// a drag to a trained pose; controlsOf maps parameters back; a rig without a jaw gives an untrained RBF.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/jaw.h"
#include "core/jaw_rbf.h"
#include "core/rig_eval.h"
#include "manipulation_fixture.h"

using namespace fplay;

TEST_CASE("jaw_rbf: reproduces its training samples; the forward model is the evaluated frame", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int C = rig.nControls();
  const core::JawRbf rbf(rig, test::smallDemoDense(), Eigen::VectorXd::Zero(C), Eigen::VectorXd::Ones(C));
  REQUIRE(rbf.trained());
  REQUIRE(rbf.vertex() >= 0);
  REQUIRE(rig.jaw.skinWeights[rbf.vertex()] > 0.9f);
  REQUIRE(rbf.active()[0]);
  REQUIRE(rbf.active()[1]);
  REQUIRE(rbf.active()[2]);
  const Eigen::MatrixX3d& Q = rbf.samplePositions();
  const Eigen::MatrixX3d& Pm = rbf.sampleParameters();
  REQUIRE(Q.rows() == 6 * 5 * 3);
  REQUIRE(rbf.lower() == Eigen::Vector3d(0, -1, 0));
  REQUIRE(rbf.upper() == Eigen::Vector3d(1, 1, 1));
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    CAPTURE(i);
    REQUIRE((rbf.predict(Q.row(i).transpose()) - Pm.row(i).transpose()).norm() < 1e-8);
  }
  // q(p) is the frame's position of the trained vertex at that jaw pose.
  const Eigen::Vector3d p(0.7, -0.3, 0.4);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(C);
  rbf.controlsOf(p, x);
  REQUIRE(x[rig.jaw.openControl] == 0.7);
  REQUIRE(x[rig.jaw.leftControl] == 0.0);
  REQUIRE(x[rig.jaw.rightControl] == 0.3);
  REQUIRE(x[rig.jaw.forwardControl] == 0.4);
  REQUIRE((core::jawParameters(rig.jaw, x.cast<float>()).cast<double>() - p).norm() < 1e-6);
  const core::Positions P = core::evaluateFrame(rig, test::smallDemoDense(), x.cast<float>()).positions;
  REQUIRE((rbf.position(p) - P.row(rbf.vertex()).transpose().cast<double>()).norm() < 1e-4);
}

TEST_CASE("jaw_rbf: solve() is still for a zero drag, follows drags to trained poses, clamps", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int C = rig.nControls();
  const core::JawRbf rbf(rig, test::smallDemoDense(), Eigen::VectorXd::Zero(C), Eigen::VectorXd::Ones(C));
  const Eigen::Vector3d p0(0.3, 0.1, 0.2);  // between grid samples
  REQUIRE((rbf.solve(p0, Eigen::Vector3d::Zero()) - p0).norm() < 1e-12);
  const Eigen::Vector3d p1(0.8, -0.5, 0.5);  // a grid sample (open 0.8, side -0.5, forward 0.5)
  const Eigen::Vector3d drag = rbf.position(p1) - rbf.position(p0);
  REQUIRE(drag.norm() > 0.5);
  REQUIRE((rbf.solve(p0, drag) - p1).norm() < 0.05);
  // Far beyond the jaw's range: parameters stay within their bounds.
  const Eigen::Vector3d far = rbf.solve(p0, Eigen::Vector3d(0, -100, 0));
  REQUIRE(far.minCoeff() >= -1.0);
  REQUIRE(far.maxCoeff() <= 1.0);
  REQUIRE(far[0] == 1.0);  // dragging the chin far down opens the jaw fully

  // controlsOf keeps the common part of left/right.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(C);
  x[rig.jaw.leftControl] = 0.3;
  x[rig.jaw.rightControl] = 0.1;
  rbf.controlsOf(core::jawParameters(rig.jaw, x.cast<float>()).cast<double>(), x);
  REQUIRE(x[rig.jaw.leftControl] == Approx(0.3));
  REQUIRE(x[rig.jaw.rightControl] == Approx(0.1));
}

TEST_CASE("jaw_rbf: no jaw, bad options", "[core]") {
  core::Rig rig = test::smallDemoRig();
  const int C = rig.nControls();
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(C), hi = Eigen::VectorXd::Ones(C);
  rig.jaw.present = false;
  const core::JawRbf none(rig, test::smallDemoDense(), lo, hi);
  REQUIRE_FALSE(none.trained());
  REQUIRE_THROWS_WITH(none.predict(Eigen::Vector3d::Zero()), Catch::Contains("not trained"));
  core::JawRbfOptions o;
  o.sideSamples = 1;
  REQUIRE_THROWS_WITH(core::JawRbf(test::smallDemoRig(), test::smallDemoDense(), lo, hi, o),
                      Catch::Contains("sideSamples: expected >= 2, got 1"));
  o = core::JawRbfOptions();
  o.vertex = rig.nVertices();
  REQUIRE_THROWS_WITH(core::JawRbf(test::smallDemoRig(), test::smallDemoDense(), lo, hi, o), Catch::Contains("vertex: expected -1"));
  REQUIRE_THROWS_WITH(core::JawRbf(test::smallDemoRig(), test::smallDemoDense(), Eigen::VectorXd::Zero(2), hi),
                      Catch::Contains("bounds: expected " + std::to_string(C)));
}
