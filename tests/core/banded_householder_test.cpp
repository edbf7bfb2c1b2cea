// banded_householder_test.cpp — U = G C with banded reflectors (core/banded_householder.h): orthonormality, same
// subspace, reconstruction, apply/applyT against the dense G, storage, band structure and edge sizes.
#include <catch2/catch.hpp>
#include <Eigen/QR>
#include <random>
#include <vector>

#include "core/banded_householder.h"
#include "core/error.h"

using namespace fplay;

namespace {

Eigen::MatrixXf randomOrthonormal(int m, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> N(0.0f, 1.0f);
  Eigen::MatrixXf A(m, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) A(i, j) = N(rng);
  Eigen::HouseholderQR<Eigen::MatrixXf> qr(A);
  return qr.householderQ() * Eigen::MatrixXf::Identity(m, n);
}

// Reference G built from explicit dense reflectors H_1···H_n [I_n; 0] (the obviously correct slow path).
Eigen::MatrixXf referenceG(const core::BandedFactor& f) {
  const int m = f.m(), n = f.n(), w = m - n;
  Eigen::MatrixXd G = Eigen::MatrixXd::Identity(m, n);
  for (int i = n - 1; i >= 0; --i) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(m);
    v[i] = 1.0;
    for (int r = 0; r < w; ++r) v[i + 1 + r] = f.v(r, i);
    // G <- H_i G = G - tau_i v_i (v_iᵀ G)
    const Eigen::RowVectorXd vtG = v.transpose() * G;
    G -= static_cast<double>(f.tau[i]) * v * vtG;
  }
  return G.cast<float>();
}

void checkFactor(const Eigen::MatrixXf& U, float tol) {
  const int m = static_cast<int>(U.rows()), n = static_cast<int>(U.cols());
  CAPTURE(m, n);
  const core::BandedFactor f = core::bandedHouseholder(U);
  REQUIRE(f.m() == m);
  REQUIRE(f.n() == n);
  REQUIRE(f.v.rows() == m - n);
  REQUIRE(f.v.cols() == n);
  REQUIRE(f.v.size() == static_cast<Eigen::Index>(n) * (m - n));  // storage n(m-n)
  REQUIRE(f.C.rows() == n);
  REQUIRE(f.C.cols() == n);
  if (n == 0) return;
  const Eigen::MatrixXf G = core::bandedDense(f);
  const Eigen::MatrixXf Gref = referenceG(f);
  REQUIRE(Gref.norm() > 0.0f);
  CHECK((G - Gref).norm() < tol);
  // orthonormal columns
  CHECK((G.transpose() * G - Eigen::MatrixXf::Identity(n, n)).norm() < tol);
  // same subspace
  CHECK((U * U.transpose() - G * G.transpose()).norm() < tol);
  // U = G C
  CHECK((U - G * f.C).norm() < tol * std::max(1.0f, U.norm()));
  // C orthogonal for orthonormal U
  CHECK((f.C.transpose() * f.C - Eigen::MatrixXf::Identity(n, n)).norm() < tol);
  // apply / applyT on random vectors vs the dense G
  std::mt19937 rng(7u + static_cast<unsigned>(m * 31 + n));
  std::normal_distribution<float> N(0.0f, 1.0f);
  Eigen::VectorXf x(n), y(m);
  for (int i = 0; i < n; ++i) x[i] = N(rng);
  for (int i = 0; i < m; ++i) y[i] = N(rng);
  Eigen::VectorXf Gx(m), Gty(n);
  core::bandedApply(m, n, f.v.data(), f.tau.data(), x.data(), Gx.data());
  CHECK((Gx - Gref * x).norm() < tol * x.norm());
  core::bandedApplyT(m, n, f.v.data(), f.tau.data(), y.data(), Gty.data());
  CHECK((Gty - Gref.transpose() * y).norm() < tol * y.norm());
  // explicit work buffer, aliasing y
  Eigen::VectorXf ycopy = y, Gty2(n);
  core::bandedApplyT(m, n, f.v.data(), f.tau.data(), ycopy.data(), Gty2.data(), ycopy.data());
  CHECK((Gty2 - Gty).norm() <= 1e-6f * std::max(1.0f, Gty.norm()));
  // Eigen wrappers, several columns
  const Eigen::MatrixXf X = Eigen::MatrixXf::Random(n, 3), Y = Eigen::MatrixXf::Random(m, 3);
  CHECK((core::bandedApply(f, X) - Gref * X).norm() < tol * X.norm());
  CHECK((core::bandedApplyT(f, Y) - Gref.transpose() * Y).norm() < tol * Y.norm());
}

}  // namespace

TEST_CASE("banded_householder: random orthonormal bases of many shapes", "[core]") {
  const auto shape = GENERATE(std::make_pair(1, 1), std::make_pair(2, 1), std::make_pair(5, 1), std::make_pair(5, 4),
                              std::make_pair(6, 6), std::make_pair(17, 5), std::make_pair(40, 13),
                              std::make_pair(64, 63), std::make_pair(96, 32), std::make_pair(200, 20),
                              std::make_pair(129, 64));
  checkFactor(randomOrthonormal(shape.first, shape.second, 100u + static_cast<unsigned>(shape.first)), 2e-5f);
}

TEST_CASE("banded_householder: m == n gives G = I and no stored tails", "[core]") {
  const Eigen::MatrixXf U = randomOrthonormal(8, 8, 3);
  const core::BandedFactor f = core::bandedHouseholder(U);
  REQUIRE(f.v.size() == 0);
  REQUIRE(f.tau.size() == 8);
  CHECK(f.tau.cwiseAbs().maxCoeff() == 0.0f);
  CHECK((core::bandedDense(f) - Eigen::MatrixXf::Identity(8, 8)).norm() == 0.0f);
  CHECK((f.C - U).norm() < 1e-6f);
  checkFactor(U, 2e-5f);
}

TEST_CASE("banded_householder: n == 0 and non-orthonormal full-rank input", "[core]") {
  const core::BandedFactor f0 = core::bandedHouseholder(Eigen::MatrixXf(7, 0));
  REQUIRE(f0.n() == 0);
  REQUIRE(f0.m() == 7);
  REQUIRE(f0.C.size() == 0);
  Eigen::VectorXf y = Eigen::VectorXf::Ones(7);
  core::bandedApply(7, 0, f0.v.data(), f0.tau.data(), nullptr, y.data());
  CHECK(y.norm() == 0.0f);  // G x for an empty x is the zero vector

  // A full-rank but non-orthonormal U: span and U = G C still hold.
  Eigen::MatrixXf U = randomOrthonormal(30, 6, 11) * (Eigen::MatrixXf::Random(6, 6) + 3.0f * Eigen::MatrixXf::Identity(6, 6));
  const core::BandedFactor f = core::bandedHouseholder(U);
  const Eigen::MatrixXf G = core::bandedDense(f);
  CHECK((U - G * f.C).norm() < 1e-5f * U.norm());
  CHECK((G.transpose() * G - Eigen::MatrixXf::Identity(6, 6)).norm() < 2e-5f);
}

TEST_CASE("banded_householder: reflectors are banded (columns of G vanish below row i+m-n)", "[core]") {
  const int m = 50, n = 12;
  const core::BandedFactor f = core::bandedHouseholder(randomOrthonormal(m, n, 5));
  const Eigen::MatrixXf G = core::bandedDense(f);
  // G = H_1..H_n [I;0]: column j of G is H_1..H_{j+1} e_j, supported on rows 0 .. j+m-n.
  for (int j = 0; j < n; ++j)
    for (int r = j + m - n + 1; r < m; ++r) CHECK(G(r, j) == 0.0f);
  // Signed identity on a permutation-like basis: U = the last n columns of I_m (already banded at the bottom).
  Eigen::MatrixXf E = Eigen::MatrixXf::Zero(m, n);
  for (int j = 0; j < n; ++j) E(m - n + j, j) = 1.0f;
  checkFactor(E, 1e-5f);
  // Rank-deficient top block: U = the first n columns of I_m.
  Eigen::MatrixXf F = Eigen::MatrixXf::Identity(m, n);
  checkFactor(F, 1e-5f);
}

TEST_CASE("banded_householder: arena round trip through HssMatrix", "[core]") {
  const int m = 33, n = 9;
  const core::BandedFactor f = core::bandedHouseholder(randomOrthonormal(m, n, 9));
  core::HssMatrix H;
  H.append(Eigen::MatrixXf::Ones(2, 2));  // something before, so offsets are nonzero
  const core::BandedBlock b = core::appendBanded(H, f);
  REQUIRE(b.m == m);
  REQUIRE(b.n == n);
  REQUIRE(b.v.size() == static_cast<std::size_t>(n * (m - n)));
  REQUIRE(b.tau.size() == static_cast<std::size_t>(n));
  CHECK((core::bandedDense(H, b) - core::bandedDense(f)).norm() == 0.0f);
  Eigen::VectorXf y = Eigen::VectorXf::Random(m), x(n), work(m);
  core::bandedApplyT(H, b, y.data(), x.data(), work.data());
  CHECK((x - core::bandedDense(f).transpose() * y).norm() < 1e-5f);
}

TEST_CASE("banded_householder: rejects bad input", "[core]") {
  REQUIRE_THROWS_WITH(core::bandedHouseholder(Eigen::MatrixXf::Zero(3, 5)),
                      Catch::Contains("expected m >= n") && Catch::Contains("3x5"));
  Eigen::MatrixXf U = randomOrthonormal(6, 2, 1);
  U(4, 1) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_WITH(core::bandedHouseholder(U), Catch::Contains("expected finite") && Catch::Contains("(4, 1)"));
  const core::BandedFactor f = core::bandedHouseholder(randomOrthonormal(6, 2, 1));
  REQUIRE_THROWS_WITH(core::bandedApply(f, Eigen::MatrixXf::Zero(3, 1)), Catch::Contains("X: expected 2 rows, got 3"));
  REQUIRE_THROWS_WITH(core::bandedApplyT(f, Eigen::MatrixXf::Zero(2, 1)), Catch::Contains("Y: expected 6 rows, got 2"));
}
