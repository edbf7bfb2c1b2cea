// hss_gpu_test.cpp — gpu::HssGpu (gpu/hss_gpu.h) and gpu::DenseGpu (gpu/dense_gpu.h), also through the
// DeviceOperator interface (gpu/device_operator.h), against their CPU references: the HSS sweeps of
// core/hss_operator.h (d = P·H·Q·w) and Eigen's dense product. Fresh random w per check, outputs poisoned with NaN
// before each run so an unwritten element fails, references required non-zero (no vacuous pass); relative error
// < 1e-5. Sizes: one vertex, odd sizes, leaves of 16 ± 1 and 256 ± 1 vertices, trees deeper than log2 T.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <vector>

#include <cuda_runtime.h>

#include "core/hss_build.h"
#include "core/hss_operator.h"
#include "gpu/dense_gpu.h"
#include "gpu/device_operator.h"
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

double norm(const std::vector<float>& v) {
  return Eigen::Map<const Eigen::VectorXf>(v.data(), static_cast<Eigen::Index>(v.size())).cast<double>().norm();
}

/// ‖got − ref‖ / ‖ref‖; REQUIREs ‖ref‖ > 0 first (STYLE §6: a zero reference would compare absolutely).
double relErr(const std::vector<float>& got, const std::vector<float>& ref) {
  REQUIRE(norm(ref) > 0);
  using M = Eigen::Map<const Eigen::MatrixXf>;
  const Eigen::Index n = static_cast<Eigen::Index>(got.size());
  return test::relErr(M(got.data(), n, 1), M(ref.data(), n, 1));
}

std::vector<float> randomVector(int n, unsigned seed) {
  const Eigen::MatrixXf r = test::randomMatrix(n, 1, seed);
  return std::vector<float>(r.data(), r.data() + n);
}

/// The device product against the CPU sweeps for a few random w, without and with a base, through the interface.
void checkAgainstCpu(gpu::DeviceOperator& dev, const core::BlendshapeOperator& cpu, int V, int T) {
  for (unsigned trial = 0; trial < 3; ++trial) {
    CAPTURE(trial);
    const std::vector<float> w = randomVector(T, 100 + trial), base = randomVector(3 * V, 200 + trial);
    std::vector<float> ref(static_cast<std::size_t>(3 * V)), got(ref.size(), kNaN);
    cpu.apply(w.data(), ref.data());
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
  // (V, T, levels): default depth; deeper than log2 T (leaves without columns); one level; a single leaf (L = 0);
  // one vertex; odd sizes; leaves of 16 ± 1 (31, 33 vertices: the banded default) and 256 ± 1 (511, 513: dense)
  const auto shape = GENERATE(std::make_tuple(600, 48, -1), std::make_tuple(700, 20, 7), std::make_tuple(90, 30, 1),
                              std::make_tuple(40, 6, 0), std::make_tuple(3000, 160, 5), std::make_tuple(1, 1, 0),
                              std::make_tuple(1, 7, 0), std::make_tuple(37, 13, -1), std::make_tuple(31, 9, -1),
                              std::make_tuple(33, 9, -1), std::make_tuple(511, 9, -1), std::make_tuple(513, 9, -1),
                              std::make_tuple(200, 5, 6));
  const bool expand = GENERATE(false, true);  // banded bases uploaded as dense G
  const int V = std::get<0>(shape), T = std::get<1>(shape), L = std::get<2>(shape);
  CAPTURE(core::toString(banded), V, T, L, expand);
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 3) + 0.01f * test::randomMatrix(3 * V, T, 4);
  const core::HssMatrix H = build(B, 1e-3f, banded, L);
  const auto cpu = core::makeHssOperator(H);
  gpu::HssGpuOptions options;
  options.expandBanded = expand;
  gpu::HssGpu dev(H, options);
  CAPTURE(dev.describe());
  REQUIRE(dev.banded() == H.anyBanded());
  if (banded == core::BandedMode::All && H.nLevels() > 1) REQUIRE(H.anyBanded());
  REQUIRE(dev.nRows() == 3 * V);
  REQUIRE(dev.nCols() == T);
  REQUIRE(dev.deviceBytes() >= H.arenaFloats() * sizeof(float));
  checkAgainstCpu(dev, *cpu, V, T);
}

TEST_CASE("hss_gpu: other launch options give the same product", "[gpu]") {
  // tile widths 4 / 16 (the default 8 runs above), narrow banded blocks, no graph cache
  const auto shape = GENERATE(std::make_tuple(600, 48, -1), std::make_tuple(700, 20, 7), std::make_tuple(37, 13, -1));
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All);
  const int warps = GENERATE(4, 16);
  const int V = std::get<0>(shape), T = std::get<1>(shape), L = std::get<2>(shape);
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 3) + 0.01f * test::randomMatrix(3 * V, T, 4);
  const core::HssMatrix H = build(B, 1e-3f, banded, L);
  gpu::HssGpuOptions options;
  options.tileWarps = warps;
  options.bandedMaxThreads = 64;
  options.graphCache = 0;
  gpu::HssGpu dev(H, options);
  CAPTURE(core::toString(banded), V, T, L, dev.describe());
  checkAgainstCpu(dev, *core::makeHssOperator(H), V, T);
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
  // (rows, cols): the player's shape, one vertex with one and with a few targets, odd sizes, one column
  const auto shape = GENERATE(std::make_pair(3 * 517, 45), std::make_pair(3, 1), std::make_pair(3, 7),
                              std::make_pair(3 * 37, 13), std::make_pair(3 * 600, 1));
  const int rows = shape.first, cols = shape.second;
  CAPTURE(rows, cols);
  const Eigen::MatrixXf B = test::randomMatrix(rows, cols, 7);
  gpu::DenseGpu dev(B.data(), rows, cols);
  REQUIRE(dev.nRows() == rows);
  REQUIRE(dev.nCols() == cols);
  const std::vector<float> w = randomVector(cols, 11), base = randomVector(rows, 12);
  const Eigen::VectorXf r = B * Eigen::Map<const Eigen::VectorXf>(w.data(), cols);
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

TEST_CASE("hss_gpu: makeDeviceOperator picks HssGpu for an HssMatrix and DenseGpu otherwise", "[gpu]") {
  const int V = 300, T = 24;
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 8);
  const core::HssMatrix H = build(B, 1e-3f, core::BandedMode::All, -1);
  const std::unique_ptr<gpu::DeviceOperator> hss = gpu::makeDeviceOperator(B, &H);
  const std::unique_ptr<gpu::DeviceOperator> dense = gpu::makeDeviceOperator(B, nullptr);
  REQUIRE(dynamic_cast<gpu::HssGpu*>(hss.get()) != nullptr);
  REQUIRE(dynamic_cast<gpu::DenseGpu*>(dense.get()) != nullptr);
  CHECK(hss->describe().rfind("hss (banded bases) on the device: tileWarps 8", 0) == 0);
  CHECK(dense->describe().rfind("dense 900 x 24 on the device", 0) == 0);
  for (gpu::DeviceOperator* op : {hss.get(), dense.get()}) {
    CAPTURE(op->describe());
    REQUIRE(op->nRows() == 3 * V);
    REQUIRE(op->nCols() == T);
    REQUIRE(op->deviceBytes() > 0);
  }
  checkAgainstCpu(*hss, *core::makeHssOperator(H), V, T);
  // the dense one against Eigen, through the interface's device-pointer apply()
  const std::vector<float> w = randomVector(T, 21);
  const Eigen::VectorXf r = B * Eigen::Map<const Eigen::VectorXf>(w.data(), T);
  const std::vector<float> ref(r.data(), r.data() + r.size());
  std::vector<float> got(ref.size(), kNaN);
  float *dW = nullptr, *dOut = nullptr;
  REQUIRE(cudaMalloc(&dW, T * sizeof(float)) == cudaSuccess);
  REQUIRE(cudaMalloc(&dOut, got.size() * sizeof(float)) == cudaSuccess);
  REQUIRE(cudaMemcpy(dOut, got.data(), got.size() * sizeof(float), cudaMemcpyHostToDevice) == cudaSuccess);  // poison
  REQUIRE(cudaMemcpy(dW, w.data(), T * sizeof(float), cudaMemcpyHostToDevice) == cudaSuccess);
  dense->apply(dW, dOut);
  dense->synchronize();
  REQUIRE(cudaMemcpy(got.data(), dOut, got.size() * sizeof(float), cudaMemcpyDeviceToHost) == cudaSuccess);
  cudaFree(dW);
  cudaFree(dOut);
  REQUIRE(allFinite(got));
  REQUIRE(relErr(got, ref) < 1e-5);
}
