// rig_eval_test.cpp — evaluateFrame against a direct dense computation o = LBS_jaw(n + B f(x)) written out
// independently here, the positions-only reference and the heatmap distances (rig_eval.h). The normals themselves
// are tested in mesh_topology_test.cpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/jaw.h"
#include "core/rig_eval.h"
#include "core/rig_rules.h"

using namespace fplay;
using core::Positions;
using core::Triangles;

namespace {
core::Rig smallRig(int V, std::mt19937& rng) {
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  core::Rig rig;
  rig.name = "small";
  rig.n.resize(V, 3);
  for (int v = 0; v < V; ++v) rig.n.row(v) << U(rng), U(rng), U(rng);
  rig.triangles.resize(V - 2, 3);
  for (int f = 0; f < V - 2; ++f) rig.triangles.row(f) << f, f + 1, f + 2;
  rig.rules.controls = {"jawOpen", "jawLeft", "jawRight", "jawForward", "smile_L", "blink"};
  using K = core::TargetKind;
  auto add = [&](const std::string& name, K kind, int control, std::vector<int> drivers = {}, float w0 = 0.5f) {
    core::TargetRule r;
    r.kind = kind;
    r.control = control;
    r.drivers = std::move(drivers);
    r.w0 = w0;
    rig.rules.targets.push_back(r);
    rig.targetNames.push_back(name);
  };
  add("jawOpen", K::Primary, 0);
  add("jawLeft", K::Primary, 1);
  add("smile_L", K::Primary, 4);
  add("blink", K::Primary, 5);
  add("blink_50", K::InBetween, 5, {}, 0.5f);
  add("jawOpen_smile_L", K::Corrective, -1, {0, 2});
  add("blink_50_smile_L_jawOpen", K::Corrective, -1, {4, 2, 0});
  const int T = static_cast<int>(rig.targetNames.size());
  rig.B.resize(3 * V, T);
  for (int j = 0; j < T; ++j)
    for (int r = 0; r < 3 * V; ++r) rig.B(r, j) = 0.2f * U(rng);
  rig.jaw.present = true;
  rig.jaw.pivot = Eigen::Vector3f(0.1f, -0.5f, -0.3f);
  rig.jaw.openAxis = Eigen::Vector3f(1, 0.2f, 0).normalized();
  rig.jaw.sideAxis = Eigen::Vector3f::UnitY();
  rig.jaw.forwardDir = Eigen::Vector3f::UnitZ();
  rig.jaw.openAngle = 0.35f;
  rig.jaw.sideAngle = 0.1f;
  rig.jaw.forwardDistance = 0.2f;
  rig.jaw.openControl = 0;
  rig.jaw.leftControl = 1;
  rig.jaw.rightControl = 2;
  rig.jaw.forwardControl = 3;
  rig.jaw.skinWeights.resize(V);
  for (int v = 0; v < V; ++v) rig.jaw.skinWeights[v] = std::clamp(0.5f - rig.n(v, 1), 0.0f, 1.0f);
  return rig;
}
}  // namespace

TEST_CASE("rig_eval: evaluateFrame matches a direct dense computation including the jaw", "[core]") {
  std::mt19937 rng(1234);
  const int V = 50;
  const core::Rig rig = smallRig(V, rng);
  REQUIRE_NOTHROW(rig.validate("small"));
  const auto M = core::makeDenseOperator(rig.B);
  std::uniform_real_distribution<float> U01(0.0f, 1.0f);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXf x(rig.nControls());
    for (int c = 0; c < x.size(); ++c) x[c] = U01(rng);
    CAPTURE(trial, x.transpose());
    // Direct: w by hand, p = n + B w, LBS with explicit rotation matrices.
    Eigen::VectorXf w(rig.nTargets());
    const float hat = x[5] <= 0.5f ? x[5] / 0.5f : (1.0f - x[5]) / 0.5f;
    w << x[0], x[1], x[4], x[5], hat, x[0] * x[4], hat * x[4] * x[0];
    const Eigen::VectorXf d = rig.B * w;
    const float open = x[0], side = x[1] - x[2], fwd = x[3];
    const Eigen::Matrix3f Ro = Eigen::AngleAxisf(open * rig.jaw.openAngle, rig.jaw.openAxis).toRotationMatrix();
    const Eigen::Matrix3f Rs = Eigen::AngleAxisf(side * rig.jaw.sideAngle, rig.jaw.sideAxis).toRotationMatrix();
    Positions expect(V, 3);
    for (int v = 0; v < V; ++v) {
      const Eigen::Vector3f p = rig.n.row(v).transpose() + d.segment<3>(3 * v);
      const Eigen::Vector3f q = Rs * (Ro * (p - rig.jaw.pivot)) + rig.jaw.pivot + fwd * rig.jaw.forwardDistance * rig.jaw.forwardDir;
      const float s = rig.jaw.skinWeights[v];
      expect.row(v) = ((1 - s) * p + s * q).transpose();
    }
    const core::Frame frame = core::evaluateFrame(rig, *M, x);
    const Positions &P = frame.positions, &N = frame.normals;
    const core::EvalTimings& tm = frame.timings;
    Positions Nexpect;
    REQUIRE(P.rows() == V);
    REQUIRE(expect.norm() > 0);
    CHECK((P - expect).norm() / expect.norm() < 1e-5f);
    core::vertexNormals(expect, rig.triangles, Nexpect);
    CHECK((N - Nexpect).cwiseAbs().maxCoeff() < 1e-3f);
    CHECK(tm.weights >= 0);
    CHECK(tm.matvec >= 0);
    CHECK(tm.lbs >= 0);
    CHECK(tm.normals >= 0);
  }
  // x = 0: the neutral.
  CHECK(core::evaluateFrame(rig, *M, Eigen::VectorXf::Zero(rig.nControls())).positions == rig.n);
}

TEST_CASE("rig_eval: the Frame holds f(x); a reused Frame and evaluatePositions give the same o", "[core]") {
  std::mt19937 rng(55);
  const core::Rig rig = smallRig(40, rng);
  const auto M = core::makeDenseOperator(rig.B);
  const auto coarse = core::makeDenseOperator(0.5f * rig.B);  // a "reference" that differs from M
  std::uniform_real_distribution<float> U01(0.0f, 1.0f);
  core::Frame reused;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXf x(rig.nControls());
    for (int c = 0; c < x.size(); ++c) x[c] = U01(rng);
    CAPTURE(trial);
    core::evaluateFrame(rig, *M, x, reused);
    const core::Frame once = core::evaluateFrame(rig, *M, x);
    REQUIRE(once.w == core::activate(rig.rules, x));
    REQUIRE(reused.w == once.w);
    REQUIRE(reused.positions == once.positions);
    REQUIRE(reused.normals == once.normals);
    REQUIRE(once.normals.rows() == rig.nVertices());
    // positions only, from the frame's w: the same o without normals; another operator gives its own o
    Positions o;
    core::EvalTimings t;
    t.weights = t.normals = -1.0;
    core::evaluatePositions(rig, *M, x, once.w, o, &t);
    REQUIRE(o == once.positions);
    CHECK(t.weights == 0.0);
    CHECK(t.normals == 0.0);
    CHECK(t.matvec >= 0.0);
    Positions oRef;
    core::evaluatePositions(rig, *coarse, x, once.w, oRef);
    Eigen::VectorXf d(3 * rig.nVertices());
    coarse->apply(once.w.data(), d.data());
    Positions expect = rig.n + Eigen::Map<const Positions>(d.data(), rig.nVertices(), 3);  // n + B' w, then the jaw
    core::applyJawLbs(rig.jaw, x, expect);
    REQUIRE(oRef == expect);
    REQUIRE(oRef != o);
  }
  Positions o;
  REQUIRE_THROWS_WITH(core::evaluatePositions(rig, *M, Eigen::VectorXf::Zero(rig.nControls()), Eigen::VectorXf::Zero(3), o),
                      Catch::Contains("evaluatePositions: w: expected 7 target weights, got 3"));
  REQUIRE_THROWS_WITH(core::evaluatePositions(rig, *M, Eigen::VectorXf::Zero(1), Eigen::VectorXf::Zero(7), o),
                      Catch::Contains("evaluatePositions: x: expected 6 control values, got 1"));
}

TEST_CASE("rig_eval: vertexDistances is the per-vertex distance and its maximum", "[core]") {
  Positions o(3, 3), r(3, 3);
  o << 0, 0, 0, 1, 2, 2, 5, 5, 5;
  r << 0, 0, 0, 0, 0, 0, 5, 5, 1;
  Eigen::VectorXf e;
  REQUIRE(core::vertexDistances(o, r, e) == 4.0f);
  REQUIRE(e.size() == 3);
  CHECK(e[0] == 0.0f);
  CHECK(e[1] == 3.0f);  // ‖(1, 2, 2)‖
  CHECK(e[2] == 4.0f);
  REQUIRE(core::vertexDistances(Positions(0, 3), Positions(0, 3), e) == 0.0f);
  REQUIRE(e.size() == 0);
  o(0, 0) = std::nanf("");
  REQUIRE(core::vertexDistances(o, r, e) == 4.0f);  // a NaN distance never wins
  REQUIRE(std::isnan(e[0]));
  REQUIRE_THROWS_WITH(core::vertexDistances(o, Positions(2, 3), e), Catch::Contains("expected 3 x 3 positions, got 2 x 3"));
}

TEST_CASE("rig_eval: evaluateFrame rejects a mismatched operator or control vector", "[core]") {
  std::mt19937 rng(7);
  const core::Rig rig = smallRig(20, rng);
  core::Frame frame;
  const auto wrong = core::makeDenseOperator(Eigen::MatrixXf::Zero(30, rig.nTargets()));
  REQUIRE_THROWS_WITH(core::evaluateFrame(rig, *wrong, Eigen::VectorXf::Zero(rig.nControls()), frame),
                      Catch::Contains("operator 'dense'") && Catch::Contains("expected 60 x 7") && Catch::Contains("got 30 x 7"));
  const auto M = core::makeDenseOperator(rig.B);
  REQUIRE_THROWS_WITH(core::evaluateFrame(rig, *M, Eigen::VectorXf::Zero(2), frame),
                      Catch::Contains("x: expected 6 control values, got 2"));
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  x[4] = std::nanf("");
  REQUIRE_THROWS_WITH(core::evaluateFrame(rig, *M, x, frame), Catch::Contains("smile_L"));
}

TEST_CASE("rig_eval: the dense operator is B w, batched and row-gathered consistently", "[core]") {
  std::mt19937 rng(99);
  std::normal_distribution<float> G;
  for (int V : {1, 7, 5000}) {  // 5000 vertices = 15000 rows: more than one OpenMP row block
    CAPTURE(V);
    Eigen::MatrixXf B(3 * V, 9);
    for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = G(rng);
    const auto M = core::makeDenseOperator(B);
    CHECK(M->name() == "dense");
    CHECK(M->storageBytes() == static_cast<std::size_t>(3 * V * 9 * 4));
    Eigen::MatrixXf W(9, 3);
    for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = G(rng);
    Eigen::VectorXf d(3 * V);
    M->apply(W.col(0).data(), d.data());
    const Eigen::VectorXf ref = B * W.col(0);
    REQUIRE(ref.norm() > 0);
    CHECK((d - ref).norm() <= 1e-5f * ref.norm());
    Eigen::MatrixXf D(3 * V, 3);
    M->applyBatch(W.data(), 3, D.data());
    CHECK((D - B * W).norm() <= 1e-5f * (B * W).norm());
    const std::vector<int> verts = {V - 1, 0};
    const Eigen::MatrixXf rows = M->vertexRows(verts);
    CHECK(rows.topRows(3) == B.middleRows(3 * (V - 1), 3));
    CHECK(rows.bottomRows(3) == B.topRows(3));
    REQUIRE_THROWS_WITH(M->vertexRows({V}), Catch::Contains("expected 0.." + std::to_string(V - 1)));
  }
  Eigen::MatrixXf bad = Eigen::MatrixXf::Zero(6, 2);
  bad(4, 1) = std::nanf("");
  REQUIRE_THROWS_WITH(core::makeDenseOperator(bad), Catch::Contains("row 4, column 1"));
  REQUIRE_THROWS_WITH(core::makeDenseOperator(Eigen::MatrixXf::Zero(5, 2)), Catch::Contains("multiple of 3 rows"));
  REQUIRE_THROWS_WITH(core::makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf>()), Catch::Contains("nullptr"));
}
