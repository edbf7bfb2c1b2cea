// baseline_tuning_test.cpp — every tunable baseline reaches its target relative error within 2% (or, for the
// rank-quantized PCA forms, is the finest step at or below it), on a small rig with a wide spread of block sizes.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/baseline_tuning.h"
#include "core/error.h"
#include "core/operator_registry.h"
#include "core/pca_operators.h"
#include "core/report.h"
#include "matrix_rig.h"

using namespace fplay;

namespace {

/// 3V x T with block magnitudes spread over four decades (so threshold dropping has fine steps) and a decaying
/// spectrum (so PCA has something to truncate).
core::Rig spreadRig(int nv, int T) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Eigen::MatrixXf L = Eigen::MatrixXf::Random(3 * nv, 4), R = Eigen::MatrixXf::Random(4, T);
  Eigen::MatrixXf B = L * R;
  for (int v = 0; v < nv; ++v)
    for (int j = 0; j < T; ++j) B.block<3, 1>(3 * v, j) *= std::pow(10.0f, -4.0f * u(rng));
  B += 1e-3f * Eigen::MatrixXf::Random(3 * nv, T);
  return test::matrixRig(B, "spread");
}

}  // namespace

TEST_CASE("baseline_tuning: thresholded vertex blocks hit the target within 2%", "[core]") {
  const core::Rig rig = spreadRig(3000, 10);
  for (core::Representation r : {core::Representation::VBlock, core::Representation::VBlockFp16})
    for (double t : {3e-3, 1e-2, 5e-2}) {
      INFO(core::representationName(r) << " target " << t);
      const core::TunedBaseline b = core::tuneToRelativeError(r, rig, t);
      REQUIRE(b.op);
      REQUIRE(b.met);
      REQUIRE(b.relativeError == Approx(t).epsilon(0.02));
      // The measured error is the operator's own, by the independent report path too.
      REQUIRE(core::compareToDense(rig, *b.op).relativeError == Approx(b.relativeError).epsilon(1e-3));
      // Storage shrinks with the threshold: tuned is smaller than the exact form.
      REQUIRE(b.op->storageBytes() < core::makeOperator(r, rig)->storageBytes());
    }
}

TEST_CASE("baseline_tuning: PCA forms reach the target or the finest rank step at or below it", "[core]") {
  const core::Rig rig = spreadRig(1500, 12);
  const double t = 2e-2;
  const core::TunedBaseline p = core::tuneToRelativeError(core::Representation::Pca, rig, t);
  REQUIRE(p.relativeError <= t * 1.02);
  const int k = core::pcaRank(*p.op);
  REQUIRE(k >= 1);
  // One component fewer misses the target: k is the least rank, whether or not it lands within 2%.
  const core::PcaFactor f = core::truncatedPca(rig.B, 0.0f);
  const Eigen::MatrixXf Bk = f.U.leftCols(k - 1) * f.C.topRows(k - 1);
  const double fewer = (rig.B - Bk).norm() / rig.B.norm();
  REQUIRE(fewer > t);
  REQUIRE(p.met == (std::fabs(p.relativeError - t) <= 0.02 * t));
  REQUIRE(p.quantized == !p.met);

  const core::TunedBaseline l = core::tuneToRelativeError(core::Representation::LocalPca, rig, t);
  REQUIRE(l.relativeError <= t * 1.02);
  REQUIRE(l.parameter >= t);  // per-region τ is at least the overall target
  REQUIRE(l.met == (std::fabs(l.relativeError - t) <= 0.02 * t));
}

TEST_CASE("baseline_tuning: fp16 below its rounding error is reported unmet, bad input is rejected", "[core]") {
  const core::Rig rig = spreadRig(500, 6);
  const core::TunedBaseline b = core::tuneToRelativeError(core::Representation::VBlockFp16, rig, 1e-7);
  REQUIRE_FALSE(b.met);
  REQUIRE(b.parameter == 0.0);
  REQUIRE(b.relativeError > 1e-7);
  REQUIRE_THROWS_AS(core::tuneToRelativeError(core::Representation::Dense, rig, 1e-2), InvalidInput);
  REQUIRE_THROWS_AS(core::tuneToRelativeError(core::Representation::VBlock, rig, 0.0), InvalidInput);
  REQUIRE_THROWS_AS(core::tuneToRelativeError(core::Representation::VBlock, rig, 1e-2, 0.0), InvalidInput);
  core::Rig zero = rig;
  zero.B.setZero();
  REQUIRE_THROWS_AS(core::tuneToRelativeError(core::Representation::VBlock, zero, 1e-2), InvalidInput);
}
