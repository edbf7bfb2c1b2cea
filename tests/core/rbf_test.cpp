// rbf_test.cpp — core/rbf.h: the biharmonic RBF interpolates its centres (in 3D, on a plane, on a curve, one
// point), reproduces linear functions exactly (the polynomial part), and rejects bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/rbf.h"

using namespace fplay;

namespace {
Eigen::MatrixX3d randomPoints(int K, unsigned seed, int dims) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX3d P(K, 3);
  for (int i = 0; i < K; ++i) {
    if (dims == 1) {  // an arc in the xy plane
      const double a = u(rng);
      P.row(i) << std::cos(a), std::sin(a), 0.0;
    } else {
      P.row(i) << u(rng), u(rng), dims == 3 ? u(rng) : 0.25;
    }
  }
  return P;
}
}  // namespace

TEST_CASE("rbf: interpolates its centres and reproduces linear functions", "[core]") {
  for (int dims : {3, 2, 1}) {
    CAPTURE(dims);
    const Eigen::MatrixX3d P = randomPoints(40, 3 + static_cast<unsigned>(dims), dims);
    Eigen::MatrixXd Y(40, 2);
    for (int i = 0; i < 40; ++i) Y.row(i) << std::sin(3 * P(i, 0)) + P(i, 1) * P(i, 1), 2 * P(i, 0) - P(i, 1) + 0.5;
    const core::BiharmonicRbf rbf(P, Y);
    REQUIRE(rbf.polynomialDimensions() == (dims == 1 ? 2 : dims));  // an arc spans a plane
    for (int i = 0; i < 40; ++i) REQUIRE((rbf.evaluate(P.row(i).transpose()) - Y.row(i).transpose()).norm() < 1e-9);
    // Output 1 is linear: reproduced everywhere on the samples' span, not only at the centres.
    const Eigen::Vector3d q(0.3, -0.2, dims == 3 ? 0.1 : 0.25);
    if (dims != 1) REQUIRE(rbf.evaluate(q)[1] == Approx(2 * q[0] - q[1] + 0.5).margin(1e-9));
  }
  Eigen::MatrixX3d one(1, 3);
  one << 1, 2, 3;
  const core::BiharmonicRbf c(one, Eigen::MatrixXd::Constant(1, 1, 4.0));
  REQUIRE(c.evaluate(Eigen::Vector3d(5, 5, 5))[0] == Approx(4.0));
}

TEST_CASE("rbf: bad input", "[core]") {
  Eigen::MatrixX3d P(2, 3);
  P << 0, 0, 0, 0, 0, 0;
  REQUIRE_THROWS_WITH(core::BiharmonicRbf(P, Eigen::MatrixXd::Zero(2, 1)), Catch::Contains("expected distinct points"));
  REQUIRE_THROWS_WITH(core::BiharmonicRbf(P, Eigen::MatrixXd::Zero(3, 1)), Catch::Contains("expected 2 rows"));
  REQUIRE_THROWS_WITH(core::BiharmonicRbf(Eigen::MatrixX3d(0, 3), Eigen::MatrixXd(0, 1)), Catch::Contains("expected >= 1 rows"));
  P(1, 0) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(core::BiharmonicRbf(P, Eigen::MatrixXd::Zero(2, 1)), Catch::Contains("centre 1: expected finite"));
  REQUIRE_THROWS_WITH(core::BiharmonicRbf().evaluate(Eigen::Vector3d::Zero()), Catch::Contains("empty"));
}
