// null_renderer_test.cpp — render::NullRenderer, the Renderer without GL: meshes validate their indices like
// VertexBuffers and keep what an evaluator wrote, clears and draws are recorded, readPixels is the clear colour,
// and the failMaps hook makes a sink fail mid-frame. No EGL context or display is needed.
#include <catch2/catch.hpp>

#include "app/faceplay/frame_evaluator.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "core/rig_eval.h"
#include "render/gl_check.h"
#include "render/null_renderer.h"

using namespace fplay;

TEST_CASE("null_renderer: meshes keep what the evaluator wrote; draws are recorded", "[app]") {
  const core::Rig rig = test::tinyRig();
  render::NullRenderer r;
  const std::unique_ptr<render::MeshBuffers> mesh = r.createMesh(rig.nVertices(), rig.triangles);
  REQUIRE(mesh->nVertices() == 9);
  REQUIRE(mesh->nTriangles() == 8);
  REQUIRE(mesh->nEdges() == 16);  // as VertexBuffers counts them (render_test)
  REQUIRE(mesh->glBuffers().positions == 0);

  const auto dense = core::makeDenseOperator(rig.B);
  app::CpuFrameEvaluator ev(rig, *dense, nullptr);
  Eigen::VectorXf x(4);
  x << 0.5f, 1.0f, 0.6f, 0.2f;
  app::FrameTimings t;
  ev.evaluate(x, *mesh, t);
  const core::Frame f = core::evaluateFrame(rig, *dense, x);
  const core::Positions& P = f.positions;
  const core::Positions& N = f.normals;
  const auto& m = dynamic_cast<const render::NullMesh&>(*mesh);
  REQUIRE(m.mapCount() == 1);
  for (int i = 0; i < 3 * rig.nVertices(); ++i) {
    REQUIRE(m.positions()[i] == P.data()[i]);
    REQUIRE(m.normals()[i] == N.data()[i]);
  }
  const std::vector<float> s = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  mesh->writeScalars(s.data());
  REQUIRE(m.scalars() == s);

  r.clear(40, 30, Eigen::Vector3f(1.0f, 0.5f, 0.0f));
  render::DrawOptions o;
  o.wireframe = true;
  o.scalars = render::ScalarColoring{0.25f};
  render::OrbitCamera cam;
  cam.yaw = 0.3f;
  r.drawMesh(*mesh, cam, {4, 5, 20, 10}, o);
  REQUIRE(r.clears() == 1);
  REQUIRE(r.draws().size() == 1);
  const auto& d = r.draws()[0];
  REQUIRE(d.mesh == mesh.get());
  REQUIRE(d.viewport.x == 4);
  REQUIRE(d.viewport.height == 10);
  REQUIRE(d.options.wireframe);
  REQUIRE(d.options.scalars->max == 0.25f);
  REQUIRE(d.camera.yaw == 0.3f);
  const render::Image img = r.readPixels(40, 30);
  REQUIRE(img.width == 40);
  REQUIRE(img.pixels.size() == 40u * 30u * 4u);
  REQUIRE(int(img.pixels[0]) == 255);
  REQUIRE(int(img.pixels[1]) == 128);
  REQUIRE(int(img.pixels[2]) == 0);
  REQUIRE(int(img.pixels[3]) == 255);
  r.forget();
  REQUIRE(r.draws().empty());
  REQUIRE(r.clears() == 0);
}

TEST_CASE("null_renderer: bad meshes, viewports and foreign meshes are rejected; failMaps fails a frame", "[app]") {
  render::NullRenderer r;
  core::Triangles t(1, 3);
  t << 0, 1, 5;
  REQUIRE_THROWS_WITH(r.createMesh(3, t), Catch::Contains("NullMesh: triangle 0: vertex index: expected 0..2, got 5"));
  REQUIRE_THROWS_WITH(r.createMesh(0, t), Catch::Contains("nVertices: expected > 0, got 0"));
  const auto mesh = r.createMesh(3, core::Triangles(0, 3));
  REQUIRE_THROWS_WITH(r.drawMesh(*mesh, render::OrbitCamera(), {0, 0, 0, 10}, {}),
                      Catch::Contains("viewport: size: expected > 0 x > 0, got 0x10"));
  REQUIRE_THROWS_WITH(r.clear(0, 1, Eigen::Vector3f::Zero()), Catch::Contains("got 0x1"));
  REQUIRE_THROWS_WITH(r.readPixels(1, -1), Catch::Contains("got 1x-1"));

  class Foreign final : public render::MeshBuffers {
   public:
    int nVertices() const override { return 1; }
    int nTriangles() const override { return 0; }
    int nEdges() const override { return 0; }
    render::HostVertexView mapHost(bool) override { return {}; }
    void unmapHost() override {}
    void writeScalars(const float*) override {}
    render::GlBufferNames glBuffers() const override { return {}; }
    void setColors(const core::Colors&) override {}
    bool hasColors() const override { return false; }
    void setSurface(const core::Surface&, const core::TexCoords&) override {}
  } foreign;
  REQUIRE_THROWS_WITH(r.drawMesh(foreign, render::OrbitCamera(), {0, 0, 1, 1}, {}),
                      Catch::Contains("expected one made by this renderer"));
  REQUIRE(r.draws().empty());

  auto& m = dynamic_cast<render::NullMesh&>(*mesh);
  m.failMaps = true;
  REQUIRE_THROWS_AS(m.mapHost(false), render::GlError);
  REQUIRE(m.mapCount() == 1);
}

TEST_CASE("null_renderer: uniqueEdges lists each edge once, sorted", "[app]") {
  core::Triangles t(2, 3);
  t << 0, 1, 2, 2, 1, 3;
  REQUIRE(render::uniqueEdges(4, t, "x") == std::vector<std::uint32_t>{0, 1, 0, 2, 1, 2, 1, 3, 2, 3});
}

TEST_CASE("null_renderer: a rig's colours reach its mesh; none leave it on the base colour", "[app]") {
  render::NullRenderer r;
  core::Triangles t(1, 3);
  t << 0, 1, 2;
  const auto mesh = r.createMesh(3, t);
  render::applyRigColors(*mesh, core::Colors(0, 3));
  REQUIRE_FALSE(mesh->hasColors());
  core::Colors c(3, 3);
  c << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  render::applyRigColors(*mesh, c);
  REQUIRE(mesh->hasColors());
  REQUIRE(dynamic_cast<render::NullMesh&>(*mesh).colors() == c);
  REQUIRE_THROWS_WITH(mesh->setColors(core::Colors(2, 3)), Catch::Contains("expected 3 rows, got 2"));
}
