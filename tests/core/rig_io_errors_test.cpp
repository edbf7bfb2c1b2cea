// rig_io_errors_test.cpp — tests core/rig_io.h, core/obj_folder_io.h and core/gltf_io.h on good and bad input:
// every rejection names the file, the element and the value. Bad files are made here from a small generated rig.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/obj_folder_io.h"
#include "core/rig_io.h"
#include "glb_bytes.h"
#include "gltf_corpus.h"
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

TEST_CASE("rig_io: untrusted OBJ folders: huge faces, unparsable numbers, escaping mtllib, huge identity numbers",
          "[core]") {
  const std::string dir = test::tmpDir("rig_io_obj_untrusted");
  writeText(dir + "/a.obj", gridObj(4, 3, 0.5f));
  {  // a face of 300 corners: tinyobjloader's 8-bit corner count wraps (a wild write before)
    std::string obj;
    for (int i = 0; i < 300; ++i) obj += "v " + std::to_string(i) + " 0 0\n";
    obj += "f";
    for (int i = 1; i <= 300; ++i) obj += " " + std::to_string(i);
    writeText(dir + "/neutral.obj", obj + "\n");
    REQUIRE_THROWS_WITH(core::loadRig(dir), dir + "/neutral.obj: faces list 300 corners, but their corner counts add "
                                                  "up to 44: expected faces of at most 255 corners");
  }
  writeText(dir + "/neutral.obj", gridObj(4, 3, 0.0f));
  {  // nan / inf were read as 0 without a word
    writeText(dir + "/a.obj", "v 0 0 0\nv 1 nan 0\n");
    REQUIRE_THROWS_AS(core::loadRig(dir), InvalidInput);
    REQUIRE_THROWS_WITH(core::loadRig(dir),
                        dir + "/a.obj: line 2: expected finite numeric coordinates, got \"v 1 nan 0\"");
    writeText(dir + "/a.obj", gridObj(4, 3, 0.5f));
  }
  {  // mtllib is confined like a glTF uri (materials are never read)
    writeText(dir + "/neutral.obj", "mtllib ../../../etc/passwd\n" + gridObj(4, 3, 0.0f));
    REQUIRE_THROWS_WITH(core::loadRig(dir), dir + "/neutral.obj: mtllib \"../../../etc/passwd\": refused: it climbs "
                                                  "out of the folder \"" + dir + "\" with \"..\"");
    REQUIRE(::mkfifo((dir + "/m.mtl").c_str(), 0600) == 0);
    writeText(dir + "/neutral.obj", "mtllib m.mtl\n" + gridObj(4, 3, 0.0f));
    REQUIRE_THROWS_WITH(core::loadRig(dir), dir + "/neutral.obj: mtllib \"m.mtl\": refused: it names a FIFO, "
                                                  "expected a regular file");
    std::filesystem::remove(dir + "/m.mtl");
    writeText(dir + "/m.mtl", "newmtl skin\n");
    REQUIRE(core::loadRig(dir).nVertices() == 12);
  }
  {  // identity numbers wider than long: compared as digit strings (std::stol threw "stol" before)
    writeText(dir + "/identity99999999999999999999999.obj", gridObj(4, 3, 0.25f));
    writeText(dir + "/identity2.obj", gridObj(4, 3, 0.75f));
    const core::Rig rig = core::loadRig(dir);
    REQUIRE(rig.identity.names == std::vector<std::string>{"identity2", "identity99999999999999999999999"});
  }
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

TEST_CASE("rig_io: a skin joint slot that is no integer is refused naming the attribute, vertex and value", "[core]") {
  // JOINTS_0 pointed at the float WEIGHTS_0 accessor: slots like 0.8333 (before: static_cast<int> of file data,
  // undefined for 1e30 or NaN, silently 0 for 0.8333)
  json j = json::parse(gltfText(test::makeIoTestRig()));
  json& attrs = j["meshes"][0]["primitives"][0]["attributes"];
  REQUIRE(attrs.contains("JOINTS_0"));
  attrs["JOINTS_0"] = attrs["WEIGHTS_0"];
  REQUIRE_THROWS_AS(loadText(j.dump(), "rig.gltf"), InvalidInput);
  REQUIRE_THROWS_WITH(loadText(j.dump(), "rig.gltf"),
                      Contains("rig.gltf: JOINTS_0 of vertex ") &&
                          Contains(": expected a joint slot (an integer >= 0), got 0."));
}

TEST_CASE("rig_io: weight and TRS channels read their samplers alike: a bad sampler index, a short output", "[core]") {
  for (const bool skinned : {false, true}) {  // weights of the io-test rig's clips; the skinned rig's rotation track
    CAPTURE(skinned);
    const json good = json::parse(gltfText(skinned ? test::makeSkinnedTestRig() : test::makeIoTestRig()));
    const char* path = skinned ? "rotation" : "weights";
    size_t a = 0, c = 0;
    bool found = false;
    for (a = 0; a < good["animations"].size() && !found; ++a)
      for (c = 0; c < good["animations"][a]["channels"].size() && !found; ++c)
        found = good["animations"][a]["channels"][c]["target"]["path"] == path;
    REQUIRE(found);
    --a, --c;
    json j = good;
    j["animations"][a]["channels"][c]["sampler"] = 99;
    REQUIRE_THROWS_WITH(loadText(j.dump(), "rig.gltf"), Contains("channel sampler 99 out of range [0, "));
    j = good;
    const int s = j["animations"][a]["channels"][c]["sampler"].get<int>();
    j["animations"][a]["samplers"][s]["output"] = j["animations"][a]["samplers"][s]["input"];  // K scalars
    REQUIRE_THROWS_WITH(loadText(j.dump(), "rig.gltf"),
                        Contains(std::string("animation output (") + path + ")") && Contains("expected"));
  }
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

// ---- untrusted glTF (issue 15): every bad input of the issue, with its exact error ---------------------------------

namespace {
/// The test rig as .gltf JSON with its buffer moved out to `bin` beside it (uri "rig.bin"), so uris can be edited.
json externalBufferGltf(const std::string& dir) {
  json j = json::parse(gltfText(test::makeIoTestRig()));
  const std::string uri = j["buffers"][0]["uri"].get<std::string>();
  const std::string b64 = uri.substr(uri.find(',') + 1);
  // the data: uri decoded by a round trip through tinygltf would need its base64; write the decoded bytes instead
  static const std::string chars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bin;
  std::uint32_t val = 0;
  int bits = -8;
  for (char c : b64) {
    const auto p = chars.find(c);
    if (p == std::string::npos) break;
    val = ((val << 6) | static_cast<std::uint32_t>(p)) & 0xFFFFFFu;  // the last 4 sextets are all we need
    bits += 6;
    if (bits >= 0) {
      bin.push_back(static_cast<char>((val >> bits) & 0xFF));
      bits -= 8;
    }
  }
  core::writeFileAtomic(dir + "/rig.bin", bin);
  j["buffers"][0]["uri"] = "rig.bin";
  return j;
}
}  // namespace

TEST_CASE("rig_io: accessor sizes are checked against their bufferView, without overflow, before allocating", "[core]") {
  const json good = json::parse(gltfText(test::makeIoTestRig()));
  const int aPos = good["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>();
  const int view = good["accessors"][aPos]["bufferView"].get<int>();
  const std::string viewBytes = std::to_string(good["bufferViews"][view]["byteLength"].get<std::size_t>());
  const std::string acc = "r.gltf: accessor " + std::to_string(aPos) + " (POSITION): ";
  {  // UNSIGNED_SHORT VEC3 whose count * 6 wraps (the heap overflow)
    json j = good;
    j["accessors"][aPos]["componentType"] = 5123;
    j["accessors"][aPos]["count"] = 3074457345618258603ull;  // 6 * this wraps to 2
    j["accessors"][aPos].erase("min");
    j["accessors"][aPos].erase("max");
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        acc + "3074457345618258603 elements of 6 bytes (stride 6, byteOffset 0) need more than 2^64 "
                              "bytes of bufferView " + std::to_string(view) + ", which has " + viewBytes);
  }
  {  // count 2^31 with a bufferView: refused by the view's size, not by std::bad_alloc
    json j = good;
    j["accessors"][aPos]["count"] = 2147483648ull;
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        acc + "2147483648 elements of 12 bytes (stride 12, byteOffset 0) need 25769803776 bytes of "
                              "bufferView " + std::to_string(view) + ", which has " + viewBytes);
  }
  {  // no bufferView (all zeros, as the spec allows): capped by --max-vertices
    json j = good;
    j["accessors"][aPos].erase("bufferView");
    j["accessors"][aPos]["count"] = 20000000;
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        acc + "20000000 elements without a bufferView (all zeros) exceed the limit of 1000000 "
                              "elements (--max-vertices)");
  }
  {  // V and T against ReadLimits
    core::ReadLimits small;
    small.maxVertices = 20;
    const std::string text = good.dump();
    const std::vector<std::uint8_t> bytes(text.begin(), text.end());
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bytes, false, "r.gltf", "", {}, small),
                        Contains("r.gltf: accessor " + std::to_string(aPos) + " (POSITION): 30 elements without") ||
                            Contains("r.gltf: mesh 0 primitive 0: 30 vertices in the primitives so far exceed the "
                                     "limit of 20 (--max-vertices)"));
    core::ReadLimits fewTargets;
    fewTargets.maxTargets = 2;
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bytes, false, "r.gltf", "", {}, fewTargets),
                        "r.gltf: mesh 0: 4 morph targets exceed the limit of 2 (--max-targets)");
    REQUIRE_NOTHROW(core::loadGltfFromMemory(bytes, false, "r.gltf"));  // a data: uri buffer is fine
  }
}

TEST_CASE("rig_io: JSON too deep or integers too wide are refused before tinygltf parses them", "[core]") {
  const json good = json::parse(gltfText(test::makeIoTestRig()));
  {
    std::string text = good.dump();
    std::string deep = "\"deep\":";
    for (int i = 0; i < 50000; ++i) deep += "[";
    for (int i = 0; i < 50000; ++i) deep += "]";
    text.insert(1, deep + ",");
    REQUIRE_THROWS_WITH(loadText(text, "r.gltf"),
                        "r.gltf: JSON: line 1, column 72: JSON nested deeper than 64 levels (refused before parsing)");
  }
  {
    json j = good;
    j["extras"]["fplay"]["version"] = 4294967297ull;  // read as 1 by a 32-bit truncation
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        Contains("r.gltf: JSON: line 1, column ") &&
                            Contains(": integer 4294967297 is outside the 32-bit range [-2147483648, 2147483647]"));
  }
  {
    json j = good;
    j["extras"]["fplay"]["targets"][0]["control"] = 1e30;  // an undefined float -> int conversion before
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        "r.gltf: extras.fplay.targets[0].control: expected an integer in the 32-bit range, got 1e+30");
    j["extras"]["fplay"]["targets"][0]["control"] = 0.5;
    REQUIRE_THROWS_WITH(loadText(j.dump(), "r.gltf"),
                        "r.gltf: extras.fplay.targets[0].control: expected an integer in the 32-bit range, got 0.5");
  }
}

TEST_CASE("rig_io: buffer and image uris stay inside the rig's folder", "[core]") {
  const std::string dir = test::tmpDir("rig_io_uris");
  const json ext = externalBufferGltf(dir);
  const std::string path = dir + "/rig.gltf";
  writeText(path, ext.dump());
  REQUIRE(core::loadRig(path).nVertices() == 30);  // a confined external buffer loads
  auto withUri = [&](const std::string& uri) {
    json j = ext;
    j["buffers"][0]["uri"] = uri;
    writeText(path, j.dump());
    return path;
  };
  REQUIRE_THROWS_WITH(core::loadRig(withUri("../../../../etc/passwd")),
                      path + ": uri \"../../../../etc/passwd\": refused: it climbs out of the folder \"" + dir +
                          "\" with \"..\"");
  REQUIRE_THROWS_WITH(core::loadRig(withUri("%2E%2E/%2e%2e/etc/passwd")),  // percent-decoded first
                      path + ": uri \"../../etc/passwd\": refused: it climbs out of the folder \"" + dir +
                          "\" with \"..\"");
  REQUIRE_THROWS_WITH(core::loadRig(withUri("/etc/passwd")),
                      Contains(path + ": uri \"") && Contains("etc/passwd\": refused: absolute paths are not allowed"));
  REQUIRE(::mkfifo((dir + "/fifo.bin").c_str(), 0600) == 0);
  REQUIRE_THROWS_WITH(core::loadRig(withUri("fifo.bin")),  // hung forever before
                      path + ": uri \"fifo.bin\": refused: it names a FIFO, expected a regular file");
  std::filesystem::create_directory_symlink("/etc", dir + "/etc");
  REQUIRE_THROWS_WITH(core::loadRig(withUri("etc/passwd")), Contains("leads outside the folder"));
  {  // an image uri is confined the same way
    json j = ext;
    j["images"] = json::array({json{{"uri", "../secret.png"}}});
    writeText(path, j.dump());
    REQUIRE_THROWS_WITH(core::loadRig(path), Contains(path + ": uri \"../secret.png\": refused: it climbs out"));
  }
  {  // from memory there is no folder: only data: uris
    const std::string text = withUri("rig.bin"), t = core::readFileText(text);
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(std::vector<std::uint8_t>(t.begin(), t.end()), false, "m.gltf"),
                        Contains("m.gltf: uri") && Contains("refused: an in-memory glTF may only use data: uris"));
  }
}
