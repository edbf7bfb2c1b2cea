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

TEST_CASE("app_options: --review RIG A B and --resume; review-only and player-only options are refused", "[app]") {
  auto r = parse({"--review", "face.glb", "dense", "face.hss", "--trials", "8", "--source", "random:2", "--seed", "7",
                  "--reviewer", "ann", "--mode", "flip", "--segment", "1.5", "--out", "ann.csv"});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.review);
  const app::ReviewArgs& a = *r.options.review;
  REQUIRE(a.rigPath == "face.glb");
  REQUIRE(a.a == "dense");
  REQUIRE(a.b == "face.hss");
  REQUIRE(a.out == "ann.csv");
  REQUIRE(a.resume.empty());
  REQUIRE(a.trials.value() == 8);
  REQUIRE(a.source.value() == "random:2");
  REQUIRE(a.seed.value() == 7);
  REQUIRE(a.mode.value() == "flip");
  REQUIRE(a.segmentSeconds.value() == Approx(1.5));
  REQUIRE(a.reviewer == "ann");
  // unset options stay unset (a resumed session takes them from its file)
  r = parse({"--resume", "ann.csv"});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.review->resume == "ann.csv");
  REQUIRE(r.options.review->rigPath.empty());
  REQUIRE_FALSE(r.options.review->trials);
  REQUIRE_FALSE(r.options.review->seed);
  REQUIRE_FALSE(r.options.review->mode);
  REQUIRE_FALSE(parse({"face.glb"}).options.review);

  auto refused = [](std::vector<std::string> args, const std::string& says) {
    const auto p = parse(std::move(args));
    INFO(p.message);
    REQUIRE(p.exitCode.value_or(0) == 2);
    REQUIRE(p.message.find(says) != std::string::npos);
  };
  refused({"--review", "face.glb", "dense", "face.hss"}, "expected --out results.csv or --resume results.csv");
  refused({"--review", "face.glb", "dense", "--out", "x.csv"}, "--review");
  refused({"--review", "face.glb", "dense", "b.hss", "--out", "x.csv", "--resume", "y.csv"}, "expected one");
  refused({"--review", "face.glb", "dense", "b.hss", "--out", "x.csv", "--headless"}, "expected no --headless");
  refused({"--resume", "x.csv", "other.glb"}, "got \"other.glb\" as well");
  refused({"--review", "face.glb", "dense", "b.hss", "--out", "x.csv", "--mode", "spin"}, "--mode");
  refused({"--review", "face.glb", "dense", "b.hss", "--out", "x.csv", "--trials", "0"}, "--trials");
  for (const char* player : {"--heatmap", "--wireframe", "--demo-small"})
    refused({"--review", "face.glb", "dense", "b.hss", "--out", "x.csv", player}, std::string(player) + " is the player's");
  refused({"--resume", "x.csv", "--repr", "hss"}, "--repr is the player's");
  refused({"--resume", "x.csv", "--clip", "c.csv"}, "--clip is the player's");
  refused({"face.glb", "--seed", "3"}, "--seed is a review option");
  refused({"--trials", "3"}, "--trials is a review option");
}

TEST_CASE("app_options: --time nan, inf and -inf are refused (exit 2)", "[app]") {
  for (const char* bad : {"nan", "inf", "-inf", "NaN"}) {
    CAPTURE(bad);
    const auto r = parse({"--headless", "--time", bad, "-o", "o.png"});
    REQUIRE(r.exitCode == 2);
    REQUIRE(r.message.find("--time: expected a finite number of seconds") != std::string::npos);
  }
}

TEST_CASE("app_options: --camera and --frame-all choose the view; a bad view is a usage error", "[app]") {
  auto r = parse({"--headless", "-o", "o.png", "--camera", "three-quarter", "--frame-all"});
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.camera == "three-quarter");
  REQUIRE(r.options.frameAll);
  r = parse({"face.glb", "--camera", "30,10,40"});  // the window takes them too
  REQUIRE_FALSE(r.exitCode);
  REQUIRE(r.options.camera == "30,10,40");
  REQUIRE_FALSE(r.options.frameAll);
  for (const char* bad : {"top", "30,10", "30,10,0"}) {
    CAPTURE(bad);
    r = parse({"--headless", "-o", "o.png", "--camera", bad});
    REQUIRE(r.exitCode == 2);
    REQUIRE_THAT(r.message, Catch::Contains("--camera"));
  }
}
