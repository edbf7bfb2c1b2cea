// gltf_material_test.cpp — materials (core/material.h) through the glTF reader and writer: every primitive's
// material kept as a triangle range (base colour, base colour texture decoded from an embedded PNG, sampler,
// alphaMode, doubleSided); FacePlay's export (one primitive per range over shared accessors) reads back to the same
// surface and vertices and re-exports byte for byte; a file as other tools write it (one vertex block per
// primitive); bad input (texture index out of range, an image that does not decode, a texture without an image, a
// missing or escaping image uri, a primitive's material out of range) listed as unused or refused by name; the
// mesh's default weights as the rest pose.
#include <catch2/catch.hpp>

#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "gltf_corpus.h"
#include "material_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;
using nlohmann::json;

namespace {

void requireSameSurface(const core::Surface& a, const core::Surface& b) {
  REQUIRE(a.materials.size() == b.materials.size());
  for (size_t k = 0; k < a.materials.size(); ++k) {
    CAPTURE(k);
    const core::Material &x = a.materials[k], &y = b.materials[k];
    REQUIRE(x.name == y.name);
    REQUIRE(x.baseColor == y.baseColor);
    REQUIRE(x.baseColorTexture == y.baseColorTexture);
    REQUIRE(x.alphaMode == y.alphaMode);
    REQUIRE(x.alphaCutoff == y.alphaCutoff);
    REQUIRE(x.doubleSided == y.doubleSided);
  }
  REQUIRE(a.ranges.size() == b.ranges.size());
  for (size_t r = 0; r < a.ranges.size(); ++r) {
    REQUIRE(a.ranges[r].firstTriangle == b.ranges[r].firstTriangle);
    REQUIRE(a.ranges[r].nTriangles == b.ranges[r].nTriangles);
    REQUIRE(a.ranges[r].material == b.ranges[r].material);
  }
  REQUIRE(a.textures.size() == b.textures.size());
  for (size_t t = 0; t < a.textures.size(); ++t) {
    const core::Texture &x = a.textures[t], &y = b.textures[t];
    REQUIRE(x.name == y.name);
    REQUIRE(x.mimeType == y.mimeType);
    REQUIRE(x.encoded == y.encoded);
    REQUIRE(x.width == y.width);
    REQUIRE(x.height == y.height);
    REQUIRE(x.rgba == y.rgba);
    REQUIRE(x.wrapS == y.wrapS);
    REQUIRE(x.wrapT == y.wrapT);
    REQUIRE(x.magFilter == y.magFilter);
    REQUIRE(x.minFilter == y.minFilter);
  }
}

std::string unusedText(const core::Rig& rig) {
  std::string s;
  for (const std::string& u : rig.unused) s += u + "\n";
  return s;
}

bool listed(const core::Rig& rig, const std::string& text) {
  for (const std::string& u : rig.unused)
    if (u.find(text) != std::string::npos) return true;
  return false;
}

/// Knobs of the other-tools file: a mesh of three primitives (each its own vertices: three quads), materials red,
/// green and "textured" (baseColorTexture `textureIndex`, on TEXCOORD_0 of the third primitive only).
struct CorpusOptions {
  int textureIndex = 0;
  int textureSource = 0;
  std::vector<std::uint8_t> image = test::materialTestTexture().encoded;
  std::string imageUri;  ///< set: the image is this uri instead of a bufferView
  int thirdMaterial = 2;
  std::vector<double> meshWeights;
};

test::GltfFile corpusFile(const CorpusOptions& o) {
  test::GltfFile f;
  const core::Rig r = test::makeMaterialTestRig();
  json prims = json::array();
  for (int q = 0; q < 3; ++q) {
    std::vector<float> p, uv, d;
    for (int v = 4 * q; v < 4 * q + 4; ++v) {
      for (int c = 0; c < 3; ++c) p.push_back(r.n(v, c));
      for (int c = 0; c < 2; ++c) uv.push_back(r.uv(v, c));
      for (int c = 0; c < 3; ++c) d.push_back(r.B(3 * v + c, 0));
    }
    json prim = {{"attributes", {{"POSITION", f.positions(p)}}},
                 {"indices", f.indices({0, 1, 2, 0, 2, 3})},
                 {"targets", json::array({{{"POSITION", f.floats(d, "VEC3")}}})},
                 {"material", q < 2 ? q : o.thirdMaterial}};
    if (q == 2) prim["attributes"]["TEXCOORD_0"] = f.floats(uv, "VEC2");
    prims.push_back(prim);
  }
  f.mesh("quads", prims, {"lift"});
  if (!o.meshWeights.empty()) f.j["meshes"][0]["weights"] = o.meshWeights;
  f.j["materials"] = json::array(
      {{{"name", "red"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}}}},
       {{"name", "green"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0, 1, 0, 1}}}}, {"doubleSided", true}},
       {{"name", "textured"},
        {"alphaMode", "MASK"},
        {"alphaCutoff", 0.25},
        {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", o.textureIndex}}}}}}});
  f.j["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}});
  f.j["textures"] = json::array({{{"name", "checker"}, {"sampler", 0}, {"source", o.textureSource}}});
  json image = {{"name", "checker"}};
  if (o.imageUri.empty()) {
    image["bufferView"] = f.view(o.image.data(), o.image.size());
    image["mimeType"] = "image/png";
  } else {
    image["uri"] = o.imageUri;
  }
  f.j["images"] = json::array({image});
  f.node({{"mesh", 0}, {"name", "quads"}});
  f.scene({0});
  return f;
}

}  // namespace

TEST_CASE("gltf materials: FacePlay's export of three materials and a texture reads back to the same surface",
          "[core]") {
  const core::Rig rig = test::makeMaterialTestRig();
  rig.validate("material test rig");
  for (const bool binary : {true, false}) {
    CAPTURE(binary);
    const std::vector<std::uint8_t> bytes = core::gltfBytes(rig, binary);
    const core::Rig back = core::loadGltfFromMemory(bytes, binary, "materials");
    // the three primitives share one vertex block: read once, not three times
    REQUIRE(back.nVertices() == rig.nVertices());
    REQUIRE(back.triangles == rig.triangles);
    REQUIRE(back.n == rig.n);
    REQUIRE(back.uv == rig.uv);
    REQUIRE(back.B == rig.B);
    requireSameSurface(back.surface, rig.surface);
    REQUIRE(back.unused.empty());
    REQUIRE(core::gltfBytes(back, binary) == bytes);  // import → export is byte for byte
  }
}

TEST_CASE("gltf materials: a file with one vertex block per primitive keeps each primitive's material", "[core]") {
  const test::GltfFile f = corpusFile({});
  const core::Rig ref = test::makeMaterialTestRig();
  for (const bool binary : {true, false}) {
    CAPTURE(binary);
    const core::Rig rig = core::loadGltfFromMemory(binary ? f.glb() : f.text(), binary, "corpus");
    INFO(unusedText(rig));
    REQUIRE(rig.nVertices() == 12);
    REQUIRE(rig.n == ref.n);
    // TEXCOORD_0 only on the third primitive: the others get (0, 0)
    REQUIRE(rig.uv.rows() == 12);
    REQUIRE(rig.uv.topRows(8).isZero());
    REQUIRE(rig.uv.bottomRows(4) == ref.uv.bottomRows(4));
    requireSameSurface(rig.surface, ref.surface);
    REQUIRE(rig.unused.empty());
  }
}

TEST_CASE("gltf materials: what cannot be drawn is listed by material, texture and image, never a failed import",
          "[core]") {
  auto load = [](const CorpusOptions& o) { return core::loadGltfFromMemory(corpusFile(o).glb(), true, "bad.glb"); };
  auto requireUntextured = [](const core::Rig& rig) {
    REQUIRE(rig.surface.materials.size() == 3);
    REQUIRE(rig.surface.materials[2].baseColorTexture == -1);
    REQUIRE(rig.surface.textures.empty());
    REQUIRE(rig.surface.materials[0].baseColor == Eigen::Vector4f(1, 0, 0, 1));  // the rest is kept
  };
  CorpusOptions outOfRange, undecodable, noSource;
  outOfRange.textureIndex = 5;
  undecodable.image = {'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'};
  noSource.textureSource = 3;
  const std::pair<CorpusOptions, std::string> cases[] = {
      {outOfRange, "material 2 (\"textured\"): baseColorTexture: texture 5 out of range [0, 1)"},
      {undecodable, "material 2 (\"textured\"): baseColorTexture: image 0 (\"checker\"): does not decode"},
      {noSource, "texture 0: source 3 out of range [0, 1)"}};
  for (const auto& [o, text] : cases) {
    const core::Rig rig = load(o);
    INFO(unusedText(rig));
    requireUntextured(rig);
    REQUIRE(listed(rig, text));
  }
  {
    CorpusOptions o;
    o.thirdMaterial = 9;
    const core::Rig rig = load(o);
    INFO(unusedText(rig));
    REQUIRE(rig.surface.ranges.size() == 3);
    REQUIRE(rig.surface.ranges[2].material == -1);
    REQUIRE(listed(rig, "mesh 0 primitive 2: material 9 out of range [0, 3)"));
  }
}

TEST_CASE("gltf materials: image uris resolve beside the file; a missing one is listed, an escaping one refused",
          "[core]") {
  const std::string dir = test::tmpDir("gltf_material_uri");
  std::filesystem::create_directories(dir + "/sub");
  core::writeFileAtomic(dir + "/sub/checker.png", test::materialTestTexture().encoded);
  core::writeFileAtomic(dir + "/outside.png", test::materialTestTexture().encoded);
  auto save = [&](const std::string& uri) {
    CorpusOptions o;
    o.imageUri = uri;
    core::writeFileAtomic(dir + "/sub/quads.gltf", corpusFile(o).text());
    return dir + "/sub/quads.gltf";
  };
  {
    const core::Rig rig = core::loadGltf(save("checker.png"));
    REQUIRE(rig.surface.textures.size() == 1);
    REQUIRE(rig.surface.textures[0].rgba == test::materialTestTexture().rgba);
    REQUIRE(rig.surface.materials[2].baseColorTexture == 0);
  }
  {
    const core::Rig rig = core::loadGltf(save("missing.png"));
    INFO(unusedText(rig));
    REQUIRE(rig.surface.textures.empty());
    REQUIRE(listed(rig, "image 0 (\"checker\"): not loaded (uri \"missing.png\""));
  }
  REQUIRE_THROWS_WITH(core::loadGltf(save("../outside.png")), Contains("../outside.png") && Contains("quads.gltf"));
}

TEST_CASE("gltf materials: the mesh's default weights are the rest pose, and are written back", "[core]") {
  CorpusOptions o;
  o.meshWeights = {0.25};
  const core::Rig rig = core::loadGltfFromMemory(corpusFile(o).glb(), true, "weights.glb");
  REQUIRE(rig.restPose.size() == 1);
  REQUIRE(rig.restPose(0) == 0.25f);
  const core::Rig back = core::loadGltfFromMemory(core::gltfBytes(rig, true), true, "back.glb");
  REQUIRE(back.restPose.size() == 1);
  REQUIRE(back.restPose(0) == 0.25f);
  o.meshWeights = {0.0};
  REQUIRE(core::loadGltfFromMemory(corpusFile(o).glb(), true, "zero.glb").restPose.size() == 0);  // all 0: none
}

TEST_CASE("gltf materials: an invalid surface is refused naming the material or range", "[core]") {
  core::Rig rig = test::makeMaterialTestRig();
  rig.surface.materials[1].baseColorTexture = 4;
  REQUIRE_THROWS_WITH(rig.validate("r"), Contains("material 1 (\"green\"): baseColorTexture: expected -1 or a texture "
                                                  "in [0, 1), got 4"));
  rig = test::makeMaterialTestRig();
  rig.surface.ranges[1].firstTriangle = 3;
  REQUIRE_THROWS_WITH(rig.validate("r"), Contains("material range 1: expected triangles from 2"));
  rig = test::makeMaterialTestRig();
  rig.uv.resize(0, 2);
  REQUIRE_THROWS_WITH(rig.validate("r"), Contains("material 2 (\"textured\"): baseColorTexture: expected texture "
                                                  "coordinates"));
}
