// hss_flat_test.cpp — the flat form (core/hss_flat.h) against the nested sweeps (core/hss_matvec.h) and the dense H
// (core/hss_to_dense.h): dense and banded bases, default and deep trees, one leaf; the operator against
// makeHssOperator (P, Q applied).
#include <catch2/catch.hpp>

#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_matvec.h"
#include "core/hss_operator.h"
#include "core/hss_to_dense.h"
#include "hss_test_matrices.h"

using namespace fplay;

TEST_CASE("hss_flat: the two-step product equals the nested sweeps", "[core]") {
  const auto dims = GENERATE(std::make_pair(1, 1), std::make_pair(5, 1), std::make_pair(17, 3), std::make_pair(64, 33),
                             std::make_pair(301, 45), std::make_pair(700, 97));
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly);
  const int levels = GENERATE(-1, 0, 99);  // default depth, one leaf, the deepest tree (2^L <= V: deeper than log2 T)
  CAPTURE(dims.first, dims.second, core::toString(banded), levels);
  const Eigen::MatrixXf B = test::localizedTargets(dims.first, dims.second, 23);
  core::HssOptions o;
  o.tau = 1e-3f;
  o.banded = banded;
  int maxLevels = 0;
  while ((2 << maxLevels) <= dims.first) ++maxLevels;
  o.levels = std::min(levels, maxLevels);
  const core::HssMatrix H = core::buildHss(B, o);
  const core::HssFlat Hf = core::flattenHss(H);
  REQUIRE(Hf.nRows == H.nRows);
  REQUIRE(Hf.nCols == H.nCols);
  int rows = 0;
  for (const core::HssFlatLeaf& L : Hf.leaves) {
    REQUIRE(L.row0 == rows);  // leaves tile the permuted rows in order
    rows += L.nRows;
  }
  REQUIRE(rows == H.nRows);

  const Eigen::VectorXf x = test::randomMatrix(H.nCols, 1, 5);
  Eigen::VectorXf ref(H.nRows);
  core::hssMatvec(H, x.data(), 1, ref.data());
  REQUIRE(ref.norm() > 0);
  Eigen::VectorXf y = Eigen::VectorXf::Constant(H.nRows, std::numeric_limits<float>::quiet_NaN());
  std::vector<float> f(std::max(Hf.fRows, 1));
  core::flatMatvec(Hf, x.data(), f.data(), y.data());
  REQUIRE(test::relErr(y, ref) < 1e-5);
  REQUIRE(test::relErr(y, core::hssToDense(H) * x) < 1e-5);

  // the operator applies Q and P like makeHssOperator
  const auto flatOp = core::makeHssFlatOperator(std::make_shared<core::HssFlat>(Hf));
  const auto nestedOp = core::makeHssOperator(H);
  const Eigen::VectorXf w = test::randomMatrix(H.nCols, 1, 9);
  Eigen::VectorXf d1(H.nRows), d2 = Eigen::VectorXf::Constant(H.nRows, std::numeric_limits<float>::quiet_NaN());
  nestedOp->apply(w.data(), d1.data());
  flatOp->apply(w.data(), d2.data());
  REQUIRE(test::relErr(d2, d1) < 1e-5);
  REQUIRE(flatOp->name() == "hss-flat");
  REQUIRE(flatOp->storageBytes() == Hf.storageBytes());
}
