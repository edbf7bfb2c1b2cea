// gltf_write.cpp — Rig → glTF 2.0 (gltfBytes, saveGltf) through tinygltf (layout rules: gltf_io.h,
// docs/rig-format.md).
//
// Index: [SECTION] buffer builder · [SECTION] model parts (geometry, jaw skin, identity, clips) · public API
// The order in which parts append bufferViews and accessors is the file layout: changing it changes the bytes.
#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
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

/// The mesh node's transform as TRS (meshTransform decomposed), or false when the geometry is written in world
/// space: an identity transform, a rig with a jaw or skin (a skinned mesh's node transform is ignored by glTF), or
/// a matrix that is not T · R · S (shear).
bool meshNodePose(const Rig& rig, NodePose& pose) {
  const Eigen::Matrix4f& M = rig.meshTransform;
  if (M == Eigen::Matrix4f::Identity() || rig.jaw.present || rig.skin.present()) return false;
  bool exact = false;
  const NodePose p = decomposeTrs(M.cast<double>(), &exact);
  if (!exact) return false;
  pose = p;
  return true;
}

/// The triangle ranges written as primitives: the surface's non-empty material ranges, or all triangles as one.
std::vector<MaterialRange> primitiveRanges(const Rig& rig) {
  std::vector<MaterialRange> out;
  for (const MaterialRange& r : rig.surface.ranges)
    if (r.nTriangles > 0) out.push_back(r);
  if (out.empty()) out.push_back({0, rig.nTriangles(), rig.surface.empty() ? -1 : 0});
  return out;
}

/// POSITION (min/max), TEXCOORD_0, COLOR_0, indices (one accessor per primitive range, returned; prim gets the
/// first) and one POSITION morph target per column of B (dense, or sparse with options.sparseTargets); with a
/// mesh node pose G, positions G⁻¹ n and deltas L⁻¹ d (L = G's linear part), so the file's world geometry is the
/// rig's.
std::vector<int> addGeometry(Builder& b, const Rig& rig, const GltfWriteOptions& options, tinygltf::Primitive& prim,
                             const NodePose* nodePose, const std::vector<MaterialRange>& ranges) {
  const size_t V = static_cast<size_t>(rig.nVertices());
  Eigen::Matrix4d Ginv = Eigen::Matrix4d::Identity();
  if (nodePose) Ginv = nodePose->matrix().cast<double>().inverse();
  const Eigen::Matrix3d Linv = Ginv.topLeftCorner<3, 3>();
  {
    std::vector<float> pos(V * 3);
    for (size_t v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c) pos[3 * v + static_cast<size_t>(c)] = rig.n(static_cast<Eigen::Index>(v), c);
    if (nodePose)
      for (size_t v = 0; v < V; ++v) {
        const Eigen::Vector4d q = Ginv * Eigen::Vector4d(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0);
        for (int c = 0; c < 3; ++c) pos[3 * v + static_cast<size_t>(c)] = static_cast<float>(q(c));
      }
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
  std::vector<int> indexAccessors;
  for (const MaterialRange& r : ranges) {
    std::vector<std::uint32_t> idx(static_cast<size_t>(r.nTriangles) * 3);
    for (Eigen::Index t = 0; t < r.nTriangles; ++t)
      for (int c = 0; c < 3; ++c)
        idx[static_cast<size_t>(3 * t + c)] = static_cast<std::uint32_t>(rig.triangles(r.firstTriangle + t, c));
    tinygltf::Accessor a;
    a.bufferView = b.addView(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = idx.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    a.name = "indices";
    b.m.accessors.push_back(a);
    indexAccessors.push_back(static_cast<int>(b.m.accessors.size()) - 1);
  }
  prim.indices = indexAccessors.front();
  std::vector<float> d;
  for (int j = 0; j < rig.nTargets(); ++j) {
    const std::string& name = rig.targetNames[static_cast<size_t>(j)];
    const float* col = rig.B.col(j).data();
    if (nodePose) {
      d.assign(col, col + 3 * V);
      for (size_t v = 0; v < V; ++v) {
        const Eigen::Vector3d q = Linv * Eigen::Vector3d(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
        for (int c = 0; c < 3; ++c) d[3 * v + static_cast<size_t>(c)] = static_cast<float>(q(c));
      }
      col = d.data();
    }
    prim.targets.push_back(
        {{"POSITION", options.sparseTargets
                          ? b.addSparseVec3(col, V, name)
                          : b.addFloats(col, V, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true, name)}});
  }
  return indexAccessors;
}

/// The surface's materials, with their base colour textures: each texture's image embedded in the buffer as it
/// was read (a bufferView with its mimeType), its sampler, the texture.
void addSurface(Builder& b, const Rig& rig) {
  for (const Texture& t : rig.surface.textures) {
    tinygltf::Image im;
    im.name = t.name;
    im.mimeType = t.mimeType;
    im.bufferView = b.addView(t.encoded.data(), t.encoded.size(), 0);
    b.m.images.push_back(im);
    tinygltf::Sampler sm;
    sm.wrapS = t.wrapS;
    sm.wrapT = t.wrapT;
    sm.magFilter = t.magFilter;
    sm.minFilter = t.minFilter;
    b.m.samplers.push_back(sm);
    tinygltf::Texture tex;
    tex.name = t.name;
    tex.source = static_cast<int>(b.m.images.size()) - 1;
    tex.sampler = static_cast<int>(b.m.samplers.size()) - 1;
    b.m.textures.push_back(tex);
  }
  for (const Material& m : rig.surface.materials) {
    tinygltf::Material mat;
    mat.name = m.name;
    const Eigen::Vector4f& c = m.baseColor;
    mat.pbrMetallicRoughness.baseColorFactor = {c(0), c(1), c(2), c(3)};
    mat.pbrMetallicRoughness.baseColorTexture.index = m.baseColorTexture;
    mat.alphaMode = m.alphaMode;
    mat.alphaCutoff = m.alphaMode == "MASK" ? m.alphaCutoff : 0.5;
    mat.doubleSided = m.doubleSided;
    b.m.materials.push_back(mat);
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
/// JOINTS_0 (4 joint indices per vertex: unsigned byte, or unsigned short when `wide`) and WEIGHTS_0 (4 floats per
/// vertex) of `prim`, from V x 4 arrays.
void addJointsWeights(Builder& b, tinygltf::Primitive& prim, std::size_t V, const void* joints, bool wide,
                      const std::vector<float>& weights) {
  tinygltf::Accessor ja;
  ja.bufferView = b.addView(joints, V * 4 * (wide ? 2 : 1), TINYGLTF_TARGET_ARRAY_BUFFER);
  ja.componentType = wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  ja.count = V;
  ja.type = TINYGLTF_TYPE_VEC4;
  ja.name = "JOINTS_0";
  b.m.accessors.push_back(ja);
  prim.attributes["JOINTS_0"] = static_cast<int>(b.m.accessors.size()) - 1;
  prim.attributes["WEIGHTS_0"] =
      b.addFloats(weights.data(), V, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false, "WEIGHTS_0");
}

void addJawSkin(Builder& b, const Rig& rig, tinygltf::Primitive& prim, tinygltf::Scene& scene) {
  const JawRig& jaw = rig.jaw;
  const size_t V = static_cast<size_t>(rig.nVertices());
  std::vector<unsigned char> joints(V * 4, 0);
  std::vector<float> weights(V * 4, 0.0f);
  for (size_t v = 0; v < V; ++v) {
    const float s = jaw.skinWeights(static_cast<Eigen::Index>(v));
    joints[4 * v + 1] = s != 0.0f ? 1 : 0;  // a joint used with zero weight must be 0 (glTF-Validator)
    weights[4 * v + 0] = 1.0f - s;
    weights[4 * v + 1] = s;
  }
  addJointsWeights(b, prim, V, joints.data(), false, weights);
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

/// A node's TRS, only the components that differ from the default.
void setNodePose(tinygltf::Node& n, const NodePose& p) {
  if (p.t != Eigen::Vector3f::Zero()) n.translation = {p.t.x(), p.t.y(), p.t.z()};
  if (!p.r.coeffs().isApprox(Eigen::Quaternionf::Identity().coeffs(), 0.0f))
    n.rotation = {p.r.x(), p.r.y(), p.r.z(), p.r.w()};
  if (p.s != Eigen::Vector3f::Ones()) n.scale = {p.s.x(), p.s.y(), p.s.z()};
}

/// The rig's skin (skin.h) as glTF: its nodes after the mesh node (children from the parents, roots in the scene),
/// skin 0 with the inverse bind matrices, JOINTS_0 / WEIGHTS_0 (a joint slot of weight 0 is written as joint 0:
/// glTF-Validator warns otherwise). A vertex the skin leaves unweighted gets weight 1 on an extra "static" joint
/// at the scene root with an identity inverse bind matrix (K = I: the vertex stays put), since glTF requires every
/// vertex of a skinned mesh to be weighted. Returns the glTF node of each skin node.
std::vector<int> addSkin(Builder& b, const Rig& rig, tinygltf::Primitive& prim, tinygltf::Scene& scene) {
  const Skin& sk = rig.skin;
  const size_t V = static_cast<size_t>(rig.nVertices());
  std::vector<int> nodeOf(sk.nodes.size());
  const int first = static_cast<int>(b.m.nodes.size());
  for (size_t i = 0; i < sk.nodes.size(); ++i) {
    nodeOf[i] = first + static_cast<int>(i);
    tinygltf::Node n;
    n.name = sk.nodes[i].name;
    setNodePose(n, sk.nodes[i].rest);
    b.m.nodes.push_back(n);
  }
  std::vector<int> roots;
  for (size_t i = 0; i < sk.nodes.size(); ++i) {
    const int p = sk.nodes[i].parent;
    if (p >= 0)
      b.m.nodes[static_cast<size_t>(nodeOf[static_cast<size_t>(p)])].children.push_back(nodeOf[i]);
    else
      roots.push_back(nodeOf[i]);
  }
  bool unweighted = false;
  for (Eigen::Index v = 0; v < sk.vertexWeights.rows(); ++v) unweighted = unweighted || sk.vertexWeights.row(v).sum() == 0.0f;
  std::vector<int> joints;
  for (const int j : sk.joints) joints.push_back(nodeOf[static_cast<size_t>(j)]);
  std::vector<Eigen::Matrix4f> ibm = sk.inverseBind;
  int staticSlot = -1;
  if (unweighted) {
    tinygltf::Node n;
    n.name = "static";
    b.m.nodes.push_back(n);
    staticSlot = static_cast<int>(joints.size());
    joints.push_back(static_cast<int>(b.m.nodes.size()) - 1);
    roots.push_back(joints.back());
    ibm.push_back(Eigen::Matrix4f::Identity());
  }
  for (const int r : roots) scene.nodes.push_back(r);
  const bool wide = joints.size() > 256;
  std::vector<unsigned char> j8;
  std::vector<std::uint16_t> j16;
  std::vector<float> weights(V * 4, 0.0f);
  (wide ? j16.resize(V * 4) : j8.resize(V * 4));
  for (size_t v = 0; v < V; ++v) {
    const auto vv = static_cast<Eigen::Index>(v);
    const bool none = sk.vertexWeights.row(vv).sum() == 0.0f;
    for (int c = 0; c < 4; ++c) {
      const float w = none ? (c == 0 ? 1.0f : 0.0f) : sk.vertexWeights(vv, c);
      const int j = none ? (c == 0 ? staticSlot : 0) : (w != 0.0f ? sk.vertexJoints(vv, c) : 0);
      weights[4 * v + static_cast<size_t>(c)] = w;
      if (wide)
        j16[4 * v + static_cast<size_t>(c)] = static_cast<std::uint16_t>(j);
      else
        j8[4 * v + static_cast<size_t>(c)] = static_cast<unsigned char>(j);
    }
  }
  addJointsWeights(b, prim, V, wide ? static_cast<const void*>(j16.data()) : j8.data(), wide, weights);
  std::vector<float> ibmData(ibm.size() * 16);
  for (size_t j = 0; j < ibm.size(); ++j)
    std::memcpy(ibmData.data() + 16 * j, ibm[j].data(), 16 * sizeof(float));  // column-major, as glTF
  tinygltf::Skin gs;
  gs.name = sk.name;
  gs.joints = joints;
  if (roots.size() == 1) gs.skeleton = roots[0];
  gs.inverseBindMatrices = b.addFloats(ibmData.data(), ibm.size(), TINYGLTF_TYPE_MAT4, 0, false, "inverseBindMatrices");
  b.m.skins.push_back(gs);
  b.m.nodes[0].skin = 0;
  return nodeOf;
}

/// Each skeletal clip's tracks as translation / rotation / scale channels, added to the animation of the same name
/// (a control clip's) or to a new one.
void addSkeletalClips(Builder& b, const Rig& rig, const std::vector<int>& nodeOf) {
  for (const SkeletalClip& sc : rig.skeletalClips) {
    tinygltf::Animation* anim = nullptr;
    for (auto& a : b.m.animations)
      if (a.name == sc.name) anim = &a;
    if (!anim) {
      b.m.animations.emplace_back();
      anim = &b.m.animations.back();
      anim->name = sc.name;
    }
    for (const NodeTrack& tr : sc.tracks) {
      const Clip& k = tr.keys;
      const bool cubic = k.interpolation == Interpolation::CubicSpline;
      const size_t K = static_cast<size_t>(k.nKeys()), nc = static_cast<size_t>(k.nChannels());
      std::vector<float> times(K), out(K * nc * (cubic ? 3 : 1));
      for (size_t e = 0; e < K; ++e) {
        const auto ek = static_cast<Eigen::Index>(e);
        times[e] = static_cast<float>(k.times[e]);
        for (size_t c = 0; c < nc; ++c) {
          const auto cc = static_cast<Eigen::Index>(c);
          if (cubic) {
            out[(3 * e + 0) * nc + c] = k.inTangents(ek, cc);
            out[(3 * e + 1) * nc + c] = k.values(ek, cc);
            out[(3 * e + 2) * nc + c] = k.outTangents(ek, cc);
          } else {
            out[e * nc + c] = k.values(ek, cc);
          }
        }
      }
      const std::string label = sc.name + " " + rig.skin.nodes[static_cast<size_t>(tr.node)].name + " " +
                                enumName(kNodePathNames, tr.path);
      tinygltf::AnimationSampler smp;
      smp.input = b.addFloats(times.data(), K, TINYGLTF_TYPE_SCALAR, 0, true, label + " times");
      smp.output = b.addFloats(out.data(), out.size() / nc, nc == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, 0,
                               false, label);
      smp.interpolation = enumName(kInterpolationNames, k.interpolation);
      anim->samplers.push_back(smp);
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(anim->samplers.size()) - 1;
      ch.target_node = nodeOf[static_cast<size_t>(tr.node)];
      ch.target_path = enumName(kNodePathNames, tr.path);
      anim->channels.push_back(ch);
    }
  }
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
  // B dominates the buffer (12·V bytes per target, identity mode and the neutral): reserve it once, so a 2.4 GB
  // rig is not copied while the buffer grows
  b.buf.reserve(static_cast<std::size_t>(rig.B.size() + rig.identity.I.size() + 6 * rig.n.rows()) * sizeof(float) +
                (1u << 20));
  b.m.asset.version = "2.0";
  b.m.asset.generator = "FacePlay facepack";
  json fx = {{"version", kRigSchemaVersion}, {"name", rig.name}, {"synthetic", rig.synthetic}};
  fx["controls"] = rig.rules.controls;
  fx["targets"] = rulesJson(rig.rules);

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  NodePose nodePose;
  const bool placed = meshNodePose(rig, nodePose);
  const std::vector<MaterialRange> ranges = primitiveRanges(rig);
  const std::vector<int> indexAccessors = addGeometry(b, rig, options, prim, placed ? &nodePose : nullptr, ranges);
  tinygltf::Node meshNode;
  meshNode.name = rig.name.empty() ? "face" : rig.name;
  meshNode.mesh = 0;
  if (placed) setNodePose(meshNode, nodePose);
  b.m.nodes.push_back(meshNode);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  std::vector<int> skinNodes;
  if (rig.skin.present()) {
    skinNodes = addSkin(b, rig, prim, scene);
  } else if (rig.jaw.present) {
    addJawSkin(b, rig, prim, scene);
  }
  if (rig.jaw.present) {
    fx["jaw"] = jawJson(rig);
    if (rig.skin.present()) {  // the jaw joint is the skin's joint named like one (as the reader finds it)
      fx["jaw"].erase("joint");
      for (const int j : rig.skin.joints) {
        if (isJawJointName(rig.skin.nodes[static_cast<size_t>(j)].name)) {
          fx["jaw"]["joint"] = skinNodes[static_cast<size_t>(j)];
          break;
        }
      }
    }
  }
  addSurface(b, rig);

  tinygltf::Mesh mesh;
  mesh.name = rig.name;
  for (size_t k = 0; k < ranges.size(); ++k) {  // one primitive per material range, over the same vertex accessors
    prim.indices = indexAccessors[k];
    prim.material = ranges[k].material;
    mesh.primitives.push_back(prim);
  }
  mesh.weights.assign(static_cast<size_t>(rig.nTargets()), 0.0);
  if (rig.restPose.size() == rig.nControls() && rig.nControls() > 0) {
    const Eigen::VectorXf w0 = activate(rig.rules, rig.restPose);
    for (int j = 0; j < rig.nTargets(); ++j) mesh.weights[static_cast<size_t>(j)] = w0(j);
  }
  if (rig.nTargets() > 0) mesh.extras = toValue(json{{"targetNames", rig.targetNames}});
  b.m.meshes.push_back(mesh);
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;

  if (rig.identity.nModes() > 0) fx["identity"] = addIdentity(b, rig);
  const json clips = addClips(b, rig);
  if (!clips.empty()) fx["clips"] = clips;
  if (rig.skin.present()) addSkeletalClips(b, rig, skinNodes);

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

namespace {
/// The model as GLB (binary) or glTF JSON bytes; `what` names it in the error.
std::vector<std::uint8_t> serialize(const tinygltf::Model& model, bool binary, const std::string& what) {
  /// An output stream buffer appending to a byte vector: the serialized rig is held once (a std::ostringstream's
  /// string plus the copy out of it held it three times).
  struct VectorSink : std::streambuf {
    std::vector<std::uint8_t> bytes;
    int_type overflow(int_type c) override {
      if (!traits_type::eq_int_type(c, traits_type::eof())) bytes.push_back(static_cast<std::uint8_t>(c));
      return traits_type::not_eof(c);
    }
    std::streamsize xsputn(const char* p, std::streamsize n) override {
      bytes.insert(bytes.end(), reinterpret_cast<const std::uint8_t*>(p), reinterpret_cast<const std::uint8_t*>(p) + n);
      return n;
    }
  };
  tinygltf::TinyGLTF writer;
  VectorSink sink;
  std::size_t total = 1u << 20;
  for (const tinygltf::Buffer& b : model.buffers) total += b.data.size();
  sink.bytes.reserve(binary ? total : 2 * total);  // a .gltf holds the buffers as base64 data: URIs (4/3)
  std::ostream os(&sink);
  if (!writer.WriteGltfSceneToStream(&model, os, false, binary) || !os)
    throw FileError(what + ": tinygltf failed to serialize it");
  return std::move(sink.bytes);
}
}  // namespace

std::vector<std::uint8_t> gltfBytes(const Rig& rig, bool binary, const GltfWriteOptions& options) {
  return serialize(buildModel(rig, options), binary, "saveGltf: rig " + quoted(rig.name));
}

void saveGltf(const Rig& rig, const std::string& path, const GltfWriteOptions& options) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  writeFileAtomic(path, gltfBytes(rig, ext == ".glb", options));
}

std::vector<std::uint8_t> gltfClipBytes(const Rig& rig, const std::vector<Clip>& clips, bool binary,
                                        const std::vector<SkeletalClip>& skeletal) {
  // the rig's name, target names and rules over a placeholder: one degenerate triangle, T zero targets
  Rig stub;
  stub.name = rig.name;
  stub.n = Positions::Zero(3, 3);
  stub.triangles.resize(1, 3);
  stub.triangles << 0, 1, 2;
  stub.B = Eigen::MatrixXf::Zero(9, rig.nTargets());
  stub.targetNames = rig.targetNames;
  stub.rules = rig.rules;
  stub.synthetic = rig.synthetic;
  stub.clips = clips;
  for (const Clip& c : clips)
    if (c.nKeys() == 0) throw InvalidInput("saveGltfClips: clip " + quoted(c.name) + ": expected keys, got none");
  if (!skeletal.empty()) {  // the skeleton's nodes by name, the placeholder's vertices on the writer's static joint
    if (!rig.skin.present())
      throw InvalidInput("saveGltfClips: clip " + quoted(skeletal.front().name) + ": joint tracks, but rig " +
                         quoted(rig.name) + " has no skeleton");
    stub.skin = rig.skin;
    stub.skin.vertexJoints = JointIndices::Zero(3, 4);
    stub.skin.vertexWeights = JointWeights::Zero(3, 4);
    stub.skeletalClips = skeletal;
  }
  tinygltf::Model model = buildModel(stub, GltfWriteOptions{});
  json root = toJson(model.extras);
  root["fplay"]["clipsOnly"] = true;
  model.extras = toValue(root);
  model.asset.generator = "FacePlay faceplay (clip file)";
  return serialize(model, binary, "saveGltfClips: the clips of rig " + quoted(rig.name));
}

void saveGltfClips(const Rig& rig, const std::vector<Clip>& clips, const std::string& path,
                   const std::vector<SkeletalClip>& skeletal) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  writeFileAtomic(path, gltfClipBytes(rig, clips, ext == ".glb", skeletal));
}

}  // namespace fplay::core
