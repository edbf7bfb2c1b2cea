// json_guard_test.cpp — core/json_guard.h: nesting, integer width and float range are checked before a parser builds
// a tree, with the line and column of the offending value; values are found by path for later messages.
#include <catch2/catch.hpp>

#include <string>

#include "core/error.h"
#include "core/json_guard.h"

using namespace fplay;
using Catch::Contains;

TEST_CASE("json_guard: nesting deeper than the limit is refused before parsing", "[core]") {
  std::string deep = "{\"extras\":";
  for (int i = 0; i < 50000; ++i) deep += "[";  // issue 15: 50,000 deep overflowed tinygltf's stack
  REQUIRE_THROWS_WITH(core::checkJsonText(deep, "r.gltf"),
                      "r.gltf: line 1, column 74: JSON nested deeper than 64 levels (refused before parsing)");
  std::string ok = "{\"a\":";
  for (int i = 0; i < 63; ++i) ok += "[";
  for (int i = 0; i < 63; ++i) ok += "]";
  ok += "}";
  REQUIRE_NOTHROW(core::checkJsonText(ok, "r.gltf"));  // 64 levels
  REQUIRE_THROWS_WITH(core::checkJsonText("[" + ok + "]", "r.gltf"), Catch::Contains("nested deeper than 64"));
}

TEST_CASE("json_guard: integers wider than 32 bits and numbers beyond float are refused where they are", "[core]") {
  REQUIRE_THROWS_WITH(core::checkJsonText("{\"extras\": {\"fplay\": {\n  \"version\": 4294967297}}}", "r.gltf"),
                      "r.gltf: line 2, column 14: integer 4294967297 is outside the 32-bit range [-2147483648, "
                      "2147483647]");
  REQUIRE_NOTHROW(core::checkJsonText("[2147483647, -2147483648]", "x"));
  REQUIRE_THROWS_WITH(core::checkJsonText("[-2147483649]", "x"), Contains("integer -2147483649 is outside"));
  REQUIRE_THROWS_WITH(core::checkJsonText("{\"x\": 1e300}", "p.json"),
                      Contains("p.json: line 1, column 7: number 1e300 is outside the float range"));
  core::JsonGuard g;
  g.wideFields = {{"accessors", "count"}};
  REQUIRE_NOTHROW(core::checkJsonText("{\"accessors\": [{\"count\": 4294967296}]}", "r.gltf", g));
  REQUIRE_THROWS_WITH(core::checkJsonText("{\"accessors\": [{\"type\": 4294967296}]}", "r.gltf", g),
                      Contains("integer 4294967296"));
  REQUIRE_NOTHROW(core::checkJsonText("not json at all [[[", "x"));  // left to the parser's own error
}

TEST_CASE("json_guard: values are found by path with their line and column", "[core]") {
  const std::string t = "{\"version\": 1,\n \"controls\": {\"a\": 0.5,\n  \"jawOpen\": 1e30}}";
  const auto p = core::jsonValuePosition(t, {"controls", "jawOpen"});
  REQUIRE(p.has_value());
  REQUIRE(core::lineColumn(*p) == "line 3, column 14");
  REQUIRE_FALSE(core::jsonValuePosition(t, {"controls", "nope"}).has_value());
  REQUIRE(core::lineColumn(*core::jsonValuePosition("[1, [2, 3]]", {"1", "1"})) == "line 1, column 9");
}
