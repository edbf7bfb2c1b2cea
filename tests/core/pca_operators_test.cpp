// pca_operators_test.cpp — PCA and local PCA keep the fewest components within τ, and their operators agree with
// their factors; face-region assignment from target names.
#include <catch2/catch.hpp>
#include <Eigen/SVD>
#include <random>

#include "core/error.h"
#include "core/face_regions.h"
#include "core/pca_operators.h"

using namespace fplay;

namespace {

/// 3V x T with a decaying spectrum: σ_i = 0.7^i.
Eigen::MatrixXf decayingMatrix(int nv, int T, unsigned seed) {
  std::srand(seed);
  Eigen::MatrixXf X = Eigen::MatrixXf::Random(3 * nv, T), Y = Eigen::MatrixXf::Random(T, T);
  Eigen::HouseholderQR<Eigen::MatrixXf> qx(X), qy(Y);
  const Eigen::MatrixXf Q1 = qx.householderQ() * Eigen::MatrixXf::Identity(3 * nv, T);
  const Eigen::MatrixXf Q2 = qy.householderQ();
  Eigen::VectorXf s(T);
  for (int i = 0; i < T; ++i) s[i] = std::pow(0.7f, static_cast<float>(i));
  return Q1 * s.asDiagonal() * Q2.transpose();
}

double relErr(const Eigen::MatrixXf& B, const core::BlendshapeOperator& op) {
  std::vector<int> all(B.rows() / 3);
  for (std::size_t v = 0; v < all.size(); ++v) all[v] = static_cast<int>(v);
  return (op.vertexRows(all) - B).norm() / B.norm();
}

}  // namespace

TEST_CASE("pca_operators: truncatedPca keeps the fewest components within tau", "[core]") {
  const int nv = 60, T = 20;
  const Eigen::MatrixXf A = decayingMatrix(nv, T, 3);
  const float tau = GENERATE(1e-1f, 1e-2f, 1e-3f);
  CAPTURE(tau);
  const core::PcaFactor f = core::truncatedPca(A, tau);
  // exact rank from the known spectrum 0.7^i
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A.cast<double>());
  const Eigen::VectorXd s = svd.singularValues();
  int k = 0;
  while (k < T && std::sqrt(s.tail(T - k).squaredNorm() / s.squaredNorm()) > tau) ++k;
  REQUIRE(f.rank() == k);
  const double err = (A - f.U * f.C).norm() / A.norm();
  REQUIRE(err <= tau * 1.001 + 1e-6);
  REQUIRE(err == Approx(f.relativeError).epsilon(1e-2).margin(1e-5));
  // one fewer component would exceed τ
  REQUIRE(std::sqrt(s.tail(T - k + 1).squaredNorm() / s.squaredNorm()) > tau);
  // wide input (m < T) takes the other Gram
  const core::PcaFactor g = core::truncatedPca(A.transpose(), tau);
  REQUIRE(g.rank() == k);
  REQUIRE((A.transpose() - g.U * g.C).norm() / A.norm() <= tau * 1.001 + 1e-6);
}

TEST_CASE("pca_operators: pca operator apply, rows and storage", "[core]") {
  const int nv = 80, T = 16;
  const Eigen::MatrixXf B = decayingMatrix(nv, T, 7);
  auto op = core::makePcaOperator(B, 1e-2f);
  REQUIRE(op->name() == "pca");
  const int k = core::pcaRank(*op);
  REQUIRE(k > 0);
  REQUIRE(k < T);
  REQUIRE(op->storageBytes() == static_cast<std::size_t>(4 * (3 * nv * k + k * T)));
  REQUIRE(relErr(B, *op) <= 1.001e-2);
  Eigen::VectorXf w = Eigen::VectorXf::Random(T), d(3 * nv);
  op->apply(w.data(), d.data());
  const Eigen::VectorXf ref = B * w;
  REQUIRE(ref.norm() > 0);
  REQUIRE((d - ref).norm() <= 1.001e-2 * B.norm() * w.norm());
  std::vector<int> all(nv);
  for (int v = 0; v < nv; ++v) all[v] = v;
  REQUIRE((op->vertexRows(all) * w - d).cwiseAbs().maxCoeff() <= 1e-4f * d.cwiseAbs().maxCoeff());
  REQUIRE_THROWS_WITH(core::makePcaOperator(B, 1.5f), Catch::Contains("tau: expected a value in [0, 1)"));
  REQUIRE_THROWS_WITH(core::makePcaOperator(Eigen::MatrixXf::Ones(4, 2)), Catch::Contains("expected 3V rows"));
}

TEST_CASE("pca_operators: local pca per region within tau, scattered back to the right rows", "[core]") {
  const int nv = 90, T = 12;
  Eigen::MatrixXf B = decayingMatrix(nv, T, 11);
  std::vector<int> region(nv);
  for (int v = 0; v < nv; ++v) region[v] = (v * 7) % 4;  // interleaved, so the row map matters
  auto op = core::makeLocalPcaOperator(B, region, 4, 1e-2f);
  REQUIRE(op->name() == "local-pca");
  const std::vector<int> ranks = core::localPcaRanks(*op);
  REQUIRE(ranks.size() == 4);
  std::size_t floats = 0;
  for (int r = 0; r < 4; ++r) {
    int nvr = 0;
    for (int v = 0; v < nv; ++v) nvr += region[v] == r;
    floats += static_cast<std::size_t>(ranks[r]) * (3 * nvr + T);
  }
  REQUIRE(op->storageBytes() == 4 * floats + 4 * nv);
  REQUIRE(relErr(B, *op) <= 1.001e-2);
  Eigen::VectorXf w = Eigen::VectorXf::Random(T), d(3 * nv);
  op->apply(w.data(), d.data());
  const Eigen::VectorXf ref = B * w;
  REQUIRE((d - ref).norm() <= 1.001e-2 * B.norm() * w.norm());
  // tau = 0 reproduces B
  auto exact = core::makeLocalPcaOperator(B, region, 4, 0.0f);
  REQUIRE(relErr(B, *exact) <= 1e-4);
  REQUIRE_THROWS_WITH(core::makeLocalPcaOperator(B, std::vector<int>(nv, 4), 4),
                      Catch::Contains("vertexRegion[0]") && Catch::Contains("got 4"));
  REQUIRE_THROWS_WITH(core::makeLocalPcaOperator(B, std::vector<int>(3, 0), 4), Catch::Contains("expected 90 entries"));
}

TEST_CASE("face_regions: keywords classify targets, vertices take the region that moves them most", "[core]") {
  REQUIRE(core::targetRegion("eyeBlink_L") == core::FaceRegion::Eyes);
  REQUIRE(core::targetRegion("browInnerUp_R") == core::FaceRegion::Eyes);
  REQUIRE(core::targetRegion("noseSneer_L") == core::FaceRegion::Nose);
  REQUIRE(core::targetRegion("JawOpen") == core::FaceRegion::Mouth);
  REQUIRE(core::targetRegion("cheekPuff_L") == core::FaceRegion::Mouth);
  REQUIRE(core::targetRegion("eyeSquint_L+mouthSmile_L") == core::FaceRegion::Eyes);   // earliest keyword
  REQUIRE(core::targetRegion("mouthSmile_L+eyeSquint_L") == core::FaceRegion::Mouth);
  REQUIRE(core::targetRegion("neckStretchy") == core::FaceRegion::Mouth);  // "stretch"
  REQUIRE(core::targetRegion("earWiggle") == core::FaceRegion::Rest);
  // 5 vertices: moved by eyes, by nose + a little mouth, by an unclassified target only, by nothing, by the
  // mouth target at its peak (so jawOpen at v1 is 1/4 of its peak: nose wins there)
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(15, 4);
  B(0, 0) = 1.0f;              // v0 eyeBlink
  B(4, 1) = 2.0f;              // v1 noseSneer
  B(5, 2) = 0.5f;              // v1 jawOpen (smaller)
  B(7, 3) = 3.0f;              // v2 earWiggle
  B(13, 2) = 2.0f;             // v4 jawOpen peak
  const std::vector<int> r = core::faceRegions(B, {"eyeBlink_L", "noseSneer_L", "jawOpen", "earWiggle"});
  REQUIRE(r == std::vector<int>{0, 1, 3, 3, 2});
  REQUIRE(core::toString(core::FaceRegion::Mouth) == "mouth");
  REQUIRE_THROWS_WITH(core::faceRegions(B, {"a"}), Catch::Contains("expected 4 names") && Catch::Contains("got 1"));
}
