// sparse_operators_test.cpp — CSR / vertex-block / fp16 / active-column operators against a double-precision B·w.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/sparse_operators.h"

using namespace fplay;

namespace {

/// 3V x T with ~`density` of the 3x1 blocks nonzero, magnitudes spread over 1e-4 .. 10 (like mesh-unit deltas).
Eigen::MatrixXf randomBlockSparse(int nv, int T, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), u01(0.0f, 1.0f);
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(3 * nv, T);
  for (int j = 0; j < T; ++j)
    for (int v = 0; v < nv; ++v)
      if (u01(rng) < density) {
        const float mag = std::pow(10.0f, -4.0f + 5.0f * u01(rng));
        for (int c = 0; c < 3; ++c) B(3 * v + c, j) = mag * u(rng);
      }
  return B;
}

Eigen::VectorXd refApply(const Eigen::MatrixXf& B, const Eigen::VectorXf& w) {
  return B.cast<double>() * w.cast<double>();
}

using OpList = std::vector<std::unique_ptr<core::BlendshapeOperator>>;

/// csr, vblock, active-dense (exact ones), then vblock-fp16 when `withFp16`.
OpList operators(const Eigen::MatrixXf& B, bool withFp16) {
  OpList ops;
  ops.push_back(core::makeCsrOperator(B));
  ops.push_back(core::makeVertexBlockOperator(B));
  ops.push_back(core::makeActiveDenseOperator(B));
  if (withFp16) ops.push_back(core::makeVertexBlockFp16Operator(B));
  return ops;
}

}  // namespace

TEST_CASE("sparse_operators: csr, vblock and active-dense match B w to float rounding", "[core]") {
  const int nv = GENERATE(1, 7, 300);
  const int T = GENERATE(1, 5, 33);
  CAPTURE(nv, T);
  const Eigen::MatrixXf B = randomBlockSparse(nv, T, 0.3, 17u + nv * 31 + T);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Eigen::VectorXf w(T);
  for (int j = 0; j < T; ++j) w[j] = (j % 3 == 1) ? 0.0f : u(rng);  // some inactive columns
  const Eigen::VectorXd ref = refApply(B, w);
  const double bound = 1e-6 * (B.cwiseAbs().cast<double>() * w.cwiseAbs().cast<double>()).maxCoeff() + 1e-30;
  for (auto& op : operators(B, false)) {
    CAPTURE(op->name());
    REQUIRE(op->nRows() == 3 * nv);
    REQUIRE(op->nCols() == T);
    Eigen::VectorXf d = Eigen::VectorXf::Constant(3 * nv, 123.0f);
    op->apply(w.data(), d.data());
    REQUIRE((d.cast<double>() - ref).cwiseAbs().maxCoeff() <= bound);
  }
}

TEST_CASE("sparse_operators: fp16 stays within the documented rounding bound", "[core]") {
  const int nv = 200, T = 24;
  const Eigen::MatrixXf B = randomBlockSparse(nv, T, 0.4, 3);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Eigen::VectorXf w(T);
  for (int j = 0; j < T; ++j) w[j] = u(rng);
  REQUIRE(B.norm() > 0);
  auto op = core::makeVertexBlockFp16Operator(B);
  REQUIRE(op->name() == "vblock-fp16");
  Eigen::VectorXf d(3 * nv);
  op->apply(w.data(), d.data());
  const Eigen::VectorXd ref = refApply(B, w);
  Eigen::VectorXd s(T);
  for (int j = 0; j < T; ++j) s[j] = B.col(j).cwiseAbs().maxCoeff();
  // |err_i| <= Σ_j |w_j| (2^-11 |B_ij| + 2^-14 s_j), plus float accumulation slack
  const Eigen::VectorXd bound = (B.cwiseAbs().cast<double>() * w.cwiseAbs().cast<double>()) * std::ldexp(1.0, -11) +
                                Eigen::VectorXd::Constant(3 * nv, w.cwiseAbs().cast<double>().dot(s) * std::ldexp(1.0, -14)) +
                                Eigen::VectorXd::Constant(3 * nv, 1e-6 * ref.cwiseAbs().maxCoeff());
  REQUIRE(((d.cast<double>() - ref).cwiseAbs() - bound).maxCoeff() <= 0.0);
  // and it is not exact: fp16 really rounds
  REQUIRE((d.cast<double>() - ref).cwiseAbs().maxCoeff() > 0.0);
}

TEST_CASE("sparse_operators: applyBatch equals column-by-column apply", "[core]") {
  const int nv = 50, T = 9, k = 4;
  const Eigen::MatrixXf B = randomBlockSparse(nv, T, 0.3, 11);
  Eigen::MatrixXf W = Eigen::MatrixXf::Random(T, k);
  for (auto& op : operators(B, true)) {
    CAPTURE(op->name());
    Eigen::MatrixXf D(3 * nv, k);
    op->applyBatch(W.data(), k, D.data());
    for (int b = 0; b < k; ++b) {
      Eigen::VectorXf d(3 * nv);
      op->apply(W.col(b).data(), d.data());
      REQUIRE((D.col(b) - d).cwiseAbs().maxCoeff() <= 1e-5f * (1.0f + d.cwiseAbs().maxCoeff()));
    }
    REQUIRE_THROWS_WITH(op->applyBatch(W.data(), -1, D.data()), Catch::Contains("k: expected >= 0"));
  }
}

TEST_CASE("sparse_operators: vertexRows are B's rows", "[core]") {
  const int nv = 40, T = 6;
  const Eigen::MatrixXf B = randomBlockSparse(nv, T, 0.5, 21);
  const std::vector<int> vs = {0, 39, 7, 7, 12};
  for (auto& op : operators(B, true)) {
    CAPTURE(op->name());
    const Eigen::MatrixXf R = op->vertexRows(vs);
    REQUIRE(R.rows() == 15);
    REQUIRE(R.cols() == T);
    const float tol = op->name() == "vblock-fp16" ? 2e-3f * B.cwiseAbs().maxCoeff() : 0.0f;
    for (std::size_t i = 0; i < vs.size(); ++i)
      REQUIRE((R.middleRows(3 * i, 3) - B.middleRows(3 * vs[i], 3)).cwiseAbs().maxCoeff() <= tol);
    REQUIRE_THROWS_WITH(op->vertexRows({40}), Catch::Contains("expected 0..39") && Catch::Contains("got 40"));
  }
}

TEST_CASE("sparse_operators: storage counts values and indices", "[core]") {
  // 2 vertices, 3 targets; nonzeros: vertex 0 target 0 (x,z), vertex 1 target 2 (y)
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(6, 3);
  B(0, 0) = 1.0f;
  B(2, 0) = 2.0f;
  B(4, 2) = -3.0f;
  REQUIRE(core::makeCsrOperator(B)->storageBytes() == 3 * 8 + 7 * 4);              // nnz(4+4) + (3V+1)·4
  REQUIRE(core::makeVertexBlockOperator(B)->storageBytes() == 2 * 16 + 3 * 4);     // nb(12+4) + (V+1)·4
  REQUIRE(core::makeVertexBlockFp16Operator(B)->storageBytes() == 2 * 8 + 3 * 4 + 3 * 4);  // nb(6+2) + (V+1)·4 + T·4
  REQUIRE(core::makeActiveDenseOperator(B)->storageBytes() == 18 * 4);
  // eps drops small entries
  B(1, 1) = 1e-5f;
  REQUIRE(core::makeCsrOperator(B, 1e-4f)->storageBytes() == 3 * 8 + 7 * 4);
  REQUIRE(core::makeCsrOperator(B)->storageBytes() == 4 * 8 + 7 * 4);
}

TEST_CASE("sparse_operators: half conversion rounds to nearest even", "[core]") {
  REQUIRE(core::floatToHalf(1.0f) == 0x3c00);
  REQUIRE(core::floatToHalf(-2.0f) == 0xc000);
  REQUIRE(core::floatToHalf(65504.0f) == 0x7bff);
  REQUIRE(core::floatToHalf(70000.0f) == 0x7c00);
  REQUIRE(core::floatToHalf(1.0f + std::ldexp(1.0f, -11)) == 0x3c00);  // tie → even
  REQUIRE(core::floatToHalf(1.0f + 3 * std::ldexp(1.0f, -11)) == 0x3c02);
  REQUIRE(core::halfToFloat(0x0001) == std::ldexp(1.0f, -24));       // smallest subnormal
  REQUIRE(core::floatToHalf(std::ldexp(1.0f, -24)) == 0x0001);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> e(-14.0f, 15.0f);
  for (int i = 0; i < 1000; ++i) {
    const float f = std::pow(2.0f, e(rng));
    const float back = core::halfToFloat(core::floatToHalf(f));
    REQUIRE(std::fabs(back - f) <= std::ldexp(f, -11));
  }
}

TEST_CASE("sparse_operators: bad input is rejected with a message", "[core]") {
  Eigen::MatrixXf B = Eigen::MatrixXf::Ones(6, 2);
  REQUIRE_THROWS_WITH(core::makeCsrOperator(Eigen::MatrixXf::Ones(5, 2)), Catch::Contains("expected 3V rows") && Catch::Contains("got 5"));
  REQUIRE_THROWS_WITH(core::makeVertexBlockOperator(B, -1.0f), Catch::Contains("eps: expected a finite value >= 0"));
  B(4, 1) = std::nanf("");
  REQUIRE_THROWS_WITH(core::makeActiveDenseOperator(B), Catch::Contains("expected finite values") && Catch::Contains("row 4, column 1"));
  REQUIRE_THROWS_WITH(core::makeVertexBlockFp16Operator(Eigen::MatrixXf::Zero(3, 65536)), Catch::Contains("<= 65535 columns"));
}
