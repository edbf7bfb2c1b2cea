// clip_json_test.cpp — authored keyframe tracks (core/clip_json.h): the merged clip samples every track exactly,
// holds outside a track's keys, and bad input names the file, the track and the key.
#include <catch2/catch.hpp>

#include "core/clip_json.h"
#include "core/error.h"

using namespace fplay;

TEST_CASE("clip_json: tracks merge into one LINEAR clip that samples each track exactly", "[core]") {
  const core::Clip c = core::parseClipJson(
      R"({"version": 1, "name": "take", "tracks": {"jawOpen": [[1, 0], [2, 0.8], [3, 0]],
                                                   "eyeBlink_L": [[0, 0], [0.5, 1], [1.5, 0]]}})",
      "t.json");
  REQUIRE(c.name == "take");
  REQUIRE(c.interpolation == core::Interpolation::Linear);
  REQUIRE(c.channels == std::vector<std::string>{"eyeBlink_L", "jawOpen"});  // the JSON object's (sorted) order
  REQUIRE(c.times == std::vector<double>{0, 0.5, 1, 1.5, 2, 3});
  // eyeBlink_L after its last key holds 0; jawOpen before its first key holds 0
  CHECK(c.sample(0.5)(0) == Approx(1.0f));
  CHECK(c.sample(0.5)(1) == Approx(0.0f));
  CHECK(c.sample(1.0)(0) == Approx(0.5f));   // halfway down: a union key between the track's keys
  CHECK(c.sample(1.75)(1) == Approx(0.6f));  // 0.8 * 0.75
  CHECK(c.sample(2.5)(1) == Approx(0.4f));
  CHECK(c.sample(2.5)(0) == Approx(0.0f));
  CHECK(c.sample(10)(1) == Approx(0.0f));
}

TEST_CASE("clip_json: bad input names the file, track and key", "[core]") {
  auto err = [](const std::string& text) {
    try {
      core::parseClipJson(text, "c.json");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    } catch (const FileError& e) {  // what the JSON itself gets wrong (json_guard.h's parseCheckedJson)
      return "FileError: " + std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err("[1]"), Catch::Contains("c.json: expected a JSON object"));
  CHECK_THAT(err("{"), Catch::Contains("FileError: c.json: not a JSON clip"));
  // nesting the parser would recurse through is refused by the depth guard before parsing, with its position
  CHECK_THAT(err(R"({"tracks": {"a": )" + std::string(100000, '[')),
             Catch::Contains("FileError: c.json: line 1, column 80: JSON nested deeper than 64 levels"));
  CHECK_THAT(err(R"({"version": 2, "tracks": {"a": [[0, 1]]}})"), Catch::Contains("version: expected 1, got 2"));
  CHECK_THAT(err(R"({"tracks": {}})"), Catch::Contains("tracks: expected an object"));
  CHECK_THAT(err(R"({"tracks": {"a": 3}})"), Catch::Contains("track \"a\": expected an array"));
  CHECK_THAT(err(R"({"tracks": {"a": [[0, 1, 2]]}})"), Catch::Contains("track \"a\" key 0: expected [time, value]"));
  CHECK_THAT(err(R"({"tracks": {"a": [[0, "x"]]}})"), Catch::Contains("track \"a\" key 0 value: expected a number"));
  CHECK_THAT(err(R"({"tracks": {"a": [[1, 0], [1, 1]]}})"),
             Catch::Contains("track \"a\" key 1: expected a time after 1, got 1"));
  CHECK_THAT(err(R"({"name": 5, "tracks": {"a": [[0, 1]]}})"), Catch::Contains("name: expected a string"));
}
