// gemv_kernels_test.cpp — core/gemv_kernels.h at every level this CPU supports against a double-precision
// reference and against the portable level (within float rounding), and the determinism the thread splits rely on:
// a split of the outputs gives bit-identical results.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/gemv_kernels.h"
#include "core/simd_level.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {
/// max_i |a_i - b_i| / (Σ_j |A_ij x_j| + tiny): the error relative to the magnitude a float sum can resolve.
double relativeToMagnitude(const Eigen::VectorXd& ref, const Eigen::VectorXd& mag, const float* y) {
  double worst = 0;
  for (Eigen::Index i = 0; i < ref.size(); ++i)
    worst = std::max(worst, std::abs(ref[i] - static_cast<double>(y[i])) / (mag[i] + 1e-30));
  return worst;
}
}  // namespace

TEST_CASE("gemv_kernels: every supported level matches the double reference", "[core]") {
  const auto dims = GENERATE(std::make_pair(1, 1), std::make_pair(3, 7), std::make_pair(17, 5), std::make_pair(64, 33),
                             std::make_pair(301, 45), std::make_pair(1000, 130));
  const int pad = GENERATE(0, 5);  // lda = m + pad
  const bool accumulate = GENERATE(false, true);
  const int m = dims.first, n = dims.second, lda = m + pad;
  const Eigen::MatrixXf Afull = test::randomMatrix(lda, n, 3);
  const Eigen::VectorXf xN = test::randomMatrix(n, 1, 4), xT = test::randomMatrix(m, 1, 5);
  const Eigen::VectorXf y0N = test::randomMatrix(m, 1, 6), y0T = test::randomMatrix(n, 1, 7);
  const Eigen::MatrixXd A = Afull.topRows(m).cast<double>();
  const double a = accumulate ? 1.0 : 0.0;
  const Eigen::VectorXd y0Nd = a * y0N.cast<double>(), y0Td = a * y0T.cast<double>();
  const Eigen::VectorXd refN = A * xN.cast<double>() + y0Nd;
  const Eigen::VectorXd refT = A.transpose() * xT.cast<double>() + y0Td;
  const Eigen::VectorXd magN = A.cwiseAbs() * xN.cast<double>().cwiseAbs() + y0Nd.cwiseAbs();
  const Eigen::VectorXd magT = A.cwiseAbs().transpose() * xT.cast<double>().cwiseAbs() + y0Td.cwiseAbs();
  std::vector<float> portableN, portableT;
  for (const core::SimdLevel level : core::supportedSimdLevels()) {
    CAPTURE(m, n, lda, accumulate, core::enumName(core::kSimdLevelNames, level));
    Eigen::VectorXf yN = y0N, yT = y0T;
    core::gemvN(level, m, n, Afull.data(), static_cast<std::size_t>(lda), xN.data(), yN.data(), accumulate);
    core::gemvT(level, m, n, Afull.data(), static_cast<std::size_t>(lda), xT.data(), yT.data(), accumulate);
    CHECK(relativeToMagnitude(refN, magN, yN.data()) < 1e-5);
    CHECK(relativeToMagnitude(refT, magT, yT.data()) < 1e-5);
    if (level == core::SimdLevel::Portable) {
      portableN.assign(yN.data(), yN.data() + m);
      portableT.assign(yT.data(), yT.data() + n);
    } else {  // the same products as the portable path, within float rounding
      for (int i = 0; i < m; ++i) CHECK(std::abs(yN[i] - portableN[i]) <= 1e-5 * (magN[i] + 1e-30));
      for (int j = 0; j < n; ++j) CHECK(std::abs(yT[j] - portableT[j]) <= 1e-5 * (magT[j] + 1e-30));
    }
  }
}

TEST_CASE("gemv_kernels: splitting the outputs gives bit-identical results", "[core]") {
  const int m = 301, n = 45;
  const Eigen::MatrixXf A = test::randomMatrix(m, n, 11);
  const Eigen::VectorXf xN = test::randomMatrix(n, 1, 12), xT = test::randomMatrix(m, 1, 13);
  const int split = GENERATE(1, 8, 13, 16, 200, 300);
  for (const core::SimdLevel level : core::supportedSimdLevels()) {
    CAPTURE(split, core::enumName(core::kSimdLevelNames, level));
    Eigen::VectorXf whole(m), parts(m);
    core::gemvN(level, m, n, A.data(), m, xN.data(), whole.data());
    core::gemvN(level, split, n, A.data(), m, xN.data(), parts.data());
    core::gemvN(level, m - split, n, A.data() + split, m, xN.data(), parts.data() + split);
    for (int i = 0; i < m; ++i) REQUIRE(whole[i] == parts[i]);
    const int cs = split % n;
    Eigen::VectorXf wholeT(n), partsT(n);
    core::gemvT(level, m, n, A.data(), m, xT.data(), wholeT.data());
    core::gemvT(level, m, cs, A.data(), m, xT.data(), partsT.data());
    core::gemvT(level, m, n - cs, A.data() + static_cast<std::size_t>(cs) * m, m, xT.data(), partsT.data() + cs);
    for (int j = 0; j < n; ++j) REQUIRE(wholeT[j] == partsT[j]);
  }
}

TEST_CASE("gemv_kernels: empty dimensions", "[core]") {
  std::vector<float> A(4, 1.0f), x(4, 1.0f), y(4, 7.0f);
  core::gemvN(3, 0, A.data(), 3, x.data(), y.data());  // y = A x with no columns: zero
  CHECK(y[0] == 0.0f);
  CHECK(y[2] == 0.0f);
  CHECK(y[3] == 7.0f);
  y.assign(4, 7.0f);
  core::gemvN(3, 0, A.data(), 3, x.data(), y.data(), true);  // y += nothing
  CHECK(y[0] == 7.0f);
  core::gemvT(0, 2, A.data(), 1, x.data(), y.data());  // y = Aᵀ x with no rows: zero
  CHECK(y[0] == 0.0f);
  CHECK(y[1] == 0.0f);
  CHECK(y[2] == 7.0f);
}

TEST_CASE("simd_level: the level can be chosen among the supported ones only", "[core]") {
  const core::SimdLevel before = core::simdLevel();
  CHECK(core::simdSupported(core::SimdLevel::Portable));
  CHECK(core::supportedSimdLevels().front() == core::SimdLevel::Portable);
  for (const core::SimdLevel level : core::supportedSimdLevels()) {
    core::setSimdLevel(level);
    CHECK(core::simdLevel() == level);
  }
  for (const auto& e : core::kSimdLevelNames)
    if (!core::simdSupported(e.value)) {
      CHECK_THROWS_AS(core::setSimdLevel(e.value), InvalidInput);
      std::vector<float> a(1, 1.0f), y(1);
      CHECK_THROWS_AS(core::gemvN(e.value, 1, 1, a.data(), 1, a.data(), y.data()), InvalidInput);
    }
  core::setSimdLevel(before);
  CHECK(core::simdLevel() == before);
}
