// gltf_decode_test.cpp — files as compressing tools write them (gltf_decode.h), made by the test: KHR_mesh_quantization
// (integer and normalized positions and morph deltas, dequantized by the node transform), EXT_meshopt_compression
// (vertex, index and morph data encoded with libmeshoptimizer, with a fallback buffer that holds no bytes),
// KHR_draco_mesh_compression (a mesh encoded with libdraco, uncompressed morph targets); the geometry after import
// is the one encoded, exactly. A required extension FacePlay does not read is refused naming it; one that is only
// used is listed in the rig's unused list.
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/gltf_decode.h"
#include "core/gltf_io.h"
#include "gltf_corpus.h"

using namespace fplay;
using Catch::Contains;
using nlohmann::json;

namespace {

core::Rig loadBoth(const test::GltfFile& f, const std::string& name) {
  const core::Rig a = core::loadGltfFromMemory(f.glb(), true, name + ".glb");
  const core::Rig b = core::loadGltfFromMemory(f.text(), false, name + ".gltf");
  REQUIRE(a.n == b.n);
  REQUIRE(a.B == b.B);
  REQUIRE(a.triangles == b.triangles);
  return a;
}

/// The triangles as sets of rotations: meshopt's index codec keeps each triangle's winding but may rotate it.
std::vector<std::array<int, 3>> canonical(const core::Triangles& t) {
  std::vector<std::array<int, 3>> out;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    std::array<int, 3> a = {t(f, 0), t(f, 1), t(f, 2)};
    while (a[0] != std::min({a[0], a[1], a[2]})) std::rotate(a.begin(), a.begin() + 1, a.end());
    out.push_back(a);
  }
  return out;
}

}  // namespace

TEST_CASE("gltf_decode: KHR_mesh_quantization integer positions and deltas, dequantized by the node", "[core]") {
  // POSITION as UNSIGNED_SHORT, the morph delta as SHORT, both integers; node scale 0.25 and translation (1, 2, 3)
  // dequantize them (as gltfpack writes): n = t + s q, d = s q_d (no translation), exactly representable.
  test::GltfFile f;
  f.require("KHR_mesh_quantization");
  const std::vector<std::uint16_t> q = {0, 0, 0, 4, 0, 0, 8, 0, 0, 0, 4, 0, 4, 4, 0, 8, 4, 0};
  const std::vector<std::int16_t> dq = {0, 0, 2, 0, 0, 4, 0, 0, 6, 0, 0, -2, 0, 0, -4, 0, 0, -6};
  const int pos = f.data(q, 5123, "VEC3");
  f.j["accessors"][pos]["min"] = {0, 0, 0};
  f.j["accessors"][pos]["max"] = {8, 4, 0};
  const int d = f.data(dq, 5122, "VEC3");
  const int idx = f.indices(test::gridIndices());
  f.mesh("quantized", json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"targets", {{{"POSITION", d}}}}}}),
         {"puff"});
  f.node({{"mesh", 0}, {"translation", {1, 2, 3}}, {"scale", {0.25, 0.25, 0.25}}});
  f.scene({0});
  const core::Rig rig = loadBoth(f, "quantized");
  REQUIRE(rig.nVertices() == 6);
  for (int v = 0; v < 6; ++v)
    for (int c = 0; c < 3; ++c) {
      CAPTURE(v, c);
      REQUIRE(rig.n(v, c) == (c == 0 ? 1.0f : c == 1 ? 2.0f : 3.0f) + 0.25f * q[static_cast<size_t>(3 * v + c)]);
      REQUIRE(rig.B(3 * v + c, 0) == 0.25f * dq[static_cast<size_t>(3 * v + c)]);
    }
  REQUIRE(rig.meshTransform(0, 0) == 0.25f);
  REQUIRE(rig.meshTransform(1, 3) == 2.0f);
}

TEST_CASE("gltf_decode: KHR_mesh_quantization normalized SHORT deltas and UNSIGNED_BYTE normalized UVs", "[core]") {
  test::GltfFile f;
  f.require("KHR_mesh_quantization");
  const int pos = f.positions(test::gridPositions());
  const std::vector<std::int16_t> dq = {32767, 0, 0, -32767, 0, 0, 16384, 0, 0, 0, 0, 0, 0, -16384, 0, 0, 0, 32767};
  const int d = f.data(dq, 5122, "VEC3", true);
  const std::vector<std::uint8_t> uv = {0, 0, 255, 0, 51, 102, 0, 255, 255, 255, 128, 64};
  const int t = f.data(uv, 5121, "VEC2", true);
  const int idx = f.indices(test::gridIndices());
  f.mesh("q", json::array({{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", t}}}, {"indices", idx},
                            {"targets", {{{"POSITION", d}}}}}}));
  f.node({{"mesh", 0}});
  const core::Rig rig = loadBoth(f, "qn");
  // normalized SHORT: max(q / 32767, -1); UNSIGNED_BYTE: q / 255 (glTF 2.0 §3.11 "Animations" / KHR_mesh_quantization)
  for (size_t i = 0; i < dq.size(); ++i) REQUIRE(rig.B(static_cast<Eigen::Index>(i), 0) == std::max(dq[i] / 32767.0f, -1.0f));
  REQUIRE(rig.uv(2, 0) == 51 / 255.0f);
  REQUIRE(rig.uv(2, 1) == 102 / 255.0f);
  REQUIRE(rig.uv(5, 0) == 128 / 255.0f);
}

TEST_CASE("gltf_decode: EXT_meshopt_compression views decode exactly; the empty fallback buffer is accepted", "[core]") {
  const std::vector<float> pos = test::gridPositions();
  std::vector<float> delta(18);
  for (size_t i = 0; i < delta.size(); ++i) delta[i] = 0.125f * static_cast<float>(i % 5) - 0.25f;
  const std::vector<std::uint32_t> idx = test::gridIndices();
  auto encodeVertices = [](const std::vector<float>& v) {
    std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(v.size() / 3, 12));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), v.data(), v.size() / 3, 12));
    return out;
  };
  std::vector<unsigned char> ib(meshopt_encodeIndexBufferBound(idx.size(), 6));
  ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), idx.data(), idx.size()));
  const auto vb = encodeVertices(pos), db = encodeVertices(delta);

  test::GltfFile f;
  f.require("EXT_meshopt_compression");
  // The compressed bytes live in buffer 0 (the BIN chunk / data URI); the views point at fallback buffer 1.
  size_t fallbackSize = 0;
  auto meshoptView = [&](const std::vector<unsigned char>& enc, size_t count, int stride, const char* mode, int target) {
    const int cv = f.view(enc.data(), enc.size());
    const json c = f.j["bufferViews"][static_cast<size_t>(cv)];
    json bv = {{"buffer", 1}, {"byteOffset", fallbackSize}, {"byteLength", count * static_cast<size_t>(stride)},
               {"target", target},
               {"extensions", {{"EXT_meshopt_compression", {{"buffer", 0}, {"byteOffset", c["byteOffset"]},
                                                            {"byteLength", c["byteLength"]}, {"byteStride", stride},
                                                            {"count", count}, {"mode", mode}}}}}};
    if (std::string(mode) == "ATTRIBUTES") bv["byteStride"] = stride;
    fallbackSize += count * static_cast<size_t>(stride);
    while (fallbackSize % 4) ++fallbackSize;
    f.j["bufferViews"].push_back(bv);
    return static_cast<int>(f.j["bufferViews"].size()) - 1;
  };
  const int aPos = f.accessor(meshoptView(vb, 6, 12, "ATTRIBUTES", 34962), 5126, 6, "VEC3");
  f.j["accessors"][aPos]["min"] = {0, 0, 0};
  f.j["accessors"][aPos]["max"] = {2, 1, 0};
  const int aD = f.accessor(meshoptView(db, 6, 12, "ATTRIBUTES", 34962), 5126, 6, "VEC3");
  const int aI = f.accessor(meshoptView(ib, idx.size(), 4, "TRIANGLES", 34963), 5125, idx.size(), "SCALAR");
  f.mesh("mo", json::array({{{"attributes", {{"POSITION", aPos}}}, {"indices", aI}, {"targets", {{{"POSITION", aD}}}}}}),
         {"blink"});
  f.node({{"mesh", 0}});
  f.scene({0});
  // buffers: 0 = compressed (added by glb()/text()), 1 = the fallback with no bytes
  f.j["buffers"] = json::array({{{"byteLength", fallbackSize}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
  const core::Rig rig = loadBoth(f, "meshopt");
  REQUIRE(rig.nVertices() == 6);
  for (int v = 0; v < 6; ++v)
    for (int c = 0; c < 3; ++c) {
      REQUIRE(rig.n(v, c) == pos[static_cast<size_t>(3 * v + c)]);
      REQUIRE(rig.B(3 * v + c, 0) == delta[static_cast<size_t>(3 * v + c)]);
    }
  core::Triangles expect(4, 3);
  for (int t = 0; t < 4; ++t)
    for (int c = 0; c < 3; ++c) expect(t, c) = static_cast<int>(idx[static_cast<size_t>(3 * t + c)]);
  REQUIRE(canonical(rig.triangles) == canonical(expect));

  SECTION("corrupt compressed data names the bufferView") {
    test::GltfFile bad = f;
    bad.bin[0] ^= 0xff;  // the vertex codec's header byte of view 0, which view 1 decodes from
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bad.glb(), true, "bad.glb"),
                        Contains("bad.glb: bufferView 1: EXT_meshopt_compression: corrupt compressed data"));
  }
}

TEST_CASE("gltf_decode: KHR_draco_mesh_compression decodes positions, UVs and indices exactly", "[core]") {
  const std::vector<float> pos = test::gridPositions();
  const std::vector<std::uint32_t> idx = test::gridIndices();
  const std::vector<float> uv = {0, 0, 0.5f, 0, 1, 0, 0, 1, 0.5f, 1, 1, 1};
  draco::Mesh dm;
  dm.set_num_points(6);
  auto addAttribute = [&](draco::GeometryAttribute::Type type, int nc, const std::vector<float>& v) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, static_cast<std::uint8_t>(nc), draco::DT_FLOAT32, false, sizeof(float) * nc, 0);
    const int id = dm.AddAttribute(ga, true, 6);
    for (int i = 0; i < 6; ++i) dm.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(i), &v[static_cast<size_t>(nc * i)]);
    return static_cast<int>(dm.attribute(id)->unique_id());
  };
  const int idPos = addAttribute(draco::GeometryAttribute::POSITION, 3, pos);
  const int idUv = addAttribute(draco::GeometryAttribute::TEX_COORD, 2, uv);
  for (size_t t = 0; t < idx.size(); t += 3)
    dm.AddFace({draco::PointIndex(idx[t]), draco::PointIndex(idx[t + 1]), draco::PointIndex(idx[t + 2])});
  draco::Encoder enc;
  enc.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);  // keeps the point order (morph targets stay aligned)
  draco::EncoderBuffer eb;
  REQUIRE(enc.EncodeMeshToBuffer(dm, &eb).ok());

  test::GltfFile f;
  f.require("KHR_draco_mesh_compression");
  const int dv = f.view(eb.data(), eb.size());
  const int aPos = f.accessor(-1, 5126, 6, "VEC3");
  f.j["accessors"][aPos]["min"] = {0, 0, 0};
  f.j["accessors"][aPos]["max"] = {2, 1, 0};
  const int aUv = f.accessor(-1, 5126, 6, "VEC2");
  const int aI = f.accessor(-1, 5125, idx.size(), "SCALAR");
  std::vector<float> delta(18, 0.0f);
  delta[7] = 0.5f;
  const int aD = f.floats(delta, "VEC3");
  f.mesh("draco", json::array({{{"attributes", {{"POSITION", aPos}, {"TEXCOORD_0", aUv}}},
                                {"indices", aI},
                                {"targets", {{{"POSITION", aD}}}},
                                {"extensions", {{"KHR_draco_mesh_compression",
                                                 {{"bufferView", dv}, {"attributes", {{"POSITION", idPos}, {"TEXCOORD_0", idUv}}}}}}}}}));
  f.node({{"mesh", 0}});
  const core::Rig rig = loadBoth(f, "draco");
  REQUIRE(rig.nVertices() == 6);
  for (int v = 0; v < 6; ++v) {
    for (int c = 0; c < 3; ++c) REQUIRE(rig.n(v, c) == pos[static_cast<size_t>(3 * v + c)]);
    for (int c = 0; c < 2; ++c) REQUIRE(rig.uv(v, c) == uv[static_cast<size_t>(2 * v + c)]);
  }
  REQUIRE(rig.B(7, 0) == 0.5f);
  for (int t = 0; t < 4; ++t)
    for (int c = 0; c < 3; ++c) REQUIRE(rig.triangles(t, c) == static_cast<int>(idx[static_cast<size_t>(3 * t + c)]));

  SECTION("a morph target whose count differs from the decoded vertices is named") {
    test::GltfFile bad = f;
    bad.j["accessors"][aPos]["count"] = 5;
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bad.glb(), true, "d.glb"),
                        Contains("d.glb: mesh 0 primitive 0: KHR_draco_mesh_compression.attributes.POSITION: accessor " +
                                 std::to_string(aPos) + ": expected 6 elements (the decoded vertices), got 5"));
  }
  SECTION("corrupt Draco data is named") {
    test::GltfFile bad = f;
    const size_t off = bad.j["bufferViews"][static_cast<size_t>(dv)]["byteOffset"];
    for (size_t i = 0; i < 8; ++i) bad.bin[off + i] = 0;
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(bad.glb(), true, "d.glb"),
                        Contains("d.glb: mesh 0 primitive 0: KHR_draco_mesh_compression: corrupt compressed data"));
  }
}

TEST_CASE("gltf_decode: a required extension FacePlay does not read is refused naming it; a used one is listed",
          "[core]") {
  test::GltfFile f;
  const int pos = f.positions(test::gridPositions());
  f.mesh("m", json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", f.indices(test::gridIndices())}}}));
  f.node({{"mesh", 0}});
  SECTION("required, even where the buffers hold what tinygltf would refuse") {
    f.require("KHR_texture_basisu");
    f.j["bufferViews"][0]["byteLength"] = 1 << 20;
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(f.glb(), true, "x.glb"),
                        "x.glb: extensionsRequired: FacePlay does not read extension \"KHR_texture_basisu\" (it reads: "
                        "KHR_mesh_quantization, EXT_meshopt_compression, KHR_draco_mesh_compression)");
  }
  SECTION("used only") {
    f.j["extensionsUsed"] = {"KHR_materials_sheen"};
    const core::Rig rig = core::loadGltfFromMemory(f.glb(), true, "x.glb");
    REQUIRE(rig.unused == std::vector<std::string>{"extension \"KHR_materials_sheen\" (not read; ignored)"});
  }
}
