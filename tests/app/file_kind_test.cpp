// file_kind_test.cpp — what a dropped or picked file opens as (app/faceplay/file_kind.h): rigs (.glb / .gltf, an OBJ
// folder or an .obj in one), glTF clip files, blobs, Live Link CSVs, poses; unknown types and missing files refused.
#include <catch2/catch.hpp>
#include <filesystem>

#include "app/faceplay/file_kind.h"
#include "app_test_rig.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/rig_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("file_kind: each file type opens as the user expects", "[app]") {
  const std::string dir = test::tmpDir("file_kind");
  const core::Rig rig = test::tinyRig();
  core::saveRig(rig, dir + "/tiny.glb");
  core::saveRig(rig, dir + "/tiny.gltf");
  core::saveGltfClips(rig, rig.clips, dir + "/take.glb");
  std::filesystem::create_directories(dir + "/objs");
  core::writeFileAtomic(dir + "/objs/neutral.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  core::writeFileAtomic(dir + "/take.csv", "x");
  core::writeFileAtomic(dir + "/pose.JSON", "{}");
  core::writeFileAtomic(dir + "/tiny.hss", "x");
  core::writeFileAtomic(dir + "/notes.txt", "x");
  auto kind = [&](const std::string& name) { return app::classifyFile(dir + "/" + name).kind; };
  REQUIRE(kind("tiny.glb") == app::FileKind::Rig);
  REQUIRE(kind("tiny.gltf") == app::FileKind::Rig);
  REQUIRE(kind("take.glb") == app::FileKind::Clip);  // a clip file, not a rig
  REQUIRE(kind("objs") == app::FileKind::Rig);
  REQUIRE(app::classifyFile(dir + "/objs/neutral.obj").path == dir + "/objs");  // the folder is the rig
  REQUIRE(kind("take.csv") == app::FileKind::Clip);
  REQUIRE(kind("pose.JSON") == app::FileKind::Pose);
  REQUIRE(kind("tiny.hss") == app::FileKind::Blob);
  REQUIRE_THROWS_WITH(kind("notes.txt"), Catch::Contains("expected a rig (.glb, .gltf") && Catch::Contains("\".txt\""));
  REQUIRE_THROWS_AS(kind("missing.glb"), FileError);
  REQUIRE(core::enumName(app::kFileKindNames, app::FileKind::Blob) == std::string("blob"));
  REQUIRE(app::extensionsOf(app::FileKind::Clip) == std::vector<std::string>{".csv", ".glb", ".gltf"});
}
