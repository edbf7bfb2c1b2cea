// cmd_import_test.cpp — `facepack import` (app/facepack/cmd_import.cpp) on files the test writes: a glTF rig
// re-exported byte for byte, Live Link CSV clips added through the clip binding, and the errors for broken CSVs,
// unknown clip channels, a glTF clip's joint tracks (and one that drives nothing), inconsistent OBJ folders and contradictory or missing options (no output file is left).
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/rig_io.h"
#include "facepack_run.h"
#include "gltf_corpus.h"
#include "io_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;
using test::arg;
using test::facepack;
using test::FacepackResult;

namespace {

/// A Live Link Face CSV: channels Smile (→ smile), JawOpen (→ jawOpen) and HeadYaw (a rotation: drives nothing).
const char* kHeader = "Timecode,BlendshapeCount,Smile,JawOpen,HeadYaw\n";
const char* kRows =
    "10:00:00:00.000,3,0.0,0.25,0.1\n"
    "10:00:00:01.000,3,0.5,0.50,0.2\n"
    "10:00:00:02.000,3,1.0,0.75,0.3\n";

}  // namespace

TEST_CASE("facepack import: a glTF rig is re-exported byte for byte (.glb and .gltf input)", "[cli]") {
  const std::string dir = test::tmpDir("cli_import_gltf");
  const core::Rig rig = test::makeIoTestRig();
  core::saveRig(rig, dir + "/rig.glb");
  core::saveRig(rig, dir + "/rig.gltf");
  for (const char* in : {"/rig.glb", "/rig.gltf"}) {
    CAPTURE(in);
    const FacepackResult r = facepack("import " + arg(dir + in) + " -q -o " + arg(dir + "/out.glb"), dir);
    INFO(r.err);
    REQUIRE(r.code == 0);
    REQUIRE_THAT(r.out, Contains("wrote " + dir + "/out.glb: " + std::to_string(rig.nVertices()) + " vertices"));
    REQUIRE(core::readFileBytes(dir + "/out.glb") == core::readFileBytes(dir + "/rig.glb"));
  }
}

TEST_CASE("facepack import: Live Link CSV clips become control clips; unmapped channels are reported", "[cli]") {
  const std::string dir = test::tmpDir("cli_import_csv");
  core::Rig rig = test::makeIoTestRig();
  core::saveRig(rig, dir + "/rig.glb");
  core::writeFileAtomic(dir + "/take.csv", std::string(kHeader) + kRows);
  FacepackResult r =
      facepack("import " + arg(dir + "/rig.glb") + " --clip " + arg(dir + "/take.csv") + " -q -o " + arg(dir + "/a.glb"), dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Contains("clip \"take\": 3 keys") && Contains("2 of 3 channels mapped"));
  REQUIRE_THAT(r.err, Contains(dir + "/take.csv: 1 channel(s) drive no rig control: HeadYaw"));
  const core::Rig a = core::loadRig(dir + "/a.glb");
  REQUIRE(a.clips.size() == rig.clips.size() + 1);
  const core::Clip& take = a.clips.back();
  REQUIRE(take.name == "take");
  REQUIRE(take.channels == std::vector<std::string>{"smile", "jawOpen"});
  REQUIRE(take.times.size() == 3);
  CHECK(take.values(2, 0) == 1.0f);
  CHECK(take.values(1, 1) == 0.5f);
  // The same CSV as the input, with --rig, gives the same rig.
  r = facepack("import " + arg(dir + "/take.csv") + " --rig " + arg(dir + "/rig.glb") + " -q -o " + arg(dir + "/b.glb"),
               dir);
  REQUIRE(r.code == 0);
  REQUIRE(core::readFileBytes(dir + "/b.glb") == core::readFileBytes(dir + "/a.glb"));
}

TEST_CASE("facepack import: a broken CSV names the file, the line, the column and the value", "[cli]") {
  const std::string dir = test::tmpDir("cli_import_bad_csv");
  core::saveRig(test::makeIoTestRig(), dir + "/small.glb");
  struct Case {
    const char* file;
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"cols.csv", std::string(kHeader) + kRows + "10:00:00:03.000,3,0.5,0.5\n",
       "cols.csv: line 5: expected 5 columns"},
      {"num.csv", std::string(kHeader) + "10:00:00:00.000,3,0.5,abc,0.1\n",
       "num.csv: line 2, column 4 (JawOpen): expected a number, got 'abc'"},
      {"nan.csv", std::string(kHeader) + kRows + "10:00:00:03.000,3,nan,0.5,0.1\n",
       "nan.csv: line 5, column 3 (Smile): expected a finite value, got 'nan'"},
      {"time.csv", std::string(kHeader) + "10:00:00:01.000,3,0,0,0\n10:00:00:00.000,3,0,0,0\n",
       "time.csv: line 3, column 1 (Timecode): expected times strictly increasing"},
      {"none.csv", "Timecode,BlendshapeCount,TongueOut\n10:00:00:00.000,1,0.5\n",
       "none.csv: no clip channel drives a control of rig \"io-test\" (1 channels, 2 controls)"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    core::writeFileAtomic(dir + "/" + c.file, c.text);
    const FacepackResult r = facepack("import " + arg(dir + "/" + c.file) + " --rig " + arg(dir + "/small.glb") +
                                          " -q -o " + arg(dir + "/y.glb"),
                                      dir);
    REQUIRE(r.code == 1);
    REQUIRE_THAT(r.err, Contains(dir + "/" + c.message));
    REQUIRE_FALSE(std::filesystem::exists(dir + "/y.glb"));
  }
}

TEST_CASE("facepack import: bad rigs and options exit nonzero with a message naming the file and the value", "[cli]") {
  const std::string dir = test::tmpDir("cli_import_bad");
  FacepackResult r;
  // An OBJ whose vertex count differs.
  std::filesystem::create_directories(dir + "/objs");
  core::writeFileAtomic(dir + "/objs/neutral.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  core::writeFileAtomic(dir + "/objs/smile.obj", std::string("v 0 0 0\nv 1 0 0\n"));
  r = facepack("import \"" + dir + "/objs\" -o \"" + dir + "/o.glb\" -q", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find(dir + "/objs/smile.obj: expected 3 vertices (as neutral.obj), got 2") != std::string::npos);
  REQUIRE_FALSE(std::filesystem::exists(dir + "/o.glb"));
  // An unknown clip channel, in .gltf text.
  {
    const auto text = core::gltfBytes(test::makeIoTestRig(), false);
    auto j = nlohmann::json::parse(text.begin(), text.end());
    j["extras"]["fplay"]["clips"][0]["channels"][1] = "grin";
    core::writeFileAtomic(dir + "/clip.gltf", j.dump());
    r = facepack("import \"" + dir + "/clip.gltf\" -o \"" + dir + "/x.glb\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find("clip.gltf: animation 0 (\"talk-linear\"): clip channel \"grin\" names no rig control") !=
            std::string::npos);
  }
  // A Live Link CSV whose row has the wrong number of columns (the CSV parser's check, through the CLI).
  {
    core::writeFileAtomic(dir + "/cols.csv", std::string(kHeader) + "10:00:00:00.000,3,0.0,0.25,0.1\n" +
                                                 "10:00:00:01.000,3,0.5,0.50\n");
    core::saveRig(test::makeIoTestRig(), dir + "/small.glb");
    r = facepack("import \"" + dir + "/cols.csv\" --rig \"" + dir + "/small.glb\" -o \"" + dir + "/y.glb\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find(dir + "/cols.csv") != std::string::npos);
    REQUIRE(r.err.find("3") != std::string::npos);  // the line number
  }
  // Usage errors: clip.csv without --rig, contradictory jaw flags, unknown extension.
  r = facepack("import \"" + dir + "/cols.csv\" -o \"" + dir + "/z.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find("needs --rig") != std::string::npos);
  r = facepack("import \"" + dir + "/small.glb\" --fit-jaw --no-jaw-fit -o \"" + dir + "/z.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find("mutually exclusive") != std::string::npos);
  r = facepack("import \"" + dir + "/small.glb\" -o \"" + dir + "/z.fbx\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find("z.fbx: cannot save a rig as \".fbx\"") != std::string::npos);
  r = facepack("import", dir);
  REQUIRE(r.code != 0);
  REQUIRE_FALSE(std::filesystem::exists(dir + "/z.glb"));
}

TEST_CASE("facepack import --clip x.glb adds its weights and joint tracks; a clip driving nothing exits 1", "[cli]") {
  const std::string dir = test::tmpDir("cli_import_skeletal");
  core::Rig skinned = test::makeSkinnedTestRig();  // its joints neck, head; skeletal clip "turn"
  skinned.clips.clear();
  core::saveRig(skinned, dir + "/skel.glb");
  core::Rig bare = skinned;
  bare.skeletalClips.clear();
  core::saveRig(bare, dir + "/bare.glb");
  // the joint tracks onto a skinned rig without clips
  FacepackResult r =
      facepack("import " + arg(dir + "/bare.glb") + " --clip " + arg(dir + "/skel.glb") + " -q -o " + arg(dir + "/a.glb"), dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Contains("clip \"turn\": 0 keys") && Contains("2 of 2 channels mapped, 2 joint tracks"));
  const core::Rig a = core::loadRig(dir + "/a.glb");
  REQUIRE(a.skeletalClips.size() == 1);
  REQUIRE(a.skeletalClips[0].tracks.size() == 2);
  // onto a rig without a skeleton: nothing to drive
  core::saveRig(test::makeIoTestRig(), dir + "/plain.glb");
  r = facepack("import " + arg(dir + "/plain.glb") + " --clip " + arg(dir + "/skel.glb") + " -q -o " + arg(dir + "/b.glb"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(dir + "/skel.glb: no clip channel drives a control of rig \"io-test\"") &&
                          Contains("clip \"turn\", channels: head rotation, neck translation"));
  REQUIRE_FALSE(std::filesystem::exists(dir + "/b.glb"));
}
