// assets_test.cpp — assets/ (the default face) is exactly what scripts/make-assets.sh makes from ICT-FaceKit: the
// script runs into a scratch folder with this build's facepack and every generated file must equal the committed
// one byte for byte; the committed blob's fingerprint is the committed rig's; the rig has its colours, no identity
// modes and the default clip, its morph targets are quantized (KHR_mesh_quantization); assets/ stays under 16 MB. Needs ../shared (ICT-FaceKit): exits 77 without it.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sys/wait.h>

#include "core/file_io.h"
#include "core/hss_blob.h"
#include "core/rig_io.h"
#include "test_paths.h"

using namespace fplay;
namespace fs = std::filesystem;

namespace {
const char* const kGenerated[] = {"ict-face.glb", "ict-face.hss", "LICENSE-ICT-FaceKit.txt", "CREDITS-ICT-FaceKit.md"};
std::string assetsDir() { return test::sourceDir() + "/assets"; }
}  // namespace

TEST_CASE("assets: scripts/make-assets.sh regenerates the committed files byte for byte", "[shared]") {
  const std::string out = test::tmpDir("assets_regen");
  const std::string cmd = "\"" + test::sourceDir() + "/scripts/make-assets.sh\" \"" + FPLAY_FACEPACK_EXE + "\" \"" +
                          test::ictDir() + "\" \"" + out + "\" > \"" + out + "/log.txt\" 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO(core::readFileText(out + "/log.txt"));
  REQUIRE(WIFEXITED(rc));
  REQUIRE(WEXITSTATUS(rc) == 0);
  for (const char* f : kGenerated) {
    CAPTURE(f);
    REQUIRE(fs::exists(assetsDir() + "/" + f));
    // A difference means the generator changed: run scripts/make-assets.sh and commit assets/ (look at it first).
    REQUIRE(core::readFileBytes(out + "/" + f) == core::readFileBytes(assetsDir() + "/" + f));
  }
}

TEST_CASE("assets: the blob is the rig's, the rig is the default face, and assets/ is under 16 MB", "[shared]") {
  const core::Rig rig = core::loadRig(assetsDir() + "/ict-face.glb");
  const core::HssBlob blob = core::loadHssBlobFor(assetsDir() + "/ict-face.hss", rig);  // throws for another rig
  REQUIRE(blob.rig == core::fingerprint(rig));
  REQUIRE(blob.options.banded != core::BandedMode::None);
  REQUIRE(blob.options.tau == Approx(1e-3));
  REQUIRE(rig.colors.rows() == rig.nVertices());
  REQUIRE(rig.identity.nModes() == 0);
  REQUIRE(rig.jaw.present);
  REQUIRE(rig.clips.size() == 1);
  REQUIRE(rig.clips[0].name == "default");
  REQUIRE(rig.clips[0].startTime() == 0.0);
  REQUIRE(rig.clips[0].duration() >= 5.0);
  // the morph targets are quantized where that keeps 1 um (KHR_mesh_quantization, core/gltf_quantize.h)
  const std::vector<std::uint8_t> glb = core::readFileBytes(assetsDir() + "/ict-face.glb");
  std::uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, glb.data() + 12, 4);
  const std::string json(glb.begin() + 20, glb.begin() + 20 + jsonLength);
  REQUIRE_THAT(json, Catch::Contains(R"("extensionsRequired":["KHR_mesh_quantization"])"));
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(assetsDir()))
    if (e.is_regular_file()) bytes += e.file_size();
  CAPTURE(bytes);
  REQUIRE(bytes < 16u * 1024u * 1024u);
}
