// manipulation_session_test.cpp — direct manipulation in the real window under Xvfb (`faceplay --script`): a pick
// at a pixel of the demo face selects a vertex through the ray cast, a drag of mouse motion events moves the pose
// (one undo step), undo brings the pose back, an Alt+drag orbits without touching it, and a screenshot shows the
// handle, the panel and the region of influence. --alpha/--beta/--mu/--influence reach the manipulator.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "core/file_io.h"
#include "render/image.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("manipulation_session: pick, drag, release, undo and the tint in the real window", "[app]") {
  const std::string dir = test::tmpDir("manipulation_session");
  test::Xvfb x(30 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const std::string script = dir + "/events.json";
  // (585, 372): the right mouth corner of the demo face in the 1280x800 window's 3D view
  // the default clip is paused first: the pose compared before and after is at one playhead
  core::writeFileAtomic(script, R"({"events": [
    {"t": 0.1, "do": "pause"},
    {"t": 0.2, "do": "dump_state", "path": "start.json"},
    {"t": 0.3, "do": "pick", "at": [585, 372]},
    {"t": 0.4, "do": "drag", "to": [590, 380], "steps": 6},
    {"t": 0.6, "do": "screenshot", "path": "drag.png"},
    {"t": 0.7, "do": "release"},
    {"t": 0.8, "do": "dump_state", "path": "dragged.json"},
    {"t": 0.9, "do": "mouse_drag", "button": "left", "alt": true, "from": [585, 372], "to": [640, 380]},
    {"t": 1.0, "do": "dump_state", "path": "orbited.json"},
    {"t": 1.1, "do": "toggle", "what": "influence"},
    {"t": 1.3, "do": "screenshot", "path": "influence.png"},
    {"t": 1.4, "do": "undo"},
    {"t": 1.5, "do": "dump_state", "path": "undone.json"},
    {"t": 1.6, "do": "quit"}]})");
  const int rc = test::runFaceplay("--script \"" + script + "\" --size 1280x800 --alpha 0.25 --influence 0.9",
                                   dir + "/run.log", x.env());
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);
  const auto start = nlohmann::json::parse(test::slurp(dir + "/start.json"));
  const auto dragged = nlohmann::json::parse(test::slurp(dir + "/dragged.json"));
  const auto orbited = nlohmann::json::parse(test::slurp(dir + "/orbited.json"));
  const auto undone = nlohmann::json::parse(test::slurp(dir + "/undone.json"));
  REQUIRE(start["manipulation"]["handle"] == -1);
  const auto& m = dragged["manipulation"];
  REQUIRE(m["handle"].get<int>() >= 0);  // the ray cast hit the face
  REQUIRE(m["alpha"].get<double>() == 0.25);
  REQUIRE(m["influence"].get<double>() == 0.9);
  REQUIRE(m["goals_posted"] == 6);
  REQUIRE(m["goals_solved"].get<int>() >= 1);
  REQUIRE(m["goals_solved"].get<int>() <= 6);
  REQUIRE_FALSE(m["shapes"].empty());
  REQUIRE(dragged["undo_steps"] == 1);
  REQUIRE(dragged["controls"] != start["controls"]);  // the drag posed the face
  REQUIRE(dragged["errors"].empty());
  // Alt+drag on the face: the camera turned, the pose stayed
  REQUIRE(orbited["camera"]["yaw"] != dragged["camera"]["yaw"]);
  REQUIRE(orbited["controls"] == dragged["controls"]);
  REQUIRE(orbited["undo_steps"] == 1);
  // undo: the pose before the click
  REQUIRE(undone["controls"] == start["controls"]);
  REQUIRE(undone["influence"] == true);
  // the screenshots are of the whole window; the region of influence tints the face red
  auto reddish = [](const render::Image& im) {
    const std::size_t ch = im.pixels.size() / (static_cast<std::size_t>(im.width) * im.height);
    int n = 0;
    for (std::size_t i = 0; i + 2 < im.pixels.size(); i += ch)
      n += im.pixels[i] > im.pixels[i + 1] + 80 && im.pixels[i] > im.pixels[i + 2] + 80;
    return n;
  };
  const render::Image tinted = render::loadPng(dir + "/influence.png"), plain = render::loadPng(dir + "/drag.png");
  REQUIRE(tinted.width == 1280);
  REQUIRE(tinted.height == 800);
  CAPTURE(reddish(tinted), reddish(plain));
  // (the default face has red lips and gums of its own, and its clip opens the mouth: the tint adds to them)
  REQUIRE(reddish(tinted) > reddish(plain) + 200);
  REQUIRE(reddish(tinted) > 3 * reddish(plain));
}
