// manipulation_test.cpp — core/manipulation.h on the demo rig (in-betweens, correctives, LBS jaw; mirror-symmetric):
// reachable goals are met; click → drag up → drag down → back returns to x0 with both regularizers and drifts with
// β alone (the paper's Figure 13); small drags give a continuous solution; pins hold; symmetry mirrors the edit;
// a jaw handle drives the jaw through the RBF; latest-goal-only posting; the UI queries; option errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <thread>

#include "core/error.h"
#include "core/jaw.h"
#include "core/manipulation.h"
#include "core/rig_eval.h"
#include "core/sparse_operators.h"
#include "manipulation_fixture.h"

using namespace fplay;

namespace {
/// The upper lip, left of centre: seven shapes move it (pucker, funnel, upperUp_L, mouthLeft/Right, rolls, …), so
/// a drag there is under-constrained (3 equations, 7+ unknowns) and the regularizers choose the pose.
int upperLip(const core::Rig& rig) { return test::frontVertexNear(rig, 0.91f, -4.12f); }

core::ManipulationOptions dataOnly() {
  core::ManipulationOptions o;
  o.alpha = o.beta = o.mu = 0.0;
  return o;
}

/// click → N events up to +h·u → 2N events down to −h·u → N events back to the click position.
std::vector<Eigen::Vector3d> upDownBack(const Eigen::Vector3d& p0, const Eigen::Vector3d& u, double h, int N) {
  std::vector<Eigen::Vector3d> path;
  for (int k = 1; k <= N; ++k) path.push_back(p0 + u * h * k / N);
  for (int k = N - 1; k >= -N; --k) path.push_back(p0 + u * h * k / N);
  for (int k = -N + 1; k <= 0; ++k) path.push_back(p0 + u * h * k / N);
  return path;
}
}  // namespace

TEST_CASE("manipulation: a reachable goal is met to within 1e-3 of the handle's range of motion", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const core::BlendshapeOperator& M = test::smallDemoDense();
  const int C = rig.nControls();
  SECTION("upper lip, from a generic pose, with in-betweens and correctives on") {
    const int h = upperLip(rig);
    core::Manipulator man(rig, M, dataOnly());
    const Eigen::VectorXd x0 = test::genericPose(C);
    man.click(h, x0);
    const double range = man.importance().maxCoeff();
    REQUIRE(range > 0.3);
    // The goal: where the handle is at another pose of the shapes in S.
    Eigen::VectorXd xs = x0;
    for (const core::ActiveShape& s : man.activeShapes()) xs[s.control] = 0.5 + 0.4 * std::cos(3.0 * s.control);
    const core::HandleModel hm(rig, M, {h});
    const Eigen::Vector3d m = hm.positions(xs);
    REQUIRE((m - man.clickPosition()).norm() > 0.1);
    const core::SolveResult r = man.drag(m);
    CAPTURE(r.stats.evaluations, r.stats.variables);
    REQUIRE(r.stats.residual <= 1e-3 * range);
    // and the evaluated frame agrees: the handle is where the solver says.
    const core::Positions P = core::evaluateFrame(rig, M, r.x.cast<float>()).positions;
    REQUIRE((P.row(h).transpose().cast<double>() - m).norm() <= 1e-3 * range);
  }
  SECTION("the trained jaw vertex, dragged to another jaw pose (RBF, then the non-jaw solve)") {
    core::Manipulator man(rig, M, dataOnly());
    const int h = man.jawRbf().vertex();
    man.click(h, Eigen::VectorXd::Zero(C));
    REQUIRE(man.drivesJaw());
    Eigen::VectorXd xs = Eigen::VectorXd::Zero(C);
    man.jawRbf().controlsOf(Eigen::Vector3d(0.8, 0.5, 0.5), xs);
    const Eigen::Vector3d m = core::HandleModel(rig, M, {h}).positions(xs);
    REQUIRE((m - man.clickPosition()).norm() > 1.0);
    const core::SolveResult r = man.drag(m);
    REQUIRE(r.stats.jaw);
    const double range = (man.jawRbf().samplePositions().colwise().maxCoeff() - man.jawRbf().samplePositions().colwise().minCoeff()).norm();
    REQUIRE(r.stats.residual <= 1e-3 * range);
    REQUIRE(r.x[rig.jaw.openControl] == Approx(0.8).margin(1e-6));
  }
  SECTION("with the default weights the handle follows closely, and closer as the drag rests") {
    const int h = upperLip(rig);
    core::Manipulator man(rig, M);
    man.click(h, test::genericPose(C));
    const Eigen::Vector3d m = man.clickPosition() + Eigen::Vector3d(0.0, 0.1, 0.0);
    const double first = man.drag(m).stats.residual;
    for (int k = 0; k < 10; ++k) man.drag(m);
    const double rest = (man.handlePosition() - m).norm();
    CAPTURE(first, rest);
    REQUIRE(first <= 0.05 * 0.1);  // ℓ = c_max/10: ~98% on the first event (manipulation.h)
    REQUIRE(rest <= 0.01 * 0.1);
    REQUIRE(rest < first);
  }
}

TEST_CASE("manipulation: up, down and back returns to x0 with α and β; β alone drifts (Figure 13)", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int h = upperLip(rig);
  // A pose with every control in [0.1, 0.2]: µ‖x‖² biases the resting pose by µ/(α+µ)·x0 <= 6.7e-4 (the paper's
  // weights), which the 1e-3 below includes.
  const Eigen::VectorXd x0 = 0.15 * Eigen::VectorXd::Ones(rig.nControls()) + (test::genericPose(rig.nControls()).array() - 0.2).matrix() * 0.5;
  const Eigen::Vector3d up = Eigen::Vector3d(0.3, 1.0, 0.1).normalized();
  auto run = [&](double alpha) {
    core::ManipulationOptions o;
    o.alpha = alpha;
    core::Manipulator man(rig, test::smallDemoDense(), o);
    man.click(h, x0);
    REQUIRE(man.activeShapes().size() >= 7);
    for (const Eigen::Vector3d& m : upDownBack(man.clickPosition(), up, 0.3, 20)) man.drag(m);
    // The cursor rests at the click position: with β each event moves x by a fraction α/(α+β) of the way back to
    // x0 (in the directions the goal does not constrain); 15 events leave (2/3)^15 ≈ 0.2% of the lag.
    for (int k = 0; k < 15; ++k) man.drag(man.clickPosition());
    REQUIRE((man.handlePosition() - man.clickPosition()).norm() < 1e-3);
    return (man.x() - x0).cwiseAbs().maxCoeff();
  };
  const double both = run(0.3), betaOnly = run(0.0);
  CAPTURE(both, betaOnly);
  REQUIRE(both <= 1e-3);
  REQUIRE(betaOnly >= 0.1);  // the same handle position, another face
}

TEST_CASE("manipulation: the preconditioned solve and the paper's plain BOBYQA find the same poses", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  for (const auto& [px, py] : {std::pair<float, float>{0.91f, -4.12f}, {3.2f, 2.0f}}) {
    CAPTURE(px, py);
    core::ManipulationOptions plain;
    plain.predictorSteps = 0;
    plain.precondition = false;
    plain.xTolerance = 1e-7;
    core::Manipulator a(rig, test::smallDemoDense()), b(rig, test::smallDemoDense(), plain);
    const int h = test::frontVertexNear(rig, px, py);
    a.click(h, test::genericPose(rig.nControls()));
    b.click(h, test::genericPose(rig.nControls()));
    double worst = 0.0;
    int evalsA = 0, evalsB = 0;
    for (int k = 1; k <= 10; ++k) {
      const Eigen::Vector3d m = a.clickPosition() + Eigen::Vector3d(0.01, 0.02, 0.005) * k;
      const core::SolveResult ra = a.drag(m), rb = b.drag(m);
      REQUIRE(rb.stats.predictorEvaluations == 0);
      evalsA += ra.stats.evaluations + ra.stats.predictorEvaluations;
      evalsB += rb.stats.evaluations;
      worst = std::max(worst, (ra.x - rb.x).cwiseAbs().maxCoeff());
    }
    CAPTURE(evalsA, evalsB);
    REQUIRE(worst < 1e-4);
  }
}

TEST_CASE("manipulation: small drag steps give a continuous solution", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  for (const auto& [px, py] : {std::pair<float, float>{0.91f, -4.12f}, {2.6f, -4.6f}, {3.2f, 2.0f}}) {
    CAPTURE(px, py);
    const core::ManipulationOptions o;
    core::Manipulator man(rig, test::smallDemoDense(), o);
    man.click(test::frontVertexNear(rig, px, py), test::genericPose(rig.nControls()));
    const double ell = man.lengthScale(), step = 0.015;
    // Bound: for a linear f and no active bounds, consecutive solutions satisfy
    //   H Δx_k = Jᵀ Δm / ℓ² + 2β Δx_{k−1},   H = JᵀJ/ℓ² + 2λ I,   λ = α + β + µ
    // and ‖H⁻¹Jᵀ/ℓ²‖ <= 1/(2ℓ√(2λ)), ‖2βH⁻¹‖ <= β/λ, so ‖Δx‖ <= (‖Δm‖/ℓ) / (2√(2λ)) / (1 − β/λ) at any step.
    // f here has in-between kinks and corrective products: we allow 1.5 times that.
    const double lambda = o.alpha + o.beta + o.mu;
    const double bound = 1.5 * (step / ell) / (2.0 * std::sqrt(2.0 * lambda)) / (1.0 - o.beta / lambda);
    Eigen::VectorXd prev = man.x();
    double maxJump = 0.0;
    const Eigen::Vector3d dir = Eigen::Vector3d(0.2, 1.0, 0.3).normalized();
    for (int k = 1; k <= 60; ++k) {
      const core::SolveResult r = man.drag(man.clickPosition() + dir * step * (k <= 30 ? k : 60 - k));
      maxJump = std::max(maxJump, (r.x - prev).norm());
      prev = r.x;
    }
    CAPTURE(maxJump, bound);
    REQUIRE(maxJump > 0.0);
    REQUIRE(maxJump <= bound);
  }
}

TEST_CASE("manipulation: a pinned handle stays put while another handle is dragged", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int h = upperLip(rig), pinV = test::frontVertexNear(rig, -0.91f, -4.12f);
  const Eigen::VectorXd x0 = test::genericPose(rig.nControls());
  const core::HandleModel pinModel(rig, test::smallDemoDense(), {pinV});
  const Eigen::Vector3d pin0 = pinModel.positions(x0);
  auto pinMoves = [&](bool pinned) {
    core::Manipulator man(rig, test::smallDemoDense());
    if (pinned) {
      const int id = man.addPin(pinV, x0);
      REQUIRE(man.pins().size() == 1);
      REQUIRE(man.pins()[0].id == id);
      REQUIRE((man.pins()[0].goal - pin0).norm() < 1e-12);
    }
    man.click(h, x0);
    double worst = 0.0;
    for (int k = 1; k <= 20; ++k) {
      const core::SolveResult r = man.drag(man.clickPosition() + Eigen::Vector3d(0.0, 0.01 * k, 0.01 * k));
      worst = std::max(worst, (pinModel.positions(r.x) - pin0).norm());
    }
    REQUIRE((man.handlePosition() - man.clickPosition()).norm() > 0.2);  // the handle did move
    return worst;
  };
  const double free = pinMoves(false), pinned = pinMoves(true);
  CAPTURE(free, pinned);
  REQUIRE(free > 1e-2);  // the shapes that move the handle also move the other side of the lip
  REQUIRE(pinned < 1e-3);
}

TEST_CASE("manipulation: symmetry moves the mirror vertex by the mirrored displacement", "[core]") {
  // The demo rig is mirror-symmetric except for one corrective whose mirrored driver pair was not chosen
  // (mouthPress_L × jawOpen_40); without it the rig is symmetric.
  core::Rig rig = test::smallDemoRig();
  const int unpaired = rig.targetIndex("mouthPress_L_jawOpen_40");
  REQUIRE(unpaired >= 0);
  REQUIRE(rig.targetIndex("mouthPress_R_jawOpen_40") < 0);
  rig.B.col(unpaired).setZero();
  const auto M = core::makeDenseOperator(rig.B);
  const int C = rig.nControls();
  core::ManipulationOptions o;
  o.symmetry = true;
  core::Manipulator man(rig, *M, o);
  const core::RigSymmetry& sym = man.symmetry();
  // A mirror-symmetric starting pose (the rig is symmetric; its controls pair up by name).
  Eigen::VectorXd x0 = test::genericPose(C);
  for (int c = 0; c < C; ++c) x0[c] = x0[sym.mirrorControl[static_cast<std::size_t>(c)]] = 0.5 * (x0[c] + x0[sym.mirrorControl[static_cast<std::size_t>(c)]]);
  for (const auto& [px, py] : {std::pair<float, float>{0.91f, -4.12f}, {3.2f, 2.0f}, {4.0f, -0.5f}}) {
    CAPTURE(px, py);
    const int h = test::frontVertexNear(rig, px, py);
    man.click(h, x0);
    REQUIRE(man.mirrorVertex() == sym.mirrorVertex[static_cast<std::size_t>(h)]);
    REQUIRE(man.mirrorVertex() != h);
    const core::HandleModel mm(rig, *M, {man.mirrorVertex()});
    const Eigen::Vector3d q0 = mm.positions(x0);
    for (int k = 1; k <= 10; ++k) man.drag(man.clickPosition() + Eigen::Vector3d(0.02 * k, 0.03 * k, 0.0));
    const Eigen::Vector3d dh = man.handlePosition() - man.clickPosition();
    const Eigen::Vector3d dm = mm.positions(man.x()) - q0;
    CAPTURE(dh.transpose(), dm.transpose());
    REQUIRE(dh.norm() > 0.05);
    REQUIRE((dm - sym.plane.linear() * dh).norm() <= 1e-4 * (1.0 + dh.norm()));
    REQUIRE((man.mirrorPosition() - q0 - dm).norm() < 1e-12);
    man.release();
  }
}

TEST_CASE("manipulation: a handle in the jaw region drives the jaw, then the face follows", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const int C = rig.nControls();
  core::Manipulator man(rig, test::smallDemoDense());
  const int lowerLip = test::frontVertexNear(rig, 0.5f, -5.4f);
  REQUIRE(rig.jaw.skinWeights[lowerLip] >= 0.5f);
  man.click(lowerLip, Eigen::VectorXd::Zero(C));
  REQUIRE(man.drivesJaw());
  for (const core::ActiveShape& s : man.activeShapes()) {  // jaw controls are solved apart, never by BOBYQA
    REQUIRE(s.control != rig.jaw.openControl);
    REQUIRE(s.control != rig.jaw.forwardControl);
  }
  double lastOpen = 0.0;
  for (int k = 1; k <= 10; ++k) {
    const core::SolveResult r = man.drag(man.clickPosition() + Eigen::Vector3d(0.0, -0.15 * k, 0.0));
    REQUIRE(r.stats.jaw);
    REQUIRE(r.x[rig.jaw.openControl] > lastOpen);  // the jaw opens further with every step down
    lastOpen = r.x[rig.jaw.openControl];
  }
  REQUIRE((man.handlePosition() - man.goal()).norm() < 0.05 * 1.5);
  // Tint: the jaw region joins the influence tint.
  const Eigen::VectorXf tint = man.influenceTint();
  REQUIRE(tint[lowerLip] >= rig.jaw.skinWeights[lowerLip]);
  const core::ManipulationRecord rec = man.release();
  REQUIRE(rec.events == 10);
  REQUIRE(rec.before.isZero(0.0));
  REQUIRE(rec.after[rig.jaw.openControl] == lastOpen);
  REQUIRE_FALSE(man.active());
  // A handle outside the jaw region leaves the jaw where it is.
  man.click(upperLip(rig), rec.after);
  REQUIRE_FALSE(man.drivesJaw());
  const core::SolveResult r = man.drag(man.clickPosition() + Eigen::Vector3d(0.0, 0.1, 0.0));
  REQUIRE_FALSE(r.stats.jaw);
  REQUIRE(r.x[rig.jaw.openControl] == lastOpen);
}

TEST_CASE("manipulation: only the latest posted goal is solved; the UI queries", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  core::Manipulator man(rig, test::smallDemoDense());
  REQUIRE_FALSE(man.solvePending().has_value());  // nothing active
  const int h = upperLip(rig);
  const Eigen::VectorXd x0 = test::genericPose(rig.nControls());
  man.click(h, x0);
  REQUIRE_FALSE(man.solvePending().has_value());  // nothing posted
  const Eigen::Vector3d p0 = man.clickPosition();
  // Mouse events from another thread: 50 goals; the solver sees only the last.
  std::thread mouse([&] {
    for (int k = 1; k <= 50; ++k) man.postGoal(p0 + Eigen::Vector3d(0.0, 0.002 * k, 0.0));
  });
  mouse.join();
  const std::optional<core::SolveResult> r = man.solvePending();
  REQUIRE(r.has_value());
  REQUIRE((man.goal() - (p0 + Eigen::Vector3d(0.0, 0.1, 0.0))).norm() < 1e-12);
  REQUIRE_FALSE(man.solvePending().has_value());  // nothing new
  // The shapes panel: S by decreasing importance with current values.
  const std::vector<core::ActiveShape> shapes = man.activeShapes();
  REQUIRE(shapes.size() >= 2);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    REQUIRE(shapes[i].name == rig.rules.controls[static_cast<std::size_t>(shapes[i].control)]);
    REQUIRE(shapes[i].value == man.x()[shapes[i].control]);
    if (i > 0) REQUIRE(shapes[i - 1].importance >= shapes[i].importance);
  }
  // Ctrl+drag: a smaller t narrows S and re-solves the latest goal on the next frame.
  man.setInfluence(0.0);
  REQUIRE(man.activeShapes().size() == 1);
  REQUIRE(man.activeShapes()[0].control == shapes[0].control);
  const std::optional<core::SolveResult> r2 = man.solvePending();
  REQUIRE(r2.has_value());
  REQUIRE(r2->stats.variables == 1);
  for (int c = 0; c < rig.nControls(); ++c)  // controls outside S keep the values they had
    if (c != shapes[0].control) REQUIRE(r2->x[c] == r->x[c]);
  const Eigen::VectorXf tint = man.influenceTint();
  REQUIRE(tint.maxCoeff() == Approx(1.0f));
  // Release as a pin: the handle stays where it is.
  const Eigen::Vector3d at = man.handlePosition();
  man.release(true);
  REQUIRE(man.pins().size() == 1);
  REQUIRE(man.pins()[0].vertex == h);
  REQUIRE((man.pins()[0].goal - at).norm() < 1e-12);
  man.removePin(man.pins()[0].id);
  REQUIRE(man.pins().empty());
  REQUIRE(core::goalOnDragPlane(Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(0.1, 0, -1), Eigen::Vector3d(0, 0, 2),
                                Eigen::Vector3d(0, 0, 1))
              .isApprox(Eigen::Vector3d(0.8, 0, 2)));
}

TEST_CASE("manipulation: a representation switch keeps the manipulation going", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const auto other = core::makeCsrOperator(rig.B);  // another representation of the same B (exact)
  core::Manipulator man(rig, test::smallDemoDense()), ref(rig, test::smallDemoDense());
  for (core::Manipulator* m : {&man, &ref}) m->click(upperLip(rig), test::genericPose(rig.nControls()));
  const Eigen::Vector3d m1 = man.clickPosition() + Eigen::Vector3d(0.0, 0.05, 0.0), m2 = m1 + Eigen::Vector3d(0.02, 0, 0);
  REQUIRE(man.drag(m1).x == ref.drag(m1).x);
  man.setOperator(*other);
  REQUIRE(man.active());
  const Eigen::VectorXd xb = man.drag(m2).x, xr = ref.drag(m2).x;
  REQUIRE((xb - xr).cwiseAbs().maxCoeff() < 1e-6);  // csr sums in another order
  REQUIRE((xb - man.x0()).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("manipulation: a re-click of the same handle at a new pose extracts no rows; a new handle or operator does",
          "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  /// The dense operator, counting the rows it hands out (vertexRows calls × vertices).
  struct Counting final : core::BlendshapeOperator {
    const core::BlendshapeOperator& M;
    mutable long long rows = 0;
    explicit Counting(const core::BlendshapeOperator& m) : M(m) {}
    std::string name() const override { return M.name(); }
    Eigen::Index nRows() const override { return M.nRows(); }
    Eigen::Index nCols() const override { return M.nCols(); }
    std::size_t storageBytes() const override { return M.storageBytes(); }
    void apply(const float* w, float* d) const override { M.apply(w, d); }
    Eigen::MatrixXf vertexRows(const std::vector<int>& v) const override {
      rows += static_cast<long long>(v.size());
      return M.vertexRows(v);
    }
  };
  Counting counted(test::smallDemoDense()), other(test::smallDemoDense());
  core::Manipulator man(rig, counted, dataOnly()), fresh(rig, test::smallDemoDense(), dataOnly());
  const int h = upperLip(rig);
  man.click(h, test::genericPose(rig.nControls()));
  const Eigen::VectorXd x1 = man.drag(man.clickPosition() + Eigen::Vector3d(0.0, 0.05, 0.0)).x;
  man.release();
  const long long afterFirst = counted.rows;
  REQUIRE(afterFirst > 0);
  man.click(h, x1);  // the player's re-click after release (or after a slider edit)
  REQUIRE(counted.rows == afterFirst);
  // ... and it is the same manipulation as a fresh manipulator's click at that pose
  fresh.click(h, x1);
  REQUIRE(man.clickPosition() == fresh.clickPosition());
  REQUIRE(man.importance() == fresh.importance());
  const Eigen::Vector3d m2 = man.clickPosition() + Eigen::Vector3d(0.02, 0.0, 0.0);
  REQUIRE(man.drag(m2).x == fresh.drag(m2).x);
  man.release();
  man.click(h + 1, x1);  // another handle: its rows
  REQUIRE(counted.rows > afterFirst);
  const long long beforeSwitch = counted.rows;
  man.setOperator(other);  // another operator: rows from it, none from the old one
  REQUIRE(counted.rows == beforeSwitch);
  REQUIRE(other.rows > 0);
}

TEST_CASE("manipulation: bad input names the field", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const core::BlendshapeOperator& M = test::smallDemoDense();
  core::ManipulationOptions o;
  o.alpha = -1;
  REQUIRE_THROWS_WITH(core::Manipulator(rig, M, o), Catch::Contains("alpha: expected a finite value >= 0, got -1"));
  o = core::ManipulationOptions();
  o.influence = 2;
  REQUIRE_THROWS_WITH(core::Manipulator(rig, M, o), Catch::Contains("influence: expected a value in [0, 1], got 2"));
  o.influence = std::numeric_limits<double>::quiet_NaN();  // no FP exception on the way (Debug tests trap them)
  REQUIRE_THROWS_WITH(core::Manipulator(rig, M, o), Catch::Contains("influence: expected a value in [0, 1], got NaN"));
  o = core::ManipulationOptions();
  o.lower = Eigen::VectorXd::Zero(3);
  REQUIRE_THROWS_WITH(core::Manipulator(rig, M, o), Catch::Contains("lower/upper: expected both empty or"));
  o.lower = Eigen::VectorXd::Ones(rig.nControls());
  o.upper = Eigen::VectorXd::Zero(rig.nControls());
  REQUIRE_THROWS_WITH(core::Manipulator(rig, M, o), Catch::Contains("bounds of control 0: expected finite lower <= upper"));
  o = core::ManipulationOptions();
  o.jawRegion = 0;
  REQUIRE_THROWS_WITH(core::Manipulator(rig, M, o), Catch::Contains("jawRegion: expected a value in (0, 1]"));
  core::Manipulator man(rig, M);
  REQUIRE_THROWS_WITH(man.click(-1, Eigen::VectorXd::Zero(rig.nControls())), Catch::Contains("vertex: expected 0.."));
  REQUIRE_THROWS_WITH(man.click(0, Eigen::VectorXd::Zero(2)), Catch::Contains("x: expected " + std::to_string(rig.nControls())));
  REQUIRE_THROWS_WITH(man.drag(Eigen::Vector3d::Zero()), Catch::Contains("no active manipulation"));
  REQUIRE_THROWS_WITH(man.release(), Catch::Contains("no active manipulation"));
  REQUIRE_THROWS_WITH(man.removePin(42), Catch::Contains("id: expected a pin's id, got 42"));
  man.click(0, Eigen::VectorXd::Zero(rig.nControls()));
  REQUIRE_THROWS_WITH(man.postGoal(Eigen::Vector3d(0, std::nan(""), 0)), Catch::Contains("m: expected finite"));
  REQUIRE_THROWS_WITH(man.postGoal(Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0)),
                      Catch::Contains("m: expected finite"));
  const auto wrong = core::makeDenseOperator(Eigen::MatrixXf::Zero(3, 1));
  REQUIRE_THROWS_WITH(man.setOperator(*wrong), Catch::Contains("got 3 x 1"));
}
