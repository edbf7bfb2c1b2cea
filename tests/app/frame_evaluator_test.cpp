// frame_evaluator_test.cpp — the CPU evaluator writes exactly core::evaluateFrame's result into the sink; the
// heatmap scalars are the per-vertex distances to the dense result; size mismatches are rejected.
#include <catch2/catch.hpp>

#include "app/faceplay/frame_evaluator.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "core/rig_eval.h"
#include "core/rig_rules.h"
#include "core/sparse_operators.h"

using namespace fplay;

TEST_CASE("frame_evaluator: CPU evaluator output equals evaluateFrame", "[app]") {
  const core::Rig rig = test::tinyRig();
  const auto dense = core::makeDenseOperator(rig.B);
  app::CpuFrameEvaluator ev(rig, *dense, nullptr);
  render::HostVertexSink sink(rig.nVertices());
  Eigen::VectorXf x(4);
  x << 0.5f, 1.0f, 0.6f, 0.2f;
  app::FrameTimings t;
  ev.evaluate(x, sink, t);
  const core::Frame frame = core::evaluateFrame(rig, *dense, x);
  const core::Positions &P = frame.positions, &N = frame.normals;
  REQUIRE(P.norm() > 0.0f);
  for (int i = 0; i < 3 * rig.nVertices(); ++i) {
    REQUIRE(sink.positions()[i] == P.data()[i]);
    REQUIRE(sink.normals()[i] == N.data()[i]);
  }
  REQUIRE(sink.positions()[3 * 1 + 2] == Approx(0.5f));  // jawOpen lifts vertex 1 by x_0
  REQUIRE(ev.weights().size() == rig.nTargets());
  REQUIRE(ev.weights()[4] == Approx(0.6f));  // corrective = eyeBlink_L * eyeBlink_R
  REQUIRE(t.matvec >= 0.0);
  REQUIRE(ev.representation() == "dense");
}

TEST_CASE("frame_evaluator: heatmap scalars are |o - o_dense| per vertex", "[app]") {
  core::Rig rig = test::tinyRig();
  const auto dense = core::makeDenseOperator(rig.B);
  const auto csr = core::makeCsrOperator(rig.B, 0.3f);  // drops the 0.25 and 0.1 entries
  app::CpuFrameEvaluator ev(rig, *csr, dense.get());
  ev.setHeatmap(true);
  render::HostVertexSink sink(rig.nVertices());
  Eigen::VectorXf x(4);
  x << 0.0f, 1.0f, 1.0f, 1.0f;  // mouthSmile 0.25·1 on z and corrective 0.1·1 on x of the centre vertex
  app::FrameTimings t;
  ev.evaluate(x, sink, t);
  REQUIRE(sink.scalars()[4] == Approx(std::sqrt(0.25f * 0.25f + 0.1f * 0.1f)));
  REQUIRE(sink.scalars()[0] == Approx(0.0f).margin(1e-7));
  REQUIRE(ev.maxError() == Approx(sink.scalars()[4]));
}

TEST_CASE("frame_evaluator: the heatmap's reference is kept while x and the skin pose stay, redone when either changes", "[app]") {
  core::Rig rig = test::tinyRig();
  const Eigen::Index V = rig.nVertices();
  core::Skin& skin = rig.skin;  // one rigid "head" joint carrying every vertex
  skin.nodes.push_back(core::SkinNode{"head", -1, core::NodePose{}});
  skin.joints = {0};
  skin.inverseBind = {Eigen::Matrix4f::Identity()};
  skin.vertexJoints = core::JointIndices::Zero(V, 4);
  skin.vertexWeights = core::JointWeights::Zero(V, 4);
  skin.vertexWeights.col(0).setOnes();
  const auto dense = core::makeDenseOperator(rig.B);
  const auto csr = core::makeCsrOperator(rig.B, 0.3f);
  app::CpuFrameEvaluator ev(rig, *csr, dense.get());
  ev.setHeatmap(true);
  render::HostVertexSink sink(rig.nVertices());
  app::FrameTimings t;
  core::SkinPose turned = core::restPose(skin);
  turned[0].r = Eigen::Quaternionf(Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitY()));
  turned[0].t = Eigen::Vector3f(0.5f, 0.0f, 0.0f);
  /// The scalars must be the distances of this frame's o to the dense o_ref at the same x and pose.
  auto check = [&](const Eigen::VectorXf& x, const core::SkinPose* pose) {
    Eigen::VectorXf w, e;
    core::activate(rig.rules, x, w);
    core::Positions o, r;
    core::evaluatePositions(rig, *csr, x, w, o, nullptr, pose);
    core::evaluatePositions(rig, *dense, x, w, r, nullptr, pose);
    const float maxE = core::vertexDistances(o, r, e);
    for (Eigen::Index v = 0; v < V; ++v) REQUIRE(sink.scalars()[v] == Approx(e[v]).margin(1e-6));
    REQUIRE(ev.maxError() == Approx(maxE).margin(1e-6));
  };
  Eigen::VectorXf x(4);
  x << 0.0f, 1.0f, 1.0f, 1.0f;
  ev.setSkinPose(nullptr);
  ev.evaluate(x, sink, t);
  check(x, nullptr);
  REQUIRE(ev.referenceEvaluations() == 1);
  ev.evaluate(x, sink, t);  // the same x and pose: o_ref is kept
  check(x, nullptr);
  REQUIRE(ev.referenceEvaluations() == 1);
  ev.setSkinPose(&turned);  // the head turns, x stays: a stale o_ref would put every vertex off by the turn
  ev.evaluate(x, sink, t);
  check(x, &turned);
  REQUIRE(ev.referenceEvaluations() == 2);
  ev.evaluate(x, sink, t);
  REQUIRE(ev.referenceEvaluations() == 2);
  x[1] = 0.4f;  // x changes, the pose stays
  ev.evaluate(x, sink, t);
  check(x, &turned);
  REQUIRE(ev.referenceEvaluations() == 3);
  ev.setSkinPose(nullptr);  // back to the rest pose
  ev.evaluate(x, sink, t);
  check(x, nullptr);
  REQUIRE(ev.referenceEvaluations() == 4);
}

TEST_CASE("frame_evaluator: mismatched operator or sink is rejected", "[app]") {
  const core::Rig rig = test::tinyRig();
  const auto dense = core::makeDenseOperator(rig.B);
  const auto other = core::makeDenseOperator(Eigen::MatrixXf::Ones(6, 5));
  REQUIRE_THROWS_WITH(app::CpuFrameEvaluator(rig, *other, nullptr), Catch::Contains("expected 27 x 5, got 6 x 5"));
  app::CpuFrameEvaluator ev(rig, *dense, nullptr);
  render::HostVertexSink small(3);
  app::FrameTimings t;
  REQUIRE_THROWS_WITH(ev.evaluate(Eigen::VectorXf::Zero(4), small, t), Catch::Contains("sink: expected 9 vertices, got 3"));
}
