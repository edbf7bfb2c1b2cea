// rig_io_errors_test.cpp — tests core/rig_io.h, core/obj_folder_io.h and core/gltf_io.h on good and bad input:
// every rejection names the file, the element and the value. Bad files are made here from a small generated rig.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/obj_folder_io.h"
#include "core/rig_io.h"
#include "glb_bytes.h"
#include "io_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using nlohmann::json;
using Catch::Contains;

namespace {

void writeText(const std::string& path, const std::string& text) { core::writeFileAtomic(path, text); }

/// OBJ text: V vertices on a 3x(V/3) grid displaced by `offset`, quads between rows (1-based indices), UVs.
std::string gridObj(int cols, int rows, float offset, int dropVertices = 0, bool withUv = true) {
  std::string s = "# test grid\n";
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (r == rows - 1 && c >= cols - dropVertices) continue;
      s += "v " + std::to_string(c + offset * (c % 2)) + " " + std::to_string(r) + " " + std::to_string(offset) + "\n";
    }
  if (withUv)
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) s += "vt " + std::to_string(c * 0.25) + " " + std::to_string(r * 0.5) + "\n";
  for (int r = 0; r + 1 < rows && dropVertices == 0; ++r)
    for (int c = 0; c + 1 < cols; ++c) {
      const int a = r * cols + c + 1, b = a + 1, d = a + cols, e = d + 1;
      if (withUv)
        s += "f " + std::to_string(a) + "/" + std::to_string(a) + " " + std::to_string(b) + "/" + std::to_string(b) +
             " " + std::to_string(e) + "/" + std::to_string(e) + " " + std::to_string(d) + "/" + std::to_string(d) +
             "\n";
      else
        s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(e) + " " + std::to_string(d) +
             "\n";
    }
  return s;
}

using test::elementOffset;
using test::Glb;
using test::splitGlb;

std::string gltfText(const core::Rig& rig) {
  const auto b = core::gltfBytes(rig, false);
  return std::string(b.begin(), b.end());
}

core::Rig loadText(const std::string& text, const std::string& where) {
  return core::loadGltfFromMemory(std::vector<std::uint8_t>(text.begin(), text.end()), false, where);
}

}  // namespace

// ---- OBJ folders ------------------------------------------------------------------------------------------------

TEST_CASE("rig_io: OBJ folder keeps vertex order, fan-triangulates quads, keeps unambiguous UVs", "[core]") {
  const std::string dir = test::tmpDir("rig_io_obj_ok");
  writeText(dir + "/neutral.obj", gridObj(4, 3, 0.0f));
  writeText(dir + "/Smile.obj", gridObj(4, 3, 0.5f));
  writeText(dir + "/blink.obj", gridObj(4, 3, -0.25f));
  writeText(dir + "/identity001.obj", gridObj(4, 3, 1.0f));
  writeText(dir + "/identity000.obj", gridObj(4, 3, 2.0f));
  const core::Rig rig = core::loadRig(dir);
  REQUIRE(rig.nVertices() == 12);
  REQUIRE(rig.nTriangles() == 2 * 3 * 2);
  REQUIRE(rig.n(5, 0) == 1.0f);  // vertex 5 = row 1, col 1
  REQUIRE(rig.n(5, 1) == 1.0f);
  // quad (1 2 6 5) 1-based → triangles (0 1 5), (0 5 4)
  REQUIRE(rig.triangles(0, 0) == 0);
  REQUIRE(rig.triangles(0, 1) == 1);
  REQUIRE(rig.triangles(0, 2) == 5);
  REQUIRE(rig.triangles(1, 1) == 5);
  REQUIRE(rig.triangles(1, 2) == 4);
  REQUIRE(rig.targetNames == std::vector<std::string>{"blink", "Smile"});  // case-insensitive name order
  REQUIRE(rig.rules.controls == rig.targetNames);
  // blink: z − 0 = −0.25 everywhere, x offset −0.25 on odd columns.
  REQUIRE(rig.B(3 * 1 + 0, 0) == -0.25f);
  REQUIRE(rig.B(3 * 0 + 0, 0) == 0.0f);
  REQUIRE(rig.B(3 * 7 + 2, 1) == 0.5f);
  REQUIRE(rig.identity.names == std::vector<std::string>{"identity000", "identity001"});
  REQUIRE(rig.identity.I(2, 0) == 2.0f);
  REQUIRE(rig.identity.I(2, 1) == 1.0f);
  REQUIRE(rig.uv.rows() == 12);
  REQUIRE(rig.uv(5, 0) == 0.25f);
  REQUIRE(rig.uv(5, 1) == 0.5f);
  REQUIRE_FALSE(core::isIctFolder(dir));

  SECTION("conflicting UVs at a vertex drop the UV set") {
    std::string text = gridObj(4, 3, 0.0f);
    text += "vt 0.9 0.9\nf 1/13 2/2 6/6\n";
    writeText(dir + "/neutral.obj", text);
    REQUIRE(core::loadRig(dir).uv.rows() == 0);
  }
}

TEST_CASE("rig_io: OBJ whose vertex count differs is named with expected and actual counts", "[core]") {
  const std::string dir = test::tmpDir("rig_io_obj_count");
  writeText(dir + "/neutral.obj", gridObj(4, 3, 0.0f));
  writeText(dir + "/a.obj", gridObj(4, 3, 0.5f));
  writeText(dir + "/jawOpen.obj", gridObj(4, 3, 0.5f, 1));
  REQUIRE_THROWS_AS(core::loadRig(dir), FileError);
  REQUIRE_THROWS_WITH(core::loadRig(dir), Contains(dir + "/jawOpen.obj: expected 12 vertices (as neutral.obj), got 11"));
}

TEST_CASE("rig_io: OBJ folder errors: no neutral, non-finite coordinates, not a folder", "[core]") {
  const std::string dir = test::tmpDir("rig_io_obj_bad");
  writeText(dir + "/a.obj", gridObj(4, 3, 0.0f));
  writeText(dir + "/b.obj", gridObj(4, 3, 0.0f));
  REQUIRE_THROWS_WITH(core::loadRig(dir), Contains(dir + ": expected one neutral OBJ"));
  writeText(dir + "/neutral.obj", gridObj(4, 3, 0.0f));
  writeText(dir + "/b.obj", "v 0 0 0\nv 1 1e999 0\n");
  REQUIRE_THROWS_AS(core::loadRig(dir), InvalidInput);
  REQUIRE_THROWS_WITH(core::loadRig(dir), Contains(dir + "/b.obj: vertex 1: expected finite coordinates, got inf"));
  REQUIRE_THROWS_WITH(core::loadObjFolder(dir + "/missing"), Contains("missing: expected a folder of OBJ files"));
  const std::string empty = test::tmpDir("rig_io_obj_empty");
  REQUIRE_THROWS_WITH(core::loadRig(empty), Contains(empty + ": expected OBJ files in the folder, found none"));
}

// ---- glTF -------------------------------------------------------------------------------------------------------

TEST_CASE("rig_io: NaN or Inf in an accessor names the accessor, the value and the element", "[core]") {
  const auto good = core::gltfBytes(test::makeIoTestRig(), true);
  const Glb g = splitGlb(good);
  const int aPos = g.j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>();
  {
    auto bad = good;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(bad.data() + elementOffset(g, aPos, 17, 12) + 4, &nan, 4);
    const std::string path = test::tmpDir("rig_io_nan") + "/rig.glb";
    core::writeFileAtomic(path, bad);
    REQUIRE_THROWS_AS(core::loadRig(path), InvalidInput);
    REQUIRE_THROWS_WITH(core::loadRig(path),
                        path + ": accessor " + std::to_string(aPos) +
                            " (POSITION): expected finite values, got NaN at element 17");
  }
  {
    auto bad = good;
    const int aT = g.j["meshes"][0]["primitives"][0]["targets"][2]["POSITION"].get<int>();
    const float inf = std::numeric_limits<float>::infinity();
    std::memcpy(bad.data() + elementOffset(g, aT, 4, 12), &inf, 4);
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bad, true, "rig.glb"),
                        "rig.glb: accessor " + std::to_string(aT) +
                            " (target 2 POSITION): expected finite values, got inf at element 4");
  }
}

TEST_CASE("rig_io: loadGltfClips decodes no vertex data, but checks the rules and the animations it reads", "[core]") {
  const auto good = core::gltfBytes(test::makeIoTestRig(), true);
  const Glb g = splitGlb(good);
  const std::string dir = test::tmpDir("rig_io_clips");
  {  // A NaN in a morph target: the rig is rejected, its clips still load (B is never read).
    auto bad = good;
    const int aT = g.j["meshes"][0]["primitives"][0]["targets"][1]["POSITION"].get<int>();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(bad.data() + elementOffset(g, aT, 3, 12), &nan, 4);
    core::writeFileAtomic(dir + "/nan_target.glb", bad);
    REQUIRE_THROWS_WITH(core::loadRig(dir + "/nan_target.glb"), Contains("(target 1 POSITION): expected finite values"));
    REQUIRE(core::loadGltfClips(dir + "/nan_target.glb").size() == 3);
  }
  {  // A NaN weight in a clip's key (a pose) is rejected, naming the accessor, the value and the element.
    auto bad = good;
    const int aOut = g.j["animations"][0]["samplers"][0]["output"].get<int>();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(bad.data() + elementOffset(g, aOut, 5, 4), &nan, 4);
    const std::string path = dir + "/nan_pose.glb";
    core::writeFileAtomic(path, bad);
    REQUIRE_THROWS_AS(core::loadGltfClips(path), InvalidInput);
    REQUIRE_THROWS_WITH(core::loadGltfClips(path), path + ": accessor " + std::to_string(aOut) +
                                                       " (animation output (weights)): expected finite values, "
                                                       "got NaN at element 5");
  }
  const json text = json::parse(gltfText(test::makeIoTestRig()));
  {  // The rules are validated (an in-between's w0 outside (0,1)).
    json j = text;
    j["extras"]["fplay"]["targets"][1]["w0"] = 1.5;
    core::writeFileAtomic(dir + "/w0.gltf", j.dump());
    REQUIRE_THROWS_WITH(core::loadGltfClips(dir + "/w0.gltf"),
                        dir + "/w0.gltf: target 1 'smile_half': in-between w0 expected in (0,1), got 1.5");
  }
  {  // A clip channel naming no control: the same message as loadGltf's.
    json j = text;
    j["extras"]["fplay"]["clips"][1]["channels"][0] = "frown";
    core::writeFileAtomic(dir + "/frown.gltf", j.dump());
    REQUIRE_THROWS_WITH(core::loadGltfClips(dir + "/frown.gltf"),
                        dir + "/frown.gltf: animation 1 (\"blink-step\"): clip channel \"frown\" names no rig control "
                              "(controls: smile, jawOpen)");
  }
}

TEST_CASE("rig_io: targetNames count mismatch", "[core]") {
  json j = json::parse(gltfText(test::makeIoTestRig()));
  j["meshes"][0]["extras"]["targetNames"].erase(3);
  REQUIRE_THROWS_AS(loadText(j.dump(), "rig.gltf"), InvalidInput);
  REQUIRE_THROWS_WITH(loadText(j.dump(), "rig.gltf"),
                      "rig.gltf: mesh 0 (\"io-test\"): extras.targetNames: expected 4 names (one per morph target "
                      "of primitive 0), got 3");
}

TEST_CASE("rig_io: truncated or foreign .glb is a FileError naming the file and the sizes", "[core]") {
  const auto good = core::gltfBytes(test::makeIoTestRig(), true);
  const std::string dir = test::tmpDir("rig_io_truncated");
  const std::string path = dir + "/rig.glb";
  core::writeFileAtomic(path, std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<long>(good.size() / 2)));
  REQUIRE_THROWS_AS(core::loadRig(path), FileError);
  REQUIRE_THROWS_WITH(core::loadRig(path), path + ": truncated GLB: header declares " + std::to_string(good.size()) +
                                               " bytes, file has " + std::to_string(good.size() / 2));
  REQUIRE_THROWS_WITH(core::loadGltfFromMemory(std::vector<std::uint8_t>(good.begin(), good.begin() + 10), true, "x.glb"),
                      "x.glb: truncated GLB: 10 bytes, the header needs 12");
  // A header that claims the right size but a chunk that runs past it.
  auto lying = std::vector<std::uint8_t>(good.begin(), good.begin() + 100);
  const std::uint32_t total = 100;
  std::memcpy(lying.data() + 8, &total, 4);
  REQUIRE_THROWS_WITH(core::loadGltfFromMemory(lying, true, "y.glb"), Contains("y.glb: truncated GLB: chunk 0 declares"));
  auto notGlb = good;
  notGlb[0] = 'X';
  REQUIRE_THROWS_WITH(core::loadGltfFromMemory(notGlb, true, "z.glb"),
                      "z.glb: not a GLB file: expected magic \"glTF\" in the first 4 bytes");
  writeText(dir + "/junk.gltf", "{ this is not json");
  REQUIRE_THROWS_AS(core::loadRig(dir + "/junk.gltf"), FileError);
  REQUIRE_THROWS_WITH(core::loadRig(dir + "/junk.gltf"), Contains(dir + "/junk.gltf: invalid glTF"));
}

TEST_CASE("rig_io: a clip channel naming no control is rejected with the accepted names", "[core]") {
  json j = json::parse(gltfText(test::makeIoTestRig()));
  j["extras"]["fplay"]["clips"][1]["channels"][0] = "frown";
  REQUIRE_THROWS_AS(loadText(j.dump(), "rig.gltf"), InvalidInput);
  REQUIRE_THROWS_WITH(loadText(j.dump(), "rig.gltf"),
                      "rig.gltf: animation 1 (\"blink-step\"): clip channel \"frown\" names no rig control "
                      "(controls: smile, jawOpen)");
}

TEST_CASE("rig_io: bad extras.fplay content and out-of-range indices", "[core]") {
  const json good = json::parse(gltfText(test::makeIoTestRig()));
  {
    json j = good;
    j["extras"]["fplay"]["version"] = 99;
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"), "r.gltf: extras.fplay.version: expected 1..1, got 99");
  }
  {
    json j = good;
    j["extras"]["fplay"]["targets"][1]["kind"] = "blend";
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        "r.gltf: extras.fplay.targets[1].kind: expected one of primary, inbetween, corrective, got "
                        "\"blend\"");
  }
  {
    json j = good;
    j["extras"]["fplay"]["targets"].erase(0);
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        "r.gltf: extras.fplay.targets: expected 4 rules (one per morph target), got 3");
  }
  {
    json j = good;
    j["extras"]["fplay"]["jaw"]["openControl"] = "chew";
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        "r.gltf: extras.fplay.jaw.openControl: \"chew\" names no rig control (controls: smile, "
                        "jawOpen)");
  }
  {
    json j = good;
    j["extras"]["fplay"]["targets"][3]["drivers"] = json::array({0, 7});
    REQUIRE_THROWS_AS(loadText(j.dump(), "r.gltf"), InvalidInput);
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"), Contains("r.gltf"));
  }
  {
    json j = good;
    j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 999;
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"), Contains("r.gltf"));
  }
  {
    const auto bytes = core::gltfBytes(test::makeIoTestRig(), true);
    const Glb g = splitGlb(bytes);
    const int aIdx = g.j["meshes"][0]["primitives"][0]["indices"].get<int>();
    auto bad = bytes;
    const std::uint32_t big = 1000;
    std::memcpy(bad.data() + elementOffset(g, aIdx, 5, 4), &big, 4);
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bad, true, "i.glb"),
                        "i.glb: accessor " + std::to_string(aIdx) +
                            " (indices): expected vertex indices in [0, 30), got 1000 at element 5");
  }
}

TEST_CASE("rig_io: loadRig / saveRig reject unknown paths and formats", "[core]") {
  const std::string dir = test::tmpDir("rig_io_paths");
  REQUIRE_THROWS_AS(core::loadRig(dir + "/none.glb"), FileError);
  REQUIRE_THROWS_WITH(core::loadRig(dir + "/none.glb"), Contains(dir + "/none.glb: cannot open"));
  writeText(dir + "/rig.fbx", "x");
  REQUIRE_THROWS_WITH(core::loadRig(dir + "/rig.fbx"),
                      dir + "/rig.fbx: unknown rig format \".fbx\": expected a .glb or .gltf file or a folder of OBJs");
  REQUIRE_THROWS_WITH(core::saveRig(test::makeIoTestRig(), dir + "/rig.obj"),
                      dir + "/rig.obj: cannot save a rig as \".obj\": expected a .glb or .gltf path");
  core::Rig broken = test::makeIoTestRig();
  broken.targetNames.pop_back();
  REQUIRE_THROWS_AS(core::saveRig(broken, dir + "/broken.glb"), InvalidInput);
}
