// hss_precision_test.cpp — HSS generators in fp16 / bf16 (core/hss_precision.h): every block decodes to within its
// precision's rounding of the float32 value, banded taus stay exact for the stored tails, the sweeps on a mixed
// matrix (fp32 + fp16 blocks) match the dense product of the decoded matrix, and the flat form and the float32
// decode give the same product.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_matvec.h"
#include "core/hss_operator.h"
#include "core/hss_precision.h"
#include "core/hss_to_dense.h"
#include "core/thread_choice.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {

core::HssMatrix build(core::BandedMode banded, float scale = 1.0f) {
  core::HssOptions o;
  o.tau = 1e-4f;
  o.levels = 3;
  o.banded = banded;
  const Eigen::MatrixXf B = scale * (test::localizedTargets(200, 24, 7) + 1e-2f * test::randomMatrix(600, 24, 8));
  return core::buildHss(B, o);
}

/// Every stored value of a block of `half` within the rounding of precision p of the same block of `full`.
void checkRounding(const core::HssMatrix& full, const core::Block& a, const core::HssMatrix& half,
                   const core::Block& b, core::Precision p) {
  REQUIRE(a.rows == b.rows);
  REQUIRE(a.cols == b.cols);
  if (a.empty()) return;
  const Eigen::MatrixXf x = full.decode(a), y = half.decode(b);
  const float u = p == core::Precision::F16 ? std::ldexp(1.0f, -11) : std::ldexp(1.0f, -8);
  const float floor = p == core::Precision::F16 ? std::ldexp(1.0f, -25) : 0.0f;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    CAPTURE(i, x(i), y(i));
    REQUIRE(std::isfinite(y(i)));
    REQUIRE(std::fabs(y(i) - x(i)) <= u * std::fabs(x(i)) + floor);
  }
}

}  // namespace

TEST_CASE("hss_precision: fp16 / bf16 blocks decode to within their rounding of the fp32 values", "[core]") {
  for (core::BandedMode banded : {core::BandedMode::None, core::BandedMode::All}) {
    const core::HssMatrix H = build(banded);
    for (core::Precision p : {core::Precision::F16, core::Precision::BF16}) {
      CAPTURE(core::toString(banded), core::toString(p));
      const core::HssMatrix L = core::withPrecision(H, p);
      REQUIRE(core::storedPrecision(L) == p);
      REQUIRE(L.anyHalf());
      REQUIRE(L.storageBytes() < H.storageBytes() * 6 / 10);  // about half (taus, p and q stay 32-bit)
      for (std::size_t k = 0; k < H.nodes.size(); ++k) {
        const core::HssNode& a = H.nodes[k];
        const core::HssNode& b = L.nodes[k];
        REQUIRE(a.uBanded == b.uBanded);
        REQUIRE(a.vBanded == b.vBanded);
        for (auto [x, y] : {std::pair{&a.D, &b.D}, std::pair{&a.U, &b.U}, std::pair{&a.V, &b.V},
                            std::pair{&a.B01, &b.B01}, std::pair{&a.B10, &b.B10}, std::pair{&a.Ub.v, &b.Ub.v},
                            std::pair{&a.Vb.v, &b.Vb.v}}) {
          if (!y->empty()) REQUIRE(y->precision == p);
          checkRounding(H, *x, L, *y, p);
        }
        // banded taus: float32, 2 / (1 + ‖v̂_i‖²) of the stored tail (exactly orthogonal reflectors)
        for (const core::BandedBlock* bb : {&b.Ub, &b.Vb}) {
          if (bb->empty()) continue;
          REQUIRE(bb->tau.precision == core::Precision::F32);
          const Eigen::MatrixXf v = L.decode(bb->v), t = L.decode(bb->tau);
          for (int i = 0; i < bb->n; ++i)
            if (t(i) != 0.0f) REQUIRE(t(i) == Approx(2.0 / (1.0 + v.col(i).cast<double>().squaredNorm())).epsilon(1e-6));
        }
      }
    }
  }
}

TEST_CASE("hss_precision: buildHss with a precision is the fp32 build re-encoded", "[core]") {
  core::HssOptions o;
  o.tau = 1e-3f;
  o.levels = 3;
  o.banded = core::BandedMode::All;
  const Eigen::MatrixXf B = test::localizedTargets(150, 16, 3);
  const core::HssMatrix H = core::buildHss(B, o);
  o.precision = core::Precision::F16;
  const core::HssMatrix L = core::buildHss(B, o);
  const core::HssMatrix R = core::withPrecision(H, core::Precision::F16);
  REQUIRE(L.arenaFloats() == R.arenaFloats());
  REQUIRE(std::equal(L.arena(), L.arena() + L.arenaFloats(), R.arena(), [](float a, float b) {
    return std::memcmp(&a, &b, 4) == 0;
  }));
}

TEST_CASE("hss_precision: the mixed-form matvec matches the dense product of the decoded matrix", "[core]") {
  // scale 1e5: D blocks and couplings exceed fp16's range (65504) and stay fp32, the bases become fp16
  for (core::BandedMode banded : {core::BandedMode::None, core::BandedMode::All}) {
    const core::HssMatrix L = core::withPrecision(build(banded, 1e5f), core::Precision::F16);
    int f32 = 0, f16 = 0;
    for (const core::HssNode& n : L.nodes)
      for (const core::Block* b : {&n.D, &n.U, &n.V, &n.B01, &n.B10, &n.Ub.v, &n.Vb.v}) {
        if (b->empty()) continue;
        f32 += b->precision == core::Precision::F32;
        f16 += b->precision == core::Precision::F16;
      }
    CAPTURE(core::toString(banded), f32, f16);
    REQUIRE(f32 > 0);
    REQUIRE(f16 > 0);
    const Eigen::MatrixXf Hd = core::hssToDense(L);  // dense from the decoded generators
    const Eigen::MatrixXf X = test::randomMatrix(L.nCols, 5, 11);
    Eigen::MatrixXf Y(L.nRows, 5);
    core::hssMatvec(L, X.data(), 5, Y.data());
    const Eigen::MatrixXf ref = Hd * X;
    REQUIRE((Y - ref).norm() <= 1e-5f * ref.norm());
    Eigen::VectorXf y1(L.nRows);
    core::hssMatvec(L, X.data(), 1, y1.data());
    REQUIRE((y1 - ref.col(0)).norm() <= 1e-5f * ref.col(0).norm());
    // the float32 decode and the flat form are the same matrix
    const core::HssMatrix F = core::decodedToFp32(L);
    REQUIRE_FALSE(F.anyHalf());
    REQUIRE((core::hssToDense(F) - Hd).norm() == 0.0f);
    const core::HssFlat flat = core::flattenHss(L);
    Eigen::VectorXf f(std::max(flat.fRows, 1)), yf(L.nRows);
    core::flatMatvec(flat, X.data(), f.data(), yf.data());
    REQUIRE((yf - ref.col(0)).norm() <= 1e-5f * ref.col(0).norm());
    // rows through the tree walk
    const Eigen::MatrixXf R = core::hssRows(L, {0, 7, 199});
    for (int i = 0; i < 3; ++i) {
      const int v = i == 0 ? 0 : i == 1 ? 7 : 199;
      REQUIRE((R.middleRows(3 * i, 3) - Hd.middleRows(3 * v, 3)).norm() <= 1e-5f * Hd.norm());
    }
  }
}

TEST_CASE("hss_precision: the nodes above the cut, split by rows across threads, give the float32 decode's product", "[core]") {
  // Big enough for the parallel sweeps (arena x k >= 2^15 floats) and 5 levels, so levels 0-3 are "top" nodes whose
  // rows each thread decodes only its share of (hss_matvec.cpp blockRowsTimes); 3 threads give uneven shares.
  core::HssOptions o;
  o.tau = 1e-5f;
  o.levels = 5;
  const Eigen::MatrixXf B = test::localizedTargets(1600, 64, 5) + 1e-2f * test::randomMatrix(4800, 64, 6);
  for (core::BandedMode banded : {core::BandedMode::None, core::BandedMode::All}) {
    o.banded = banded;
    for (core::Precision p : {core::Precision::F16, core::Precision::BF16}) {
      CAPTURE(core::toString(banded), core::toString(p));
      const core::HssMatrix L = core::withPrecision(core::buildHss(B, o), p);
      const core::HssMatrix F = core::decodedToFp32(L);
      REQUIRE(L.arenaFloats() >= (1u << 15));  // parallel at k = 1 too
      for (int threads : {1, 2, 3})
        for (int k : {1, 4}) {
          CAPTURE(threads, k);
          const core::ScopedOmpThreads team(threads);
          const Eigen::MatrixXf X = test::randomMatrix(L.nCols, k, 12);
          Eigen::MatrixXf Y(L.nRows, k), Yf(L.nRows, k);
          core::hssMatvec(L, X.data(), k, Y.data());
          core::hssMatvec(F, X.data(), k, Yf.data());
          REQUIRE(Yf.norm() > 0.0f);
          REQUIRE((Y - Yf).norm() <= 1e-6f * Yf.norm());
        }
    }
  }
}

TEST_CASE("hss_precision: fp16 storage costs about 2^-11 of relative error, bf16 about 2^-8", "[core]") {
  const core::HssMatrix H = build(core::BandedMode::All);
  const Eigen::MatrixXf Hd = core::hssToDense(H);
  const double e16 = (core::hssToDense(core::withPrecision(H, core::Precision::F16)) - Hd).norm() / Hd.norm();
  const double e8 = (core::hssToDense(core::withPrecision(H, core::Precision::BF16)) - Hd).norm() / Hd.norm();
  CAPTURE(e16, e8);
  REQUIRE(e16 > 0);
  REQUIRE(e16 < 4 * std::ldexp(1.0, -11));
  REQUIRE(e8 < 4 * std::ldexp(1.0, -8));
  REQUIRE(e8 > 2 * e16);
}

TEST_CASE("hss_precision: names", "[core]") {
  REQUIRE(core::parsePrecision("bf16") == core::Precision::BF16);
  REQUIRE(core::toString(core::Precision::F16) == "fp16");
  REQUIRE_THROWS_WITH(core::parsePrecision("fp8"), Catch::Contains("fp32, fp16, bf16"));
}
