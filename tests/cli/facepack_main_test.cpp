// facepack_main_test.cpp — app/facepack/main.cpp: the subcommand dispatch (a missing or unknown subcommand is a
// usage error naming what was given and what is accepted; --help lists every subcommand).
#include <catch2/catch.hpp>

#include "facepack_run.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;

TEST_CASE("facepack: an unknown subcommand is named, with the accepted ones", "[cli]") {
  const std::string dir = test::tmpDir("cli_main_unknown");
  const test::FacepackResult r = test::facepack("frobnicate rig.glb", dir);
  REQUIRE(r.code == 109);  // CLI11's ExtrasError, like any unexpected argument
  REQUIRE_THAT(r.err, Contains("unknown subcommand \"frobnicate\": expected one of compress, import, info, report, "
                               "review-summary, synth, table, verify"));
  REQUIRE(r.out.empty());
}

TEST_CASE("facepack: no subcommand is a usage error; --help lists the subcommands", "[cli]") {
  const std::string dir = test::tmpDir("cli_main_help");
  test::FacepackResult r = test::facepack("", dir);
  REQUIRE(r.code == 106);  // CLI11's RequiredError
  REQUIRE_THAT(r.err, Contains("A subcommand is required"));
  r = test::facepack("--help", dir);
  REQUIRE(r.code == 0);
  for (const char* sub : {"compress", "import", "info", "synth", "table", "verify"}) {
    CAPTURE(sub);
    REQUIRE_THAT(r.out, Contains(std::string("\n  ") + sub + " "));
  }
  r = test::facepack("info", dir);  // a subcommand without its required argument
  REQUIRE(r.code != 0);
  REQUIRE_THAT(r.err, Contains("rig is required"));
}
