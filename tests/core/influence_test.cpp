// influence_test.cpp — core/influence.h: importance is the handle's displacement per control (‖B̄ column‖ at the
// rest pose for a plain primary; the jaw LBS counts); S(t) is {argmax c} at t = 0 and grows monotonically with t;
// ε drops negligible shapes; the tint is 1 at S's strongest vertex and 0 where S moves nothing; errors.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/influence.h"
#include "manipulation_fixture.h"

using namespace fplay;

TEST_CASE("influence: importance, S(t) monotone in t with S(0) = {argmax c}", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int C = rig.nControls();
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(C), hi = Eigen::VectorXd::Ones(C);
  const std::vector<char> all(static_cast<std::size_t>(C), 1);
  const int lip = test::frontVertexNear(rig, 0.91f, -4.12f);
  const core::HandleModel model(rig, test::smallDemoDense(), {lip});
  const Eigen::VectorXd c0 = core::importance(model, 0, Eigen::VectorXd::Zero(C), lo, hi, all);
  // At rest, a primary's importance is the norm of its column at the handle.
  const int pucker = rig.controlIndex("mouthPucker");
  REQUIRE(c0[pucker] == Approx(rig.B.block<3, 1>(3 * lip, rig.targetIndex("mouthPucker")).cast<double>().norm()).epsilon(1e-6));
  const Eigen::VectorXd c = core::importance(model, 0, test::genericPose(C), lo, hi, all);
  Eigen::Index arg = 0;
  const double cmax = c.maxCoeff(&arg);
  REQUIRE(cmax > 0.1);
  std::vector<int> prev;
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 20.0;
    CAPTURE(t);
    const std::vector<int> S = core::influenceSet(c, t, 0.0);
    if (k == 0) REQUIRE(S == std::vector<int>{static_cast<int>(arg)});
    for (int i : prev) REQUIRE(std::find(S.begin(), S.end(), i) != S.end());  // monotone
    for (std::size_t a = 1; a < S.size(); ++a) REQUIRE(c[S[a - 1]] >= c[S[a]]);  // sorted by importance
    for (int i : S) REQUIRE(c[i] >= cmax * (1 - t));
    prev = S;
  }
  REQUIRE(prev.size() >= 7);  // several shapes move the upper lip
  const std::vector<int> S1 = core::influenceSet(c, 1.0, 0.0), Seps = core::influenceSet(c, 1.0, 0.05);
  REQUIRE(Seps.size() < S1.size());
  for (int i : Seps) REQUIRE(c[i] >= 0.05 * cmax);
  int positive = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) positive += c[i] > 0;
  REQUIRE(static_cast<int>(S1.size()) == positive);

  // The jaw counts: at the chin, jawOpen's importance includes the LBS rotation (centimetres).
  const int chin = test::frontVertexNear(rig, 0.0f, -7.0f);
  const core::HandleModel chinModel(rig, test::smallDemoDense(), {chin});
  const Eigen::VectorXd cc = core::importance(chinModel, 0, Eigen::VectorXd::Zero(C), lo, hi, all);
  REQUIRE(cc[rig.jaw.openControl] > 1.0);
  REQUIRE(cc[rig.jaw.openControl] >
          5 * rig.B.block<3, 1>(3 * chin, rig.targetIndex("jawOpen")).cast<double>().norm());
  std::vector<char> none(static_cast<std::size_t>(C), 0);
  REQUIRE(core::importance(chinModel, 0, Eigen::VectorXd::Zero(C), lo, hi, none).isZero(0.0));
}

TEST_CASE("influence: the tint of S's combined displacement", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int C = rig.nControls();
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(C), hi = Eigen::VectorXd::Ones(C);
  const int blink = rig.controlIndex("eyeBlink_L");
  const Eigen::VectorXf tint = core::influenceTint(rig, test::smallDemoDense(), Eigen::VectorXd::Zero(C), {blink}, lo, hi);
  REQUIRE(tint.size() == rig.nVertices());
  REQUIRE(tint.maxCoeff() == Approx(1.0f));
  REQUIRE(tint.minCoeff() == 0.0f);
  const Eigen::Index lid = test::frontVertexNear(rig, 3.2f, 2.0f), otherLid = test::frontVertexNear(rig, -3.2f, 2.0f);
  REQUIRE(tint[lid] > 0.5f);
  REQUIRE(tint[otherLid] == 0.0f);
  int tinted = 0;
  for (Eigen::Index v = 0; v < tint.size(); ++v) tinted += tint[v] > 0.05f;
  REQUIRE(tinted < rig.nVertices() / 10);  // a localized region
  REQUIRE(core::influenceTint(rig, test::smallDemoDense(), Eigen::VectorXd::Zero(C), {}, lo, hi).isZero(0.0f));
}

TEST_CASE("influence: bad input", "[core]") {
  const Eigen::VectorXd c = Eigen::Vector3d(0.1, 0.5, 0.2);
  REQUIRE_THROWS_WITH(core::influenceSet(c, 1.5, 0.0), Catch::Contains("t: expected a value in [0, 1], got 1.5"));
  REQUIRE_THROWS_WITH(core::influenceSet(c, 0.5, -1.0), Catch::Contains("minFraction: expected a value in [0, 1]"));
  REQUIRE_THROWS_WITH(core::influenceSet(Eigen::Vector3d(0.1, -0.5, 0.2), 0.5, 0.0), Catch::Contains("c[1]: expected a finite value >= 0"));
  REQUIRE(core::influenceSet(Eigen::Vector3d::Zero(), 1.0, 0.0).empty());
  const core::Rig& rig = test::smallDemoRig();
  const int C = rig.nControls();
  const core::HandleModel model(rig, test::smallDemoDense(), {0});
  REQUIRE_THROWS_WITH(core::importance(model, 1, Eigen::VectorXd::Zero(C), Eigen::VectorXd::Zero(C),
                                       Eigen::VectorXd::Ones(C), std::vector<char>(static_cast<std::size_t>(C), 1)),
                      Catch::Contains("handle: expected 0..0, got 1"));
  REQUIRE_THROWS_WITH(core::influenceTint(rig, test::smallDemoDense(), Eigen::VectorXd::Zero(C), {C}, Eigen::VectorXd::Zero(C),
                                          Eigen::VectorXd::Ones(C)),
                      Catch::Contains("S: control index expected"));
}
