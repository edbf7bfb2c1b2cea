// mesh_quantity_test.cpp — the mesh's quantities (app/faceplay/mesh_quantity.h, error_heatmap.h): the player's list,
// one shown at a time, lookups by key and shortcut; the error heatmap asks the evaluator for ‖o − o_dense‖, follows
// the frame's max (or keeps a fixed one) and styles the draw; a quantity written in one place (here, in this test)
// reaches the mesh and the draw options through the same calls. No GL (render::NullRenderer's mesh).
#include <catch2/catch.hpp>
#include <cmath>

#include "app/faceplay/error_heatmap.h"
#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/scene_view.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "core/sparse_operators.h"
#include "render/null_renderer.h"

using namespace fplay;

namespace {
/// A second per-vertex quantity, as a feature would add one: values it computes itself (here: vertex index / V).
class VertexIndexTint final : public app::MeshQuantity {
 public:
  const char* key() const override { return "index"; }
  const char* title() const override { return "Vertex index"; }
  char shortcut() const override { return 'I'; }
  void update(const app::FrameEvaluator&, render::VertexSink& mesh) override {
    std::vector<float> v(static_cast<std::size_t>(mesh.nVertices()));
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i) / float(v.size());
    mesh.writeScalars(v.data());
  }
  void style(render::DrawOptions& o) const override { o.scalars = render::ScalarColoring{1.0f}; }
  void drawUi(const app::AppContext&) override {}
};
}  // namespace

TEST_CASE("mesh_quantity: the player's quantities, one shown at a time", "[app]") {
  app::MeshQuantities q;
  REQUIRE(q.size() == 2);
  REQUIRE(q.keys() == std::vector<std::string>{"heatmap", "influence"});
  REQUIRE(q.withShortcut('I') == q.find("influence"));
  app::MeshQuantity* heat = q.find("heatmap");
  REQUIRE(heat);
  REQUIRE(std::string(heat->title()) == "Error heatmap");
  REQUIRE(q.withShortcut('H') == heat);
  REQUIRE(q.withShortcut('Q') == nullptr);
  REQUIRE(q.find("nosuch") == nullptr);
  REQUIRE(q.shown() == nullptr);
  q.toggle(*heat);
  REQUIRE(q.shown() == heat);
  app::MeshQuantity& tint = q.add(std::make_unique<VertexIndexTint>());
  q.show(tint, true);  // showing one hides the others
  REQUIRE_FALSE(heat->shown());
  REQUIRE(q.shown() == &tint);
  q.show(tint, false);
  REQUIRE(q.shown() == nullptr);
  render::DrawOptions o;
  q.style(o);
  REQUIRE_FALSE(o.scalars);  // nothing shown: lit
}

TEST_CASE("mesh_quantity: the error heatmap is |o - o_dense| per vertex, its range and style", "[app]") {
  const core::Rig rig = test::tinyRig();
  const auto dense = core::makeDenseOperator(rig.B);
  const auto csr = core::makeCsrOperator(rig.B, 0.3f);  // drops the 0.25 and 0.1 entries
  app::CpuFrameEvaluator ev(rig, *csr, dense.get());
  render::NullMesh mesh(rig.nVertices(), rig.triangles);
  app::MeshQuantities q;
  auto& heat = dynamic_cast<app::ErrorHeatmap&>(*q.find("heatmap"));
  Eigen::VectorXf x(4);
  x << 0.0f, 1.0f, 1.0f, 1.0f;
  app::FrameTimings t;

  REQUIRE_FALSE(heat.autoRange);  // a fixed range by default (the auto range is tested here)
  heat.autoRange = true;
  app::evaluateInto(ev, x, mesh, q, t);  // hidden: no reference frame, no scalars
  REQUIRE(t.heatmap == 0.0);
  REQUIRE(heat.max == 0.01f);

  q.show(heat, true);
  app::evaluateInto(ev, x, mesh, q, t);
  const float expected = std::sqrt(0.25f * 0.25f + 0.1f * 0.1f);
  REQUIRE(mesh.scalars()[4] == Approx(expected));
  REQUIRE(heat.frameMax() == Approx(expected));
  REQUIRE(heat.max == Approx(expected));  // auto range
  const render::DrawOptions o = app::sceneDrawOptions(render::DrawOptions(), q);
  REQUIRE(o.scalars);
  REQUIRE(o.scalars->max == heat.max);

  heat.autoRange = false;
  heat.max = 0.5f;
  app::evaluateInto(ev, Eigen::VectorXf::Zero(4), mesh, q, t);
  REQUIRE(heat.frameMax() == 0.0f);
  REQUIRE(heat.max == 0.5f);  // a fixed max stays
  heat.autoRange = true;
  app::evaluateInto(ev, Eigen::VectorXf::Zero(4), mesh, q, t);
  REQUIRE(heat.max == 1e-6f);  // the floor of the auto range
}

TEST_CASE("mesh_quantity: the heatmap reads out in mm on a known cm rig, over a fixed range by default", "[app]") {
  app::ErrorHeatmap heat;
  core::Rig rig = test::tinyRig();
  heat.setRig(rig);  // "tiny": unit unknown → mesh units, top = 1e-3 of the bounding-box diagonal
  REQUIRE_FALSE(heat.unit().known());
  const float diagonal = (rig.n.colwise().maxCoeff() - rig.n.colwise().minCoeff()).norm();
  REQUIRE(heat.max == Approx(app::ErrorHeatmap::kDefaultTopOfDiagonal * diagonal));
  rig.name = "demo-small";  // the demo rigs are cm
  heat.setRig(rig);
  REQUIRE(heat.unit().name == "mm");
  REQUIRE(heat.max == Approx(app::ErrorHeatmap::kDefaultTopMm / 10.0f));  // 0.5 mm = 0.05 cm
  REQUIRE(heat.toReadout(heat.max) == Approx(app::ErrorHeatmap::kDefaultTopMm));
  heat.fixedTop = 2.0f;  // the user's top (readout unit) survives a new rig
  heat.setRig(rig);
  REQUIRE(heat.max == Approx(0.2f));
  heat.meshUnitOption = "m";
  heat.setRig(rig);
  REQUIRE(heat.max == Approx(0.002f));
}

TEST_CASE("mesh_quantity: the heatmap legend window shows its title once (painted), the caption only the unit",
          "[app]") {
  app::ErrorHeatmap heat;
  core::Rig rig = test::tinyRig();
  rig.name = "demo-small";  // cm → mm
  heat.setRig(rig);
  const std::string title = app::ErrorHeatmap::legendTitle("hss-banded");
  REQUIRE(title == "|o - o_dense| (hss-banded vs dense)");
  REQUIRE(heat.windowCaption() == "per vertex, in mm");  // issue 12: it repeated the painted title
  REQUIRE(heat.windowCaption().find("o_dense") == std::string::npos);
  rig.name = "tiny";
  heat.setRig(rig);
  REQUIRE(heat.windowCaption() == "per vertex, in mesh units");
}

TEST_CASE("mesh_quantity: a quantity of its own writes the mesh's scalars and styles the draw", "[app]") {
  const core::Rig rig = test::tinyRig();
  const auto dense = core::makeDenseOperator(rig.B);
  app::CpuFrameEvaluator ev(rig, *dense, dense.get());
  render::NullRenderer r;
  const auto mesh = r.createMesh(rig.nVertices(), rig.triangles);
  app::MeshQuantities q;
  q.show(q.add(std::make_unique<VertexIndexTint>()), true);
  app::FrameTimings t;
  app::evaluateInto(ev, Eigen::VectorXf::Zero(4), *mesh, q, t);
  const auto& m = dynamic_cast<const render::NullMesh&>(*mesh);
  REQUIRE(m.scalars()[0] == 0.0f);
  REQUIRE(m.scalars()[8] == Approx(8.0f / 9.0f));
  REQUIRE(t.heatmap == 0.0);  // the heatmap is hidden, so the evaluator skipped the reference frame
  r.drawMesh(*mesh, render::OrbitCamera(), {0, 0, 10, 10}, app::sceneDrawOptions(render::DrawOptions(), q));
  REQUIRE(r.draws().back().options.scalars->max == 1.0f);
}
