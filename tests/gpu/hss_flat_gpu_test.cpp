// hss_flat_gpu_test.cpp — gpu::HssFlatGpu (gpu/hss_flat_gpu.h) against its CPU references: core::flatMatvec through
// makeHssFlatOperator, and the nested sweeps (makeHssOperator) it equals. KL-reordered rigs (non-trivial P, Q),
// dense and banded bases, default / deep / one-level / single-leaf trees, one vertex and odd sizes, column chunks
// 1, 3 and auto, with and without a base; outputs poisoned with NaN before each run; fresh w for each check.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/hss_flat_gpu.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double relErr(const std::vector<float>& a, const std::vector<float>& b) {
  using M = Eigen::Map<const Eigen::MatrixXf>;
  const Eigen::Index n = static_cast<Eigen::Index>(a.size());
  return test::relErr(M(a.data(), n, 1), M(b.data(), n, 1));
}

std::vector<float> randomVector(int n, unsigned seed) {
  const Eigen::MatrixXf r = test::randomMatrix(n, 1, seed);
  return std::vector<float>(r.data(), r.data() + n);
}
}  // namespace

TEST_CASE("hss_flat_gpu: the two device launches match the CPU flat product and the nested sweeps", "[gpu]") {
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All);
  // (V, T, levels): one vertex; odd; default depth; deeper than log2 T; one level; a single leaf; larger
  const auto shape = GENERATE(std::make_tuple(1, 1, 0), std::make_tuple(37, 5, -1), std::make_tuple(600, 48, -1),
                              std::make_tuple(700, 20, 7), std::make_tuple(90, 30, 1), std::make_tuple(40, 6, 0),
                              std::make_tuple(3000, 160, 5));
  const int chunks = GENERATE(0, 1, 3);
  const int V = std::get<0>(shape), T = std::get<1>(shape), L = std::get<2>(shape);
  CAPTURE(core::toString(banded), V, T, L, chunks);
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 3) + 0.01f * test::randomMatrix(3 * V, T, 4);
  core::HssOptions o;
  o.tau = 1e-3f;
  o.banded = banded;
  o.levels = L;
  o.reorder.method = core::ReorderMethod::KernighanLin;
  const core::HssMatrix H = core::buildHss(B, o);
  auto Hf = std::make_shared<core::HssFlat>(core::flattenHss(H));
  const auto flatCpu = core::makeHssFlatOperator(Hf);
  const auto nestedCpu = core::makeHssOperator(H);
  gpu::HssFlatGpuOptions opt;
  opt.chunks = chunks;
  gpu::HssFlatGpu dev(*Hf, opt);
  REQUIRE(dev.nRows() == 3 * V);
  REQUIRE(dev.nCols() == T);
  for (int trial = 0; trial < 3; ++trial) {
    CAPTURE(trial, dev.describe());
    const std::vector<float> w = randomVector(T, 100 + trial);
    const std::vector<float> base = randomVector(3 * V, 200 + trial);
    std::vector<float> ref(3 * V), nested(3 * V);
    flatCpu->apply(w.data(), ref.data());
    nestedCpu->apply(w.data(), nested.data());
    REQUIRE(Eigen::Map<const Eigen::VectorXf>(ref.data(), 3 * V).norm() > 0);
    REQUIRE(relErr(ref, nested) < 1e-5);
    std::vector<float> out(3 * V, kNaN);
    dev.applyHost(w.data(), out.data());
    REQUIRE(relErr(out, ref) < 1e-5);
    std::vector<float> outBase(3 * V, kNaN), refBase(3 * V);
    for (int i = 0; i < 3 * V; ++i) refBase[i] = ref[i] + base[i];
    dev.applyHost(w.data(), outBase.data(), base.data());
    REQUIRE(relErr(outBase, refBase) < 1e-5);
  }
}

TEST_CASE("hss_flat_gpu: bad options are refused", "[gpu]") {
  const Eigen::MatrixXf B = test::localizedTargets(20, 4, 1);
  const core::HssFlat Hf = core::flattenHss(core::buildHss(B));
  gpu::HssFlatGpuOptions opt;
  opt.chunks = -2;
  REQUIRE_THROWS_WITH(gpu::HssFlatGpu(Hf, opt), Catch::Contains("chunks") && Catch::Contains("-2"));
}

TEST_CASE("hss_flat_gpu: fp16 and bf16 storage stay within their rounding of the fp32 product", "[gpu]") {
  using P = gpu::HssFlatGpuOptions::Precision;
  const auto prec = GENERATE(P::Fp16, P::Bf16);
  // half a unit in the last place, relative: fp16 2^-11, bf16 2^-8 (the product's error stays below it)
  const double bound = prec == P::Fp16 ? std::ldexp(1.0, -11) : std::ldexp(1.0, -8);
  CAPTURE(gpu::HssFlatGpuOptions::precisionName(prec));
  const Eigen::MatrixXf B = test::localizedTargets(900, 60, 8) + 0.01f * test::randomMatrix(2700, 60, 9);
  const core::HssMatrix H = core::buildHss(B);
  auto Hf = std::make_shared<core::HssFlat>(core::flattenHss(H));
  const auto cpu = core::makeHssFlatOperator(Hf);
  gpu::HssFlatGpuOptions opt;
  opt.precision = prec;
  gpu::HssFlatGpu dev(*Hf, opt);
  for (int trial = 0; trial < 3; ++trial) {
    const std::vector<float> w = randomVector(60, 300 + trial);
    std::vector<float> ref(2700), out(2700, kNaN);
    cpu->apply(w.data(), ref.data());
    dev.applyHost(w.data(), out.data());
    const double e = relErr(out, ref);
    CAPTURE(trial, e);
    REQUIRE(e < bound);
    REQUIRE(e > 1e-6);  // the storage really is reduced (an fp32 upload gives ~1e-7)
  }
}

TEST_CASE("hss_flat_gpu: the batched (crowd) product matches k single CPU products", "[gpu]") {
  const auto shape = GENERATE(std::make_tuple(1, 1, 0), std::make_tuple(301, 45, -1), std::make_tuple(700, 20, 7),
                              std::make_tuple(2000, 157, -1));
  const int k = GENERATE(1, 3, 64, 130);  // below, at and across the 64-vector tile
  const int V = std::get<0>(shape), T = std::get<1>(shape), L = std::get<2>(shape);
  CAPTURE(V, T, L, k);
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 13) + 0.01f * test::randomMatrix(3 * V, T, 14);
  core::HssOptions o;
  o.levels = L;
  const core::HssMatrix H = core::buildHss(B, o);
  auto Hf = std::make_shared<core::HssFlat>(core::flattenHss(H));
  const auto cpu = core::makeHssFlatOperator(Hf);
  gpu::HssFlatGpu dev(*Hf);
  const Eigen::MatrixXf W = test::randomMatrix(T, k, 17);
  const Eigen::VectorXf Base = test::randomMatrix(3 * V, 1, 18);  // one neutral for every column
  Eigen::MatrixXf ref(3 * V, k);
  for (int c = 0; c < k; ++c) cpu->apply(W.col(c).data(), ref.col(c).data());
  REQUIRE(ref.norm() > 0);
  for (bool withBase : {false, true}) {
    CAPTURE(withBase);
    gpu::DeviceBuffer<float> d_W = gpu::uploadBuffer(W.data(), W.size());
    gpu::DeviceBuffer<float> d_base = gpu::uploadBuffer(Base.data(), Base.size());
    const std::vector<float> nan(static_cast<std::size_t>(3 * V) * k, kNaN);
    gpu::DeviceBuffer<float> d_out = gpu::uploadBuffer(nan.data(), nan.size());
    dev.applyBatch(d_W.data(), k, d_out.data(), withBase ? d_base.data() : nullptr);
    dev.synchronize();
    Eigen::MatrixXf out(3 * V, k);
    FPLAY_CUDA_CHECK(cudaMemcpy(out.data(), d_out.data(), d_out.bytes(), cudaMemcpyDeviceToHost));
    const Eigen::MatrixXf want = withBase ? Eigen::MatrixXf(ref.colwise() + Base) : ref;
    REQUIRE(test::relErr(out, want) < 1e-5);
  }
}
