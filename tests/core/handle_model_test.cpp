// handle_model_test.cpp — core/handle_model.h: o_h(x) equals the evaluated frame (rig_eval.h) at the handle
// vertices, jaw-skinned ones included; B̄ from every representation (operator_registry.h, HSS and banded HSS built
// here; every entry of core/representation.h) matches dense B's rows within that representation's error; split()
// reproduces positions; errors.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/handle_model.h"
#include "core/hss_build.h"
#include "core/operator_registry.h"
#include "core/rig_eval.h"
#include "manipulation_fixture.h"

using namespace fplay;

namespace {
std::vector<int> spreadVertices(const core::Rig& rig) {
  std::vector<int> vs;
  for (int v = 0; v < rig.nVertices(); v += 97) vs.push_back(v);
  vs.push_back(test::frontVertexNear(rig, 0.0f, -6.5f));  // chin: jaw-skinned
  vs.push_back(test::frontVertexNear(rig, 2.6f, -4.6f));  // mouth corner
  return vs;
}
}  // namespace

TEST_CASE("handle_model: positions equal the evaluated frame, jaw LBS included", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const core::BlendshapeOperator& M = test::smallDemoDense();
  const std::vector<int> vs = spreadVertices(rig);
  const core::HandleModel model(rig, M, vs);
  REQUIRE(model.nHandles() == static_cast<int>(vs.size()));
  int skinned = 0;
  for (int i = 0; i < model.nHandles(); ++i) skinned += model.skinWeights()[i] > 0.5;
  REQUIRE(skinned >= 1);
  Eigen::VectorXd x = test::genericPose(rig.nControls());
  x[rig.jaw.openControl] = 0.8;  // a wide-open jaw: LBS moves the skinned handles by centimetres
  x[rig.jaw.leftControl] = 0.4;
  const core::Positions P = core::evaluateFrame(rig, M, x.cast<float>()).positions;
  const Eigen::VectorXd o = model.positions(x);
  const core::Positions P0 = core::evaluateFrame(rig, M, Eigen::VectorXf::Zero(rig.nControls())).positions;
  double moved = 0;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    CAPTURE(vs[i]);
    const Eigen::Vector3d frame = P.row(vs[i]).transpose().cast<double>();
    REQUIRE((o.segment<3>(3 * static_cast<Eigen::Index>(i)) - frame).norm() < 1e-4);  // float frame vs double model
    moved = std::max(moved, (frame - P0.row(vs[i]).transpose().cast<double>()).norm());
  }
  REQUIRE(moved > 1.0);

  // split(): offset + varRows · w_var reproduces the blended positions for any free set.
  std::vector<char> free(static_cast<std::size_t>(rig.nControls()), 0);
  for (int c = 0; c < rig.nControls(); c += 3) free[static_cast<std::size_t>(c)] = 1;
  const core::HandleModel::Split s = model.split(free);
  REQUIRE(s.varPlan.nTargets() + s.constPlan.nTargets() == static_cast<int>(model.columns().size()));
  REQUIRE(s.varPlan.nTargets() > 0);
  const Eigen::VectorXd p = s.offset(x) + s.varRows * s.varPlan.evaluate(x);
  REQUIRE((p - model.blended(x)).cwiseAbs().maxCoeff() < 1e-9);
  for (int k = 0; k < s.constPlan.nTargets(); ++k)
    for (int c = 0; c < rig.nControls(); ++c)
      if (free[static_cast<std::size_t>(c)]) REQUIRE_FALSE(s.constPlan.dependsOn(k, c));
}

TEST_CASE("handle_model: B̄ from every representation matches dense B's rows within its error", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const std::vector<int> vs = spreadVertices(rig);
  const core::HandleModel dense(rig, test::smallDemoDense(), vs);
  core::HssOptions ho;
  const core::HssMatrix H = core::buildHss(rig.B, ho);
  ho.banded = core::BandedMode::All;
  const core::HssMatrix Hb = core::buildHss(rig.B, ho);
  const Eigen::Index T = rig.nTargets(), R = rig.B.rows();
  const Eigen::MatrixXf I = Eigen::MatrixXf::Identity(T, T);
  for (const core::Representation r : core::allRepresentations()) {
    const std::string name = core::representationName(r);
    CAPTURE(name);
    const auto M = core::makeOperator(r, rig, r == core::Representation::Hss ? &H
                                              : r == core::Representation::HssBanded ? &Hb : nullptr);
    // The representation's error, measured through apply() (what the frame draws), independently of vertexRows.
    Eigen::MatrixXf D(R, T);
    M->applyBatch(I.data(), static_cast<int>(T), D.data());
    const double repError = (D - rig.B).cast<double>().norm();
    const core::HandleModel model(rig, *M, vs);
    // Both models as full 3k x T matrices.
    auto full = [&](const core::HandleModel& m) {
      Eigen::MatrixXd F = Eigen::MatrixXd::Zero(3 * m.nHandles(), T);
      for (std::size_t c = 0; c < m.columns().size(); ++c) F.col(m.columns()[c]) = m.rows().col(static_cast<Eigen::Index>(c));
      return F;
    };
    const Eigen::MatrixXd Bbar = full(model), Bref = full(dense);
    Eigen::MatrixXd Drows(3 * static_cast<Eigen::Index>(vs.size()), T);
    for (std::size_t i = 0; i < vs.size(); ++i)
      Drows.middleRows(3 * static_cast<Eigen::Index>(i), 3) = D.middleRows(3 * vs[i], 3).cast<double>();
    const double scale = rig.B.cwiseAbs().maxCoeff();
    // B̄ is what this representation draws at those vertices (float summation order apart) …
    REQUIRE((Bbar - Drows).cwiseAbs().maxCoeff() <= 2e-5 * scale);
    // … so it is within the representation's error of dense B's rows.
    const double rowError = (Bbar - Bref).norm();
    REQUIRE(rowError <= repError + 1e-5 * scale);
    using R = core::Representation;
    if (r == R::Dense || r == R::Csr || r == R::VBlock || r == R::ActiveDense) REQUIRE(rowError <= 1e-6 * scale);
    else REQUIRE(repError > 0);  // the lossy ones really are lossy here
  }
}

TEST_CASE("handle_model: bad input names the argument", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  REQUIRE_THROWS_WITH(core::HandleModel(rig, test::smallDemoDense(), {rig.nVertices()}),
                      Catch::Contains("handle vertex: expected 0..") && Catch::Contains("got " + std::to_string(rig.nVertices())));
  const auto small = core::makeDenseOperator(Eigen::MatrixXf::Zero(6, 2));
  REQUIRE_THROWS_WITH(core::HandleModel(rig, *small, {0}), Catch::Contains("expected " + std::to_string(3 * rig.nVertices())) &&
                                                             Catch::Contains("got 6 x 2"));
  const core::HandleModel model(rig, test::smallDemoDense(), {0});
  REQUIRE_THROWS_WITH(model.positions(Eigen::VectorXd::Zero(3)), Catch::Contains("expected " + std::to_string(rig.nControls()) + " control values, got 3"));
  REQUIRE_THROWS_WITH(model.split({1, 0}), Catch::Contains("free: expected " + std::to_string(rig.nControls()) + " flags"));
}
