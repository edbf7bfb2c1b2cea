// activation_gpu_test.cpp — gpu::ActivationGpu (f(x) and T(x) on the device) against core::activate and
// core::jawAffine / core::jawTransform, on the demo rig (primaries, in-betweens, correctives, jaw) and on a rig of
// one target. Device outputs are poisoned with NaN first: an element the kernel does not write fails.
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/activation_table.h"
#include "core/demo_rig.h"
#include "core/jaw.h"
#include "core/rig_rules.h"
#include "gpu/activation_gpu.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"

using namespace fplay;

namespace {

struct DeviceResult {
  std::vector<float> w;
  core::JawAffineF T;
};

DeviceResult runOnDevice(const gpu::ActivationGpu& dev, const Eigen::VectorXf& x) {
  gpu::DeviceBuffer<float> d_x = gpu::uploadBuffer(x.data(), static_cast<std::size_t>(x.size()));
  const std::vector<float> nan(std::max(dev.nTargets(), 1), std::numeric_limits<float>::quiet_NaN());
  gpu::DeviceBuffer<float> d_w = gpu::uploadBuffer(nan.data(), nan.size());
  core::JawAffineF poisoned;
  for (float& v : poisoned.L) v = std::numeric_limits<float>::quiet_NaN();
  poisoned.identity = -1;
  gpu::DeviceBuffer<core::JawAffineF> d_T = gpu::uploadBuffer(&poisoned, 1);
  dev.evaluate(d_x.data(), d_w.data(), d_T.data(), nullptr);
  FPLAY_CUDA_CHECK(cudaDeviceSynchronize());
  DeviceResult r;
  r.w.resize(dev.nTargets());
  if (!r.w.empty()) FPLAY_CUDA_CHECK(cudaMemcpy(r.w.data(), d_w.data(), r.w.size() * sizeof(float), cudaMemcpyDeviceToHost));
  FPLAY_CUDA_CHECK(cudaMemcpy(&r.T, d_T.data(), sizeof r.T, cudaMemcpyDeviceToHost));
  return r;
}

}  // namespace

TEST_CASE("activation_gpu: w = f(x) on the device is bit-identical to core::activate; T matches jawTransform", "[gpu]") {
  const core::Rig rig = core::makeDemoRig({0});
  const core::ActivationTable table = core::compileActivation(rig.rules, rig.jaw);
  const int blockSize = GENERATE(32, 128, 1024);
  CAPTURE(blockSize);
  gpu::ActivationGpuOptions opt;
  opt.blockSize = blockSize;
  const gpu::ActivationGpu dev(table, opt);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.25f, 1.25f);
  for (int trial = 0; trial < 10; ++trial) {
    CAPTURE(trial);
    Eigen::VectorXf x(rig.nControls());
    for (int c = 0; c < x.size(); ++c) x[c] = trial == 0 ? 0.0f : u(rng);
    const DeviceResult r = runOnDevice(dev, x);
    const Eigen::VectorXf ref = core::activate(rig.rules, x);
    if (trial > 0) REQUIRE(ref.norm() > 0.0f);  // no vacuous pass on all-zero weights
    REQUIRE(std::memcmp(r.w.data(), ref.data(), r.w.size() * sizeof(float)) == 0);
    const core::JawAffineF host = core::jawAffine(table.jaw, x.data());
    REQUIRE(r.T.identity == host.identity);
    if (trial == 0) REQUIRE(r.T.identity == 1);
    const Eigen::Affine3f T = core::jawTransform(rig.jaw, core::jawParameters(rig.jaw, x));
    const float scale = std::max(1.0f, rig.jaw.pivot.norm());
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) REQUIRE(r.T.L[3 * i + k] == Approx(T.linear()(i, k)).margin(2e-6));
      REQUIRE(r.T.t[i] == Approx(T.translation()[i]).margin(4e-6 * scale));
    }
  }
}

TEST_CASE("activation_gpu: one target, no jaw", "[gpu]") {
  core::RigRules rules = core::allPrimaryRules({"only"});
  const core::ActivationTable table = core::compileActivation(rules, core::JawRig());
  const gpu::ActivationGpu dev(table);
  Eigen::VectorXf x(1);
  x[0] = 0.375f;
  const DeviceResult r = runOnDevice(dev, x);
  REQUIRE(r.w == std::vector<float>{0.375f});
  REQUIRE(r.T.identity == 1);
  REQUIRE(r.T.L[0] == 1.0f);
}

TEST_CASE("activation_gpu: bad options are refused", "[gpu]") {
  const core::ActivationTable table = core::compileActivation(core::allPrimaryRules({"a"}), core::JawRig());
  gpu::ActivationGpuOptions opt;
  opt.blockSize = 48;
  REQUIRE_THROWS_WITH(gpu::ActivationGpu(table, opt), Catch::Contains("blockSize") && Catch::Contains("48"));
}
