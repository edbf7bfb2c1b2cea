// killed_export_test.cpp — issue 15 item 6 for the player: its export (the clip alone as a glTF clip file or Live
// Link CSV, and the rig with the clip) SIGKILLed at spread moments of a run that keeps writing leaves the file
// either as it was or as the complete new one, and no temporary once a complete run follows (killed_run.h, the
// mechanism of facepack's killed_writes_test). The run is fplay_export_driver (export_driver.cpp).
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "core/demo_rig.h"
#include "core/file_io.h"
#include "core/rig_io.h"
#include "killed_run.h"
#include "test_paths.h"

using namespace fplay;

namespace {

/// Runs the driver to completion; its duration.
std::chrono::microseconds timeDriver(const std::vector<std::string>& cmd, const std::string& log) {
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE_FALSE(test::runAndKill(test::Argv(cmd), std::chrono::minutes(5), log));
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
}

}  // namespace

TEST_CASE("killed_export: SIGKILL of the player's clip / rig export mid-write leaves the old or the new file",
          "[app]") {
  const std::string dir = test::tmpDir("app_killed_export");
  core::DemoRigOptions small;
  small.resolution = 0;
  const std::string rig = dir + "/demo.glb", outDir = dir + "/out";
  std::filesystem::create_directories(outDir);
  core::saveRig(core::makeDemoRig(small), rig);
  const std::string oldText = "the previous take\n";
  const std::vector<std::uint8_t> old(oldText.begin(), oldText.end());
  auto check = [&](const std::string& mode, const std::string& name, int repeats) {
    // the complete file, written once elsewhere; then a run that writes it `repeats` times, killed while it writes
    const std::string fresh = dir + "/fresh-" + name, out = outDir + "/" + name;
    timeDriver({FPLAY_EXPORT_DRIVER_EXE, mode, rig, fresh, "1"}, dir + "/fresh.log");
    const std::vector<std::uint8_t> bytes = core::readFileBytes(fresh);
    REQUIRE(bytes.size() > old.size());
    const std::vector<std::string> cmd = {FPLAY_EXPORT_DRIVER_EXE, mode, rig, out, std::to_string(repeats)};
    const auto full = timeDriver(cmd, dir + "/full.log");
    test::killAtSpreadMoments(cmd, out, old, bytes, full, dir);
  };
  SECTION("clip alone, glTF clip file") { check("clip", "take.glb", 50); }
  SECTION("clip alone, Live Link CSV") { check("clip", "take.csv", 50); }
  SECTION("rig with the clip") { check("rig", "rig.glb", 3); }
}
