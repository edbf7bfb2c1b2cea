// hss_matvec_test.cpp — the up/down sweeps (core/hss_matvec.h) against the dense H assembled by hss_to_dense.h:
// single and batched products, dense vs banded bases, row extraction.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/hss_build.h"
#include "core/hss_matvec.h"
#include "core/hss_to_dense.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {
core::HssMatrix build(const Eigen::MatrixXf& B, float tau, core::BandedMode banded, int levels = -1) {
  core::HssOptions o;
  o.tau = tau;
  o.banded = banded;
  o.levels = levels;
  o.reorder.method = core::ReorderMethod::None;
  return core::buildHss(B, o);
}
}  // namespace

TEST_CASE("hss_matvec: single and batched products match the dense H", "[core]") {
  // 1 vertex, odd sizes, T = 1, T not a power of two, large (for a unit test)
  const auto dims = GENERATE(std::make_pair(1, 1), std::make_pair(1, 4), std::make_pair(5, 1), std::make_pair(17, 3),
                             std::make_pair(31, 7), std::make_pair(64, 33), std::make_pair(301, 45),
                             std::make_pair(700, 97));
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly);
  const int k = GENERATE(1, 3, 8);
  const unsigned seed = 17;
  CAPTURE(dims.first, dims.second, core::toString(banded), k, seed);
  const Eigen::MatrixXf B = test::localizedTargets(dims.first, dims.second, seed);
  const core::HssMatrix H = build(B, 1e-3f, banded);
  const Eigen::MatrixXf Hd = core::hssToDense(H);
  const Eigen::MatrixXf X = test::randomMatrix(dims.second, k, seed + 1);
  const Eigen::MatrixXf ref = Hd * X;
  REQUIRE(ref.norm() > 0);
  Eigen::MatrixXf Y = Eigen::MatrixXf::Constant(H.nRows, k, 123.0f);  // every entry must be overwritten
  core::hssMatvec(H, X.data(), k, Y.data());
  REQUIRE(test::relErr(Y, ref) < 1e-5);
  // column by column equals the batch
  for (int c = 0; c < k; ++c) {
    Eigen::VectorXf y(H.nRows);
    core::hssMatvec(H, X.col(c).data(), 1, y.data());
    REQUIRE(test::relErr(y, Y.col(c)) < 1e-6);
  }
  // the explicit sweeps with a reused plan, and with a row map
  const core::HssSweepPlan plan = core::makeSweepPlan(H);
  std::vector<float> g(static_cast<std::size_t>(plan.gSize) * k), f(static_cast<std::size_t>(plan.fSize) * k);
  Eigen::MatrixXf Y2(H.nRows, k);
  core::upSweep(H, plan, X.data(), k, g.data());
  std::vector<int> rev(static_cast<std::size_t>(H.nRows / 3));
  for (std::size_t i = 0; i < rev.size(); ++i) rev[i] = static_cast<int>(rev.size() - 1 - i);
  core::downSweep(H, plan, X.data(), g.data(), k, f.data(), Y2.data(), rev.data());
  for (int v = 0; v < H.nRows / 3; ++v)
    REQUIRE((Y2.middleRows(3 * rev[static_cast<std::size_t>(v)], 3) - Y.middleRows(3 * v, 3)).norm() <=
            1e-6f * (1 + Y.middleRows(3 * v, 3).norm()));
}

TEST_CASE("hss_matvec: constant input and zero input", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(90, 20, 2);
  const core::HssMatrix H = build(B, 1e-4f, core::BandedMode::All);
  const Eigen::VectorXf ones = Eigen::VectorXf::Ones(20);
  Eigen::VectorXf y(H.nRows);
  core::hssMatvec(H, ones.data(), 1, y.data());
  const Eigen::VectorXf ref = core::hssToDense(H) * ones;
  REQUIRE(ref.norm() > 0);
  REQUIRE(test::relErr(y, ref) < 1e-5);
  REQUIRE(test::relErr(y, B * ones) < 1e-3);
  const Eigen::VectorXf zero = Eigen::VectorXf::Zero(20);
  core::hssMatvec(H, zero.data(), 1, y.data());
  REQUIRE(y.norm() == 0.0f);
  REQUIRE_THROWS_WITH(core::hssMatvec(H, zero.data(), -1, y.data()), Catch::Contains("k") && Catch::Contains("-1"));
}

TEST_CASE("hss_matvec: banded and dense forms give the same product", "[core]") {
  const int V = GENERATE(40, 257);
  const Eigen::MatrixXf B = test::localizedTargets(V, 30, 8);
  // one tree for all three forms (the default depth differs per mode)
  const int L = core::hssLevels(V, 30);
  const core::HssMatrix Hd = build(B, 1e-3f, core::BandedMode::None, L + 1);
  const core::HssMatrix Hb = build(B, 1e-3f, core::BandedMode::All, L + 1);
  const core::HssMatrix Ht = build(B, 1e-3f, core::BandedMode::TransferOnly, L + 1);
  const Eigen::MatrixXf X = test::randomMatrix(30, 4, 3);
  Eigen::MatrixXf Yd(Hd.nRows, 4), Yb(Hd.nRows, 4), Yt(Hd.nRows, 4);
  core::hssMatvec(Hd, X.data(), 4, Yd.data());
  core::hssMatvec(Hb, X.data(), 4, Yb.data());
  core::hssMatvec(Ht, X.data(), 4, Yt.data());
  REQUIRE(Yd.norm() > 0);
  REQUIRE(test::relErr(Yb, Yd) < 1e-5);
  REQUIRE(test::relErr(Yt, Yd) < 1e-5);
}

TEST_CASE("hss_matvec: basis helpers agree with the materialized bases", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(120, 24, 6);
  const core::HssMatrix H = build(B, 1e-3f, core::BandedMode::All);
  int checked = 0;
  for (std::size_t k = 1; k < H.nodes.size(); ++k) {
    for (core::Basis which : {core::Basis::U, core::Basis::V}) {
      const Eigen::MatrixXf M = core::basisDense(H, static_cast<int>(k), which);
      if (M.cols() == 0) continue;
      ++checked;
      const Eigen::MatrixXf X = test::randomMatrix(static_cast<int>(M.cols()), 2, 4);
      const Eigen::MatrixXf Y = test::randomMatrix(static_cast<int>(M.rows()), 2, 5);
      Eigen::MatrixXf out(M.rows(), 2), outT(M.cols(), 2);
      core::basisApply(H, static_cast<int>(k), which, core::Trans::N, X.data(), static_cast<int>(X.rows()), 2, out.data(), static_cast<int>(M.rows()));
      core::basisApply(H, static_cast<int>(k), which, core::Trans::T, Y.data(), static_cast<int>(Y.rows()), 2, outT.data(), static_cast<int>(M.cols()));
      REQUIRE(test::relErr(out, M * X) < 1e-5);
      REQUIRE(test::relErr(outT, M.transpose() * Y) < 1e-5);
      core::basisApply(H, static_cast<int>(k), which, core::Trans::N, X.data(), static_cast<int>(X.rows()), 2, out.data(), static_cast<int>(M.rows()), true);
      REQUIRE(test::relErr(out, 2 * M * X) < 1e-5);
      core::basisApply(H, static_cast<int>(k), which, core::Trans::T, Y.data(), static_cast<int>(Y.rows()), 2, outT.data(), static_cast<int>(M.cols()), true);
      REQUIRE(test::relErr(outT, 2 * M.transpose() * Y) < 1e-5);
    }
  }
  REQUIRE(checked > 4);
}

TEST_CASE("hss_matvec: row extraction matches the dense rows", "[core]") {
  const auto dims = GENERATE(std::make_pair(1, 1), std::make_pair(9, 2), std::make_pair(77, 19), std::make_pair(300, 41));
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All);
  CAPTURE(dims.first, dims.second, core::toString(banded));
  const Eigen::MatrixXf B = test::localizedTargets(dims.first, dims.second, 13);
  const core::HssMatrix H = build(B, 1e-3f, banded);
  const Eigen::MatrixXf Hd = core::hssToDense(H);
  const int V = dims.first;
  std::vector<int> verts = {V - 1, 0, V / 2, V / 3, V - 1};  // repeated and unordered on purpose
  const Eigen::MatrixXf R = core::hssRows(H, verts);
  REQUIRE(R.rows() == 3 * static_cast<Eigen::Index>(verts.size()));
  REQUIRE(R.cols() == H.nCols);
  for (std::size_t i = 0; i < verts.size(); ++i) {
    CAPTURE(i, verts[i]);
    const Eigen::MatrixXf ref = Hd.middleRows(3 * verts[i], 3);
    REQUIRE((R.middleRows(3 * static_cast<Eigen::Index>(i), 3) - ref).norm() <= 1e-5f * (1.0f + ref.norm()));
  }
  REQUIRE(core::hssRows(H, {}).rows() == 0);
  REQUIRE_THROWS_WITH(core::hssRows(H, {V}), Catch::Contains("vertices[0]") && Catch::Contains("got " + std::to_string(V)));
  REQUIRE_THROWS_WITH(core::hssRows(H, {0, -1}), Catch::Contains("vertices[1]") && Catch::Contains("got -1"));
}
