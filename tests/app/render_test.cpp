// render_test.cpp — the GL renderer in-process through EGL (Mesa llvmpipe / NVIDIA): VertexBuffers written through
// the VertexSink mapping are what GlRenderer draws (pixels change where the mesh moves), shading modes differ, its
// read-back is the offscreen target's, errors. (The same calls without GL: null_renderer_test.cpp.)
#include <catch2/catch.hpp>

#include "app/faceplay/frame_evaluator.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "render/egl_context.h"
#include "render/gl_check.h"
#include "render/gl_renderer.h"
#include "render/null_renderer.h"
#include "render/offscreen_target.h"
#include "render/vertex_buffers.h"

using namespace fplay;

namespace {
std::size_t nonBackground(const render::Image& img) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 4)
    if (std::abs(int(img.pixels[i]) - int(0.22f * 255 + 0.5f)) > 3) ++n;
  return n;
}
}  // namespace

TEST_CASE("render: mapped vertex buffers are drawn; modes and poses change pixels", "[app]") {
  render::EglContext gl;
  INFO("GL: " << gl.rendererString() << " via " << gl.mode());
  const core::Rig rig = test::tinyRig();
  const auto dense = core::makeDenseOperator(rig.B);
  render::OffscreenTarget target(64, 64);
  render::VertexBuffers mesh(rig.nVertices(), rig.triangles);
  REQUIRE(mesh.nEdges() == 16);  // 3x3 grid: 12 boundary+inner axis edges + 4 diagonals
  REQUIRE(mesh.glBuffers().positions != 0);
  render::GlRenderer renderer;
  render::OrbitCamera cam;
  cam.frame(rig.n);
  app::CpuFrameEvaluator ev(rig, *dense, dense.get());
  app::FrameTimings t;
  auto draw = [&](const render::DrawOptions& o) {
    renderer.clear(64, 64, o.background);
    renderer.drawMesh(mesh, cam, {0, 0, 64, 64}, o);
  };

  target.bind();
  ev.evaluate(Eigen::VectorXf::Zero(4), mesh, t);
  draw({});
  const render::Image rest = target.read();
  REQUIRE(nonBackground(rest) > 64 * 64 / 4);  // the quad covers a good part of the view

  Eigen::VectorXf x(4);
  x << 1.0f, 1.0f, 0.0f, 1.0f;
  ev.evaluate(x, mesh, t);
  draw({});
  const render::Image posed = target.read();
  REQUIRE(render::compareImages(posed, renderer.readPixels(64, 64)).meanAbs == 0.0);  // one read-back
  REQUIRE(render::compareImages(rest, posed).fractionDiffering > 0.01);

  render::DrawOptions wire;
  wire.wireframe = true;
  draw(wire);
  REQUIRE(render::compareImages(posed, target.read()).fractionDiffering > 0.01);
  render::DrawOptions heat;
  heat.scalars = render::ScalarColoring{};
  draw(heat);
  REQUIRE(render::compareImages(posed, target.read()).meanAbs > 5.0);
  render::glCheck("render_test");
}

TEST_CASE("render: invalid sizes and indices are rejected", "[app]") {
  render::EglContext gl;
  REQUIRE_THROWS_WITH(render::OffscreenTarget(0, 10), Catch::Contains("expected 1..16384 x 1..16384, got 0x10"));
  core::Triangles t(1, 3);
  t << 0, 1, 5;
  REQUIRE_THROWS_WITH(render::VertexBuffers(3, t), Catch::Contains("triangle 0: vertex index: expected 0..2, got 5"));
  REQUIRE_THROWS_WITH(render::VertexBuffers(0, t), Catch::Contains("nVertices: expected > 0, got 0"));
  render::GlRenderer renderer;
  const render::NullMesh foreign(3, core::Triangles(0, 3));
  REQUIRE_THROWS_WITH(renderer.drawMesh(foreign, render::OrbitCamera(), {0, 0, 8, 8}, {}),
                      Catch::Contains("expected one made by this renderer"));
}
