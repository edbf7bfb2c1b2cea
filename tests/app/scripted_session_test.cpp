// scripted_session_test.cpp — the real windowed app under Xvfb, driven by `faceplay --script`: a slider moves,
// the demo clip plays (the playhead advances with the wall clock), a pose is saved and holds the expected weights,
// a camera drag orbits, and a screenshot of the whole window shows the panels. The test starts Xvfb itself on a
// display derived from its pid and kills it afterwards.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>


#include "app_test_util.h"
#include "core/demo_rig.h"
#include "core/file_io.h"
#include "render/image.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("scripted_session: slider, play, save pose, orbit and screenshot in the real window", "[app]") {
  const std::string dir = test::tmpDir("scripted_session");
  test::Xvfb x(60 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const std::string script = dir + "/events.json";
  core::writeFileAtomic(script, R"({"events": [
    {"t": 0.2, "do": "seek", "time": 1.0},
    {"t": 0.3, "do": "set_slider", "control": "jawOpen", "value": 0.6},
    {"t": 0.4, "do": "dump_state", "path": "after_slider.json"},
    {"t": 0.5, "do": "play"},
    {"t": 1.5, "do": "pause"},
    {"t": 1.6, "do": "set_slider", "control": "mouthSmile_L", "value": 0.9},
    {"t": 1.7, "do": "save_pose", "path": "pose.json"},
    {"t": 1.8, "do": "dump_state", "path": "after_play.json"},
    {"t": 1.9, "do": "mouse_drag", "button": "left", "alt": true, "from": [640, 300], "to": [700, 320]},
    {"t": 2.0, "do": "dump_state", "path": "after_drag.json"},
    {"t": 2.1, "do": "screenshot", "path": "ui.png"},
    {"t": 2.2, "do": "quit"}]})");
  const int rc = test::runFaceplay("--demo-procedural --script \"" + script + "\" --size 1280x800", dir + "/run.log", x.env());
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);

  // the slider moved x
  const auto s1 = nlohmann::json::parse(test::slurp(dir + "/after_slider.json"));
  REQUIRE(s1["controls"]["jawOpen"].get<float>() == Approx(0.6f));
  REQUIRE(s1["time"].get<double>() == Approx(1.0));
  REQUIRE(s1["undo_steps"] == 1);

  // the clip played for about a second of wall time, then paused
  const auto s2 = nlohmann::json::parse(test::slurp(dir + "/after_play.json"));
  const double t = s2["time"].get<double>();
  CAPTURE(t);
  REQUIRE_FALSE(s2["playing"].get<bool>());
  // play and pause run on different frames (a later t runs on a later frame), so the playhead moved; how far depends
  // on the frame times (~1 s on an idle machine, a frame's worth when one frame takes longer than the script's gaps)
  REQUIRE(t > 1.0);
  REQUIRE(t < 8.0);
  REQUIRE(s2["clip"] == "demo");

  // the saved pose: the slider value, and the demo clip's values at the paused playhead for the rest
  const auto pose = nlohmann::json::parse(test::slurp(dir + "/pose.json"));
  REQUIRE(pose["version"] == 1);
  REQUIRE(pose["rig"] == "demo");
  REQUIRE(pose["controls"]["mouthSmile_L"].get<float>() == Approx(0.9f));
  const core::Rig demo = core::makeDemoRig();
  const Eigen::VectorXf expected = demo.clips[0].sample(t);
  int compared = 0, nonzero = 0;
  for (int i = 0; i < demo.nControls(); ++i) {
    const std::string& name = demo.rules.controls[i];
    if (name == "mouthSmile_L") continue;
    CAPTURE(name);
    REQUIRE(pose["controls"][name].get<float>() == Approx(expected[i]).margin(1e-6));
    ++compared;
    nonzero += expected[i] != 0.0f;
  }
  REQUIRE(compared == demo.nControls() - 1);
  REQUIRE(nonzero > 0);  // the clip is doing something at that time, so the comparison is not vacuous

  // Alt+LMB drag orbits the camera
  const auto s3 = nlohmann::json::parse(test::slurp(dir + "/after_drag.json"));
  REQUIRE(s3["camera"]["yaw"].get<float>() != 0.0f);
  REQUIRE(s3["camera"]["pitch"].get<float>() != 0.0f);

  // the screenshot is the whole window with the panels drawn over the 3D view
  const render::Image ui = render::loadPng(dir + "/ui.png");
  REQUIRE(ui.width == 1280);
  REQUIRE(ui.height == 800);
  auto differsFromBackground = [&](int x0, int y0, int x1, int y1) {
    int n = 0, total = 0;
    for (int y = y0; y < y1; ++y)
      for (int xx = x0; xx < x1; ++xx, ++total) {
        const std::uint8_t* p = &ui.pixels[(std::size_t(y) * ui.width + xx) * 4];
        n += std::abs(p[0] - 56) + std::abs(p[1] - 59) + std::abs(p[2] - 66) > 12;
      }
    return double(n) / total;
  };
  REQUIRE(differsFromBackground(6, 30, 300, 580) > 0.5);      // primaries panel
  REQUIRE(differsFromBackground(935, 30, 1275, 370) > 0.5);   // stats panel
  REQUIRE(differsFromBackground(6, 610, 900, 795) > 0.5);     // timeline
  REQUIRE(differsFromBackground(500, 200, 780, 450) > 0.3);   // the face in the 3D view
}

TEST_CASE("scripted_session: a bad file in the app shows an error and keeps the rig; the script reports it", "[app]") {
  const std::string dir = test::tmpDir("scripted_errors");
  test::Xvfb x(30 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const std::string script = dir + "/events.json";
  core::writeFileAtomic(dir + "/broken.glb", std::string("not a gltf"));
  core::writeFileAtomic(script, R"({"events": [
    {"t": 0.1, "do": "open_rig", "path": "broken.glb"},
    {"t": 0.2, "do": "import_clip", "path": "nonexistent/clip.csv"},
    {"t": 0.3, "do": "set_slider", "control": "jawOpen", "value": 0.5},
    {"t": 0.4, "do": "dump_state", "path": "state.json"},
    {"t": 0.5, "do": "screenshot", "path": "error.png"}]})");
  const int rc = test::runFaceplay("--demo-small --script \"" + script + "\" --size 1024x700", dir + "/run.log", x.env());
  const std::string log = test::slurp(dir + "/run.log");
  INFO(log);
  REQUIRE(rc == 3);  // the run finished, but error popups were left open
  REQUIRE_THAT(log, Catch::Contains("broken.glb"));
  REQUIRE_THAT(log, Catch::Contains("/nonexistent/clip.csv"));
  const auto s = nlohmann::json::parse(test::slurp(dir + "/state.json"));
  REQUIRE(s["controls"]["jawOpen"].get<float>() == Approx(0.5f));  // still the demo rig, still editable
  REQUIRE(s["errors"].size() == 2);
  REQUIRE(render::loadPng(dir + "/error.png").width == 1024);
}
