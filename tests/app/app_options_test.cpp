// app_options_test.cpp — faceplay's command line: defaults, headless options, usage errors (exit code 2).
#include <catch2/catch.hpp>

#include <vector>

#include "app/faceplay/app_options.h"

using namespace fplay;

namespace {
app::ParsedArgs parse(std::vector<std::string> args) {
  args.insert(args.begin(), "faceplay");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return app::parseAppOptions(static_cast<int>(argv.size()), argv.data());
}
}  // namespace

TEST_CASE("app_options: positional rig and blob, headless defaults", "[app]") {
  auto r = parse({"face.glb", "face.hss"});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.rigPath == "face.glb");
  REQUIRE(r.options.hssPath == "face.hss");
  REQUIRE_FALSE(r.options.headless);
  r = parse({"--headless", "--clip", "c.csv", "--time", "1.5", "-o", "o.png", "--repr", "hss", "--bench-frames", "10"});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.headless);
  REQUIRE(r.options.time.value() == Approx(1.5));
  REQUIRE(r.options.width == 512);
  REQUIRE(r.options.representation == "hss");
  REQUIRE(r.options.benchFrames == 10);
  r = parse({"--headless", "-o", "o.png", "--size", "256x128"});
  REQUIRE(r.options.width == 256);
  REQUIRE(r.options.height == 128);
  REQUIRE_FALSE(r.options.time);
  REQUIRE(r.options.device == "auto");
  r = parse({"--headless", "--bench-frames", "5", "--device", "cuda"});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.device == "cuda");
}

TEST_CASE("app_options: no rig opens the default face on hss-banded; --demo-procedural the demo rig", "[app]") {
  auto r = parse({});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.defaultRig);
  REQUIRE(r.options.rigPath == app::defaultRigPath());
  REQUIRE(r.options.rigPath.size() > std::string("/assets/ict-face.glb").size());
  REQUIRE(r.options.representation == "hss-banded");
  r = parse({"--repr", "dense"});
  REQUIRE(r.options.defaultRig);
  REQUIRE(r.options.representation == "dense");
  for (const char* flag : {"--demo-procedural", "--demo-small"}) {
    CAPTURE(flag);
    r = parse({flag});
    REQUIRE_FALSE(r.exitCode);
    REQUIRE_FALSE(r.options.defaultRig);
    REQUIRE(r.options.rigPath.empty());
    REQUIRE(r.options.representation == "dense");
    r = parse({flag, "face.glb"});
    REQUIRE(r.exitCode.value() == 2);
    REQUIRE_THAT(r.message, Catch::Contains("expected no rig argument, got \"face.glb\""));
  }
  r = parse({"face.glb"});
  REQUIRE_FALSE(r.options.defaultRig);
  REQUIRE(r.options.representation == "dense");
}

TEST_CASE("app_options: usage errors exit 2 naming the option", "[app]") {
  auto r = parse({"--headless", "-o", "o.png", "--size", "big"});
  REQUIRE(r.exitCode.value() == 2);
  REQUIRE_THAT(r.message, Catch::Contains("--size: expected WxH") && Catch::Contains("got \"big\""));
  r = parse({"--headless"});
  REQUIRE(r.exitCode.value() == 2);
  REQUIRE_THAT(r.message, Catch::Contains("expected -o out.png"));
  r = parse({"--headless", "-o", "o.png", "--pose", "p.json", "--clip", "c.csv"});
  REQUIRE(r.exitCode.value() == 2);
  REQUIRE_THAT(r.message, Catch::Contains("excludes"));
  r = parse({"-o", "o.png"});
  REQUIRE(r.exitCode.value() == 2);
  REQUIRE_THAT(r.message, Catch::Contains("need --headless"));
  r = parse({"--headless", "-o", "o.png", "--script", "s.json"});
  REQUIRE(r.exitCode.value() == 2);
  REQUIRE_THAT(r.message, Catch::Contains("--script drives the windowed app"));
  r = parse({"--device", "gpu"});
  REQUIRE(r.exitCode.value() == 2);
  REQUIRE_THAT(r.message, Catch::Contains("--device") && Catch::Contains("gpu"));
  r = parse({"--help"});
  REQUIRE(r.exitCode.value() == 0);
  REQUIRE_THAT(r.message, Catch::Contains("--headless"));
}
