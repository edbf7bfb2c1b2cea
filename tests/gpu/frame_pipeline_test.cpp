// frame_pipeline_test.cpp — gpu::FramePipeline (the whole frame from x on the device, one CUDA graph) against
// core::evaluateFrame on the same rig and the representation's CPU operator: the demo rig (in-betweens,
// correctives, jaw) with the dense, hss, hss-banded and flat device operators; graph replay with changing x and
// alternating output buffers; the launches path without a graph; bad input. Outputs are poisoned with NaN first.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/dense_operator.h"
#include "core/demo_rig.h"
#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "core/rig_eval.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/device_operator.h"
#include "gpu/frame_pipeline.h"

using namespace fplay;

namespace {

struct Outputs {
  gpu::DeviceBuffer<float> o, N;
  explicit Outputs(int V) : o(3 * std::size_t(V)), N(3 * std::size_t(V)) {}
  void poison() {
    const std::vector<float> nan(o.size(), std::numeric_limits<float>::quiet_NaN());
    FPLAY_CUDA_CHECK(cudaMemcpy(o.data(), nan.data(), o.bytes(), cudaMemcpyHostToDevice));
    FPLAY_CUDA_CHECK(cudaMemcpy(N.data(), nan.data(), N.bytes(), cudaMemcpyHostToDevice));
  }
};

std::vector<float> download(const float* d, std::size_t n) {
  std::vector<float> h(n);
  FPLAY_CUDA_CHECK(cudaMemcpy(h.data(), d, n * sizeof(float), cudaMemcpyDeviceToHost));
  return h;
}

double relErr(const std::vector<float>& a, const float* ref, std::size_t n) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = double(a[i]) - double(ref[i]);
    num += d * d;
    den += double(ref[i]) * double(ref[i]);
  }
  REQUIRE(den > 0.0);  // a zero reference would make any output pass
  return std::sqrt(num / den);
}

/// One frame on the device vs evaluateFrame: w bit-identical, o and N within 1e-5 (relative, Frobenius).
void requireFrame(gpu::FramePipeline& pipe, const core::Rig& rig, const core::BlendshapeOperator& M,
                  const Eigen::VectorXf& x, Outputs& out) {
  out.poison();
  pipe.evaluate(x, out.o.data(), out.N.data());
  pipe.synchronize();
  const core::Frame ref = core::evaluateFrame(rig, M, x);
  const std::size_t n3 = 3 * std::size_t(rig.nVertices());
  const std::vector<float> w = download(pipe.d_weights(), std::size_t(rig.nTargets()));
  REQUIRE(std::memcmp(w.data(), ref.w.data(), w.size() * sizeof(float)) == 0);
  // core::Positions is row-major V x 3: the same xyz-interleaved layout as the device arrays
  const std::vector<float> o = download(out.o.data(), n3), N = download(out.N.data(), n3);
  for (float v : o) REQUIRE(std::isfinite(v));
  CHECK(relErr(o, ref.positions.data(), n3) < 1e-5);
  CHECK(relErr(N, ref.normals.data(), n3) < 1e-5);
}

Eigen::VectorXf randomControls(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Eigen::VectorXf x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

}  // namespace

TEST_CASE("frame_pipeline: the whole frame from x matches evaluateFrame for every device operator", "[gpu]") {
  const core::Rig rig = core::makeDemoRig({0});
  REQUIRE(rig.jaw.present);
  core::HssOptions ho;
  ho.banded = GENERATE(core::BandedMode::None, core::BandedMode::All);
  const core::HssMatrix H = core::buildHss(rig.B, ho);
  auto flat = std::make_shared<const core::HssFlat>(core::flattenHss(H));
  const auto denseCpu = core::makeDenseOperator(rig.B);
  const auto hssCpu = core::makeHssOperator(H);
  const auto flatCpu = core::makeHssFlatOperator(flat);
  struct Case {
    const char* name;
    const core::BlendshapeOperator* cpu;
    std::function<std::unique_ptr<gpu::DeviceOperator>()> make;
  };
  const std::vector<Case> cases = {
      {"dense", denseCpu.get(), [&] { return gpu::makeDeviceOperator(rig.B, nullptr); }},
      {"hss", hssCpu.get(), [&] { return gpu::makeDeviceOperator(rig.B, &H); }},
      {"flat", flatCpu.get(), [&] { return gpu::makeDeviceOperator(*flat); }},
  };
  for (const Case& c : cases)
    for (bool graph : {true, false}) {
      CAPTURE(c.name, core::toString(ho.banded), graph);
      gpu::FramePipelineOptions po;
      po.useGraph = graph;
      gpu::FramePipeline pipe(rig, c.make(), po);
      REQUIRE(pipe.nVertices() == rig.nVertices());
      std::mt19937 rng(11);
      Outputs a(rig.nVertices()), b(rig.nVertices());
      requireFrame(pipe, rig, *c.cpu, Eigen::VectorXf::Zero(rig.nControls()), a);  // rest: T = I
      for (int frame = 0; frame < 6; ++frame) {  // changing x, alternating outputs: two cached graphs replayed
        CAPTURE(frame);
        requireFrame(pipe, rig, *c.cpu, randomControls(rig.nControls(), rng), frame % 2 ? b : a);
      }
    }
}

TEST_CASE("frame_pipeline: back-to-back frames without a wait each read their own x", "[gpu]") {
  const core::Rig rig = core::makeDemoRig({0});
  const auto cpu = core::makeDenseOperator(rig.B);
  gpu::FramePipeline pipe(rig, gpu::makeDeviceOperator(rig.B, nullptr));
  std::mt19937 rng(5);
  const Eigen::VectorXf x1 = randomControls(rig.nControls(), rng), x2 = randomControls(rig.nControls(), rng);
  Outputs a(rig.nVertices()), b(rig.nVertices());
  a.poison();
  b.poison();
  pipe.evaluate(x1, a.o.data(), a.N.data());
  pipe.evaluate(x2, b.o.data(), b.N.data());  // overwrites the pinned x only after frame 1 has read it
  pipe.synchronize();
  const std::size_t n3 = 3 * std::size_t(rig.nVertices());
  const core::Frame r1 = core::evaluateFrame(rig, *cpu, x1), r2 = core::evaluateFrame(rig, *cpu, x2);
  CHECK(relErr(download(a.o.data(), n3), r1.positions.data(), n3) < 1e-5);
  CHECK(relErr(download(b.o.data(), n3), r2.positions.data(), n3) < 1e-5);
}

TEST_CASE("frame_pipeline: bad input names the field", "[gpu]") {
  const core::Rig rig = core::makeDemoRig({0});
  REQUIRE_THROWS_WITH(gpu::FramePipeline(rig, nullptr), Catch::Contains("M: expected a device operator"));
  const Eigen::MatrixXf wrong = Eigen::MatrixXf::Zero(rig.B.rows() - 3, rig.B.cols());
  REQUIRE_THROWS_WITH(gpu::FramePipeline(rig, gpu::makeDeviceOperator(wrong, nullptr)),
                      Catch::Contains("the rig's 3V x T"));
  gpu::FramePipelineOptions po;
  po.graphCache = 0;
  REQUIRE_THROWS_WITH(gpu::FramePipeline(rig, gpu::makeDeviceOperator(rig.B, nullptr), po),
                      Catch::Contains("graphCache: expected >= 1, got 0"));
  gpu::FramePipeline pipe(rig, gpu::makeDeviceOperator(rig.B, nullptr));
  Outputs a(rig.nVertices());
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  x[1] = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_WITH(pipe.evaluate(x, a.o.data(), a.N.data()),
                      Catch::Contains("control 1 '" + rig.rules.controls[1] + "': expected a finite value"));
  REQUIRE_THROWS_WITH(pipe.evaluate(Eigen::VectorXf::Zero(2), a.o.data(), a.N.data()),
                      Catch::Contains("expected " + std::to_string(rig.nControls()) + " control values, got 2"));
  REQUIRE_THROWS_WITH(pipe.evaluate(Eigen::VectorXf::Zero(rig.nControls()), nullptr, a.N.data()),
                      Catch::Contains("expected device pointers"));
}
