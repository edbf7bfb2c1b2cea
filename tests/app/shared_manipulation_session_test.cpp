// shared_manipulation_session_test.cpp — a scripted direct manipulation of ICT-FaceKit in the real window under
// Xvfb: pick a cheek vertex, drag it to a reachable goal (where it is at another pose of its shapes), release and
// save the pose; the saved pose puts the handle on the goal (within 1e-3 of its range of motion: --alpha 0
// --beta 0 --mu 0 from the command line, so nothing but the goal is asked for). Needs ../shared (exits 77 =
// SKIPPED without it).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "app/faceplay/player_session.h"
#include "app/faceplay/pose_io.h"
#include "app_test_util.h"
#include "core/file_io.h"
#include "core/handle_model.h"
#include "core/manipulation.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("shared_manipulation_session: an ICT cheek dragged in the window lands on its goal", "[app][shared]") {
  const std::string dir = test::tmpDir("shared_manipulation_session");
  app::PlayerSession s;  // the rig exactly as the window opens it
  s.openRig(test::ictModelDir());
  const core::Rig& rig = s.rig();
  const core::BlendshapeOperator& M = s.representations().dense();
  // the vertex cheekPuff_L moves most, at the window's start pose (no clip, no pose file: zeros)
  const int puff = rig.targetIndex("cheekPuff_L");
  REQUIRE(puff >= 0);
  int v = 0;
  for (int i = 1; i < rig.nVertices(); ++i)
    if (rig.B.block<3, 1>(3 * i, puff).norm() > rig.B.block<3, 1>(3 * v, puff).norm()) v = i;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(rig.nControls());
  core::ManipulationOptions o;
  o.alpha = o.beta = o.mu = 0.0;
  core::Manipulator man(rig, M, o);
  man.click(v, x0);
  const double range = man.importance().maxCoeff();
  Eigen::VectorXd xs = x0;
  const auto shapes = man.activeShapes();
  REQUIRE(shapes.size() >= 2);
  xs[shapes[0].control] = 0.5;
  xs[shapes[1].control] = 0.3;
  const Eigen::Vector3d goal = core::HandleModel(rig, M, {v}).positions(xs);
  REQUIRE((goal - man.clickPosition()).norm() > 0.1 * range);

  test::Xvfb x(20 + static_cast<int>(getpid() % 10));
  REQUIRE(x.ready());
  const std::string script = dir + "/events.json";
  auto num = [](double d) { return nlohmann::json(d).dump(); };
  core::writeFileAtomic(script, R"({"events": [
    {"t": 0.3, "do": "pick", "vertex": )" + std::to_string(v) + R"(},
    {"t": 0.5, "do": "drag", "goal": [)" + num(goal.x()) + ", " + num(goal.y()) + ", " + num(goal.z()) + R"(]},
    {"t": 0.8, "do": "release"},
    {"t": 0.9, "do": "save_pose", "path": "pose.json"},
    {"t": 1.0, "do": "dump_state", "path": "state.json"},
    {"t": 1.1, "do": "screenshot", "path": "ict.png"},
    {"t": 1.2, "do": "quit"}]})");
  const int rc = test::runFaceplay("\"" + test::ictModelDir() + "\" --script \"" + script +
                                       "\" --size 1280x800 --alpha 0 --beta 0 --mu 0",
                                   dir + "/run.log", x.env());
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);
  const auto state = nlohmann::json::parse(test::slurp(dir + "/state.json"));
  REQUIRE(state["errors"].empty());
  REQUIRE(state["manipulation"]["handle"] == v);
  REQUIRE(state["undo_steps"] == 1);
  // the saved pose puts the handle on the goal
  const app::LoadedPose pose = app::loadPose(dir + "/pose.json", rig);
  const Eigen::Vector3d handle = core::HandleModel(rig, M, {v}).positions(pose.x.cast<double>());
  CAPTURE(range, (handle - goal).norm());
  REQUIRE((handle - goal).norm() <= 1e-3 * range);
}
