// hss_operator_test.cpp — makeHssOperator (core/hss_operator.h): d = P·H·Q·w with real permutations, batches,
// vertex rows, naming and storage.
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "core/error.h"
#include "core/hss_build.h"
#include "core/hss_operator.h"
#include "core/hss_to_dense.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {
/// H with non-trivial permutations: build on A(i, j) = B(p[i], q[j]) in the given order, then attach p, q, so that
/// P·H·Q ≈ B (tests the operator's P and Q independently of reorder()).
core::HssMatrix permutedHss(const Eigen::MatrixXf& B, core::BandedMode banded, unsigned seed) {
  const int V = static_cast<int>(B.rows() / 3), T = static_cast<int>(B.cols());
  std::vector<int> p(static_cast<std::size_t>(V)), q(static_cast<std::size_t>(T));
  std::iota(p.begin(), p.end(), 0);
  std::iota(q.begin(), q.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(p.begin(), p.end(), rng);
  std::shuffle(q.begin(), q.end(), rng);
  Eigen::MatrixXf A(B.rows(), B.cols());
  for (int j = 0; j < T; ++j)
    for (int i = 0; i < V; ++i) A.block<3, 1>(3 * i, j) = B.block<3, 1>(3 * p[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(j)]);
  core::HssOptions o;
  o.tau = 1e-4f;
  o.banded = banded;
  o.reorder.method = core::ReorderMethod::None;
  core::HssMatrix H = core::buildHss(A, o);
  H.p = p;
  H.q = q;
  H.validate();
  return H;
}
}  // namespace

TEST_CASE("hss_operator: apply and applyBatch compute P·H·Q·w", "[core]") {
  const auto dims = GENERATE(std::make_pair(1, 1), std::make_pair(13, 5), std::make_pair(250, 37));
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All);
  CAPTURE(dims.first, dims.second, core::toString(banded));
  const Eigen::MatrixXf B = test::localizedTargets(dims.first, dims.second, 31);
  const core::HssMatrix H = permutedHss(B, banded, 7);
  const auto op = core::makeHssOperator(H);
  REQUIRE(op->nRows() == B.rows());
  REQUIRE(op->nCols() == B.cols());
  REQUIRE(op->storageBytes() == H.storageBytes());
  const Eigen::MatrixXf M = core::hssToDenseOriginal(H);
  REQUIRE(test::relErr(M, B) < 1e-3);
  const Eigen::MatrixXf W = test::randomMatrix(dims.second, 5, 99);
  Eigen::VectorXf d(B.rows());
  op->apply(W.col(0).data(), d.data());
  REQUIRE((M * W.col(0)).norm() > 0);
  REQUIRE(test::relErr(d, M * W.col(0)) < 1e-5);
  Eigen::MatrixXf D = Eigen::MatrixXf::Constant(B.rows(), 5, -7.0f);
  op->applyBatch(W.data(), 5, D.data());
  REQUIRE(test::relErr(D, M * W) < 1e-5);
  op->applyBatch(W.data(), 0, D.data());
  REQUIRE_THROWS_WITH(op->applyBatch(W.data(), -2, D.data()), Catch::Contains("k") && Catch::Contains("-2"));
}

TEST_CASE("hss_operator: vertexRows match the rows of P·H·Q", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(180, 29, 41);
  const core::HssMatrix H = permutedHss(B, core::BandedMode::All, 3);
  const auto op = core::makeHssOperator(H);
  const Eigen::MatrixXf M = core::hssToDenseOriginal(H);
  const std::vector<int> verts = {0, 179, 42, 42, 100};
  const Eigen::MatrixXf R = op->vertexRows(verts);
  REQUIRE(R.rows() == 15);
  REQUIRE(R.cols() == 29);
  for (std::size_t i = 0; i < verts.size(); ++i) {
    const Eigen::MatrixXf ref = M.middleRows(3 * verts[i], 3);
    REQUIRE((R.middleRows(3 * static_cast<Eigen::Index>(i), 3) - ref).norm() <= 1e-5f * (1.0f + ref.norm()));
  }
  REQUIRE_THROWS_WITH(op->vertexRows({180}), Catch::Contains("vertex index") && Catch::Contains("got 180"));
  REQUIRE_THROWS_WITH(op->vertexRows({-3}), Catch::Contains("got -3"));
}

TEST_CASE("hss_operator: name says whether any basis is banded; concurrent applies agree", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(120, 16, 5);
  core::HssOptions o;
  o.reorder.method = core::ReorderMethod::None;
  o.levels = 3;  // inner nodes below the root, so TransferOnly has bases to band
  const auto dense = core::makeHssOperator(core::buildHss(B, o));
  o.banded = core::BandedMode::TransferOnly;
  const auto banded = core::makeHssOperator(core::buildHss(B, o));
  REQUIRE(dense->name() == "hss");
  REQUIRE(banded->name() == "hss-banded");
  const Eigen::MatrixXf W = test::randomMatrix(16, 8, 1);
  Eigen::MatrixXf ref(B.rows(), 8), par(B.rows(), 8);
  for (int c = 0; c < 8; ++c) dense->apply(W.col(c).data(), ref.col(c).data());
#pragma omp parallel for
  for (int c = 0; c < 8; ++c) dense->apply(W.col(c).data(), par.col(c).data());
  REQUIRE(ref.norm() > 0);
  REQUIRE(test::relErr(par, ref) == 0.0);
  core::HssMatrix broken = core::buildHss(B, o);
  broken.q.pop_back();
  REQUIRE_THROWS_AS(core::makeHssOperator(broken), InvalidInput);
}
