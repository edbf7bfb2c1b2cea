// gltf_write.cpp — Rig → glTF 2.0 (gltfBytes, saveGltf) through tinygltf (layout rules: gltf_io.h,
// docs/rig-format.md).
//
// Index: [SECTION] buffer builder · [SECTION] model parts (geometry, jaw skin, identity, clips) · public API
// The order in which parts append bufferViews and accessors is the file layout: changing it changes the bytes.
#include <tiny_gltf.h>

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/clip_binding.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_extras.h"
#include "core/gltf_io.h"
#include "core/text.h"

namespace fplay::core {
namespace {

using nlohmann::json;

// =============================================================================================================
// [SECTION] buffer builder
// =============================================================================================================

struct Builder {
  tinygltf::Model m;
  std::vector<unsigned char> buf;

  int addView(const void* data, size_t bytes, int target) {
    while (buf.size() % 4 != 0) buf.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = buf.size();
    bv.byteLength = bytes;
    bv.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    m.bufferViews.push_back(bv);
    return static_cast<int>(m.bufferViews.size()) - 1;
  }

  /// FLOAT accessor of `count` elements of `nc` components; withMinMax computes per-component min/max.
  int addFloats(const float* data, size_t count, int type, int target, bool withMinMax, const std::string& name = "") {
    const int nc = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type));
    tinygltf::Accessor a;
    a.bufferView = addView(data, count * static_cast<size_t>(nc) * sizeof(float), target);
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = count;
    a.type = type;
    a.name = name;
    if (withMinMax && count > 0) {
      a.minValues.assign(static_cast<size_t>(nc), std::numeric_limits<double>::infinity());
      a.maxValues.assign(static_cast<size_t>(nc), -std::numeric_limits<double>::infinity());
      for (size_t e = 0; e < count; ++e)
        for (int c = 0; c < nc; ++c) {
          const double v = data[e * static_cast<size_t>(nc) + static_cast<size_t>(c)];
          a.minValues[static_cast<size_t>(c)] = std::min(a.minValues[static_cast<size_t>(c)], v);
          a.maxValues[static_cast<size_t>(c)] = std::max(a.maxValues[static_cast<size_t>(c)], v);
        }
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size()) - 1;
  }

  /// VEC3 float morph-target deltas (V elements, xyz interleaved) as a sparse accessor with no base bufferView:
  /// the vertices whose delta is not exactly (0, 0, 0), indices UNSIGNED_SHORT when V <= 65536 else UNSIGNED_INT,
  /// values VEC3 float (lossless). No such vertex: no bufferView and no sparse part (all zeros). min/max cover all
  /// V elements (the zeros included), as the glTF spec requires.
  int addSparseVec3(const float* data, size_t V, const std::string& name) {
    std::vector<std::uint32_t> idx;
    std::vector<float> val;
    for (size_t v = 0; v < V; ++v) {
      const float* d = data + 3 * v;
      if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) continue;
      idx.push_back(static_cast<std::uint32_t>(v));
      val.insert(val.end(), d, d + 3);
    }
    tinygltf::Accessor a;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = V;
    a.type = TINYGLTF_TYPE_VEC3;
    a.name = name;
    a.minValues.assign(3, idx.size() < V ? 0.0 : std::numeric_limits<double>::infinity());
    a.maxValues.assign(3, idx.size() < V ? 0.0 : -std::numeric_limits<double>::infinity());
    for (size_t e = 0; e < idx.size(); ++e)
      for (size_t c = 0; c < 3; ++c) {
        a.minValues[c] = std::min(a.minValues[c], static_cast<double>(val[3 * e + c]));
        a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(val[3 * e + c]));
      }
    if (!idx.empty()) {
      a.sparse.isSparse = true;
      a.sparse.count = static_cast<int>(idx.size());
      a.sparse.indices.byteOffset = 0;  // tinygltf leaves these uninitialized
      a.sparse.values.byteOffset = 0;
      if (V <= 65536) {
        const std::vector<std::uint16_t> i16(idx.begin(), idx.end());
        a.sparse.indices.bufferView = addView(i16.data(), i16.size() * 2, 0);
        a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      } else {
        a.sparse.indices.bufferView = addView(idx.data(), idx.size() * 4, 0);
        a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      }
      a.sparse.values.bufferView = addView(val.data(), val.size() * 4, 0);
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size()) - 1;
  }
};

// =============================================================================================================
// [SECTION] model parts
// =============================================================================================================

json rulesJson(const RigRules& rules) {
  json targets = json::array();
  for (const auto& r : rules.targets) {
    json t = {{"kind", enumName(kTargetKindNames, r.kind)}};
    if (r.kind != TargetKind::Corrective) t["control"] = r.control;
    if (r.kind == TargetKind::InBetween) t["w0"] = r.w0;
    if (r.kind == TargetKind::Corrective) t["drivers"] = r.drivers;
    targets.push_back(t);
  }
  return targets;
}

/// POSITION (min/max), TEXCOORD_0, COLOR_0, indices and one POSITION morph target per column of B (dense, or
/// sparse with options.sparseTargets).
void addGeometry(Builder& b, const Rig& rig, const GltfWriteOptions& options, tinygltf::Primitive& prim) {
  const size_t V = static_cast<size_t>(rig.nVertices());
  {
    std::vector<float> pos(V * 3);
    for (size_t v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c) pos[3 * v + static_cast<size_t>(c)] = rig.n(static_cast<Eigen::Index>(v), c);
    prim.attributes["POSITION"] =
        b.addFloats(pos.data(), V, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true, "POSITION");
  }
  if (rig.uv.rows() == static_cast<Eigen::Index>(V) && V > 0) {
    std::vector<float> uv(V * 2);
    for (size_t v = 0; v < V; ++v)
      for (int c = 0; c < 2; ++c) uv[2 * v + static_cast<size_t>(c)] = rig.uv(static_cast<Eigen::Index>(v), c);
    prim.attributes["TEXCOORD_0"] =
        b.addFloats(uv.data(), V, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, false, "TEXCOORD_0");
  }
  if (rig.colors.rows() == static_cast<Eigen::Index>(V) && V > 0)
    prim.attributes["COLOR_0"] =
        b.addFloats(rig.colors.data(), V, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false, "COLOR_0");
  {
    std::vector<std::uint32_t> idx(static_cast<size_t>(rig.nTriangles()) * 3);
    for (Eigen::Index t = 0; t < rig.triangles.rows(); ++t)
      for (int c = 0; c < 3; ++c) idx[static_cast<size_t>(3 * t + c)] = static_cast<std::uint32_t>(rig.triangles(t, c));
    tinygltf::Accessor a;
    a.bufferView = b.addView(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = idx.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    a.name = "indices";
    b.m.accessors.push_back(a);
    prim.indices = static_cast<int>(b.m.accessors.size()) - 1;
  }
  for (int j = 0; j < rig.nTargets(); ++j) {
    const std::string& name = rig.targetNames[static_cast<size_t>(j)];
    prim.targets.push_back(
        {{"POSITION", options.sparseTargets
                          ? b.addSparseVec3(rig.B.col(j).data(), V, name)
                          : b.addFloats(rig.B.col(j).data(), V, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER,
                                        true, name)}});
  }
}

/// extras.fplay.jaw: the hinge parameters, the controls by name, the fit residuals, and the joint node (2).
json jawJson(const Rig& rig) {
  const JawRig& jaw = rig.jaw;
  auto ctlName = [&](int c) -> json {
    return c >= 0 ? json(rig.rules.controls[static_cast<size_t>(c)]) : json(nullptr);
  };
  auto v3 = [](const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); };
  return {{"joint", 2},
          {"pivot", v3(jaw.pivot)},
          {"openAxis", v3(jaw.openAxis)},
          {"sideAxis", v3(jaw.sideAxis)},
          {"forwardDir", v3(jaw.forwardDir)},
          {"openAngle", jaw.openAngle},
          {"sideAngle", jaw.sideAngle},
          {"forwardDistance", jaw.forwardDistance},
          {"openControl", ctlName(jaw.openControl)},
          {"leftControl", ctlName(jaw.leftControl)},
          {"rightControl", ctlName(jaw.rightControl)},
          {"forwardControl", ctlName(jaw.forwardControl)},
          {"fitRmsError", jaw.fitRmsError},
          {"fitMaxError", jaw.fitMaxError}};
}

/// The jaw as a two-joint skin (jaw_root, jaw at the pivot; s_v on joint 1, 1 - s_v on joint 0): JOINTS_0,
/// WEIGHTS_0, the inverse bind matrices, nodes 1 and 2 and skin 0 on the mesh node.
void addJawSkin(Builder& b, const Rig& rig, tinygltf::Primitive& prim, tinygltf::Scene& scene) {
  const JawRig& jaw = rig.jaw;
  const size_t V = static_cast<size_t>(rig.nVertices());
  std::vector<unsigned char> joints(V * 4, 0);
  std::vector<float> weights(V * 4, 0.0f);
  for (size_t v = 0; v < V; ++v) {
    const float s = jaw.skinWeights(static_cast<Eigen::Index>(v));
    joints[4 * v + 1] = 1;
    weights[4 * v + 0] = 1.0f - s;
    weights[4 * v + 1] = s;
  }
  tinygltf::Accessor ja;
  ja.bufferView = b.addView(joints.data(), joints.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
  ja.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  ja.count = V;
  ja.type = TINYGLTF_TYPE_VEC4;
  ja.name = "JOINTS_0";
  b.m.accessors.push_back(ja);
  prim.attributes["JOINTS_0"] = static_cast<int>(b.m.accessors.size()) - 1;
  prim.attributes["WEIGHTS_0"] =
      b.addFloats(weights.data(), V, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false, "WEIGHTS_0");
  // Inverse bind matrices (column-major): identity for jaw_root, Translate(-pivot) for the jaw.
  // clang-format off
  const float ibm[32] = {1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1,
                         1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  -jaw.pivot.x(), -jaw.pivot.y(), -jaw.pivot.z(), 1};
  // clang-format on
  tinygltf::Node root, jn;
  root.name = "jaw_root";
  root.children = {2};
  jn.name = "jaw";
  jn.translation = {jaw.pivot.x(), jaw.pivot.y(), jaw.pivot.z()};
  b.m.nodes.push_back(root);
  b.m.nodes.push_back(jn);
  scene.nodes.push_back(1);
  tinygltf::Skin sk;
  sk.name = "jaw";
  sk.joints = {1, 2};
  sk.skeleton = 1;
  sk.inverseBindMatrices = b.addFloats(ibm, 2, TINYGLTF_TYPE_MAT4, 0, false, "inverseBindMatrices");
  b.m.skins.push_back(sk);
  b.m.nodes[0].skin = 0;
}

/// One plain VEC3 accessor per identity mode. Returns extras.fplay.identity.
json addIdentity(Builder& b, const Rig& rig) {
  const size_t V = static_cast<size_t>(rig.nVertices());
  json accs = json::array();
  for (int k = 0; k < rig.identity.nModes(); ++k)
    accs.push_back(b.addFloats(rig.identity.I.col(k).data(), V, TINYGLTF_TYPE_VEC3, 0, false,
                               "identity " + rig.identity.names[static_cast<size_t>(k)]));
  return {{"names", rig.identity.names}, {"accessors", accs}};
}

/// One animation per clip with keys, targeting the mesh node's weights: sampler output = w = f(x) for all T
/// targets at each key (CUBICSPLINE tangents: exact for primaries, J_f · tangent by central differences for the
/// others). x comes from the clip's control clip (clip_binding.h). Returns extras.fplay.clips (empty: no clips).
json addClips(Builder& b, const Rig& rig) {
  const int T = rig.nTargets();
  json clipsJson = json::array();
  for (const Clip& clip : rig.clips) {
    if (clip.nKeys() == 0) continue;
    const Clip ctl = toControlClip(clip, bindClip(clip, rig.rules), rig.rules);
    const std::vector<int> control = controlIndices(ctl.channels, rig.rules, "saveGltf: clip " + quoted(clip.name));
    const bool cubic = ctl.interpolation == Interpolation::CubicSpline;
    const size_t K = static_cast<size_t>(ctl.nKeys()), Ts = static_cast<size_t>(T);
    std::vector<float> times(K), out(K * Ts * (cubic ? 3 : 1));
    Eigen::VectorXf x(rig.nControls()), w;
    auto controlsAt = [&](const Eigen::MatrixXf& vals, Eigen::Index k) {
      x.setZero();
      for (size_t c = 0; c < control.size(); ++c) x(control[c]) = vals(k, static_cast<Eigen::Index>(c));
      return x;
    };
    auto tangentWeights = [&](const Eigen::VectorXf& xk, const Eigen::VectorXf& tx, float* dst) {
      const float h = 1e-3f;
      const Eigen::VectorXf wp = activate(rig.rules, xk + h * tx), wm = activate(rig.rules, xk - h * tx);
      for (int j = 0; j < T; ++j) {
        const auto& r = rig.rules.targets[static_cast<size_t>(j)];
        dst[j] = r.kind == TargetKind::Primary ? tx(r.control) : (wp(j) - wm(j)) / (2 * h);
      }
    };
    for (size_t k = 0; k < K; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      times[k] = static_cast<float>(ctl.times[k]);
      const Eigen::VectorXf xk = controlsAt(ctl.values, kk);
      activate(rig.rules, xk, w);
      float* dst = out.data() + (cubic ? (3 * k + 1) : k) * Ts;
      for (int j = 0; j < T; ++j) dst[j] = w(j);
      if (cubic) {
        const Eigen::VectorXf ti = controlsAt(ctl.inTangents, kk);
        tangentWeights(xk, ti, out.data() + 3 * k * Ts);
        const Eigen::VectorXf to = controlsAt(ctl.outTangents, kk);
        tangentWeights(xk, to, out.data() + (3 * k + 2) * Ts);
      }
    }
    tinygltf::AnimationSampler smp;
    smp.input = b.addFloats(times.data(), K, TINYGLTF_TYPE_SCALAR, 0, true, clip.name + " times");
    smp.output = b.addFloats(out.data(), out.size(), TINYGLTF_TYPE_SCALAR, 0, false, clip.name + " weights");
    smp.interpolation = enumName(kInterpolationNames, ctl.interpolation);
    tinygltf::AnimationChannel ch;
    ch.sampler = 0;
    ch.target_node = 0;
    ch.target_path = "weights";
    tinygltf::Animation anim;
    anim.name = clip.name;
    anim.samplers.push_back(smp);
    anim.channels.push_back(ch);
    b.m.animations.push_back(anim);
    clipsJson.push_back(
        {{"animation", static_cast<int>(b.m.animations.size()) - 1}, {"name", clip.name}, {"channels", ctl.channels}});
  }
  return clipsJson;
}

tinygltf::Model buildModel(const Rig& rig, const GltfWriteOptions& options) {
  rig.validate("saveGltf: rig " + quoted(rig.name));
  Builder b;
  b.m.asset.version = "2.0";
  b.m.asset.generator = "FacePlay facepack";
  json fx = {{"version", kRigSchemaVersion}, {"name", rig.name}, {"synthetic", rig.synthetic}};
  fx["controls"] = rig.rules.controls;
  fx["targets"] = rulesJson(rig.rules);

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  addGeometry(b, rig, options, prim);
  tinygltf::Node meshNode;
  meshNode.name = rig.name.empty() ? "face" : rig.name;
  meshNode.mesh = 0;
  b.m.nodes.push_back(meshNode);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  if (rig.jaw.present) {
    addJawSkin(b, rig, prim, scene);
    fx["jaw"] = jawJson(rig);
  }

  tinygltf::Mesh mesh;
  mesh.name = rig.name;
  mesh.primitives.push_back(prim);
  mesh.weights.assign(static_cast<size_t>(rig.nTargets()), 0.0);
  if (rig.nTargets() > 0) mesh.extras = toValue(json{{"targetNames", rig.targetNames}});
  b.m.meshes.push_back(mesh);
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;

  if (rig.identity.nModes() > 0) fx["identity"] = addIdentity(b, rig);
  const json clips = addClips(b, rig);
  if (!clips.empty()) fx["clips"] = clips;

  while (b.buf.size() % 4 != 0) b.buf.push_back(0);
  tinygltf::Buffer buffer;
  buffer.data = std::move(b.buf);
  b.m.buffers.push_back(std::move(buffer));
  b.m.extras = toValue(json{{"fplay", fx}});
  return std::move(b.m);
}

}  // namespace

// =============================================================================================================
// public API
// =============================================================================================================

std::vector<std::uint8_t> gltfBytes(const Rig& rig, bool binary, const GltfWriteOptions& options) {
  const tinygltf::Model model = buildModel(rig, options);
  tinygltf::TinyGLTF writer;
  std::ostringstream os(std::ios::binary);
  if (!writer.WriteGltfSceneToStream(&model, os, false, binary))
    throw FileError("saveGltf: tinygltf failed to serialize rig " + quoted(rig.name));
  const std::string s = os.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

void saveGltf(const Rig& rig, const std::string& path, const GltfWriteOptions& options) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  writeFileAtomic(path, gltfBytes(rig, ext == ".glb", options));
}

}  // namespace fplay::core
