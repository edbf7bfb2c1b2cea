// script_test.cpp — script files: valid events parse in order; every validation path names the event.
#include <catch2/catch.hpp>

#include "app/faceplay/script.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("script: events parse with their arguments", "[app]") {
  const auto ev = app::parseScript(R"({"events":[
      {"t":0.1,"do":"set_slider","control":"jawOpen","value":0.5},
      {"t":0.2,"do":"mouse_drag","button":"left","from":[1,2],"to":[30,40],"alt":true},
      {"t":0.2,"do":"quit"}]})", "s.json");
  REQUIRE(ev.size() == 3);
  REQUIRE(ev[0].action == "set_slider");
  REQUIRE(ev[0].args["value"].get<float>() == Approx(0.5f));
  REQUIRE(ev[1].t == Approx(0.2));
  REQUIRE(ev[2].action == "quit");
}

TEST_CASE("script: invalid scripts name the file, the event and the value", "[app]") {
  REQUIRE_THROWS_WITH(app::parseScript("nope", "s.json"), Catch::Contains("s.json: not a JSON script"));
  REQUIRE_THROWS_WITH(app::parseScript("[]", "s.json"), Catch::Contains("expected {\"events\": [...]}, got array"));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[3]})", "s.json"), Catch::Contains("event 0: expected an object, got 3"));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[{"t":0}]})", "s.json"),
                      Catch::Contains("event 0: \"do\": expected an action name, got nothing"));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[{"t":0,"do":"dance"}]})", "s.json"),
                      Catch::Contains("got \"dance\""));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[{"do":"play"}]})", "s.json"),
                      Catch::Contains("event 0 (\"play\"): \"t\": expected seconds >= 0, got nothing"));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[{"t":1,"do":"play"},{"t":0.5,"do":"pause"}]})", "s.json"),
                      Catch::Contains("event 1 (\"pause\"): \"t\": expected >= 1"));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[{"t":0,"do":"set_slider","control":"a","value":"x"}]})", "s.json"),
                      Catch::Contains("\"value\": expected a number, got \"x\""));
  REQUIRE_THROWS_WITH(app::parseScript(R"({"events":[{"t":0,"do":"mouse_drag","button":"left","from":[1],"to":[1,2]}]})",
                                       "s.json"),
                      Catch::Contains("\"from\": expected [x, y], got [1]"));
  REQUIRE_THROWS_WITH(app::loadScript("/nonexistent/s.json"), Catch::Contains("/nonexistent/s.json"));
}

TEST_CASE("script: untrusted scripts: paths stay in the script's folder, integer args are integers", "[app]") {
  const std::string dir = test::tmpDir("script_untrusted");
  auto write = [&](const std::string& events) {
    core::writeFileAtomic(dir + "/s.json", "{\"events\": [" + events + "]}");
    return dir + "/s.json";
  };
  const auto ev = app::loadScript(write(R"({"t": 0, "do": "screenshot", "path": "shots/ui.png"},
                                          {"t": 0, "do": "open_rig", "path": "rig.glb", "hss": "rig.hss"})"));
  REQUIRE(ev[0].args["path"] == dir + "/shots/ui.png");
  REQUIRE(ev[1].args["hss"] == dir + "/rig.hss");
  const std::string s = dir + "/s.json";
  REQUIRE_THROWS_WITH(app::loadScript(write(R"({"t": 0, "do": "save_pose", "path": "../../x.json"})")),
                      s + ": event 0 (\"save_pose\"): \"path\" \"../../x.json\": refused: it climbs out of the "
                          "folder \"" + dir + "\" with \"..\"");
  REQUIRE_THROWS_WITH(app::loadScript(write(R"({"t": 0, "do": "dump_state", "path": "/etc/passwd"})")),
                      Catch::Contains("\"path\" \"/etc/passwd\": refused: absolute paths are not allowed"));
  REQUIRE_THROWS_WITH(app::loadScript(write(R"({"t": 0, "do": "step", "frames": 1e30})")),
                      s + ": event 0 (\"step\"): \"frames\": expected an integer in [-1000000, 1000000], got 1e+30");
  REQUIRE_THROWS_WITH(app::loadScript(write(R"({"t": 0, "do": "mouse_drag", "button": "left", "from": [1, 2],
                                               "to": [3, 4], "steps": 2.5})")),
                      Catch::Contains("\"steps\": expected an integer in [-1000000, 1000000], got 2.5"));
  std::string deep = "{\"events\": [], \"x\": ";
  for (int i = 0; i < 100000; ++i) deep += "{\"a\":";
  REQUIRE_THROWS_WITH(app::parseScript(deep, "s.json"),
                      Catch::Contains("s.json: line 1, column ") && Catch::Contains("JSON nested deeper than 64 levels"));
}
