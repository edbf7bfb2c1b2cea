// gpu_cuda_frame_evaluator_test.cpp — app::CudaFrameEvaluator (app/faceplay/cuda_frame_evaluator.h) writes what
// CpuFrameEvaluator writes, for dense, hss and hss-banded on the small demo rig: into a HostVertexSink (host-copy
// path) and into real GL VBOs through EGL (CUDA–GL interop when GL runs on the CUDA device, else the host copy; the
// test says which it exercised), heatmap scalars included (computed on the device). Needs a CUDA device:
// fplay_tests_app_gpu exits 77 (Skipped) without one (tests/main_gpu.cpp).
#include <catch2/catch.hpp>
#include <epoxy/gl.h>

#include <cmath>
#include <limits>
#include <vector>

#include "app/faceplay/cuda_frame_evaluator.h"
#include "app/faceplay/evaluator_device.h"
#include "app/faceplay/representation_set.h"
#include "app_test_rig.h"
#include "core/demo_rig.h"
#include "core/rig_rules.h"
#include "render/egl_context.h"
#include "render/vertex_buffers.h"

using namespace fplay;

namespace {

std::shared_ptr<const core::Rig> smallDemoRig() {
  static const auto rig = [] {
    core::DemoRigOptions o;
    o.resolution = 0;
    return std::make_shared<const core::Rig>(core::makeDemoRig(o));
  }();
  return rig;
}

Eigen::VectorXf demoPose(const core::Rig& rig, unsigned seed) {
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  for (int i = 0; i < x.size(); ++i) x[i] = 0.5f + 0.5f * std::sin(1.7f * float(i) + float(seed));
  return x;
}

/// max_i |a_i − b_i| (+inf when a holds a non-finite value: an element the evaluator did not write).
double maxAbsDiff(const float* a, const float* b, std::size_t n) {
  double m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(a[i])) return std::numeric_limits<double>::infinity();
    m = std::max(m, std::abs(double(a[i]) - double(b[i])));
  }
  return m;
}

double meshSize(const core::Positions& n) { return (n.colwise().maxCoeff() - n.colwise().minCoeff()).norm(); }

/// Requires positions within 1e-5 · mesh size and normals within 1e-4 of the CPU evaluator's.
void requireClose(const core::Rig& rig, const float* positions, const float* normals, const app::CpuFrameEvaluator& cpu) {
  const std::size_t n = 3 * static_cast<std::size_t>(rig.nVertices());
  REQUIRE(cpu.positions().norm() > 0.0f);
  const double dP = maxAbsDiff(positions, cpu.positions().data(), n), dN = maxAbsDiff(normals, cpu.normals().data(), n);
  INFO("max |positions - CPU| = " << dP << " (mesh size " << meshSize(rig.n) << "), max |normals - CPU| = " << dN);
  REQUIRE(dP <= 1e-5 * meshSize(rig.n));
  REQUIRE(dN <= 1e-4);
}

}  // namespace

TEST_CASE("cuda_frame_evaluator: dense, hss, hss-banded into a host sink match the CPU evaluator", "[gpu]") {
  const auto rig = smallDemoRig();
  app::RepresentationSet reps(rig);
  const std::string repr = GENERATE("dense", "hss", "hss-banded");
  CAPTURE(repr);
  const core::BlendshapeOperator& M = reps.get(core::parseRepresentation(repr));
  app::CudaFrameEvaluator gpu(*rig, M, reps.hssMatrix(core::parseRepresentation(repr)), &reps.dense());
  app::CpuFrameEvaluator cpu(*rig, M, &reps.dense());
  REQUIRE(gpu.representation() == repr);
  REQUIRE(gpu.device().rfind("CUDA ", 0) == 0);
  const int V = rig->nVertices();
  for (unsigned seed = 0; seed < 3; ++seed) {
    CAPTURE(seed);
    const Eigen::VectorXf x = demoPose(*rig, seed);
    render::HostVertexSink sink(V);
    {  // poison: every element must be written
      render::HostVertexView v = sink.mapHost(false);
      std::fill(v.positions, v.positions + 3 * V, std::numeric_limits<float>::quiet_NaN());
      std::fill(v.normals, v.normals + 3 * V, std::numeric_limits<float>::quiet_NaN());
    }
    app::FrameTimings t, tc;
    gpu.evaluate(x, sink, t);
    render::HostVertexSink cpuSink(V);
    cpu.evaluate(x, cpuSink, tc);
    requireClose(*rig, sink.positions().data(), sink.normals().data(), cpu);
    REQUIRE(gpu.weights() == core::activate(rig->rules, x));
    REQUIRE(gpu.transfer() == "host copy");
    REQUIRE(t.matvec > 0.0);
    REQUIRE(t.normals > 0.0);
    REQUIRE(t.lbs >= 0.0);
    REQUIRE(t.upload > 0.0);
  }
}

TEST_CASE("cuda_frame_evaluator: heatmap frames on the device match the CPU evaluator's map", "[gpu]") {
  const auto rig = smallDemoRig();
  app::RepresentationSet reps(rig);
  const auto repr = GENERATE(core::Representation::HssBanded, core::Representation::Hss,
                             core::Representation::Dense);  // dense: the reference is its own upload
  CAPTURE(core::representationName(repr));
  const core::BlendshapeOperator& M = reps.get(repr);
  app::CudaFrameEvaluator gpu(*rig, M, reps.hssMatrix(repr), &reps.dense());
  app::CpuFrameEvaluator cpu(*rig, M, &reps.dense());
  gpu.setHeatmap(true);
  cpu.setHeatmap(true);
  REQUIRE(gpu.device().find("CPU") == std::string::npos);
  const int V = rig->nVertices();
  const double size = meshSize(rig->n);
  for (unsigned seed = 7; seed < 9; ++seed) {
    CAPTURE(seed);
    const Eigen::VectorXf x = demoPose(*rig, seed);
    render::HostVertexSink a(V), b(V);
    {  // poison: every scalar must be written
      render::HostVertexView v = a.mapHost(true);
      std::fill(v.scalars, v.scalars + V, std::numeric_limits<float>::quiet_NaN());
    }
    app::FrameTimings t, tc;
    gpu.evaluate(x, a, t);
    cpu.evaluate(x, b, tc);
    REQUIRE(gpu.transfer() == "host copy");
    requireClose(*rig, a.positions().data(), a.normals().data(), cpu);
    const double dE = maxAbsDiff(a.scalars().data(), b.scalars().data(), std::size_t(V));
    INFO("max |e - e_CPU| = " << dE << ", max e " << gpu.maxError() << " (CPU " << cpu.maxError() << ")");
    REQUIRE(dE <= 2e-5 * size);  // e inherits the rounding of o and of o_ref (each within requireClose's 1e-5)
    REQUIRE(std::abs(gpu.maxError() - cpu.maxError()) <= 2e-5 * size);
    REQUIRE(t.heatmap > 0.0);
    if (repr == core::Representation::Dense) {  // the same product twice: exactly no error
      REQUIRE(gpu.maxError() == 0.0f);
      REQUIRE(a.scalars() == std::vector<float>(std::size_t(V), 0.0f));
    } else {
      REQUIRE(cpu.maxError() > 0.0f);  // HSS differs from dense: the map is not trivially zero
    }
  }
  gpu.setHeatmap(false);
  render::HostVertexSink c(V);
  app::FrameTimings t;
  gpu.evaluate(demoPose(*rig, 9), c, t);
  REQUIRE(t.heatmap == 0.0);
  REQUIRE(gpu.transfer() == "host copy");
}

TEST_CASE("cuda_frame_evaluator: a non-dense heatmap reference is rejected", "[gpu]") {
  const auto rig = smallDemoRig();
  app::RepresentationSet reps(rig);
  REQUIRE_THROWS_WITH(app::CudaFrameEvaluator(*rig, reps.get(core::Representation::Hss), reps.hssMatrix(core::Representation::Hss),
                                                &reps.get(core::Representation::Csr)),
                      Catch::Contains("reference: expected the dense operator (its B is uploaded), got \"csr\""));
}

TEST_CASE("cuda_frame_evaluator: writes the GL vertex buffers (interop or host copy)", "[gpu]") {
  std::unique_ptr<render::EglContext> gl;
  try {
    gl = std::make_unique<render::EglContext>();
  } catch (const std::exception& e) {
    FAIL("no EGL context for the GL half of this test (install Mesa's libegl1 / libgl1-mesa-dri, or NVIDIA's EGL): "
         << e.what());
  }
  INFO("GL: " << gl->rendererString() << " via " << gl->mode());
  const auto rig = smallDemoRig();
  app::RepresentationSet reps(rig);
  const core::BlendshapeOperator& M = reps.get(core::Representation::Hss);
  app::CpuFrameEvaluator cpu(*rig, M, nullptr);
  const int V = rig->nVertices();
  render::VertexBuffers mesh(V, rig->triangles);
  app::FrameTimings t;
  render::HostVertexSink scratch(V);  // the CPU evaluator's sink
  std::vector<float> P(3 * std::size_t(V)), N(P.size());
  auto readBack = [&] {
    const render::GlBufferNames b = mesh.glBuffers();
    glBindBuffer(GL_ARRAY_BUFFER, b.positions);
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float) * P.size()), P.data());
    glBindBuffer(GL_ARRAY_BUFFER, b.normals);
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float) * N.size()), N.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    REQUIRE(glGetError() == GL_NO_ERROR);
  };
  {
    app::CudaFrameEvaluator gpu(*rig, M, reps.hssMatrix(core::Representation::Hss), nullptr);
    for (unsigned seed = 0; seed < 2; ++seed) {  // the second frame reuses the registration
      CAPTURE(seed);
      const Eigen::VectorXf x = demoPose(*rig, 20 + seed);
      const std::vector<float> nan(P.size(), std::numeric_limits<float>::quiet_NaN());
      mesh.upload(nan.data(), nan.data());
      gpu.evaluate(x, mesh, t);
      cpu.evaluate(x, scratch, t);
      readBack();
      WARN("CUDA -> GL path exercised: " << gpu.transfer() << " (device: " << gpu.device() << ")");
      REQUIRE((gpu.transfer() == "GL interop" || gpu.transfer().rfind("host copy (", 0) == 0));
      requireClose(*rig, P.data(), N.data(), cpu);
    }
  }
  // the evaluator is gone (resources unregistered): a new one registers the same buffers again
  app::CudaFrameEvaluator again(*rig, M, reps.hssMatrix(core::Representation::Hss), nullptr);
  const Eigen::VectorXf x = demoPose(*rig, 30);
  again.evaluate(x, mesh, t);
  cpu.evaluate(x, scratch, t);
  readBack();
  requireClose(*rig, P.data(), N.data(), cpu);

  // a heatmap frame: the scalars VBO is written too (mapped with the others, or through the host copy)
  app::CudaFrameEvaluator heat(*rig, M, reps.hssMatrix(core::Representation::Hss), &reps.dense());
  app::CpuFrameEvaluator cpuHeat(*rig, M, &reps.dense());
  heat.setHeatmap(true);
  cpuHeat.setHeatmap(true);
  const std::vector<float> nan(P.size(), std::numeric_limits<float>::quiet_NaN());
  mesh.upload(nan.data(), nan.data(), nan.data());
  heat.evaluate(x, mesh, t);
  cpuHeat.evaluate(x, scratch, t);
  readBack();
  std::vector<float> S(static_cast<std::size_t>(V));
  glBindBuffer(GL_ARRAY_BUFFER, mesh.glBuffers().scalars);
  glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float) * S.size()), S.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  REQUIRE(glGetError() == GL_NO_ERROR);
  WARN("heatmap frame: " << heat.transfer());
  requireClose(*rig, P.data(), N.data(), cpuHeat);
  REQUIRE(cpuHeat.maxError() > 0.0f);
  REQUIRE(maxAbsDiff(S.data(), scratch.scalars().data(), S.size()) <= 2e-5 * meshSize(rig->n));
}

TEST_CASE("cuda_frame_evaluator: bad representation, missing matrix, mismatched input are rejected", "[gpu]") {
  const auto rig = smallDemoRig();
  app::RepresentationSet reps(rig);
  REQUIRE_THROWS_WITH(app::CudaFrameEvaluator(*rig, reps.get(core::Representation::Csr), nullptr, nullptr),
                      Catch::Contains("representation: expected dense, hss or hss-banded, got \"csr\""));
  REQUIRE_THROWS_WITH(app::CudaFrameEvaluator(*rig, reps.get(core::Representation::Hss), nullptr, nullptr),
                      Catch::Contains("representation \"hss\": expected its HssMatrix, got none"));
  const core::Rig tiny = test::tinyRig();
  REQUIRE_THROWS_WITH(app::CudaFrameEvaluator(tiny, reps.dense(), nullptr, nullptr), Catch::Contains("expected 27 x 5"));
  app::CudaFrameEvaluator gpu(*rig, reps.dense(), nullptr, nullptr);
  app::FrameTimings t;
  render::HostVertexSink small(3);
  REQUIRE_THROWS_WITH(gpu.evaluate(Eigen::VectorXf::Zero(rig->nControls()), small, t),
                      Catch::Contains("sink: expected " + std::to_string(rig->nVertices()) + " vertices, got 3"));
  render::HostVertexSink sink(rig->nVertices());
  REQUIRE_THROWS_WITH(gpu.evaluate(Eigen::VectorXf::Zero(2), sink, t),
                      Catch::Contains("x: expected " + std::to_string(rig->nControls()) + " control values, got 2"));
}

TEST_CASE("cuda_frame_evaluator: --device auto and cuda pick CUDA for dense / hss, the CPU for the rest", "[gpu]") {
  const auto rig = smallDemoRig();
  app::RepresentationSet reps(rig);
  std::string note;
  for (const char* device : {"auto", "cuda"}) {
    CAPTURE(device);
    using R = core::Representation;
    REQUIRE(app::makeFrameEvaluator(device, *rig, reps, R::Hss, &note)->device().rfind("CUDA ", 0) == 0);
    REQUIRE(note.empty());
    REQUIRE(app::makeFrameEvaluator(device, *rig, reps, R::Csr, &note)->device().rfind("CPU", 0) == 0);
  }
  REQUIRE_THAT(note, Catch::Contains("\"csr\" has no CUDA path"));
  REQUIRE(app::makeFrameEvaluator("cpu", *rig, reps, core::Representation::Dense, &note)->device().rfind("CPU", 0) ==
          0);
}
