// report_test.cpp — compareToDense on a known perturbation, medianApplyMs, and the operator registry by name.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "core/hss_build.h"
#include "core/hss_operator.h"
#include "core/operator_registry.h"
#include "core/report.h"
#include "core/sparse_operators.h"
#include "matrix_rig.h"

using namespace fplay;

namespace {

core::Rig smallRig(int nv, int T) {
  const core::Positions n = core::Positions::Random(nv, 3);  // drawn before B, as before
  core::Rig rig = test::matrixRig(Eigen::MatrixXf::Random(3 * nv, T), "small");
  rig.n = n;
  return rig;
}

}  // namespace

TEST_CASE("report: compareToDense measures a known perturbation", "[core]") {
  const core::Rig rig = smallRig(200, 6);
  Eigen::MatrixXf M = rig.B;
  M(3 * 17 + 1, 4) += 0.5f;  // vertex 17, target 4, y
  M(3 * 30 + 2, 0) -= 0.25f; // vertex 30, target 0, z
  M(3 * 50 + 0, 2) += 0.1f;  // vertex 50, target 2, x
  auto op = core::makeActiveDenseOperator(M);
  const core::ErrorReport e = core::compareToDense(rig, *op);
  REQUIRE(e.relativeError == Approx(std::sqrt(0.25 + 0.0625 + 0.01) / rig.B.norm()).epsilon(1e-4));
  REQUIRE(e.maxVertexError == Approx(0.5).epsilon(1e-5));
  REQUIRE(e.p99VertexError == Approx(0.1).epsilon(1e-4));  // nearest rank ceil(0.99·200) = 198: 197 zeros, then 0.1
  REQUIRE(e.clipMaxVertexError == -1.0);
  REQUIRE(e.allOnMaxVertexError == Approx(0.5).epsilon(1e-4));
  auto exact = core::makeCsrOperator(rig.B);
  const core::ErrorReport z = core::compareToDense(rig, *exact);
  REQUIRE(z.relativeError <= 1e-7);
  REQUIRE(z.maxVertexError == 0.0);
  auto wrong = core::makeCsrOperator(Eigen::MatrixXf::Ones(6, 6));
  REQUIRE_THROWS_WITH(core::compareToDense(rig, *wrong), Catch::Contains("expected 600 x 6") && Catch::Contains("got 6 x 6"));
  REQUIRE(core::medianApplyMs(*exact, 3) >= 0.0);
  REQUIRE_THROWS_WITH(core::medianApplyMs(*exact, 0), Catch::Contains("runs: expected >= 1"));
}

TEST_CASE("operator_registry: every non-HSS name builds, unknown names list the valid ones", "[core]") {
  const core::Rig rig = smallRig(60, 8);
  for (const core::RepresentationTraits& t : core::kRepresentations) {
    const std::string n = t.name;
    if (t.isHss) {
      REQUIRE_THROWS_WITH(core::makeOperator(n, rig), Catch::Contains("expected an HSS matrix"));
      continue;
    }
    auto op = core::makeOperator(n, rig);
    REQUIRE(op->name() == n);
    REQUIRE(op->nRows() == 180);
    REQUIRE(op->nCols() == 8);
  }
  REQUIRE_THROWS_WITH(core::makeOperator("nosuch", rig),
                      Catch::Contains("unknown operator \"nosuch\"") && Catch::Contains("dense, csr, vblock"));
}

TEST_CASE("report: relativeErrorToDense is compareToDense's relative error, for HSS and other operators", "[core]") {
  const core::Rig rig = smallRig(200, 6);
  Eigen::MatrixXf M = rig.B;
  M(3 * 17 + 1, 4) += 0.5f;
  M(3 * 120 + 2, 1) -= 0.125f;
  auto sparse = core::makeActiveDenseOperator(M);
  REQUIRE(core::relativeErrorToDense(rig.B, *sparse) == core::compareToDense(rig, *sparse).relativeError);
  REQUIRE(core::relativeErrorToDense(rig.B, *sparse) ==
          Approx(std::sqrt(0.25 + 0.015625) / rig.B.norm()).epsilon(1e-4));
  core::HssOptions o;
  o.tau = 1e-2f;
  o.levels = 2;
  auto hss = core::makeHssOperator(core::buildHss(rig.B, o));  // read through applyBatch by both
  REQUIRE(core::relativeErrorToDense(rig.B, *hss) == core::compareToDense(rig, *hss).relativeError);
  auto wrong = core::makeCsrOperator(Eigen::MatrixXf::Ones(6, 6));
  REQUIRE_THROWS_WITH(core::relativeErrorToDense(rig.B, *wrong),
                      Catch::Contains("relativeErrorToDense: operator") && Catch::Contains("expected 600 x 6, got 6 x 6"));
}
