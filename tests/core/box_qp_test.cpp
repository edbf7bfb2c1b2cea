// box_qp_test.cpp — core/box_qp.h: the unconstrained optimum when it is feasible; the KKT conditions (a stationary
// free set, multipliers of the right sign) on random problems with active bounds, against a projected-gradient
// reference; fixed variables; errors.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <random>

#include "core/box_qp.h"
#include "core/error.h"

using namespace fplay;

namespace {
double qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& d) { return 0.5 * d.dot(H * d) + g.dot(d); }

/// Reference: projected gradient descent with step 1/‖H‖, many iterations.
Eigen::VectorXd projectedGradient(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                                  const Eigen::VectorXd& hi) {
  const double L = H.operatorNorm();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(g.size());
  for (int it = 0; it < 200000; ++it) d = (d - (H * d + g) / L).cwiseMax(lo).cwiseMin(hi);
  return d;
}
}  // namespace

TEST_CASE("box_qp: unconstrained optimum, KKT on random problems, fixed variables", "[core]") {
  const int n = GENERATE(1, 2, 7, 30);
  CAPTURE(n);
  std::mt19937 rng(static_cast<unsigned>(n));
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd A(n + 3, n);
  for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = N(rng);
  const Eigen::MatrixXd H = A.transpose() * A + 0.1 * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g(n);
  for (int i = 0; i < n; ++i) g[i] = 3.0 * N(rng);
  // Wide bounds: the unconstrained minimizer −H⁻¹g.
  const Eigen::VectorXd free = -H.ldlt().solve(g);
  const Eigen::VectorXd wide = Eigen::VectorXd::Constant(n, 1e6);
  REQUIRE((core::boxQp(H, g, -wide, wide) - free).norm() < 1e-9 * (1.0 + free.norm()));
  // Tight bounds: some active; KKT and agreement with the reference.
  const Eigen::VectorXd lo = -0.2 * Eigen::VectorXd::Ones(n), hi = 0.3 * Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd d = core::boxQp(H, g, lo, hi);
  const Eigen::VectorXd grad = H * d + g;
  int active = 0;
  for (int i = 0; i < n; ++i) {
    CAPTURE(i);
    REQUIRE(d[i] >= lo[i]);
    REQUIRE(d[i] <= hi[i]);
    if (d[i] == lo[i]) {
      REQUIRE(grad[i] >= -1e-9);
      ++active;
    } else if (d[i] == hi[i]) {
      REQUIRE(grad[i] <= 1e-9);
      ++active;
    } else {
      REQUIRE(std::abs(grad[i]) < 1e-9);
    }
  }
  if (n >= 7) REQUIRE(active > 0);
  const Eigen::VectorXd ref = projectedGradient(H, g, lo, hi);
  REQUIRE(qp(H, g, d) <= qp(H, g, ref) + 1e-9);
  REQUIRE((d - ref).norm() < 1e-5);
  // A fixed variable (lo == hi == 0) stays at 0.
  Eigen::VectorXd lo0 = lo, hi0 = hi;
  lo0[0] = hi0[0] = 0.0;
  REQUIRE(core::boxQp(H, g, lo0, hi0)[0] == 0.0);
}

TEST_CASE("box_qp: bad input", "[core]") {
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  REQUIRE_THROWS_WITH(core::boxQp(H, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)),
                      Catch::Contains("expected H 3 x 3"));
  REQUIRE_THROWS_WITH(core::boxQp(H, Eigen::VectorXd::Zero(2), Eigen::Vector2d(0.1, 0), Eigen::Vector2d(1, 1)),
                      Catch::Contains("bounds of 0: expected lo <= 0 <= hi, got [0.1, 1]"));
}
