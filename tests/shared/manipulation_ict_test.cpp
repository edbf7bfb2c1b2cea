// manipulation_ict_test.cpp — core/manipulation.h on ICT-FaceKit (../shared; 57 sculpted expressions, the jaw
// fitted as `facepack import` does): a reachable goal at a cheek is met, the symmetry plane is the mesh's x = 0 and
// the _L/_R and Left/Right controls pair up, the chin drives the fitted jaw, and a symmetric drag of an eyebrow
// moves the other brow by the mirrored displacement.
#include <catch2/catch.hpp>

#include "core/dense_operator.h"
#include "core/jaw_fit.h"
#include "core/manipulation.h"
#include "core/rig_eval.h"
#include "core/rig_io.h"
#include "test_paths.h"

using namespace fplay;

namespace {
const core::Rig& ict() {
  static const core::Rig rig = [] {
    core::Rig r = core::loadRig(test::ictModelDir());
    core::fitJaw(r);
    return r;
  }();
  return rig;
}
const core::BlendshapeOperator& ictDense() {
  static const auto M = core::makeDenseOperator(ict().B);
  return *M;
}
/// The vertex that control `name` moves most.
int mostMovedBy(const core::Rig& rig, const std::string& name) {
  const int j = rig.targetIndex(name);
  REQUIRE(j >= 0);
  int best = 0;
  float bn = 0.0f;
  for (int v = 0; v < rig.nVertices(); ++v) {
    const float n = rig.B.block<3, 1>(3 * v, j).norm();
    if (n > bn) bn = n, best = v;
  }
  return best;
}
}  // namespace

TEST_CASE("manipulation on ICT: a reachable goal is met; the jaw; symmetry", "[shared]") {
  const core::Rig& rig = ict();
  REQUIRE(rig.nTargets() == 57);
  REQUIRE(rig.jaw.present);
  const int C = rig.nControls();

  SECTION("reachable goal at the cheek") {
    core::ManipulationOptions o;
    o.alpha = o.beta = o.mu = 0.0;
    core::Manipulator man(rig, ictDense(), o);
    const int h = mostMovedBy(rig, "cheekSquint_L");
    Eigen::VectorXd x0 = Eigen::VectorXd::Constant(C, 0.1);
    man.click(h, x0);
    const double range = man.importance().maxCoeff();
    REQUIRE(man.activeShapes().size() >= 5);
    Eigen::VectorXd xs = x0;
    for (const core::ActiveShape& s : man.activeShapes()) xs[s.control] = 0.35 + 0.3 * std::sin(2.0 * s.control);
    const Eigen::Vector3d m = core::HandleModel(rig, ictDense(), {h}).positions(xs);
    REQUIRE((m - man.clickPosition()).norm() > 0.05 * range);
    const core::SolveResult r = man.drag(m);
    REQUIRE(r.stats.residual <= 1e-3 * range);
    const core::Positions P = core::evaluateFrame(rig, ictDense(), r.x.cast<float>()).positions;
    REQUIRE((P.row(h).transpose().cast<double>() - m).norm() <= 1e-3 * range);
  }
  SECTION("the chin drives the fitted jaw") {
    core::Manipulator man(rig, ictDense());
    REQUIRE(man.jawRbf().trained());
    const int chin = man.jawRbf().vertex();
    man.click(chin, Eigen::VectorXd::Zero(C));
    REQUIRE(man.drivesJaw());
    Eigen::VectorXd xs = Eigen::VectorXd::Zero(C);
    xs[rig.jaw.openControl] = 0.6;
    const Eigen::Vector3d m = core::HandleModel(rig, ictDense(), {chin}).positions(xs);
    const core::SolveResult r = man.drag(m);
    REQUIRE(r.stats.jaw);
    REQUIRE(r.x[rig.jaw.openControl] == Approx(0.6).margin(0.02));
    REQUIRE(r.stats.residual < 0.02 * (m - man.clickPosition()).norm());
  }
  SECTION("symmetry plane, control pairs and a symmetric brow drag") {
    core::ManipulationOptions o;
    o.symmetry = true;
    core::Manipulator man(rig, ictDense(), o);
    const core::RigSymmetry& s = man.symmetry();
    REQUIRE(std::abs(s.plane.normal.x()) > 0.999);
    REQUIRE(s.matched > rig.nVertices() * 9 / 10);
    for (const char* name : {"eyeBlink_L", "browDown_L", "mouthSmile_L", "mouthLeft", "jawLeft"}) {
      CAPTURE(name);
      const int c = rig.controlIndex(name);
      REQUIRE(c >= 0);
      REQUIRE(s.mirrorControl[static_cast<std::size_t>(c)] == rig.controlIndex(core::mirrorName(name)));
    }
    REQUIRE(s.mirrorControl[static_cast<std::size_t>(rig.controlIndex("jawOpen"))] == rig.controlIndex("jawOpen"));
    const int brow = mostMovedBy(rig, "browOuterUp_L");
    man.click(brow, Eigen::VectorXd::Zero(C));
    REQUIRE(man.mirrorVertex() >= 0);
    const core::HandleModel mm(rig, ictDense(), {man.mirrorVertex()});
    const Eigen::Vector3d q0 = mm.positions(Eigen::VectorXd::Zero(C));
    for (int k = 1; k <= 10; ++k) man.drag(man.clickPosition() + Eigen::Vector3d(0.0, 0.05 * k, 0.0));
    const Eigen::Vector3d dh = man.handlePosition() - man.clickPosition();
    const Eigen::Vector3d dm = mm.positions(man.x()) - q0;
    CAPTURE(dh.transpose(), dm.transpose());
    REQUIRE(dh.y() > 0.2);
    // ICT's neutral is symmetric to 2e-4 cm RMS and its brow shapes are mirror images where the brow moves most
    // (L and R differ by up to 4% of the shape elsewhere): the mirror brow follows the mirrored drag.
    REQUIRE(s.rmsError < 1e-3);
    REQUIRE((dm - s.plane.linear() * dh).norm() < 1e-2 * dh.norm());
  }
}
