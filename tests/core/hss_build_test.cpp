// hss_build_test.cpp — buildHss (core/hss_build.h): exactness at τ = 0, the documented error bound (docs/hss.md),
// tree structure, banded modes and input validation.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/hss_build.h"
#include "core/hss_to_dense.h"
#include "core/progress.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {
core::HssOptions plainOptions(float tau, core::BandedMode banded = core::BandedMode::None, int levels = -1) {
  core::HssOptions o;
  o.tau = tau;
  o.levels = levels;
  o.banded = banded;
  o.reorder.method = core::ReorderMethod::None;
  return o;
}
}  // namespace

TEST_CASE("hss_build: tau = 0 reproduces B to float precision", "[core]") {
  const auto dims = GENERATE(std::make_pair(1, 1), std::make_pair(1, 5), std::make_pair(7, 1), std::make_pair(7, 3),
                             std::make_pair(33, 17), std::make_pair(64, 40));
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly);
  CAPTURE(dims.first, dims.second, core::toString(banded));
  const Eigen::MatrixXf B = test::localizedTargets(dims.first, dims.second, 11) + 0.01f * test::randomMatrix(3 * dims.first, dims.second, 12);
  REQUIRE(B.norm() > 0);
  core::HssBuildTimings tm;
  const core::HssMatrix H = core::buildHss(B, plainOptions(0.0f, banded), {}, &tm);
  REQUIRE_NOTHROW(H.validate());
  REQUIRE(H.nRows == B.rows());
  REQUIRE(H.nCols == B.cols());
  REQUIRE(test::relErr(core::hssToDenseOriginal(H), B) < 2e-6);
  REQUIRE(tm.discardedFrobenius <= 1e-6 * tm.normFrobenius);
}

TEST_CASE("hss_build: error falls with tau and stays under the documented bound", "[core]") {
  const int V = GENERATE(96, 150);
  const int T = GENERATE(24, 37);
  const int levels = GENERATE(-1, 2);
  CAPTURE(V, T, levels);
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 5);
  REQUIRE(B.norm() > 0);
  double prev = std::numeric_limits<double>::infinity();
  std::size_t prevBytes = 0;
  for (float tau : {1e-1f, 1e-2f, 1e-3f, 1e-4f, 0.0f}) {
    CAPTURE(tau);
    core::HssBuildTimings tm;
    const core::HssMatrix H = core::buildHss(B, plainOptions(tau, core::BandedMode::None, levels), {}, &tm);
    REQUIRE_NOTHROW(H.validate());
    const double err = test::relErr(core::hssToDenseOriginal(H), B);
    const int L = H.nLevels() - 1;
    const double tauEff = std::max(static_cast<double>(tau), 1.0 / 8388608.0);
    const double floatSlack = 2e-6;
    CAPTURE(err, tm.discardedFrobenius / tm.normFrobenius, tm.maxDropped, L);
    // a-posteriori bound: ‖B − PHQ‖_F <= sqrt(Σ dropped σ²)
    REQUIRE(err <= tm.discardedFrobenius / tm.normFrobenius + floatSlack);
    // a-priori bound: <= τ sqrt(2 L d_max) ‖B‖_F
    REQUIRE(tm.discardedFrobenius <= tauEff * std::sqrt(2.0 * L * tm.maxDropped) * tm.normFrobenius * (1 + 1e-9) + 1e-30);
    REQUIRE(err <= prev * 1.05 + floatSlack);  // non-increasing (up to rounding)
    if (prevBytes) REQUIRE(H.storageBytes() >= prevBytes);  // smaller τ never keeps fewer singular values
    prev = err;
    prevBytes = H.storageBytes();
    if (tau == 1e-3f) REQUIRE(err < 1e-2);
  }
  REQUIRE(prev < 2e-6);
}

TEST_CASE("hss_build: tree splits whole vertices by splitPoint and the leaves partition B", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(45, 13, 3);
  const core::HssMatrix H = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::None, 3));
  REQUIRE(H.nLevels() == 4);
  REQUIRE(H.levels[3].size() == 8);
  int rows = 0, cols = 0;
  for (int id : H.levels[3]) {
    const core::HssNode& n = H.node(id);
    REQUIRE(n.isLeaf());
    REQUIRE(n.row0 == rows);
    REQUIRE(n.col0 == cols);
    REQUIRE(n.nRows % 3 == 0);
    REQUIRE(n.nRows > 0);
    REQUIRE(n.nCols > 0);
    rows += n.nRows;
    cols += n.nCols;
  }
  REQUIRE(rows == B.rows());
  REQUIRE(cols == B.cols());
  const core::HssNode& root = H.root();
  REQUIRE(H.node(root.child[0]).nRows == 3 * core::splitPoint(45));
  REQUIRE(H.node(root.child[0]).nCols == core::splitPoint(13));
  // bases are orthonormal
  for (std::size_t k = 1; k < H.nodes.size(); ++k) {
    const Eigen::MatrixXf U = core::hssFullBasis(H, static_cast<int>(k), core::Basis::U);
    const Eigen::MatrixXf V = core::hssFullBasis(H, static_cast<int>(k), core::Basis::V);
    CAPTURE(k);
    REQUIRE((U.transpose() * U - Eigen::MatrixXf::Identity(U.cols(), U.cols())).norm() < 1e-4);
    REQUIRE((V.transpose() * V - Eigen::MatrixXf::Identity(V.cols(), V.cols())).norm() < 1e-4);
  }
}

TEST_CASE("hss_build: banded modes keep the product and trade storage", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(200, 48, 21);
  // one tree for all three (the default depth differs per mode), so the products must agree
  const core::HssMatrix Hd = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::None, 3));
  const core::HssMatrix Ha = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::All, 3));
  const core::HssMatrix Ht = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::TransferOnly, 3));
  REQUIRE_NOTHROW(Ha.validate());
  REQUIRE_NOTHROW(Ht.validate());
  const Eigen::MatrixXf D = core::hssToDense(Hd);
  REQUIRE(D.norm() > 0);
  REQUIRE(test::relErr(core::hssToDense(Ha), D) < 1e-5);
  REQUIRE(test::relErr(core::hssToDense(Ht), D) < 1e-5);
  REQUIRE(Ha.storageBytes() < Ht.storageBytes());
  REQUIRE(Ht.storageBytes() < Hd.storageBytes());
  bool leafBanded = false, innerBanded = false, leafBandedT = false;
  for (const core::HssNode& n : Ha.nodes) (n.isLeaf() ? leafBanded : innerBanded) |= n.uBanded || n.vBanded;
  for (const core::HssNode& n : Ht.nodes) if (n.isLeaf()) leafBandedT |= n.uBanded || n.vBanded;
  REQUIRE(leafBanded);
  REQUIRE(innerBanded);
  REQUIRE_FALSE(leafBandedT);
}

TEST_CASE("hss_build: trees deeper than log2(T) give leaves without columns and stay exact", "[core]") {
  // 2^5 = 32 leaves over 5 columns: 27 leaves hold rows only (D_k is |r_k| x 0, V_k is 0 x 0)
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly);
  CAPTURE(core::toString(banded));
  const Eigen::MatrixXf B = test::localizedTargets(200, 5, 8) + 0.01f * test::randomMatrix(600, 5, 9);
  const core::HssMatrix H0 = core::buildHss(B, plainOptions(0.0f, banded, 5));
  REQUIRE_NOTHROW(H0.validate());
  REQUIRE(H0.nLevels() == 6);
  int emptyLeaves = 0, cols = 0;
  for (int id : H0.levels[5]) {
    const core::HssNode& n = H0.node(id);
    REQUIRE(n.isLeaf());
    REQUIRE(n.nRows > 0);
    emptyLeaves += n.nCols == 0;
    cols += n.nCols;
  }
  REQUIRE(cols == 5);
  REQUIRE(emptyLeaves == 27);
  REQUIRE(test::relErr(core::hssToDenseOriginal(H0), B) < 2e-6);
  // and with truncation the a-posteriori bound of docs/hss.md still holds, with KL reordering too
  core::HssOptions o = plainOptions(1e-2f, banded, 5);
  o.reorder.method = core::ReorderMethod::KernighanLin;
  core::HssBuildTimings tm;
  const core::HssMatrix H = core::buildHss(B, o, {}, &tm);
  REQUIRE_NOTHROW(H.validate());
  const double err = test::relErr(core::hssToDenseOriginal(H), B);
  CAPTURE(err, tm.discardedFrobenius / tm.normFrobenius);
  REQUIRE(err <= tm.discardedFrobenius / tm.normFrobenius + 2e-6);
  REQUIRE(err < 5e-2);
}

TEST_CASE("hss_build: hssLevels and the banded mode names", "[core]") {
  REQUIRE(core::hssLevels(1, 1) == 0);
  REQUIRE(core::hssLevels(1000, 1) == 0);
  REQUIRE(core::hssLevels(2, 2) == 1);
  REQUIRE(core::hssLevels(40, 1000) == 1);
  REQUIRE(core::hssLevels(100000, 720) == 8);                            // floor(log2(100000 / 256))
  REQUIRE(core::hssLevels(100000, 720, core::BandedMode::All) == 12);   // floor(log2(100000 / 16))
  REQUIRE(core::hssLevels(100000, 720, core::BandedMode::TransferOnly) == 8);
  for (auto m : {core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly})
    for (int V : {50, 600, 26719, 42000}) {
      const int L = core::hssLevels(V, 57, m), leaf = core::hssLeafVertices(m);
      CAPTURE(core::toString(m), V, L);
      REQUIRE(L >= 1);
      REQUIRE((1 << L) <= V);
      if (V >= 2 * leaf) {
        REQUIRE((V >> L) >= leaf);        // leaves keep about leafVertices vertices ...
        REQUIRE((V >> (L + 1)) < leaf);   // ... and one level more would halve that
      }
    }
  for (auto m : {core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly})
    REQUIRE(core::parseBandedMode(core::toString(m)) == m);
  REQUIRE_THROWS_WITH(core::parseBandedMode("sometimes"), Catch::Contains("none, all, transfer") && Catch::Contains("sometimes"));
}

TEST_CASE("hss_build: invalid input throws InvalidInput naming the problem", "[core]") {
  Eigen::MatrixXf B = test::localizedTargets(10, 6, 1);
  B(4, 2) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_AS(core::buildHss(B, plainOptions(1e-3f)), InvalidInput);
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(1e-3f)), Catch::Contains("finite") && Catch::Contains("row 4") && Catch::Contains("column 2"));
  B(4, 2) = std::numeric_limits<float>::infinity();
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(1e-3f)), Catch::Contains("finite") && Catch::Contains("inf"));
  B(4, 2) = 0.0f;
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(-1e-3f)), Catch::Contains("tau") && Catch::Contains(">= 0"));
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(std::numeric_limits<float>::quiet_NaN())), Catch::Contains("tau"));
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(1e-3f, core::BandedMode::None, 4)), Catch::Contains("levels") && Catch::Contains("got 4"));
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(1e-3f, core::BandedMode::None, -2)), Catch::Contains("levels"));
  REQUIRE_THROWS_WITH(core::buildHss(Eigen::MatrixXf::Zero(7, 3), plainOptions(1e-3f)), Catch::Contains("3V rows") && Catch::Contains("7"));
  REQUIRE_THROWS_WITH(core::buildHss(Eigen::MatrixXf::Zero(6, 0), plainOptions(1e-3f)), Catch::Contains("T >= 1"));
}

TEST_CASE("hss_build: zero and rank-deficient blocks give empty bases, still exact", "[core]") {
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(3 * 16, 8);
  B.block(0, 0, 24, 4).setConstant(1.0f);  // block-diagonal: every off-diagonal block at level 1 is zero
  B.block(24, 4, 24, 4) = test::randomMatrix(24, 4, 9);
  core::HssBuildTimings tm;
  const core::HssMatrix H = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::All, 1), {}, &tm);
  REQUIRE_NOTHROW(H.validate());
  REQUIRE(H.nodes[1].ku() == 0);
  REQUIRE(H.nodes[2].kv() == 0);
  REQUIRE(test::relErr(core::hssToDenseOriginal(H), B) < 1e-6);
  const core::HssMatrix Z = core::buildHss(Eigen::MatrixXf::Zero(30, 7), plainOptions(1e-3f));
  REQUIRE(core::hssToDenseOriginal(Z).norm() == 0.0f);
  REQUIRE_NOTHROW(Z.validate());
}

TEST_CASE("hss_build: deterministic and reports progress and timings", "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(80, 20, 4);
  int calls = 0, hssCalls = 0;
  double last = -1, lastHss = -1;
  bool monotone = true;
  core::HssBuildTimings tm;
  const core::HssMatrix H1 = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::All), [&](const std::string& s, double f) {
    ++calls;
    REQUIRE((s == "hss" || s == "banded"));
    REQUIRE(f >= 0.0);
    REQUIRE(f <= 1.0);
    if (s == "hss") {
      ++hssCalls;
      monotone = monotone && f >= lastHss;
      lastHss = f;
    }
    last = f;
  }, &tm);
  // the HSS pass reports after every node of a level (U and V sides), not once per level
  REQUIRE(hssCalls >= 2 * static_cast<int>(H1.levels.back().size()));
  REQUIRE(monotone);
  const core::HssMatrix H2 = core::buildHss(B, plainOptions(1e-3f, core::BandedMode::All));
  REQUIRE(calls > 2);
  REQUIRE(last == 1.0);
  REQUIRE(tm.hssSeconds >= 0);
  REQUIRE(tm.normFrobenius == Approx(B.cast<double>().norm()));
  REQUIRE(H1.arenaFloats() == H2.arenaFloats());
  REQUIRE(std::equal(H1.arena(), H1.arena() + H1.arenaFloats(), H2.arena()));
}

TEST_CASE("hss_build: levelStats accounts for every stored float, level by level", "[core]") {
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All);
  const Eigen::MatrixXf B = test::localizedTargets(200, 5, 8);
  const core::HssMatrix H = core::buildHss(B, plainOptions(1e-3f, banded, 5));  // 27 leaves without columns
  const std::vector<core::HssLevelStats> st = core::levelStats(H);
  REQUIRE(st.size() == 6);
  std::size_t floats = 0;
  int banded_ = 0;
  for (int l = 0; l < 6; ++l) {
    CAPTURE(l);
    REQUIRE(st[static_cast<std::size_t>(l)].level == l);
    REQUIRE(st[static_cast<std::size_t>(l)].nodes == (1 << l));
    floats += st[static_cast<std::size_t>(l)].floats();
    banded_ += st[static_cast<std::size_t>(l)].bandedBases;
  }
  REQUIRE(st[5].leaves == 32);
  REQUIRE(st[5].emptyLeaves == 27);
  REQUIRE(st[0].leaves == 0);
  REQUIRE(st[0].avgKu == 0.0);
  REQUIRE(st[5].avgKu > 0.0);
  std::size_t d = 0;
  for (int id : H.levels[5]) d += static_cast<std::size_t>(H.node(id).nRows) *
                                  static_cast<std::size_t>(H.node(id).nCols);
  REQUIRE(st[5].dFloats == d);
  REQUIRE(st[4].dFloats == 0);  // D only at the leaves
  REQUIRE(floats * sizeof(float) + (H.p.size() + H.q.size()) * sizeof(std::int32_t) == H.storageBytes());
  REQUIRE((banded_ > 0) == (banded == core::BandedMode::All));
}

namespace {
bool sameHss(const core::HssMatrix& a, const core::HssMatrix& b) {
  if (a.p != b.p || a.q != b.q || a.nodes.size() != b.nodes.size() || a.levels != b.levels) return false;
  if (a.arenaFloats() != b.arenaFloats() || !std::equal(a.arena(), a.arena() + a.arenaFloats(), b.arena())) return false;
  for (std::size_t k = 0; k < a.nodes.size(); ++k) {
    const core::HssNode &x = a.nodes[k], &y = b.nodes[k];
    if (x.row0 != y.row0 || x.nRows != y.nRows || x.col0 != y.col0 || x.nCols != y.nCols || x.ku() != y.ku() ||
        x.kv() != y.kv() || x.uBanded != y.uBanded || x.vBanded != y.vBanded || x.D.offset != y.D.offset)
      return false;
  }
  return true;
}
}  // namespace

TEST_CASE("hss_build: a cancelled build throws Cancelled at the next safe point; an uncancelled token changes nothing",
          "[core]") {
  const Eigen::MatrixXf B = test::localizedTargets(300, 40, 6);
  core::HssOptions o = plainOptions(1e-3f, core::BandedMode::All, 4);
  o.reorder.method = core::ReorderMethod::KernighanLin;

  core::CancelToken before;
  before.cancel();
  REQUIRE_THROWS_WITH(core::buildHss(B, o, {}, nullptr, &before), Catch::Contains("cancelled during reorder"));
  REQUIRE_THROWS_WITH(core::buildHss(B, plainOptions(1e-3f), {}, nullptr, &before), Catch::Contains("cancelled during hss"));

  // cancelled from a progress report: the build stops before its next report (no level runs after the token is set)
  for (const std::string stage : {"hss", "banded"}) {
    CAPTURE(stage);
    core::CancelToken token;
    int after = 0;
    const auto cancelAt = [&](const std::string& s, double f) {
      if (token.cancelled()) ++after;
      if (s == stage && f == 0.0) token.cancel();
    };
    REQUIRE_THROWS_WITH(core::buildHss(B, o, cancelAt, nullptr, &token), Catch::Contains("cancelled during " + stage));
    CHECK(token.cancelled());
    CHECK(after == 0);
  }

  core::CancelToken idle;
  const core::HssMatrix a = core::buildHss(B, o, {}, nullptr, &idle), b = core::buildHss(B, o);
  REQUIRE(a.arenaFloats() > 0);
  CHECK(sameHss(a, b));
}
