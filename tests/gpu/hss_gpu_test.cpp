// hss_gpu_test.cpp — gpu::HssGpu and gpu::DenseGpu (gpu/hss_gpu.h) against their CPU references: the HSS sweeps
// of core/hss_operator.h (d = P·H·Q·w) and Eigen's dense product. Fresh random w per check, outputs poisoned with
// NaN before each run so an unwritten element fails.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include <cuda_runtime.h>

#include "core/hss_build.h"
#include "core/hss_operator.h"
#include "gpu/dense_gpu.h"
#include "gpu/hss_gpu.h"
#include "hss_test_matrices.h"

using namespace fplay;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool allFinite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

double relErr(const std::vector<float>& a, const std::vector<float>& b) {
  using M = Eigen::Map<const Eigen::MatrixXf>;
  const Eigen::Index n = static_cast<Eigen::Index>(a.size());
  return test::relErr(M(a.data(), n, 1), M(b.data(), n, 1));
}

std::vector<float> randomVector(int n, unsigned seed) {
  const Eigen::MatrixXf r = test::randomMatrix(n, 1, seed);
  return std::vector<float>(r.data(), r.data() + n);
}

core::HssMatrix build(const Eigen::MatrixXf& B, float tau, core::BandedMode banded, int levels) {
  core::HssOptions o;
  o.tau = tau;
  o.banded = banded;
  o.levels = levels;
  o.reorder.method = core::ReorderMethod::KernighanLin;  // non-trivial p and q
  return core::buildHss(B, o);
}
}  // namespace

TEST_CASE("hss_gpu: the device sweeps match the CPU sweeps", "[gpu]") {
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly);
  // (V, T, levels): default depth; deeper than log2 T (leaves without columns); one level; a single leaf (L = 0)
  const auto shape = GENERATE(std::make_tuple(600, 48, -1), std::make_tuple(700, 20, 7), std::make_tuple(90, 30, 1),
                              std::make_tuple(40, 6, 0), std::make_tuple(3000, 160, 5));
  const bool expand = GENERATE(false, true);  // banded bases uploaded as dense G
  const int V = std::get<0>(shape), T = std::get<1>(shape), L = std::get<2>(shape);
  CAPTURE(core::toString(banded), V, T, L, expand);
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 3) + 0.01f * test::randomMatrix(3 * V, T, 4);
  const core::HssMatrix H = build(B, 1e-3f, banded, L);
  const auto cpu = core::makeHssOperator(H);
  gpu::HssGpuOptions options;
  options.expandBanded = expand;
  gpu::HssGpu dev(H, options);
  REQUIRE(dev.banded() == H.anyBanded());
  if (banded == core::BandedMode::All && H.nLevels() > 1) REQUIRE(H.anyBanded());
  REQUIRE(dev.nRows() == 3 * V);
  REQUIRE(dev.nCols() == T);
  REQUIRE(dev.deviceBytes() >= H.arenaFloats() * sizeof(float));

  for (unsigned trial = 0; trial < 3; ++trial) {
    CAPTURE(trial);
    const std::vector<float> w = randomVector(T, 100 + trial), base = randomVector(3 * V, 200 + trial);
    std::vector<float> ref(static_cast<std::size_t>(3 * V)), got(ref.size(), kNaN);
    cpu->apply(w.data(), ref.data());
    dev.applyHost(w.data(), got.data());
    REQUIRE(allFinite(got));
    REQUIRE(relErr(got, ref) < 1e-5);
    // with a base (o = n + d)
    std::fill(got.begin(), got.end(), kNaN);
    dev.applyHost(w.data(), got.data(), base.data());
    REQUIRE(allFinite(got));
    std::vector<float> refBase(ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) refBase[i] = ref[i] + base[i];
    REQUIRE(relErr(got, refBase) < 1e-5);
  }
}

TEST_CASE("hss_gpu: apply() through the cached CUDA graph matches, also when the inputs change", "[gpu]") {
  const Eigen::MatrixXf B = test::localizedTargets(800, 64, 5);
  const core::HssMatrix H = build(B, 1e-3f, core::BandedMode::All, -1);
  const auto cpu = core::makeHssOperator(H);
  gpu::HssGpu dev(H);
  const std::size_t R = static_cast<std::size_t>(H.nRows), T = static_cast<std::size_t>(H.nCols);
  float *dW = nullptr, *dOut = nullptr;
  REQUIRE(cudaMalloc(&dW, T * sizeof(float)) == cudaSuccess);
  REQUIRE(cudaMalloc(&dOut, R * sizeof(float)) == cudaSuccess);
  for (unsigned trial = 0; trial < 4; ++trial) {  // same pointers each time: trials 1..3 replay the graph
    CAPTURE(trial);
    const std::vector<float> w = randomVector(static_cast<int>(T), 300 + trial);
    std::vector<float> ref(R), got(R, kNaN);
    cpu->apply(w.data(), ref.data());
    REQUIRE(cudaMemcpy(dOut, got.data(), R * sizeof(float), cudaMemcpyHostToDevice) == cudaSuccess);  // poison
    REQUIRE(cudaMemcpyAsync(dW, w.data(), T * sizeof(float), cudaMemcpyHostToDevice, dev.stream()) == cudaSuccess);
    dev.apply(dW, dOut);
    dev.synchronize();
    REQUIRE(cudaMemcpy(got.data(), dOut, R * sizeof(float), cudaMemcpyDeviceToHost) == cudaSuccess);
    REQUIRE(allFinite(got));
    REQUIRE(relErr(got, ref) < 1e-5);
  }
  cudaFree(dW);
  cudaFree(dOut);
}

TEST_CASE("hss_gpu: the dense baseline kernel matches Eigen", "[gpu]") {
  const Eigen::MatrixXf B = test::randomMatrix(3 * 517, 45, 7);
  gpu::DenseGpu dev(B.data(), static_cast<int>(B.rows()), static_cast<int>(B.cols()));
  const std::vector<float> w = randomVector(45, 11), base = randomVector(static_cast<int>(B.rows()), 12);
  const Eigen::VectorXf r = B * Eigen::Map<const Eigen::VectorXf>(w.data(), 45);
  std::vector<float> ref(r.data(), r.data() + r.size()), got(ref.size(), kNaN);
  dev.applyHost(w.data(), got.data());
  REQUIRE(allFinite(got));
  REQUIRE(relErr(got, ref) < 1e-5);
  std::fill(got.begin(), got.end(), kNaN);
  dev.applyHost(w.data(), got.data(), base.data());
  for (std::size_t i = 0; i < ref.size(); ++i) ref[i] += base[i];
  REQUIRE(allFinite(got));
  REQUIRE(relErr(got, ref) < 1e-5);
  REQUIRE_THROWS_AS(gpu::DenseGpu(B.data(), -1, 3), std::invalid_argument);
}
