// gltf_corpus.h — small glTF files as other tools write them, made by the tests (no file is checked in):
// GltfFile assembles JSON + one binary buffer into GLB or .gltf bytes with whatever accessors, extensions and
// nodes a case needs (quantized, meshopt, Draco, multi-mesh, node-transformed, skinned), and makeSkinnedTestRig is
// a rig with a skeleton and a skeletal clip for FacePlay's own writer. Shared by tests/core and tests/cli.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/rig.h"
#include "io_test_rig.h"

namespace fplay::test {

/// A rotation about +x by `angle` radians as a 4 x 4 matrix.
inline Eigen::Matrix4f rotationX(float angle) {
  Eigen::Affine3f A(Eigen::AngleAxisf(angle, Eigen::Vector3f::UnitX()));
  return A.matrix();
}

/// glTF JSON + one binary buffer (buffer 0).
struct GltfFile {
  nlohmann::json j = {{"asset", {{"version", "2.0"}, {"generator", "fplay tests"}}}};
  std::vector<std::uint8_t> bin;

  /// Appends bytes (aligned to 4) as a new bufferView of buffer 0; returns its index.
  int view(const void* data, std::size_t bytes, int stride = 0) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    nlohmann::json bv = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (stride > 0) bv["byteStride"] = stride;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    j["bufferViews"].push_back(bv);
    return static_cast<int>(j["bufferViews"].size()) - 1;
  }

  /// An accessor over view (-1: none) of `count` elements; returns its index.
  int accessor(int view, int componentType, std::size_t count, const char* type, bool normalized = false) {
    nlohmann::json a = {{"componentType", componentType}, {"count", count}, {"type", type}};
    if (view >= 0) a["bufferView"] = view;
    if (normalized) a["normalized"] = true;
    j["accessors"].push_back(a);
    return static_cast<int>(j["accessors"].size()) - 1;
  }

  /// A view + accessor of typed values (count elements of the type's component count).
  template <class T>
  int data(const std::vector<T>& v, int componentType, const char* type, bool normalized = false) {
    const std::size_t nc = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC2" ? 2
                           : std::string(type) == "VEC3" ? 3 : std::string(type) == "VEC4" ? 4 : 16;
    const int stride = std::string(type) != "SCALAR" && sizeof(T) * nc % 4 != 0 ? 4 * ((sizeof(T) * nc + 3) / 4) : 0;
    if (stride == 0) return accessor(view(v.data(), v.size() * sizeof(T)), componentType, v.size() / nc, type, normalized);
    // pad every element to a multiple of 4 bytes (glTF's rule for vertex attributes)
    std::vector<std::uint8_t> padded((v.size() / nc) * static_cast<std::size_t>(stride), 0);
    for (std::size_t e = 0; e < v.size() / nc; ++e)
      std::memcpy(padded.data() + e * static_cast<std::size_t>(stride), v.data() + e * nc, sizeof(T) * nc);
    return accessor(view(padded.data(), padded.size(), stride), componentType, v.size() / nc, type, normalized);
  }
  int floats(const std::vector<float>& v, const char* type) { return data(v, 5126, type); }
  /// Float VEC3 with min / max (POSITION requires them).
  int positions(const std::vector<float>& v) {
    const int a = floats(v, "VEC3");
    nlohmann::json mn = nlohmann::json::array(), mx = nlohmann::json::array();
    for (int c = 0; c < 3; ++c) {
      float lo = v[static_cast<std::size_t>(c)], hi = lo;
      for (std::size_t e = static_cast<std::size_t>(c); e < v.size(); e += 3) lo = std::min(lo, v[e]), hi = std::max(hi, v[e]);
      mn.push_back(lo), mx.push_back(hi);
    }
    j["accessors"][static_cast<std::size_t>(a)]["min"] = mn;
    j["accessors"][static_cast<std::size_t>(a)]["max"] = mx;
    return a;
  }
  int indices(const std::vector<std::uint32_t>& v) { return data(v, 5125, "SCALAR"); }

  /// Adds a mesh with one primitive per entry of prims ({"attributes": ..., "indices": ..., "targets": ...}).
  int mesh(const std::string& name, const nlohmann::json& prims, const std::vector<std::string>& targetNames = {}) {
    nlohmann::json m = {{"name", name}, {"primitives", prims}};
    if (!targetNames.empty()) m["extras"] = {{"targetNames", targetNames}};
    j["meshes"].push_back(m);
    return static_cast<int>(j["meshes"].size()) - 1;
  }
  int node(const nlohmann::json& n) {
    j["nodes"].push_back(n);
    return static_cast<int>(j["nodes"].size()) - 1;
  }
  /// One scene of the given root nodes.
  void scene(const std::vector<int>& roots) {
    j["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
    j["scene"] = 0;
  }
  void require(const std::string& ext) {
    j["extensionsUsed"].push_back(ext);
    j["extensionsRequired"].push_back(ext);
  }

  std::vector<std::uint8_t> glb() const {
    nlohmann::json jj = j;
    std::vector<std::uint8_t> b = bin;
    while (b.size() % 4 != 0) b.push_back(0);
    if (!jj.contains("buffers")) jj["buffers"] = nlohmann::json::array();
    if (!b.empty()) jj["buffers"].insert(jj["buffers"].begin(), nlohmann::json{{"byteLength", b.size()}});
    std::string text = jj.dump();
    while (text.size() % 4 != 0) text.push_back(' ');
    std::vector<std::uint8_t> out;
    auto u32 = [&](std::uint32_t v) {
      const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
      out.insert(out.end(), p, p + 4);
    };
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + (b.empty() ? 0 : 8 + b.size())));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    if (!b.empty()) {
      u32(static_cast<std::uint32_t>(b.size()));
      u32(0x004E4942u);
      out.insert(out.end(), b.begin(), b.end());
    }
    return out;
  }

  /// .gltf text with buffer 0 as a base64 data URI.
  std::vector<std::uint8_t> text() const {
    static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string b64;
    for (std::size_t i = 0; i < bin.size(); i += 3) {
      const std::uint32_t n = (static_cast<std::uint32_t>(bin[i]) << 16) |
                              (i + 1 < bin.size() ? static_cast<std::uint32_t>(bin[i + 1]) << 8 : 0u) |
                              (i + 2 < bin.size() ? static_cast<std::uint32_t>(bin[i + 2]) : 0u);
      b64 += tbl[(n >> 18) & 63];
      b64 += tbl[(n >> 12) & 63];
      b64 += i + 1 < bin.size() ? tbl[(n >> 6) & 63] : '=';
      b64 += i + 2 < bin.size() ? tbl[n & 63] : '=';
    }
    nlohmann::json jj = j;
    if (!jj.contains("buffers")) jj["buffers"] = nlohmann::json::array();
    if (!bin.empty())
      jj["buffers"].insert(jj["buffers"].begin(),
                           nlohmann::json{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + b64}});
    const std::string s = jj.dump();
    return std::vector<std::uint8_t>(s.begin(), s.end());
  }
};

/// A 3 x 2 grid quad strip: 6 vertices, 4 triangles, in the z = 0 plane.
inline std::vector<float> gridPositions() { return {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0}; }
inline std::vector<std::uint32_t> gridIndices() { return {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4}; }

/// The io test rig without its jaw, with a skeleton: a non-joint root "Armature" (rotated 0.5 rad about +z), joints
/// "neck" (at y = 0.5) and its child "head" (at y = 0.75 above the neck); vertices with y < 0.5 follow the neck,
/// the others blend into the head. The inverse bind matrices are the inverses of the joints' rest world matrices,
/// so the rest pose is the neutral. One skeletal clip "turn": head rotation LINEAR over 3 keys (about +y, 0 → 0.6 →
/// 0 rad), neck translation STEP.
inline core::Rig makeSkinnedTestRig() {
  core::Rig rig = makeIoTestRig();
  rig.jaw = core::JawRig();
  rig.identity = core::IdentityBasis();
  core::Skin& s = rig.skin;
  s.name = "body";
  core::SkinNode armature{"Armature", -1, {}}, neck{"neck", 0, {}}, head{"head", 1, {}};
  armature.rest.r = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ()));
  neck.rest.t = Eigen::Vector3f(0, 0.5f, 0);
  head.rest.t = Eigen::Vector3f(0, 0.75f, 0);
  s.nodes = {armature, neck, head};
  s.joints = {1, 2};
  const Eigen::Matrix4f G0 = armature.rest.matrix(), G1 = G0 * neck.rest.matrix(), G2 = G1 * head.rest.matrix();
  s.inverseBind = {G1.inverse(), G2.inverse()};
  const int V = rig.nVertices();
  s.vertexJoints = core::JointIndices::Zero(V, 4);
  s.vertexWeights = core::JointWeights::Zero(V, 4);
  for (int v = 0; v < V; ++v) {
    const float y = rig.n(v, 1);
    const float h = std::clamp((y - 0.5f) / 0.5f, 0.0f, 1.0f);
    s.vertexJoints.row(v) << 0, 1, 0, 0;
    s.vertexWeights.row(v) << 1.0f - h, h, 0, 0;
  }
  core::SkeletalClip clip;
  clip.name = "turn";
  core::NodeTrack rot;
  rot.node = 2;
  rot.path = core::NodePath::Rotation;
  rot.keys.channels = {"x", "y", "z", "w"};
  rot.keys.times = {0.0, 0.5, 1.0};
  rot.keys.values.resize(3, 4);
  const float angles[3] = {0.0f, 0.6f, 0.0f};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Quaternionf q(Eigen::AngleAxisf(angles[k], Eigen::Vector3f::UnitY()));
    rot.keys.values.row(k) << q.x(), q.y(), q.z(), q.w();
  }
  core::NodeTrack tr;
  tr.node = 1;
  tr.path = core::NodePath::Translation;
  tr.keys.channels = {"x", "y", "z"};
  tr.keys.interpolation = core::Interpolation::Step;
  tr.keys.times = {0.0, 0.75};
  tr.keys.values.resize(2, 3);
  tr.keys.values << 0, 0.5f, 0, 0.25f, 0.5f, 0;
  clip.tracks = {rot, tr};
  rig.skeletalClips = {clip};
  return rig;
}

}  // namespace fplay::test
