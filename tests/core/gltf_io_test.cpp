// gltf_io_test.cpp — tests core/gltf_io.h: exact export → import round trip, the structural rules of exported
// files (parsed back as JSON), sparse morph targets written by hand with tinygltf, multi-primitive merging.
#include <tiny_gltf.h>

#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/stat.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/rig_io.h"
#include "core/rig_rules.h"
#include "io_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using nlohmann::json;

namespace {

void requireSameClips(const std::vector<core::Clip>& a, const std::vector<core::Clip>& b) {
  REQUIRE(b.size() == a.size());
  for (size_t c = 0; c < a.size(); ++c) {
    CAPTURE(a[c].name);
    const auto &ca = a[c], &cb = b[c];
    REQUIRE(cb.name == ca.name);
    REQUIRE(cb.interpolation == ca.interpolation);
    REQUIRE(cb.channels == ca.channels);
    REQUIRE(cb.times == ca.times);
    REQUIRE(cb.values == ca.values);
    REQUIRE(cb.inTangents == ca.inTangents);
    REQUIRE(cb.outTangents == ca.outTangents);
  }
}

void requireSameRig(const core::Rig& a, const core::Rig& b) {
  REQUIRE(b.name == a.name);
  REQUIRE(b.nVertices() == a.nVertices());
  REQUIRE(b.nTriangles() == a.nTriangles());
  REQUIRE(b.n == a.n);
  REQUIRE(b.triangles == a.triangles);
  REQUIRE(b.uv == a.uv);
  REQUIRE(b.colors == a.colors);
  REQUIRE(b.B == a.B);
  REQUIRE(b.targetNames == a.targetNames);
  REQUIRE(b.rules.controls == a.rules.controls);
  REQUIRE(b.rules.nTargets() == a.rules.nTargets());
  for (int j = 0; j < a.rules.nTargets(); ++j) {
    CAPTURE(j);
    const auto &ra = a.rules.targets[static_cast<size_t>(j)], &rb = b.rules.targets[static_cast<size_t>(j)];
    REQUIRE(rb.kind == ra.kind);
    REQUIRE(rb.drivers == ra.drivers);
    if (ra.kind != core::TargetKind::Corrective) REQUIRE(rb.control == ra.control);
    if (ra.kind == core::TargetKind::InBetween) REQUIRE(rb.w0 == ra.w0);
  }
  REQUIRE(b.jaw.present == a.jaw.present);
  if (a.jaw.present) {
    REQUIRE(b.jaw.pivot == a.jaw.pivot);
    REQUIRE(b.jaw.openAxis == a.jaw.openAxis);
    REQUIRE(b.jaw.sideAxis == a.jaw.sideAxis);
    REQUIRE(b.jaw.forwardDir == a.jaw.forwardDir);
    REQUIRE(b.jaw.openAngle == a.jaw.openAngle);
    REQUIRE(b.jaw.sideAngle == a.jaw.sideAngle);
    REQUIRE(b.jaw.forwardDistance == a.jaw.forwardDistance);
    REQUIRE(b.jaw.openControl == a.jaw.openControl);
    REQUIRE(b.jaw.leftControl == a.jaw.leftControl);
    REQUIRE(b.jaw.rightControl == a.jaw.rightControl);
    REQUIRE(b.jaw.forwardControl == a.jaw.forwardControl);
    REQUIRE(b.jaw.skinWeights == a.jaw.skinWeights);
    REQUIRE(b.jaw.fitRmsError == a.jaw.fitRmsError);
    REQUIRE(b.jaw.fitMaxError == a.jaw.fitMaxError);
  }
  REQUIRE(b.identity.names == a.identity.names);
  REQUIRE(b.identity.I == a.identity.I);
  requireSameClips(a.clips, b.clips);
  REQUIRE(b.synthetic == a.synthetic);
}

/// Splits a GLB into its JSON and BIN chunks, checking the container's own rules on the way.
void splitGlb(const std::vector<std::uint8_t>& glb, json& j, std::vector<std::uint8_t>& bin) {
  auto u32 = [&](size_t off) {
    std::uint32_t v;
    std::memcpy(&v, glb.data() + off, 4);
    return v;
  };
  REQUIRE(glb.size() >= 20);
  REQUIRE(std::memcmp(glb.data(), "glTF", 4) == 0);
  REQUIRE(u32(4) == 2);
  REQUIRE(u32(8) == glb.size());
  const std::uint32_t jsonLen = u32(12);
  REQUIRE(u32(16) == 0x4E4F534Au);
  REQUIRE(jsonLen % 4 == 0);
  j = json::parse(glb.begin() + 20, glb.begin() + 20 + jsonLen);
  const size_t binOff = 20 + jsonLen;
  REQUIRE(glb.size() >= binOff + 8);
  const std::uint32_t binLen = u32(binOff);
  REQUIRE(u32(binOff + 4) == 0x004E4942u);
  REQUIRE(binLen % 4 == 0);
  REQUIRE(binOff + 8 + binLen == glb.size());
  bin.assign(glb.begin() + static_cast<long>(binOff + 8), glb.end());
}

std::vector<float> accessorFloats(const json& j, const std::vector<std::uint8_t>& bin, int a) {
  const auto& acc = j["accessors"][static_cast<size_t>(a)];
  const auto& bv = j["bufferViews"][acc["bufferView"].get<size_t>()];
  const size_t nc = acc["type"] == "SCALAR" ? 1 : acc["type"] == "VEC2" ? 2 : acc["type"] == "VEC3" ? 3 : 4;
  std::vector<float> out(acc["count"].get<size_t>() * nc);
  std::memcpy(out.data(), bin.data() + bv.value("byteOffset", 0) + acc.value("byteOffset", 0), out.size() * 4);
  return out;
}

void requireMinMax(const json& j, const std::vector<std::uint8_t>& bin, int a) {
  CAPTURE(a);
  const auto& acc = j["accessors"][static_cast<size_t>(a)];
  REQUIRE(acc.contains("min"));
  REQUIRE(acc.contains("max"));
  REQUIRE(acc["min"].size() == 3);
  REQUIRE(acc["max"].size() == 3);
  const auto d = accessorFloats(j, bin, a);
  for (size_t c = 0; c < 3; ++c) {
    float lo = d[c], hi = d[c];
    for (size_t e = c; e < d.size(); e += 3) lo = std::min(lo, d[e]), hi = std::max(hi, d[e]);
    REQUIRE(acc["min"][c].get<float>() == lo);
    REQUIRE(acc["max"][c].get<float>() == hi);
  }
}

std::vector<std::uint8_t> modelBytes(const tinygltf::Model& m) {
  tinygltf::TinyGLTF w;
  std::ostringstream os;
  REQUIRE(w.WriteGltfSceneToStream(&m, os, false, false));
  const std::string s = os.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

int addFloatView(tinygltf::Model& m, const std::vector<float>& f) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView bv;
  bv.buffer = 0;
  bv.byteOffset = buf.size();
  bv.byteLength = f.size() * 4;
  const auto* p = reinterpret_cast<const unsigned char*>(f.data());
  buf.insert(buf.end(), p, p + f.size() * 4);
  m.bufferViews.push_back(bv);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int addUintView(tinygltf::Model& m, const std::vector<std::uint32_t>& u) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView bv;
  bv.buffer = 0;
  bv.byteOffset = buf.size();
  bv.byteLength = u.size() * 4;
  const auto* p = reinterpret_cast<const unsigned char*>(u.data());
  buf.insert(buf.end(), p, p + u.size() * 4);
  m.bufferViews.push_back(bv);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& m, int view, int componentType, size_t count, int type) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = componentType;
  a.count = count;
  a.type = type;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace

TEST_CASE("gltf_io: export -> import round trip is exact (.glb and .gltf)", "[core]") {
  const core::Rig rig = test::makeIoTestRig();
  rig.validate("test rig");
  REQUIRE(rig.B.norm() > 0);
  const std::string dir = test::tmpDir("gltf_io_roundtrip");
  for (const char* ext : {".glb", ".gltf"}) {
    CAPTURE(ext);
    const std::string path = dir + "/rig" + ext;
    core::saveRig(rig, path);
    const core::Rig back = core::loadRig(path);
    requireSameRig(rig, back);
    // A second round trip is byte-identical (the export is deterministic).
    REQUIRE(core::gltfBytes(back, std::string(ext) == ".glb") == core::readFileBytes(path));
  }
}

TEST_CASE("gltf_io: sparse morph targets and vertex colours round trip exactly, and sparse is smaller", "[core]") {
  core::Rig rig = test::makeIoTestRig();
  rig.colors.resize(rig.nVertices(), 3);
  for (int v = 0; v < rig.nVertices(); ++v) rig.colors.row(v) << 0.1f * (v % 10), 0.5f, v % 2 ? 1.0f : 0.0f;
  rig.B.col(0).setZero();  // a target that moves nothing: an accessor with no bufferView and no sparse part
  const std::string dir = test::tmpDir("gltf_io_sparse");
  for (const char* ext : {".glb", ".gltf"}) {
    CAPTURE(ext);
    const std::string path = dir + "/rig" + ext;
    core::saveGltf(rig, path, {true});
    const core::Rig back = core::loadRig(path);
    requireSameRig(rig, back);
    REQUIRE(core::gltfBytes(back, std::string(ext) == ".glb", {true}) == core::readFileBytes(path));
  }
  json j;
  std::vector<std::uint8_t> bin;
  splitGlb(core::gltfBytes(rig, true, {true}), j, bin);
  const auto& prim = j["meshes"][0]["primitives"][0];
  REQUIRE(prim["attributes"].contains("COLOR_0"));
  const auto& t0 = j["accessors"][prim["targets"][0]["POSITION"].get<size_t>()];
  REQUIRE_FALSE(t0.contains("bufferView"));
  REQUIRE_FALSE(t0.contains("sparse"));
  REQUIRE(t0["count"] == rig.nVertices());
  for (size_t t = 1; t < prim["targets"].size(); ++t) {
    const auto& a = j["accessors"][prim["targets"][t]["POSITION"].get<size_t>()];
    CAPTURE(t);
    REQUIRE_FALSE(a.contains("bufferView"));
    REQUIRE(a["sparse"]["count"].get<int>() >= 1);
    REQUIRE(a["sparse"]["indices"]["componentType"] == 5123);  // UNSIGNED_SHORT: V <= 65536
    REQUIRE(a.contains("min"));
  }
  REQUIRE(core::gltfBytes(rig, true, {true}).size() < core::gltfBytes(rig, true).size());
}

TEST_CASE("gltf_io: loadGltfClips reads the clips loadGltf reads (.glb and .gltf)", "[core]") {
  const core::Rig rig = test::makeIoTestRig();
  REQUIRE(rig.clips.size() == 3);
  const std::string dir = test::tmpDir("gltf_io_clips");
  for (const char* ext : {".glb", ".gltf"}) {
    CAPTURE(ext);
    const std::string path = dir + "/rig" + ext;
    core::saveRig(rig, path);
    const std::vector<core::Clip> clips = core::loadGltfClips(path);
    requireSameClips(core::loadRig(path).clips, clips);
    requireSameClips(rig.clips, clips);
  }
  // A rig without animations has no clips; a path that is no glTF is a FileError.
  core::Rig still = rig;
  still.clips.clear();
  core::saveRig(still, dir + "/still.glb");
  REQUIRE(core::loadGltfClips(dir + "/still.glb").empty());
  REQUIRE_THROWS_AS(core::loadGltfClips(dir + "/rig.csv"), FileError);
  REQUIRE_THROWS_WITH(core::loadGltfClips(dir + "/none.glb"), Catch::Contains(dir + "/none.glb: cannot open"));
}

TEST_CASE("gltf_io: round trip of a rig without jaw, identity, uv or clips", "[core]") {
  core::Rig rig = test::makeIoTestRig();
  rig.jaw = core::JawRig();
  rig.identity = core::IdentityBasis();
  rig.uv.resize(0, 2);
  rig.clips.clear();
  rig.synthetic = true;
  const auto bytes = core::gltfBytes(rig, true);
  const core::Rig back = core::loadGltfFromMemory(bytes, true, "mem.glb");
  requireSameRig(rig, back);
}

TEST_CASE("gltf_io: exported .glb follows the glTF structural rules", "[core]") {
  const core::Rig rig = test::makeIoTestRig();
  json j;
  std::vector<std::uint8_t> bin;
  splitGlb(core::gltfBytes(rig, true), j, bin);

  REQUIRE(j["asset"]["version"] == "2.0");
  REQUIRE(j["buffers"].size() == 1);
  REQUIRE_FALSE(j["buffers"][0].contains("uri"));
  const size_t bufLen = j["buffers"][0]["byteLength"].get<size_t>();
  REQUIRE(bufLen <= bin.size());
  REQUIRE(bin.size() - bufLen < 4);
  for (const auto& bv : j["bufferViews"]) {
    const size_t off = bv.value("byteOffset", size_t(0)), len = bv["byteLength"].get<size_t>();
    CAPTURE(off, len);
    REQUIRE(off % 4 == 0);
    REQUIRE(off + len <= bufLen);
  }
  for (const auto& acc : j["accessors"]) {
    const int ct = acc["componentType"].get<int>();
    const size_t cs = ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : 1;
    const std::string type = acc["type"];
    const size_t nc = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
    const size_t off = acc.value("byteOffset", size_t(0));
    REQUIRE(off % cs == 0);
    const auto& bv = j["bufferViews"][acc["bufferView"].get<size_t>()];
    REQUIRE(off + acc["count"].get<size_t>() * nc * cs <= bv["byteLength"].get<size_t>());
  }
  REQUIRE(j["meshes"].size() == 1);
  const auto& mesh = j["meshes"][0];
  REQUIRE(mesh["primitives"].size() == 1);
  const auto& prim = mesh["primitives"][0];
  REQUIRE(prim.value("mode", 4) == 4);
  REQUIRE(j["accessors"][prim["attributes"]["POSITION"].get<size_t>()]["count"] == rig.nVertices());
  requireMinMax(j, bin, prim["attributes"]["POSITION"].get<int>());
  REQUIRE(j["accessors"][prim["indices"].get<size_t>()]["count"] == 3 * rig.nTriangles());
  REQUIRE(prim["targets"].size() == static_cast<size_t>(rig.nTargets()));
  for (size_t t = 0; t < prim["targets"].size(); ++t) {
    const int a = prim["targets"][t]["POSITION"].get<int>();
    REQUIRE(j["accessors"][static_cast<size_t>(a)]["count"] == rig.nVertices());
    requireMinMax(j, bin, a);
  }
  REQUIRE(mesh["extras"]["targetNames"].get<std::vector<std::string>>() == rig.targetNames);
  REQUIRE(mesh["weights"].size() == static_cast<size_t>(rig.nTargets()));
  REQUIRE(j["extras"]["fplay"]["version"] == core::kRigSchemaVersion);
  REQUIRE(j["skins"].size() == 1);
  REQUIRE(j["skins"][0]["joints"].size() == 2);

  // Animations: one per clip, `weights` path, output = full f(x) for all T targets at every key.
  REQUIRE(j["animations"].size() == rig.clips.size());
  for (size_t c = 0; c < rig.clips.size(); ++c) {
    const core::Clip& clip = rig.clips[c];
    CAPTURE(clip.name);
    const auto& anim = j["animations"][c];
    REQUIRE(anim["channels"][0]["target"]["path"] == "weights");
    const auto& smp = anim["samplers"][anim["channels"][0]["sampler"].get<size_t>()];
    const bool cubic = clip.interpolation == core::Interpolation::CubicSpline;
    REQUIRE(smp["interpolation"] == (cubic ? "CUBICSPLINE" : clip.interpolation == core::Interpolation::Step
                                                                  ? "STEP"
                                                                  : "LINEAR"));
    const auto& in = j["accessors"][smp["input"].get<size_t>()];
    REQUIRE(in.contains("min"));
    REQUIRE(in.contains("max"));
    REQUIRE(in["count"] == clip.nKeys());
    const auto out = accessorFloats(j, bin, smp["output"].get<int>());
    const size_t T = static_cast<size_t>(rig.nTargets()), per = cubic ? 3 : 1;
    REQUIRE(out.size() == static_cast<size_t>(clip.nKeys()) * T * per);
    for (int k = 0; k < clip.nKeys(); ++k) {
      Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
      for (int ch = 0; ch < clip.nChannels(); ++ch) x[rig.controlIndex(clip.channels[static_cast<size_t>(ch)])] = clip.values(k, ch);
      const Eigen::VectorXf w = core::activate(rig.rules, x);
      for (size_t t = 0; t < T; ++t) REQUIRE(out[(static_cast<size_t>(k) * per + (cubic ? 1 : 0)) * T + t] == w[static_cast<Eigen::Index>(t)]);
    }
  }
}

TEST_CASE("gltf_io: sparse morph-target accessors and targetNames import (tinygltf-built file)", "[core]") {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  // 4 vertices, 2 triangles.
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const int aPos = addAccessor(m, addFloatView(m, pos), TINYGLTF_COMPONENT_TYPE_FLOAT, 4, TINYGLTF_TYPE_VEC3);
  m.accessors[static_cast<size_t>(aPos)].minValues = {0, 0, 0};
  m.accessors[static_cast<size_t>(aPos)].maxValues = {1, 1, 0};
  const int aIdx = addAccessor(m, addUintView(m, {0, 1, 2, 0, 2, 3}), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, 6,
                               TINYGLTF_TYPE_SCALAR);
  // Target 0: sparse with no bufferView (zeros) + entries for vertices 1 and 3.
  const int sIdx0 = addUintView(m, {1, 3});
  const int sVal0 = addFloatView(m, {0.5f, 0, 0, 0, 0, -0.25f});
  const int aT0 = addAccessor(m, -1, TINYGLTF_COMPONENT_TYPE_FLOAT, 4, TINYGLTF_TYPE_VEC3);
  // Target 1: dense base (all 0.125 in y), sparse override of vertex 2.
  const int aT1 = addAccessor(m, addFloatView(m, {0, 0.125f, 0, 0, 0.125f, 0, 0, 0.125f, 0, 0, 0.125f, 0}),
                              TINYGLTF_COMPONENT_TYPE_FLOAT, 4, TINYGLTF_TYPE_VEC3);
  const int sIdx1 = addUintView(m, {2});
  const int sVal1 = addFloatView(m, {1, 2, 3});
  auto makeSparse = [&](int a, int count, int iv, int vv) {
    auto& acc = m.accessors[static_cast<size_t>(a)];
    acc.sparse.isSparse = true;
    acc.sparse.count = count;
    acc.sparse.indices.bufferView = iv;
    acc.sparse.indices.byteOffset = 0;
    acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    acc.sparse.values.bufferView = vv;
    acc.sparse.values.byteOffset = 0;
  };
  makeSparse(aT0, 2, sIdx0, sVal0);
  makeSparse(aT1, 1, sIdx1, sVal1);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = aPos;
  prim.indices = aIdx;
  prim.targets = {{{"POSITION", aT0}}, {{"POSITION", aT1}}};
  tinygltf::Mesh mesh;
  mesh.name = "quad";
  mesh.primitives.push_back(prim);
  tinygltf::Value::Array names{tinygltf::Value(std::string("browUp")), tinygltf::Value(std::string("puff"))};
  tinygltf::Value::Object ex;
  ex["targetNames"] = tinygltf::Value(names);
  mesh.extras = tinygltf::Value(ex);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  m.nodes.push_back(node);
  // A LINEAR weights animation: 2 keys x 2 targets.
  const int aTimes = addAccessor(m, addFloatView(m, {0.0f, 1.0f}), TINYGLTF_COMPONENT_TYPE_FLOAT, 2,
                                 TINYGLTF_TYPE_SCALAR);
  m.accessors[static_cast<size_t>(aTimes)].minValues = {0};
  m.accessors[static_cast<size_t>(aTimes)].maxValues = {1};
  const int aOut = addAccessor(m, addFloatView(m, {0.0f, 0.25f, 1.0f, 0.5f}), TINYGLTF_COMPONENT_TYPE_FLOAT, 4,
                               TINYGLTF_TYPE_SCALAR);
  tinygltf::Animation anim;
  anim.name = "wiggle";
  tinygltf::AnimationSampler smp;
  smp.input = aTimes;
  smp.output = aOut;
  smp.interpolation = "LINEAR";
  anim.samplers.push_back(smp);
  tinygltf::AnimationChannel ch;
  ch.sampler = 0;
  ch.target_node = 0;
  ch.target_path = "weights";
  anim.channels.push_back(ch);
  m.animations.push_back(anim);
  m.buffers[0].data.resize((m.buffers[0].data.size() + 3) / 4 * 4, 0);

  const core::Rig rig = core::loadGltfFromMemory(modelBytes(m), false, "sparse.gltf");
  REQUIRE(rig.nVertices() == 4);
  REQUIRE(rig.nTriangles() == 2);
  REQUIRE(rig.targetNames == std::vector<std::string>{"browUp", "puff"});
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(12, 2);
  B(3 * 1 + 0, 0) = 0.5f;
  B(3 * 3 + 2, 0) = -0.25f;
  for (int v = 0; v < 4; ++v) B(3 * v + 1, 1) = 0.125f;
  B(6, 1) = 1, B(7, 1) = 2, B(8, 1) = 3;
  REQUIRE(rig.B == B);
  // No extras.fplay: every target is a primary control of the same name.
  REQUIRE(rig.rules.controls == rig.targetNames);
  REQUIRE(rig.rules.targets[1].kind == core::TargetKind::Primary);
  REQUIRE(rig.rules.targets[1].control == 1);
  REQUIRE_FALSE(rig.jaw.present);
  REQUIRE(rig.clips.size() == 1);
  REQUIRE(rig.clips[0].name == "wiggle");
  REQUIRE(rig.clips[0].channels == rig.targetNames);
  REQUIRE(rig.clips[0].values(0, 1) == 0.25f);
  REQUIRE(rig.clips[0].values(1, 0) == 1.0f);

  SECTION("a sparse index past the accessor's count is rejected") {
    tinygltf::Model bad = m;
    std::uint32_t nine = 9;
    std::memcpy(bad.buffers[0].data.data() + bad.bufferViews[static_cast<size_t>(sIdx1)].byteOffset, &nine, 4);
    REQUIRE_THROWS_WITH(core::loadGltfFromMemory(modelBytes(bad), false, "sparse.gltf"),
                        Catch::Contains("sparse.gltf: accessor 3 (target 1 POSITION): sparse index 9 at entry 0 "
                                        "out of range [0, 4)"));
  }
}

TEST_CASE("gltf_io: primitives sharing their accessors merge into one vertex block", "[core]") {
  // Export a rig, then add a second primitive with the same attribute, target and index accessors (as FacePlay
  // writes one primitive per material): the vertices are read once, the triangles of both primitives kept.
  core::Rig rig = test::makeIoTestRig();
  rig.jaw = core::JawRig();
  rig.clips.clear();
  rig.identity = core::IdentityBasis();
  const auto bytes = core::gltfBytes(rig, false);
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  REQUIRE(loader.LoadASCIIFromString(&m, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                     static_cast<unsigned>(bytes.size()), ""));
  tinygltf::Primitive second = m.meshes[0].primitives[0];
  m.meshes[0].primitives.push_back(second);
  const core::Rig merged = core::loadGltfFromMemory(modelBytes(m), false, "merged.gltf");
  REQUIRE(merged.nVertices() == rig.nVertices());
  REQUIRE(merged.nTriangles() == 2 * rig.nTriangles());
  REQUIRE(merged.targetNames == rig.targetNames);
  REQUIRE(merged.B == rig.B);
  REQUIRE(merged.triangles.topRows(rig.nTriangles()) == rig.triangles);
  REQUIRE(merged.triangles.bottomRows(rig.nTriangles()) == rig.triangles);
  // a primitive with its own copy of the vertices is its own block
  const int pos = m.meshes[0].primitives[1].attributes.at("POSITION");
  m.accessors.push_back(m.accessors[static_cast<size_t>(pos)]);
  m.meshes[0].primitives[1].attributes["POSITION"] = static_cast<int>(m.accessors.size()) - 1;
  const core::Rig twice = core::loadGltfFromMemory(modelBytes(m), false, "twice.gltf");
  REQUIRE(twice.nVertices() == 2 * rig.nVertices());
  REQUIRE(twice.B.bottomRows(3 * rig.nVertices()) == rig.B);
  REQUIRE(twice.triangles.bottomRows(rig.nTriangles()) == (rig.triangles.array() + rig.nVertices()).matrix());
}

TEST_CASE("gltf_io: a clip file holds the clips alone, names the rig, and loadGltf refuses it", "[core]") {
  const core::Rig rig = test::makeIoTestRig();
  const std::string dir = test::tmpDir("gltf_io_clip_file");
  for (const char* ext : {".glb", ".gltf"}) {
    CAPTURE(ext);
    const std::string path = dir + "/take" + ext;
    core::saveGltfClips(rig, {rig.clips[0], rig.clips[2]}, path);
    REQUIRE(core::isGltfClipFile(path));
    const std::vector<core::Clip> clips = core::loadGltfClips(path);
    requireSameClips({rig.clips[0], rig.clips[2]}, clips);
    REQUIRE_THROWS_WITH(core::loadGltf(path), Catch::Contains("a clip file for rig \"io-test\""));
    // the rig's own file is no clip file, and the clip file is smaller than the rig
    core::saveRig(rig, dir + "/rig" + ext);
    REQUIRE_FALSE(core::isGltfClipFile(dir + "/rig" + ext));
    REQUIRE(core::readFileBytes(path).size() < core::readFileBytes(dir + "/rig" + ext).size());
  }
  // the node and mesh carry the rig's name, so a glTF tool binds the animation by name
  const nlohmann::json j = nlohmann::json::parse(core::readFileText(dir + "/take.gltf"));
  REQUIRE(j["nodes"][0]["name"] == "io-test");
  core::Clip empty = rig.clips[0];
  empty.times.clear();
  empty.values.resize(0, empty.nChannels());
  REQUIRE_THROWS_WITH(core::saveGltfClips(rig, {empty}, dir + "/empty.glb"), Catch::Contains("expected keys, got none"));
  REQUIRE_THROWS_WITH(core::saveGltfClips(rig, {rig.clips[0]}, dir + "/take.obj"), Catch::Contains("expected a .glb or .gltf"));
  REQUIRE_THROWS_AS(core::isGltfClipFile(dir + "/none.glb"), FileError);
}

TEST_CASE("gltf_io: isGltfClipFile reads as the loader does: no FIFO waited on, the JSON depth guard first", "[core]") {
  const std::string dir = test::tmpDir("gltf_io_clip_file_checks");
  // a FIFO named as a clip file: refused as no regular file at once (before, an ifstream waited for a writer)
  for (const char* name : {"/pipe.glb", "/pipe.gltf"}) {
    REQUIRE(::mkfifo((dir + name).c_str(), 0600) == 0);
    REQUIRE_THROWS_WITH(core::isGltfClipFile(dir + name), dir + name + ": expected a file, got a FIFO");
  }
  // nesting deeper than the guard's 64 levels: refused with its position, not parsed recursively
  core::writeFileAtomic(dir + "/deep.gltf", R"({"extras": )" + std::string(100000, '[') + "}");
  REQUIRE_THROWS_WITH(core::isGltfClipFile(dir + "/deep.gltf"),
                      Catch::Contains("deep.gltf: JSON: line 1, column 75: JSON nested deeper than 64 levels"));
  // a GLB whose chunks run past its end, or whose first chunk is not JSON, is refused naming the problem
  core::writeFileAtomic(dir + "/short.glb", std::string("glTF\x02\0\0\0\x40\0\0\0", 12));
  REQUIRE_THROWS_WITH(core::isGltfClipFile(dir + "/short.glb"), Catch::Contains("truncated GLB: header declares 64"));
  core::writeFileAtomic(dir + "/bin.glb", std::string("glTF\x02\0\0\0\x18\0\0\0\x04\0\0\0BIN\0xxxx", 24));
  REQUIRE_THROWS_WITH(core::isGltfClipFile(dir + "/bin.glb"), Catch::Contains("bin.glb: not a GLB file: expected a JSON chunk"));
}

TEST_CASE("gltf_io: tinygltf's code comes from libtinygltf, not from the copy libdraco bundles", "[core]") {
  // libdraco (Debian 12) exports an older tinygltf whose TinyGLTF has another layout; if it came first in the load
  // order, TinyGLTF::SetFsCallbacks would write over the loader's strings (seen as a bad free under ASan).
  void* sym = dlsym(RTLD_DEFAULT, "_ZN8tinygltf8TinyGLTF14SetFsCallbacksENS_11FsCallbacksE");
  REQUIRE(sym != nullptr);
  Dl_info info{};
  REQUIRE(dladdr(sym, &info) != 0);
  REQUIRE(info.dli_fname != nullptr);
  INFO("tinygltf::TinyGLTF::SetFsCallbacks resolves into " << info.dli_fname);
  REQUIRE(std::string(info.dli_fname).find("tinygltf") != std::string::npos);
}
