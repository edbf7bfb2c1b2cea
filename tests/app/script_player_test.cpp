// script_player_test.cpp — --script replay without a window (app/faceplay/script_player.h): events run when their
// time has come, through the actions and ViewportInput; toggles reach the mesh's quantities; bad names go to the
// error popup; the app quits on the third frame after the last event; dump_state names the quantities.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "app/faceplay/app_context.h"
#include "app/faceplay/script_player.h"
#include "app/faceplay/viewport_input.h"
#include "app_test_rig.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("script_player: events run at their time, a later t on a later frame; the app quits on the third frame "
          "from the last event", "[app]") {
  app::AppContext c;
  c.session.openRig(test::tinyRig(), "tiny");
  app::ViewportInput input;
  const std::string dump = test::tmpDir("script_player") + "/state.json";
  app::ScriptPlayer p(app::parseScript(R"({"events": [
      {"t": 0.1, "do": "set_slider", "control": "mouthSmile", "value": 0.7},
      {"t": 0.2, "do": "toggle", "what": "heatmap"},
      {"t": 0.2, "do": "press_key", "key": "W"},
      {"t": 0.3, "do": "set_repr", "name": "vblock"},
      {"t": 0.4, "do": "dump_state", "path": ")" + dump + R"("}]})", "s.json"));
  REQUIRE_FALSE(p.empty());
  p.runDue(c, input, 100, 0.05);
  REQUIRE(c.session.controls()[3] == 0.0f);  // not yet
  p.runDue(c, input, 100, 0.25);  // t = 0.1 and 0.2 are both due: this frame runs the first only
  REQUIRE(c.session.controls()[3] == Approx(0.7f));
  REQUIRE_FALSE(c.quantities.find("heatmap")->shown());
  p.runDue(c, input, 100, 0.25);  // both events of t = 0.2
  REQUIRE(c.quantities.find("heatmap")->shown());
  REQUIRE(c.ui.draw.wireframe);
  REQUIRE(c.session.representation() == core::Representation::Dense);
  p.runDue(c, input, 100, 1.0);
  REQUIRE(c.session.representation() == core::Representation::VBlock);
  REQUIRE_FALSE(std::filesystem::exists(dump));  // t = 0.4: the next frame
  p.runDue(c, input, 100, 1.0);
  const auto j = nlohmann::json::parse(core::readFileText(dump));
  REQUIRE(j["representation"] == "vblock");
  REQUIRE(j["heatmap"] == true);
  REQUIRE(j["wireframe"] == true);
  REQUIRE(c.ui.errors.empty());
  REQUIRE_FALSE(c.ui.quit);  // the frame that ran the last event
  p.runDue(c, input, 100, 1.1);
  REQUIRE_FALSE(c.ui.quit);
  p.runDue(c, input, 100, 1.2);
  REQUIRE(c.ui.quit);
}

TEST_CASE("script_player: unknown toggles and representations go to the error popup", "[app]") {
  app::AppContext c;
  c.session.openRig(test::tinyRig(), "tiny");
  app::ViewportInput input;
  app::ScriptPlayer p(app::parseScript(R"({"events": [
      {"t": 0, "do": "toggle", "what": "sparkles"},
      {"t": 0, "do": "set_repr", "name": "zip"}]})", "s.json"));
  p.runDue(c, input, 100, 0.0);
  REQUIRE(c.ui.errors.size() == 2);
  REQUIRE(c.ui.errors[0] == "script: toggle: expected wireframe, heatmap, influence or symmetry, got \"sparkles\"");
  REQUIRE_THAT(c.ui.errors[1], Catch::StartsWith("makeOperator: unknown operator \"zip\": expected one of dense"));
  REQUIRE(c.session.representation() == core::Representation::Dense);
  REQUIRE(app::ScriptPlayer({}).empty());
  // the review window's events mean nothing in the player
  app::ScriptPlayer review(app::parseScript(
      R"({"events": [{"t": 0, "do": "review_answer", "answer": "left", "confidence": 2}]})", "s.json"));
  c.ui.errors.clear();
  review.runDue(c, input, 100, 0.0);
  REQUIRE(c.ui.errors.size() == 1);
  REQUIRE_THAT(c.ui.errors[0], Catch::Contains("\"review_answer\" needs the review window (faceplay --review)"));
}

TEST_CASE("script_player: next_frame holds the events after it for the next frame", "[app]") {
  app::AppContext c;
  c.session.openRig(test::tinyRig(), "tiny");
  app::ViewportInput input;
  app::ScriptPlayer p(app::parseScript(R"({"events": [
      {"t": 0, "do": "set_slider", "control": "jawOpen", "value": 0.5},
      {"t": 0, "do": "next_frame"},
      {"t": 0, "do": "set_slider", "control": "jawOpen", "value": 0.75}]})", "s.json"));
  p.runDue(c, input, 100, 1.0);  // a slow frame: every event is due, the first runs
  REQUIRE(c.session.controls()[0] == Approx(0.5f));
  p.runDue(c, input, 100, 1.1);
  REQUIRE(c.session.controls()[0] == Approx(0.75f));
}
