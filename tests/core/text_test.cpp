// text_test.cpp — core/text.h, core/enum_names.h, core/stopwatch.h.
#include <catch2/catch.hpp>

#include <limits>
#include <thread>

#include "core/enum_names.h"
#include "core/stopwatch.h"
#include "core/text.h"

using namespace fplay;

namespace {
enum class Colour { Red, Green };
constexpr core::EnumName<Colour> kColourNames[] = {{Colour::Red, "red"}, {Colour::Green, "green"}};
}  // namespace

TEST_CASE("text: describe prints non-finite values and short round-trip numbers", "[core]") {
  REQUIRE(core::describe(std::numeric_limits<float>::quiet_NaN()) == "NaN");
  REQUIRE(core::describe(std::numeric_limits<double>::infinity()) == "inf");
  REQUIRE(core::describe(-std::numeric_limits<float>::infinity()) == "-inf");
  REQUIRE(core::describe(0.1f) == "0.1");
  REQUIRE(core::describe(0.1) == "0.1");
  REQUIRE(core::describe(1e30f) == "1e+30");
  REQUIRE(core::describe(-2.5) == "-2.5");
}

TEST_CASE("text: toLower, quoted, listNames", "[core]") {
  REQUIRE(core::toLower("JawOpen.GLB") == "jawopen.glb");
  REQUIRE(core::quoted("a b") == "\"a b\"");
  REQUIRE(core::listNames({"a", "b", "c"}) == "a, b, c");
  REQUIRE(core::listNames({"a", "b", "c"}, 2) == "a, b, ... (3 in all)");
  REQUIRE(core::listNames({}).empty());
}

TEST_CASE("enum_names: print, parse, list, and an error listing the valid names", "[core]") {
  REQUIRE(std::string(core::enumName(kColourNames, Colour::Green)) == "green");
  REQUIRE(core::parseEnum(kColourNames, "red", "--colour") == Colour::Red);
  REQUIRE(core::enumNames(kColourNames) == std::vector<std::string>{"red", "green"});
  REQUIRE_THROWS_WITH(core::parseEnum(kColourNames, "blue", "--colour"),
                      "--colour: expected one of red, green, got \"blue\"");
}

TEST_CASE("stopwatch: intervals grow and lap restarts", "[core]") {
  core::Stopwatch sw;
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const double a = sw.lap();
  REQUIRE(a >= 1.5);
  REQUIRE(sw.ms() < a + 1000.0);
  REQUIRE(sw.ms() >= 0.0);
}
