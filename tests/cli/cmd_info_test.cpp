// cmd_info_test.cpp — `facepack info` (app/facepack/cmd_info.cpp) on files the test writes: the demo rig and a
// small rig through core's writers, a .hss from `facepack compress`, and broken versions of each (missing,
// truncated, corrupted, NaN in the geometry or in a clip's key pose, inconsistent names): exit code 1 and an error
// naming the file, the field and the value.
#include <catch2/catch.hpp>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/demo_rig.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/rig_io.h"
#include "facepack_run.h"
#include "glb_bytes.h"
#include "io_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;
using test::arg;
using test::facepack;
using test::FacepackResult;

TEST_CASE("facepack info: the demo rig's sizes, target kinds, jaw and clips", "[cli]") {
  const std::string dir = test::tmpDir("cli_info_demo");
  const core::Rig demo = core::makeDemoRig();
  core::saveRig(demo, dir + "/demo.glb");
  const FacepackResult r = facepack("info " + arg(dir + "/demo.glb") + " --json", dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  int primary = 0, inbetween = 0, corrective = 0;
  for (const auto& t : demo.rules.targets) {
    primary += t.kind == core::TargetKind::Primary;
    inbetween += t.kind == core::TargetKind::InBetween;
    corrective += t.kind == core::TargetKind::Corrective;
  }
  REQUIRE(primary > 0);
  REQUIRE(inbetween > 0);
  REQUIRE(corrective > 0);
  CHECK(j["name"] == demo.name);
  CHECK(j["synthetic"] == true);
  CHECK(j["vertices"] == demo.nVertices());
  CHECK(j["triangles"] == demo.nTriangles());
  CHECK(j["targets"]["total"] == demo.nTargets());
  CHECK(j["targets"]["primary"] == primary);
  CHECK(j["targets"]["inbetween"] == inbetween);
  CHECK(j["targets"]["corrective"] == corrective);
  CHECK(j["controls"] == demo.nControls());
  CHECK(j["density"].get<double>() == Approx(core::blockDensity(demo.B)));
  CHECK(j["jaw"]["present"] == demo.jaw.present);
  REQUIRE(j["clips"].size() == demo.clips.size());
  for (size_t c = 0; c < demo.clips.size(); ++c) {
    CHECK(j["clips"][c]["name"] == demo.clips[c].name);
    CHECK(j["clips"][c]["keys"] == demo.clips[c].nKeys());
    CHECK(j["clips"][c]["interpolation"] == core::enumName(core::kInterpolationNames, demo.clips[c].interpolation));
  }
  // The text report says the rig is generated, and gives the same counts.
  const FacepackResult t = facepack("info " + arg(dir + "/demo.glb") + " -q", dir);
  REQUIRE(t.code == 0);
  REQUIRE_THAT(t.out, Contains("(synthetic: generated, not scanned)"));
  REQUIRE_THAT(t.out, Contains("vertices       " + std::to_string(demo.nVertices()) + "\n"));
  REQUIRE_THAT(t.out, Contains("clips          " + std::to_string(demo.clips.size()) + "\n"));
}

TEST_CASE("facepack info: a missing, truncated or NaN-poisoned rig names the file and the value", "[cli]") {
  const std::string dir = test::tmpDir("cli_info_bad");
  // Missing input.
  FacepackResult r = facepack("info \"" + dir + "/none.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find(dir + "/none.glb: cannot open") != std::string::npos);
  // Truncated .glb.
  const auto glb = core::gltfBytes(test::makeIoTestRig(), true);
  core::writeFileAtomic(dir + "/cut.glb", std::vector<std::uint8_t>(glb.begin(), glb.begin() + 200));
  r = facepack("info \"" + dir + "/cut.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find(dir + "/cut.glb: truncated GLB: header declares") != std::string::npos);
  REQUIRE_THAT(r.err, Contains("header declares " + std::to_string(glb.size()) + " bytes, file has 200"));
  const test::Glb g = test::splitGlb(glb);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // NaN in an accessor (a vertex position).
  {
    auto bad = glb;
    const int a = g.j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>();
    test::pokeFloat(bad, g, a, 2, 3, 0, nan);
    core::writeFileAtomic(dir + "/nan.glb", bad);
    r = facepack("info \"" + dir + "/nan.glb\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find(dir + "/nan.glb: accessor " + std::to_string(a) +
                       " (POSITION): expected finite values, got NaN at element 2") != std::string::npos);
  }
  // NaN weights in a pose: the weights w = f(x) of key 1 of the first clip.
  {
    auto bad = glb;
    const int a = g.j["animations"][0]["samplers"][0]["output"].get<int>();
    const size_t T = g.j["meshes"][0]["primitives"][0]["targets"].size();
    test::pokeFloat(bad, g, a, 1 * T + 2, 1, 0, nan);
    core::writeFileAtomic(dir + "/pose.glb", bad);
    r = facepack("info " + arg(dir + "/pose.glb") + " -q", dir);
    REQUIRE(r.code == 1);
    REQUIRE_THAT(r.err, Contains(dir + "/pose.glb: accessor " + std::to_string(a) +
                                 " (animation output (weights)): expected finite values, got NaN at element " +
                                 std::to_string(T + 2)));
  }
  // targetNames count mismatch, in .gltf text.
  {
    const auto text = core::gltfBytes(test::makeIoTestRig(), false);
    auto names = nlohmann::json::parse(text.begin(), text.end());
    names["meshes"][0]["extras"]["targetNames"].erase(0);
    core::writeFileAtomic(dir + "/names.gltf", names.dump());
    r = facepack("info \"" + dir + "/names.gltf\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find("names.gltf: mesh 0 (\"io-test\"): extras.targetNames: expected 4 names") != std::string::npos);
  }
  // An in-between whose w0 is outside (0, 1).
  {
    const auto text = core::gltfBytes(test::makeIoTestRig(), false);
    auto j = nlohmann::json::parse(text.begin(), text.end());
    j["extras"]["fplay"]["targets"][1]["w0"] = 1.25;
    core::writeFileAtomic(dir + "/w0.gltf", j.dump());
    r = facepack("info " + arg(dir + "/w0.gltf") + " -q", dir);
    REQUIRE(r.code == 1);
    REQUIRE_THAT(r.err, Contains(dir + "/w0.gltf: target 1 'smile_half': in-between w0 expected in (0,1), got 1.25"));
  }
}

TEST_CASE("facepack info: a .hss blob's header and levels; a truncated or corrupted blob is named", "[cli]") {
  const std::string dir = test::tmpDir("cli_info_hss");
  const core::Rig rig = test::makeIoTestRig();
  core::saveRig(rig, dir + "/rig.glb");
  FacepackResult r = facepack("compress " + arg(dir + "/rig.glb") + " -q -o " + arg(dir + "/rig.hss"), dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = facepack("info " + arg(dir + "/rig.hss") + " --json", dir);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["fingerprint"]["vertices"] == rig.nVertices());
  CHECK(j["fingerprint"]["targets"] == rig.nTargets());
  CHECK(j["rows"] == 3 * rig.nVertices());
  CHECK(j["cols"] == rig.nTargets());
  CHECK(j["file_bytes"] == std::filesystem::file_size(dir + "/rig.hss"));

  const auto blob = core::readFileBytes(dir + "/rig.hss");
  REQUIRE(blob.size() > 300);
  core::writeFileAtomic(dir + "/cut.hss", std::vector<std::uint8_t>(blob.begin(), blob.begin() + 100));
  r = facepack("info " + arg(dir + "/cut.hss"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(dir + "/cut.hss: truncated: expected at least 256 bytes (the header), got 100"));
  core::writeFileAtomic(dir + "/short.hss", std::vector<std::uint8_t>(blob.begin(), blob.end() - 8));
  r = facepack("info " + arg(dir + "/short.hss"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(dir + "/short.hss: truncated: expected " + std::to_string(blob.size()) +
                               " bytes, got " + std::to_string(blob.size() - 8)));
  auto flipped = blob;
  flipped[blob.size() - 5] ^= 0x40;  // a payload byte: its section's checksum no longer matches
  core::writeFileAtomic(dir + "/flip.hss", flipped);
  r = facepack("info " + arg(dir + "/flip.hss"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(dir + "/flip.hss: checksum mismatch in section "));
  auto foreign = blob;
  foreign[0] = 'X';
  core::writeFileAtomic(dir + "/foreign.hss", foreign);
  r = facepack("info " + arg(dir + "/foreign.hss"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(dir + "/foreign.hss: bad magic: expected \"FPLAYHSS\""));
}
