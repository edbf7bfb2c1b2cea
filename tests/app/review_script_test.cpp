// review_script_test.cpp — app/faceplay/review_script.h without a window (a ReviewScreen on render::NullRenderer):
// review_answer answers through the form (the buttons' path) and the row is on disk; due events wait for the trial
// on screen to be drawn; the keys by name; a word of the other mode, a trial not drawn yet and the player's events
// are errors, never thrown; dump_state is as blind as the screen; the window quits on the third frame after the last.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "app/faceplay/review_screen.h"
#include "app/faceplay/review_script.h"
#include "core/file_io.h"
#include "render/null_renderer.h"
#include "review_test_fixture.h"

using namespace fplay;

namespace {

const app::FrameSize kSize{1280, 800, 1280, 800};

std::unique_ptr<app::ReviewScreen> screen(const std::string& out, core::ReviewMode mode) {
  return std::make_unique<app::ReviewScreen>(
      std::make_unique<app::ReviewSession>(test::reviewFixture().rig, test::reviewOptions(out, 12, 4, mode)), "cpu");
}

}  // namespace

TEST_CASE("review_script: answers, keys and comments reach the session; the window quits after the last", "[app]") {
  const std::string dir = test::tmpDir("review_script");
  auto sp = screen(dir + "/r.csv", core::ReviewMode::SideBySide);
  app::ReviewScreen& s = *sp;
  render::NullRenderer r;
  app::ReviewScriptPlayer p(app::parseScript(R"({"events": [
      {"t": 0.0, "do": "review_answer", "answer": "left", "confidence": 2},
      {"t": 0.5, "do": "review_answer", "answer": "right", "confidence": 3, "comment": "lips, \"corner\""},
      {"t": 1.0, "do": "review_comment", "text": "typed"},
      {"t": 1.0, "do": "press_key", "key": "Down"},
      {"t": 1.0, "do": "press_key", "key": "1"},
      {"t": 1.5, "do": "press_key", "key": "Enter"},
      {"t": 1.6, "do": "mouse_drag", "button": "left", "from": [600, 300], "to": [660, 330]},
      {"t": 1.7, "do": "scroll", "notches": 1},
      {"t": 1.8, "do": "dump_state", "path": ")" + dir + R"(/state.json"}]})",
                                             "s.json"));
  // run directly before the trial's first frame, an answer is an error and writes nothing ...
  app::runReviewScriptEvent(s, app::parseScript(R"({"events": [{"t": 0, "do": "review_answer", "answer": "left",
      "confidence": 1}]})", "s.json")[0], 0.0);
  REQUIRE(s.errors.size() == 1);
  REQUIRE_THAT(s.errors[0], Catch::Contains("review_answer") && Catch::Contains("not on screen"));
  s.errors.clear();
  // ... while the player keeps due events until the trial on screen has had its first frame
  p.runDue(s, 0.0);
  REQUIRE(s.nAnswered() == 0);
  REQUIRE(s.errors.empty());
  s.frame(r, kSize, 0.1);
  p.runDue(s, 0.6);  // the t = 0 answer, to the trial drawn at 0.1; the t = 0.5 one waits for trial 2's frame
  REQUIRE(s.nAnswered() == 1);
  s.frame(r, kSize, 0.7);
  p.runDue(s, 1.2);
  REQUIRE(s.nAnswered() == 2);
  s.frame(r, kSize, 1.3);
  p.runDue(s, 1.4);
  REQUIRE(s.form().answer == core::ReviewAnswer::CantTell);
  REQUIRE(s.form().confidence == 1);
  REQUIRE(s.form().comment == "typed");
  p.runDue(s, 1.55);
  REQUIRE(s.nAnswered() == 3);
  s.frame(r, kSize, 1.6);
  const float distance = s.view().camera.distance;
  p.runDue(s, 2.0);
  REQUIRE(s.view().camera.yaw != 0.0f);
  REQUIRE(s.view().camera.distance < distance);
  REQUIRE(s.errors.empty());
  REQUIRE_FALSE(s.quit);
  p.runDue(s, 2.1);
  REQUIRE_FALSE(s.quit);
  p.runDue(s, 2.2);
  REQUIRE(s.quit);

  const core::ReviewResults res = core::loadReviewResults(dir + "/r.csv");
  REQUIRE(res.rows.size() == 3);
  REQUIRE(res.rows[0].answer == core::ReviewAnswer::First);  // "left"
  REQUIRE(res.rows[0].confidence == 2);
  REQUIRE(res.rows[0].responseSeconds == Approx(0.5));
  REQUIRE(res.rows[1].answer == core::ReviewAnswer::Second);  // "right"
  REQUIRE(res.rows[1].confidence == 3);
  REQUIRE(res.rows[1].comment == "lips, \"corner\"");
  REQUIRE(res.rows[1].responseSeconds == Approx(0.5));
  REQUIRE(res.rows[2].answer == core::ReviewAnswer::CantTell);
  REQUIRE(res.rows[2].confidence == 1);
  REQUIRE(res.rows[2].comment == "typed");
  REQUIRE(res.rows[2].responseSeconds == Approx(0.25));

  // dump_state: progress, form, camera — and nothing that names A, B or a representation
  const std::string dump = core::readFileText(dir + "/state.json");
  const auto j = nlohmann::json::parse(dump);
  REQUIRE(j["phase"] == "trial");
  REQUIRE(j["trial"] == 4);
  REQUIRE(j["trials"] == 4);
  REQUIRE(j["answered"] == 3);
  REQUIRE(j["results"] == dir + "/r.csv");
  REQUIRE(j["mode"] == "side-by-side");
  REQUIRE(j["showing"].is_null());
  REQUIRE(j["form"]["answer"] == "");
  for (const char* word : {"dense", "hss", "coarse", "A-left", "B-left", "aFirst", "original"}) {
    CAPTURE(word);
    REQUIRE(dump.find(word) == std::string::npos);
  }
}

TEST_CASE("review_script: the other mode's words, unknown keys and the player's events are errors", "[app]") {
  const std::string dir = test::tmpDir("review_script_errors");
  auto sp = screen(dir + "/r.csv", core::ReviewMode::Flip);
  app::ReviewScreen& s = *sp;
  render::NullRenderer r;
  s.frame(r, kSize, 0.0);
  auto run = [&](const std::string& event) {
    app::runReviewScriptEvent(s, app::parseScript(R"({"events": [)" + event + "]}", "s.json").at(0), 1.0);
  };
  run(R"({"t": 0, "do": "review_answer", "answer": "left", "confidence": 2})");
  run(R"({"t": 0, "do": "review_answer", "answer": "first", "confidence": 5})");
  run(R"({"t": 0, "do": "press_key", "key": "Space"})");
  run(R"({"t": 0, "do": "set_slider", "control": "jawOpen", "value": 1})");
  run(R"({"t": 0, "do": "toggle", "what": "heatmap"})");
  REQUIRE(s.errors.size() == 5);
  REQUIRE_THAT(s.errors[0], Catch::Contains("expected first, second or cant-tell (flip), got \"left\""));
  REQUIRE_THAT(s.errors[1], Catch::Contains("confidence: expected 1, 2 or 3, got 5"));
  REQUIRE_THAT(s.errors[2], Catch::Contains("a review has the keys Left, Right, Down, 1, 2, 3, Enter, F, Escape"));
  REQUIRE_THAT(s.errors[3], Catch::Contains("\"set_slider\" has no meaning in a review"));
  REQUIRE_THAT(s.errors[4], Catch::Contains("\"toggle\" has no meaning in a review"));
  REQUIRE(s.nAnswered() == 0);
  REQUIRE(core::loadReviewResults(dir + "/r.csv").rows.empty());
  // flip words answer
  run(R"({"t": 0, "do": "review_answer", "answer": "second", "confidence": 1})");
  REQUIRE(s.nAnswered() == 1);
  REQUIRE(s.session().rows()[0].answer == core::ReviewAnswer::Second);
  // a script missing an argument is refused when loaded
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events": [{"t": 0, "do": "review_answer", "answer": "left"}]})", "s.json"),
                      Catch::Contains("\"confidence\": expected a number, got nothing"));
  run(R"({"t": 0, "do": "press_key", "key": "Escape"})");
  REQUIRE(s.quit);
}
