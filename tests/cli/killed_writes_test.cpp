// killed_writes_test.cpp — `facepack import` and `facepack compress` killed with SIGKILL at spread moments of their
// run (reading, building, writing) leave their output either as it was or as a complete new file (core/file_io.h's
// atomic write), and refuse an output path that is one of their inputs.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "core/demo_rig.h"
#include "core/file_io.h"
#include "core/rig_io.h"
#include "facepack_run.h"
#include "io_test_rig.h"
#include "killed_run.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;
using test::arg;
using test::facepack;
using test::killAtSpreadMoments;

namespace {

std::chrono::microseconds timeRun(const std::string& args, const std::string& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = facepack(args, dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
}

}  // namespace

TEST_CASE("facepack compress / import: SIGKILL mid-run leaves the old or the new output", "[cli]") {
  const std::string dir = test::tmpDir("cli_killed_writes");
  core::DemoRigOptions small;
  small.resolution = 0;
  const std::string rig = dir + "/demo.glb", outDir = dir + "/out";
  std::filesystem::create_directories(outDir);
  core::saveRig(core::makeDemoRig(small), rig);

  SECTION("compress") {
    const std::string out = outDir + "/demo.hss";
    REQUIRE(facepack("compress " + arg(rig) + " --banded none -q -o " + arg(out), dir).code == 0);
    const auto old = core::readFileBytes(out);
    const auto full = timeRun("compress " + arg(rig) + " --banded all -q -o " + arg(dir + "/fresh.hss"), dir);
    const auto fresh = core::readFileBytes(dir + "/fresh.hss");
    REQUIRE(old != fresh);
    killAtSpreadMoments({FPLAY_FACEPACK_EXE, "compress", rig, "--banded", "all", "-q", "-o", out}, out, old, fresh,
                        full, dir);
  }
  SECTION("import") {
    const std::string out = outDir + "/demo-copy.glb";
    core::saveRig(test::makeIoTestRig(), out);
    const auto old = core::readFileBytes(out);
    const auto full = timeRun("import " + arg(rig) + " -q -o " + arg(dir + "/fresh.glb"), dir);
    const auto fresh = core::readFileBytes(dir + "/fresh.glb");
    killAtSpreadMoments({FPLAY_FACEPACK_EXE, "import", rig, "-q", "-o", out}, out, old, fresh, full, dir);
  }
}

TEST_CASE("facepack compress / import: an output path that is an input is refused before any work", "[cli]") {
  const std::string dir = test::tmpDir("cli_output_is_input");
  const std::string rig = dir + "/rig.glb";
  core::saveRig(test::makeIoTestRig(), rig);
  const auto before = core::readFileBytes(rig);
  auto r = facepack("compress " + arg(rig) + " -q -o " + arg(rig), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(rig + ": refusing to overwrite the input " + rig + " (choose another output path)"));
  r = facepack("import " + arg(rig) + " -q -o " + arg(dir + "/./rig.glb"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains("refusing to overwrite the input " + rig));
  REQUIRE(core::readFileBytes(rig) == before);
}

TEST_CASE("facepack import / compress: --max-vertices and --max-targets refuse larger rigs", "[cli]") {
  const std::string dir = test::tmpDir("cli_read_limits");
  const std::string rig = dir + "/rig.glb";
  core::saveRig(test::makeIoTestRig(), rig);
  auto r = facepack("import " + arg(rig) + " -q --max-targets 3 -o " + arg(dir + "/o.glb"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(rig + ": mesh 0: 4 morph targets exceed the limit of 3 (--max-targets)"));
  r = facepack("compress " + arg(rig) + " -q --max-vertices 10 -o " + arg(dir + "/o.hss"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains("exceed the limit of 10"));
  REQUIRE(facepack("compress " + arg(rig) + " -q --max-vertices 30 --max-targets 4 -o " + arg(dir + "/o.hss"), dir).code == 0);
}
