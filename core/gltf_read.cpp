// gltf_read.cpp — glTF 2.0 → Rig (loadGltf) and → clips only (loadGltfClips), through tinygltf (formats and schema:
// gltf_io.h, docs/rig-format.md).
//
// Index: [SECTION] helpers · [SECTION] accessor reading · [SECTION] import phases (extras, primitives, mesh nodes,
//        skin → jaw joint, geometry, rules, jaw, identity, clips) · [SECTION] containers and models · public API
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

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
// [SECTION] helpers
// =============================================================================================================

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown type";
  }
}

/// Reads a typed value of a json object (extras) with a message naming where and the key.
template <typename T>
T jsonGet(const json& o, const char* key, const std::string& where, const T& fallback) {
  auto it = o.find(key);
  if (it == o.end() || it->is_null()) return fallback;
  try {
    return it->get<T>();
  } catch (const std::exception&) {
    throw InvalidInput(where + "." + key + ": unexpected value " + it->dump());
  }
}

Eigen::Vector3f jsonVec3(const json& o, const char* key, const std::string& where, const Eigen::Vector3f& fallback) {
  auto it = o.find(key);
  if (it == o.end() || it->is_null()) return fallback;
  if (!it->is_array() || it->size() != 3 || !(*it)[0].is_number() || !(*it)[1].is_number() || !(*it)[2].is_number())
    throw InvalidInput(where + "." + key + ": expected an array of 3 numbers, got " + it->dump());
  return Eigen::Vector3f((*it)[0].get<float>(), (*it)[1].get<float>(), (*it)[2].get<float>());
}

Interpolation parseInterpolation(const std::string& s, const std::string& ctx) {
  if (s.empty()) return Interpolation::Linear;  // the glTF default
  return parseEnum(kInterpolationNames, s, ctx + ": interpolation");
}

Eigen::Matrix4f nodeLocalMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4f M = Eigen::Matrix4f::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) M(r, c) = static_cast<float>(n.matrix[static_cast<size_t>(c * 4 + r)]);
    return M;
  }
  Eigen::Affine3f A = Eigen::Affine3f::Identity();
  if (n.translation.size() == 3)
    A.translate(Eigen::Vector3f(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                                static_cast<float>(n.translation[2])));
  if (n.rotation.size() == 4)
    A.rotate(Eigen::Quaternionf(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                                static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2])));
  if (n.scale.size() == 3)
    A.scale(Eigen::Vector3f(static_cast<float>(n.scale[0]), static_cast<float>(n.scale[1]),
                            static_cast<float>(n.scale[2])));
  return A.matrix();
}

std::vector<std::string> meshTargetNames(const tinygltf::Mesh& mesh, const std::string& ctx) {
  std::vector<std::string> names;
  const json ex = toJson(mesh.extras);
  if (ex.is_object() && ex.contains("targetNames")) {
    const auto& tn = ex["targetNames"];
    if (!tn.is_array())
      throw InvalidInput(ctx + ": extras.targetNames: expected an array of strings, got " + tn.dump());
    for (size_t i = 0; i < tn.size(); ++i) {
      if (!tn[i].is_string())
        throw InvalidInput(ctx + ": extras.targetNames[" + std::to_string(i) + "]: expected a string, got " +
                           tn[i].dump());
      names.push_back(tn[i].get<std::string>());
    }
  }
  return names;
}

// =============================================================================================================
// [SECTION] accessor reading
// =============================================================================================================

struct Reader {
  const tinygltf::Model& m;
  std::string where;

  std::string accessorLabel(int index, const std::string& label) const {
    std::string s = where + ": accessor " + std::to_string(index);
    if (!label.empty()) s += " (" + label + ")";
    return s;
  }

  /// Bytes [offset, offset + length) of a bufferView, bounds-checked; returns the base pointer.
  const unsigned char* viewBytes(int viewIndex, const std::string& ctx, size_t& viewLength, size_t& stride) const {
    if (viewIndex < 0 || viewIndex >= static_cast<int>(m.bufferViews.size()))
      throw InvalidInput(ctx + ": bufferView " + std::to_string(viewIndex) + " out of range [0, " +
                         std::to_string(m.bufferViews.size()) + ")");
    const auto& bv = m.bufferViews[static_cast<size_t>(viewIndex)];
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()))
      throw InvalidInput(ctx + ": bufferView " + std::to_string(viewIndex) + ": buffer " + std::to_string(bv.buffer) +
                         " out of range [0, " + std::to_string(m.buffers.size()) + ")");
    const auto& buf = m.buffers[static_cast<size_t>(bv.buffer)].data;
    if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
      throw InvalidInput(ctx + ": bufferView " + std::to_string(viewIndex) + ": bytes [" +
                         std::to_string(bv.byteOffset) + ", " + std::to_string(bv.byteOffset + bv.byteLength) +
                         ") exceed buffer " + std::to_string(bv.buffer) + " of " + std::to_string(buf.size()) +
                         " bytes (truncated file?)");
    viewLength = bv.byteLength;
    stride = bv.byteStride;
    return buf.data() + bv.byteOffset;
  }

  static float component(const unsigned char* p, int componentType, bool normalized) {
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0f : static_cast<float>(p[0]);
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const auto v = static_cast<signed char>(p[0]);
        return normalized ? std::max(v / 127.0f, -1.0f) : static_cast<float>(v);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0f : static_cast<float>(v);
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0f, -1.0f) : static_cast<float>(v);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return static_cast<float>(v);
      }
      default:
        return 0.0f;
    }
  }

  static std::uint32_t indexComponent(const unsigned char* p, int componentType) {
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      default: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
  }

  const tinygltf::Accessor& accessor(int index, const std::string& label) const {
    if (index < 0 || index >= static_cast<int>(m.accessors.size()))
      throw InvalidInput(where + ": " + (label.empty() ? std::string("accessor") : label) + ": accessor index " +
                         std::to_string(index) + " out of range [0, " + std::to_string(m.accessors.size()) + ")");
    return m.accessors[static_cast<size_t>(index)];
  }

  /// count x nComponents floats (row-major), dense or sparse, bounds- and finiteness-checked.
  std::vector<float> floats(int index, const std::string& label, int expectType, size_t expectCount = SIZE_MAX) const {
    const auto& a = accessor(index, label);
    const std::string ctx = accessorLabel(index, label);
    if (a.type != expectType)
      throw InvalidInput(ctx + ": expected type " + typeName(expectType) + ", got " + typeName(a.type));
    if (expectCount != SIZE_MAX && a.count != expectCount)
      throw InvalidInput(ctx + ": expected " + std::to_string(expectCount) + " elements, got " +
                         std::to_string(a.count));
    const int cs = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    const int nc = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    if (cs <= 0 || nc <= 0) throw InvalidInput(ctx + ": unsupported componentType " + std::to_string(a.componentType));
    const size_t elemBytes = static_cast<size_t>(cs) * static_cast<size_t>(nc);
    std::vector<float> out(a.count * static_cast<size_t>(nc), 0.0f);
    if (a.bufferView >= 0 && a.count > 0) {
      size_t len = 0, stride = 0;
      const unsigned char* base = viewBytes(a.bufferView, ctx, len, stride);
      if (stride == 0) stride = elemBytes;
      if (stride < elemBytes)
        throw InvalidInput(ctx + ": byteStride " + std::to_string(stride) + " smaller than the element size " +
                           std::to_string(elemBytes));
      const size_t need = a.byteOffset + (a.count - 1) * stride + elemBytes;
      if (a.byteOffset > len || need > len)
        throw InvalidInput(ctx + ": needs " + std::to_string(need) + " bytes of bufferView " +
                           std::to_string(a.bufferView) + ", which has " + std::to_string(len));
      const unsigned char* p0 = base + a.byteOffset;
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT && stride == elemBytes) {
        std::memcpy(out.data(), p0, a.count * elemBytes);
      } else {
        for (size_t e = 0; e < a.count; ++e)
          for (int c = 0; c < nc; ++c)
            out[e * static_cast<size_t>(nc) + static_cast<size_t>(c)] =
                component(p0 + e * stride + static_cast<size_t>(c * cs), a.componentType, a.normalized);
      }
    }
    if (a.sparse.isSparse) {
      const size_t sc = static_cast<size_t>(std::max(0, a.sparse.count));
      const int ict = a.sparse.indices.componentType;
      const int ics = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(ict));
      if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        throw InvalidInput(ctx + ": sparse.indices: unsupported componentType " + std::to_string(ict));
      size_t ilen = 0, vlen = 0, istride = 0, vstride = 0;
      const unsigned char* ib = viewBytes(a.sparse.indices.bufferView, ctx + ": sparse.indices", ilen, istride);
      const unsigned char* vb = viewBytes(a.sparse.values.bufferView, ctx + ": sparse.values", vlen, vstride);
      const size_t ioff = static_cast<size_t>(std::max(0, a.sparse.indices.byteOffset));
      const size_t voff = static_cast<size_t>(std::max(0, a.sparse.values.byteOffset));
      if (ioff + sc * static_cast<size_t>(ics) > ilen || voff + sc * elemBytes > vlen)
        throw InvalidInput(ctx + ": sparse: " + std::to_string(sc) + " entries exceed their bufferViews");
      for (size_t s = 0; s < sc; ++s) {
        const std::uint32_t idx = indexComponent(ib + ioff + s * static_cast<size_t>(ics), ict);
        if (idx >= a.count)
          throw InvalidInput(ctx + ": sparse index " + std::to_string(idx) + " at entry " + std::to_string(s) +
                             " out of range [0, " + std::to_string(a.count) + ")");
        for (int c = 0; c < nc; ++c)
          out[idx * static_cast<size_t>(nc) + static_cast<size_t>(c)] =
              component(vb + voff + s * elemBytes + static_cast<size_t>(c * cs), a.componentType, a.normalized);
      }
    }
    for (size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i]))
        throw InvalidInput(ctx + ": expected finite values, got " + describe(out[i]) + " at element " +
                           std::to_string(i / static_cast<size_t>(nc)));
    return out;
  }

  /// Triangle indices, checked against the vertex count.
  std::vector<std::uint32_t> indices(int index, const std::string& label, size_t nVertices) const {
    const auto& a = accessor(index, label);
    const std::string ctx = accessorLabel(index, label);
    if (a.type != TINYGLTF_TYPE_SCALAR) throw InvalidInput(ctx + ": expected type SCALAR, got " + typeName(a.type));
    const int ct = a.componentType;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      throw InvalidInput(ctx + ": expected an unsigned integer componentType, got " + std::to_string(ct));
    if (a.sparse.isSparse) throw InvalidInput(ctx + ": sparse index accessors are not supported");
    const size_t cs = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(ct)));
    std::vector<std::uint32_t> out(a.count);
    if (a.count == 0) return out;
    size_t len = 0, stride = 0;
    const unsigned char* base = viewBytes(a.bufferView, ctx, len, stride);
    if (stride == 0) stride = cs;
    const size_t need = a.byteOffset + (a.count - 1) * stride + cs;
    if (need > len)
      throw InvalidInput(ctx + ": needs " + std::to_string(need) + " bytes of bufferView " +
                         std::to_string(a.bufferView) + ", which has " + std::to_string(len));
    for (size_t e = 0; e < a.count; ++e) {
      out[e] = indexComponent(base + a.byteOffset + e * stride, ct);
      if (out[e] >= nVertices)
        throw InvalidInput(ctx + ": expected vertex indices in [0, " + std::to_string(nVertices) + "), got " +
                           std::to_string(out[e]) + " at element " + std::to_string(e));
    }
    return out;
  }
};

// =============================================================================================================
// [SECTION] import phases
// =============================================================================================================

/// Phase 1: the root extras.fplay object (empty when absent), its schema version checked.
json readExtras(const tinygltf::Model& m, const std::string& where) {
  json fx = json::object();
  const json root = toJson(m.extras);
  if (root.is_object() && root.contains("fplay")) {
    fx = root["fplay"];
    if (!fx.is_object()) throw InvalidInput(where + ": extras.fplay: expected an object, got " + fx.dump());
    const int version = jsonGet<int>(fx, "version", where + ": extras.fplay", -1);
    if (version < 1 || version > kRigSchemaVersion)
      throw InvalidInput(where + ": extras.fplay.version: expected 1.." + std::to_string(kRigSchemaVersion) + ", got " +
                         (fx.contains("version") ? fx["version"].dump() : std::string("none")));
  }
  return fx;
}

struct PrimRef {
  int mesh = -1, prim = -1;
};

/// The primitives merged into the rig: the morph-target signature of the primitive with the most targets.
struct PrimitiveSet {
  int bestMesh = -1;                     ///< the mesh holding that primitive
  int T = 0;                             ///< its number of morph targets
  std::vector<std::string> targetNames;  ///< T names (mesh.extras.targetNames, else "target<j>")
  std::vector<PrimRef> prims;            ///< every TRIANGLES primitive with that signature or no targets
  std::vector<bool> meshIncluded;        ///< per mesh: holds one of prims
};

/// Phase 2: choose the primitives (gltf_io.h, "Import").
PrimitiveSet choosePrimitives(const tinygltf::Model& m, const std::string& where) {
  PrimitiveSet s;
  std::vector<std::vector<std::string>> namesOfMesh(m.meshes.size());
  int bestCount = -1;
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    const auto& mesh = m.meshes[mi];
    const std::string ctx = where + ": mesh " + std::to_string(mi) + " (" + quoted(mesh.name) + ")";
    namesOfMesh[mi] = meshTargetNames(mesh, ctx);
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const auto& prim = mesh.primitives[pi];
      const int nt = static_cast<int>(prim.targets.size());
      if (!namesOfMesh[mi].empty() && nt > 0 && static_cast<int>(namesOfMesh[mi].size()) != nt)
        throw InvalidInput(ctx + ": extras.targetNames: expected " + std::to_string(nt) +
                           " names (one per morph target of primitive " + std::to_string(pi) + "), got " +
                           std::to_string(namesOfMesh[mi].size()));
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      if (nt > bestCount) {
        bestCount = nt;
        s.bestMesh = static_cast<int>(mi);
      }
    }
  }
  if (s.bestMesh < 0) throw InvalidInput(where + ": expected at least one TRIANGLES mesh primitive, found none");
  s.T = bestCount;
  s.targetNames = namesOfMesh[static_cast<size_t>(s.bestMesh)];
  if (s.targetNames.empty())
    for (int j = 0; j < s.T; ++j) s.targetNames.push_back("target" + std::to_string(j));
  s.meshIncluded.assign(m.meshes.size(), false);
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    const auto& mesh = m.meshes[mi];
    std::vector<std::string> names = namesOfMesh[mi];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const auto& prim = mesh.primitives[pi];
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      const int nt = static_cast<int>(prim.targets.size());
      bool same = nt == 0;
      if (nt == s.T) {
        if (names.empty())
          for (int j = 0; j < s.T; ++j) names.push_back("target" + std::to_string(j));
        same = names == s.targetNames;
      }
      if (!same) continue;
      s.prims.push_back({static_cast<int>(mi), static_cast<int>(pi)});
      s.meshIncluded[mi] = true;
    }
  }
  return s;
}

/// The nodes that instance an included mesh; the rig's mesh node is the first, preferring one of bestMesh.
struct MeshNodes {
  std::vector<bool> isMesh;  ///< per node
  int meshNode = -1;
};

/// Phase 3a: the mesh nodes (animations target them; the skin hangs off meshNode).
MeshNodes findMeshNodes(const tinygltf::Model& m, const PrimitiveSet& ps) {
  MeshNodes mn;
  mn.isMesh.assign(m.nodes.size(), false);
  for (size_t ni = 0; ni < m.nodes.size(); ++ni) {
    const int mi = m.nodes[ni].mesh;
    if (mi >= 0 && mi < static_cast<int>(m.meshes.size()) && ps.meshIncluded[static_cast<size_t>(mi)]) {
      mn.isMesh[ni] = true;
      const bool better =
          mn.meshNode < 0 || (mi == ps.bestMesh && m.nodes[static_cast<size_t>(mn.meshNode)].mesh != ps.bestMesh);
      if (better) mn.meshNode = static_cast<int>(ni);
    }
  }
  return mn;
}

/// The jaw joint of the mesh node's skin.
struct JawJoint {
  const tinygltf::Skin* skin = nullptr;
  int slot = -1;  ///< index into skin->joints, -1 when no joint is the jaw
  int node = -1;  ///< its node, or extras.fplay.jaw.joint when that names no joint (then an error)
};

/// Phase 3b: skin → jaw joint: extras.fplay.jaw.joint, else the first joint whose name has "jaw" but not "root".
JawJoint findJawJoint(const tinygltf::Model& m, const MeshNodes& mn, const json& fxJaw, const std::string& where,
                      const std::string& fxw) {
  JawJoint jj;
  if (mn.meshNode >= 0) {
    const int si = m.nodes[static_cast<size_t>(mn.meshNode)].skin;
    if (si >= static_cast<int>(m.skins.size()))
      throw InvalidInput(where + ": node " + std::to_string(mn.meshNode) + ": skin " + std::to_string(si) +
                         " out of range [0, " + std::to_string(m.skins.size()) + ")");
    if (si >= 0) jj.skin = &m.skins[static_cast<size_t>(si)];
  }
  if (!jj.skin) return jj;
  if (fxJaw.is_object() && fxJaw.contains("joint")) jj.node = jsonGet<int>(fxJaw, "joint", fxw + ".jaw", -1);
  for (size_t k = 0; k < jj.skin->joints.size(); ++k) {
    const int jn = jj.skin->joints[k];
    if (jn < 0 || jn >= static_cast<int>(m.nodes.size()))
      throw InvalidInput(where + ": skin joint " + std::to_string(k) + ": node " + std::to_string(jn) +
                         " out of range [0, " + std::to_string(m.nodes.size()) + ")");
    if (jj.node >= 0) {
      if (jn == jj.node) jj.slot = static_cast<int>(k);
    } else {
      const std::string lower = toLower(m.nodes[static_cast<size_t>(jn)].name);
      if (lower.find("jaw") != std::string::npos && lower.find("root") == std::string::npos && jj.slot < 0)
        jj.slot = static_cast<int>(k);
    }
  }
  if (jj.node >= 0 && jj.slot < 0)
    throw InvalidInput(fxw + ".jaw.joint: node " + std::to_string(jj.node) + " is not a joint of the mesh's skin");
  if (jj.slot >= 0) jj.node = jj.skin->joints[static_cast<size_t>(jj.slot)];
  return jj;
}

/// Positions and triangle indices of each chosen primitive, read and checked before anything is allocated.
struct PrimitiveGeometry {
  std::vector<std::vector<float>> P;          ///< per primitive: nv x 3
  std::vector<std::vector<std::uint32_t>> I;  ///< per primitive: 3 F_k local vertex indices
  size_t V = 0, F = 0;                        ///< totals
  bool allUv = true;                          ///< every primitive has TEXCOORD_0
  bool allColor = true;                       ///< every primitive has COLOR_0
};

/// Phase 4a: POSITION and indices of every chosen primitive (non-indexed primitives get 0..nv-1).
PrimitiveGeometry readPrimitiveGeometry(const Reader& rd, const PrimitiveSet& ps) {
  const tinygltf::Model& m = rd.m;
  PrimitiveGeometry g;
  g.P.resize(ps.prims.size());
  g.I.resize(ps.prims.size());
  for (size_t k = 0; k < ps.prims.size(); ++k) {
    const PrimRef& pr = ps.prims[k];
    const auto& prim = m.meshes[static_cast<size_t>(pr.mesh)].primitives[static_cast<size_t>(pr.prim)];
    const std::string pctx = "mesh " + std::to_string(pr.mesh) + " primitive " + std::to_string(pr.prim);
    auto it = prim.attributes.find("POSITION");
    if (it == prim.attributes.end()) throw InvalidInput(rd.where + ": " + pctx + ": expected a POSITION attribute");
    g.P[k] = rd.floats(it->second, "POSITION", TINYGLTF_TYPE_VEC3);
    const size_t nv = g.P[k].size() / 3;
    if (prim.indices >= 0) {
      g.I[k] = rd.indices(prim.indices, "indices", nv);
    } else {
      g.I[k].resize(nv);
      for (size_t i = 0; i < nv; ++i) g.I[k][i] = static_cast<std::uint32_t>(i);
    }
    if (g.I[k].size() % 3 != 0)
      throw InvalidInput(rd.where + ": " + pctx + ": expected a multiple of 3 indices for TRIANGLES, got " +
                         std::to_string(g.I[k].size()));
    if (prim.attributes.find("TEXCOORD_0") == prim.attributes.end()) g.allUv = false;
    if (prim.attributes.find("COLOR_0") == prim.attributes.end()) g.allColor = false;
    g.V += nv;
    g.F += g.I[k].size() / 3;
  }
  return g;
}

/// The jaw skin weights s_v gathered with the geometry.
struct SkinWeights {
  Eigen::VectorXf s;  ///< V values (0 on primitives without JOINTS_0/WEIGHTS_0)
  bool any = false;   ///< some primitive had them
};

/// Phase 4b: concatenate the primitives into rig.n, rig.triangles, rig.uv and B; gather the jaw's skin weights.
SkinWeights fillGeometry(const Reader& rd, const PrimitiveSet& ps, const PrimitiveGeometry& g, int jawSlot, Rig& rig,
                         const Progress& progress) {
  const tinygltf::Model& m = rd.m;
  rig.n.resize(static_cast<Eigen::Index>(g.V), 3);
  rig.triangles.resize(static_cast<Eigen::Index>(g.F), 3);
  rig.B = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(3 * g.V), ps.T);
  if (g.allUv) rig.uv.resize(static_cast<Eigen::Index>(g.V), 2);
  if (g.allColor) rig.colors.resize(static_cast<Eigen::Index>(g.V), 3);
  SkinWeights sw;
  sw.s = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(g.V));
  size_t v0 = 0, f0 = 0;
  for (size_t k = 0; k < ps.prims.size(); ++k) {
    const auto& prim =
        m.meshes[static_cast<size_t>(ps.prims[k].mesh)].primitives[static_cast<size_t>(ps.prims[k].prim)];
    const size_t nv = g.P[k].size() / 3;
    for (size_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c) rig.n(static_cast<Eigen::Index>(v0 + i), c) = g.P[k][3 * i + static_cast<size_t>(c)];
    for (size_t t = 0; t < g.I[k].size() / 3; ++t)
      for (int c = 0; c < 3; ++c)
        rig.triangles(static_cast<Eigen::Index>(f0 + t), c) =
            static_cast<int>(v0 + g.I[k][3 * t + static_cast<size_t>(c)]);
    if (g.allUv) {
      const auto uv = rd.floats(prim.attributes.at("TEXCOORD_0"), "TEXCOORD_0", TINYGLTF_TYPE_VEC2, nv);
      for (size_t i = 0; i < nv; ++i)
        for (int c = 0; c < 2; ++c) rig.uv(static_cast<Eigen::Index>(v0 + i), c) = uv[2 * i + static_cast<size_t>(c)];
    }
    if (g.allColor) {  // COLOR_0: VEC3 or VEC4 (alpha not kept), float or normalized integers
      const int a = prim.attributes.at("COLOR_0");
      const int type = rd.accessor(a, "COLOR_0").type == TINYGLTF_TYPE_VEC4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3;
      const size_t nc = type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
      const auto col = rd.floats(a, "COLOR_0", type, nv);
      for (size_t i = 0; i < nv; ++i)
        for (int c = 0; c < 3; ++c) rig.colors(static_cast<Eigen::Index>(v0 + i), c) =
              std::clamp(col[nc * i + static_cast<size_t>(c)], 0.0f, 1.0f);  // finite (floats checks it)
    }
    for (size_t j = 0; j < prim.targets.size(); ++j) {
      auto it = prim.targets[j].find("POSITION");
      if (it == prim.targets[j].end()) continue;
      const auto d = rd.floats(it->second, "target " + std::to_string(j) + " POSITION", TINYGLTF_TYPE_VEC3, nv);
      std::memcpy(rig.B.col(static_cast<Eigen::Index>(j)).data() + 3 * v0, d.data(), d.size() * sizeof(float));
    }
    if (jawSlot >= 0 && prim.attributes.count("JOINTS_0") && prim.attributes.count("WEIGHTS_0")) {
      const auto J = rd.floats(prim.attributes.at("JOINTS_0"), "JOINTS_0", TINYGLTF_TYPE_VEC4, nv);
      const auto W = rd.floats(prim.attributes.at("WEIGHTS_0"), "WEIGHTS_0", TINYGLTF_TYPE_VEC4, nv);
      for (size_t i = 0; i < nv; ++i) {
        float s = 0.0f;
        for (int c = 0; c < 4; ++c)
          if (static_cast<int>(J[4 * i + static_cast<size_t>(c)]) == jawSlot) s += W[4 * i + static_cast<size_t>(c)];
        sw.s(static_cast<Eigen::Index>(v0 + i)) = s;
      }
      sw.any = true;
    }
    v0 += nv;
    f0 += g.I[k].size() / 3;
    report(progress, "import glTF", 0.2 + 0.6 * static_cast<double>(k + 1) / static_cast<double>(ps.prims.size()));
  }
  return sw;
}

/// Phase 5: extras.fplay.controls / targets, else every target a primary control of its own name.
RigRules readRules(const json& fx, const std::string& fxw, const PrimitiveSet& ps) {
  if (!fx.contains("targets") && !fx.contains("controls")) return allPrimaryRules(ps.targetNames);
  RigRules rules;
  const json& ctl = fx.contains("controls") ? fx["controls"] : json::array();
  if (!ctl.is_array()) throw InvalidInput(fxw + ".controls: expected an array of strings, got " + ctl.dump());
  for (size_t i = 0; i < ctl.size(); ++i) {
    if (!ctl[i].is_string())
      throw InvalidInput(fxw + ".controls[" + std::to_string(i) + "]: expected a string, got " + ctl[i].dump());
    rules.controls.push_back(ctl[i].get<std::string>());
  }
  const json& tg = fx.contains("targets") ? fx["targets"] : json::array();
  if (!tg.is_array() || static_cast<int>(tg.size()) != ps.T)
    throw InvalidInput(fxw + ".targets: expected " + std::to_string(ps.T) + " rules (one per morph target), got " +
                       (tg.is_array() ? std::to_string(tg.size()) : tg.dump()));
  for (size_t j = 0; j < tg.size(); ++j) {
    const std::string ctx = fxw + ".targets[" + std::to_string(j) + "]";
    if (!tg[j].is_object()) throw InvalidInput(ctx + ": expected an object, got " + tg[j].dump());
    TargetRule r;
    r.kind = parseEnum(kTargetKindNames, jsonGet<std::string>(tg[j], "kind", ctx, "primary"), ctx + ".kind");
    r.control = jsonGet<int>(tg[j], "control", ctx, -1);
    r.w0 = jsonGet<float>(tg[j], "w0", ctx, 0.5f);
    r.drivers = jsonGet<std::vector<int>>(tg[j], "drivers", ctx, {});
    rules.targets.push_back(r);
  }
  return rules;
}

/// Phase 6: the jaw (present when the skin has a jaw joint or extras.fplay.jaw exists): skin weights, pivot (from
/// the inverse bind matrix, else the joint node, else extras), axes, ranges and controls.
JawRig readJaw(const Reader& rd, const JawJoint& jj, const SkinWeights& sw, const json& fxJaw, const std::string& fxw,
               const RigRules& rules) {
  JawRig jaw;
  if (!sw.any)
    throw InvalidInput(rd.where + ": jaw: expected JOINTS_0/WEIGHTS_0 on the mesh primitives for the jaw joint" +
                       (jj.node >= 0 ? " (node " + std::to_string(jj.node) + ")" : std::string()) + ", found none");
  jaw.present = true;
  jaw.skinWeights = sw.s;
  if (jj.skin && jj.skin->inverseBindMatrices >= 0 && jj.slot >= 0) {
    const auto ibm =
        rd.floats(jj.skin->inverseBindMatrices, "inverseBindMatrices", TINYGLTF_TYPE_MAT4, jj.skin->joints.size());
    Eigen::Matrix4f M;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) M(r, c) = ibm[static_cast<size_t>(jj.slot) * 16 + static_cast<size_t>(c * 4 + r)];
    jaw.pivot = M.inverse().block<3, 1>(0, 3);
  } else if (jj.node >= 0) {
    jaw.pivot = nodeLocalMatrix(rd.m.nodes[static_cast<size_t>(jj.node)]).block<3, 1>(0, 3);
  }
  if (!fxJaw.is_object()) {
    jaw.openControl = rules.controlIndex("jawOpen");
    jaw.leftControl = rules.controlIndex("jawLeft");
    jaw.rightControl = rules.controlIndex("jawRight");
    jaw.forwardControl = rules.controlIndex("jawForward");
    return jaw;
  }
  const std::string jw = fxw + ".jaw";
  jaw.pivot = jsonVec3(fxJaw, "pivot", jw, jaw.pivot);
  jaw.openAxis = jsonVec3(fxJaw, "openAxis", jw, jaw.openAxis);
  jaw.sideAxis = jsonVec3(fxJaw, "sideAxis", jw, jaw.sideAxis);
  jaw.forwardDir = jsonVec3(fxJaw, "forwardDir", jw, jaw.forwardDir);
  jaw.openAngle = jsonGet<float>(fxJaw, "openAngle", jw, 0.0f);
  jaw.sideAngle = jsonGet<float>(fxJaw, "sideAngle", jw, 0.0f);
  jaw.forwardDistance = jsonGet<float>(fxJaw, "forwardDistance", jw, 0.0f);
  jaw.fitRmsError = jsonGet<float>(fxJaw, "fitRmsError", jw, -1.0f);
  jaw.fitMaxError = jsonGet<float>(fxJaw, "fitMaxError", jw, -1.0f);
  auto control = [&](const char* key) {
    const std::string name = jsonGet<std::string>(fxJaw, key, jw, "");
    if (name.empty()) return -1;
    const int c = rules.controlIndex(name);
    if (c < 0)
      throw InvalidInput(jw + "." + key + ": " + quoted(name) +
                         " names no rig control (controls: " + listNames(rules.controls) + ")");
    return c;
  };
  jaw.openControl = control("openControl");
  jaw.leftControl = control("leftControl");
  jaw.rightControl = control("rightControl");
  jaw.forwardControl = control("forwardControl");
  return jaw;
}

/// Phase 7: extras.fplay.identity: one VEC3 accessor of V deltas per mode name.
IdentityBasis readIdentity(const Reader& rd, const json& id, const std::string& fxw, size_t V) {
  const std::string iw = fxw + ".identity";
  const auto names = jsonGet<std::vector<std::string>>(id, "names", iw, {});
  const auto accs = jsonGet<std::vector<int>>(id, "accessors", iw, {});
  if (names.size() != accs.size())
    throw InvalidInput(iw + ": expected as many accessors as names (" + std::to_string(names.size()) + "), got " +
                       std::to_string(accs.size()));
  IdentityBasis basis;
  basis.names = names;
  basis.I.resize(static_cast<Eigen::Index>(3 * V), static_cast<Eigen::Index>(names.size()));
  for (size_t k = 0; k < accs.size(); ++k) {
    const auto d = rd.floats(accs[k], "identity " + quoted(names[k]), TINYGLTF_TYPE_VEC3, V);
    std::memcpy(basis.I.col(static_cast<Eigen::Index>(k)).data(), d.data(), d.size() * sizeof(float));
  }
  return basis;
}

/// extras.fplay.clips: per animation index, its declaration (name, channels).
std::map<int, json> clipDeclarations(const json& fx, const std::string& fxw, size_t nAnimations) {
  std::map<int, json> decl;
  if (!fx.contains("clips")) return decl;
  const json& cl = fx["clips"];
  if (!cl.is_array()) throw InvalidInput(fxw + ".clips: expected an array, got " + cl.dump());
  for (size_t i = 0; i < cl.size(); ++i) {
    const std::string cw = fxw + ".clips[" + std::to_string(i) + "]";
    const int a = jsonGet<int>(cl[i], "animation", cw, -1);
    if (a < 0 || a >= static_cast<int>(nAnimations))
      throw InvalidInput(cw + ".animation: expected an animation index in [0, " + std::to_string(nAnimations) +
                         "), got " + std::to_string(a));
    decl[a] = cl[i];
  }
  return decl;
}

/// Per control: its first Primary target (whose weight is the control's value), or -1.
std::vector<int> primaryTargets(const RigRules& rules) {
  std::vector<int> primaryOf(static_cast<size_t>(rules.nControls()), -1);
  for (int j = 0; j < rules.nTargets(); ++j) {
    const auto& r = rules.targets[static_cast<size_t>(j)];
    if (r.kind == TargetKind::Primary && r.control >= 0 && r.control < rules.nControls() &&
        primaryOf[static_cast<size_t>(r.control)] < 0)
      primaryOf[static_cast<size_t>(r.control)] = j;
  }
  return primaryOf;
}

/// One animation's `weights` channel as a control clip: x_c at key k = the output weight of c's primary target.
Clip readClip(const Reader& rd, const tinygltf::Animation& anim, const tinygltf::AnimationChannel& ch,
              const std::string& aw, const std::string& defaultName, const json& decl, const RigRules& rules,
              const std::vector<int>& primaryOf, int T) {
  if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
    throw InvalidInput(aw + ": channel sampler " + std::to_string(ch.sampler) + " out of range [0, " +
                       std::to_string(anim.samplers.size()) + ")");
  const auto& smp = anim.samplers[static_cast<size_t>(ch.sampler)];
  Clip clip;
  clip.interpolation = parseInterpolation(smp.interpolation, aw);
  const auto times = rd.floats(smp.input, "animation input", TINYGLTF_TYPE_SCALAR);
  const size_t K = times.size();
  const size_t per = clip.interpolation == Interpolation::CubicSpline ? 3 : 1;
  const auto out =
      rd.floats(smp.output, "animation output (weights)", TINYGLTF_TYPE_SCALAR, K * per * static_cast<size_t>(T));
  clip.name = jsonGet<std::string>(decl, "name", aw, defaultName);
  if (decl.contains("channels")) {
    clip.channels = jsonGet<std::vector<std::string>>(decl, "channels", aw + ": extras.fplay.clips", {});
  } else {
    clip.channels = rules.controls;
  }
  std::vector<int> target = controlIndices(clip.channels, rules, aw);
  for (size_t c = 0; c < target.size(); ++c) {
    if (primaryOf[static_cast<size_t>(target[c])] < 0)
      throw InvalidInput(aw + ": clip channel " + core::quoted(clip.channels[c]) +
                         ": the control has no primary target, so its value cannot be read from the weights");
    target[c] = primaryOf[static_cast<size_t>(target[c])];
  }
  const Eigen::Index C = static_cast<Eigen::Index>(target.size());
  clip.times.assign(times.begin(), times.end());
  clip.values.resize(static_cast<Eigen::Index>(K), C);
  if (per == 3) {
    clip.inTangents.resize(static_cast<Eigen::Index>(K), C);
    clip.outTangents.resize(static_cast<Eigen::Index>(K), C);
  }
  const size_t Ts = static_cast<size_t>(T);
  for (size_t k = 0; k < K; ++k)
    for (Eigen::Index c = 0; c < C; ++c) {
      const size_t j = static_cast<size_t>(target[static_cast<size_t>(c)]);
      const auto kk = static_cast<Eigen::Index>(k);
      if (per == 3) {
        clip.inTangents(kk, c) = out[(3 * k + 0) * Ts + j];
        clip.values(kk, c) = out[(3 * k + 1) * Ts + j];
        clip.outTangents(kk, c) = out[(3 * k + 2) * Ts + j];
      } else {
        clip.values(kk, c) = out[k * Ts + j];
      }
    }
  clip.validate(aw);
  return clip;
}

/// Phase 8: every animation with a `weights` channel on a mesh node becomes a control clip (readClip), named and
/// given channels by extras.fplay.clips[i] (default: the animation's name, every control). Each is validated.
std::vector<Clip> readClips(const Reader& rd, const json& fx, const std::string& fxw, const RigRules& rules,
                            const MeshNodes& mn, int T) {
  const tinygltf::Model& m = rd.m;
  const std::map<int, json> decls = clipDeclarations(fx, fxw, m.animations.size());
  const std::vector<int> primaryOf = primaryTargets(rules);
  std::vector<Clip> clips;
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    const auto& anim = m.animations[ai];
    const tinygltf::AnimationChannel* ch = nullptr;
    for (const auto& c : anim.channels)
      if (c.target_path == "weights" && c.target_node >= 0 && c.target_node < static_cast<int>(m.nodes.size()) &&
          mn.isMesh[static_cast<size_t>(c.target_node)]) {
        ch = &c;
        break;
      }
    if (!ch) continue;
    const std::string aw = rd.where + ": animation " + std::to_string(ai) + " (" + quoted(anim.name) + ")";
    const auto it = decls.find(static_cast<int>(ai));
    clips.push_back(readClip(rd, anim, *ch, aw, anim.name.empty() ? "animation" + std::to_string(ai) : anim.name,
                             it != decls.end() ? it->second : json::object(), rules, primaryOf, T));
  }
  return clips;
}

Rig importModel(const tinygltf::Model& m, const std::string& where, const Progress& progress) {
  const Reader rd{m, where};
  report(progress, "import glTF", 0.0);
  const json fx = readExtras(m, where);
  const std::string fxw = where + ": extras.fplay";
  const json fxJaw = fx.contains("jaw") ? fx["jaw"] : json();
  const PrimitiveSet ps = choosePrimitives(m, where);
  const MeshNodes mn = findMeshNodes(m, ps);
  const JawJoint jj = findJawJoint(m, mn, fxJaw, where, fxw);
  const PrimitiveGeometry g = readPrimitiveGeometry(rd, ps);
  report(progress, "import glTF", 0.2);

  Rig rig;
  const SkinWeights sw = fillGeometry(rd, ps, g, jj.slot, rig, progress);
  rig.targetNames = ps.targetNames;
  rig.rules = readRules(fx, fxw, ps);
  if (jj.slot >= 0 || fxJaw.is_object()) rig.jaw = readJaw(rd, jj, sw, fxJaw, fxw, rig.rules);
  if (fx.contains("identity")) rig.identity = readIdentity(rd, fx["identity"], fxw, g.V);
  rig.clips = readClips(rd, fx, fxw, rig.rules, mn, ps.T);
  rig.name = jsonGet<std::string>(fx, "name", fxw, "");
  if (rig.name.empty()) rig.name = m.meshes[static_cast<size_t>(ps.bestMesh)].name;
  if (rig.name.empty()) rig.name = std::filesystem::path(where).stem().string();
  rig.synthetic = jsonGet<bool>(fx, "synthetic", fxw, false);
  report(progress, "import glTF", 0.9);
  rig.validate(where);
  report(progress, "import glTF", 1.0);
  return rig;
}

/// The clips phase alone, with what it depends on (extras, primitive signature, mesh nodes, rules) read and
/// validated; no vertex data is decoded.
std::vector<Clip> importClips(const tinygltf::Model& m, const std::string& where) {
  const Reader rd{m, where};
  const json fx = readExtras(m, where);
  const std::string fxw = where + ": extras.fplay";
  const PrimitiveSet ps = choosePrimitives(m, where);
  const MeshNodes mn = findMeshNodes(m, ps);
  const RigRules rules = readRules(fx, fxw, ps);
  validateRules(rules, ps.targetNames, where);
  return readClips(rd, fx, fxw, rules, mn, ps.T);
}

// =============================================================================================================
// [SECTION] containers and models
// =============================================================================================================

void checkGlbContainer(const std::vector<std::uint8_t>& bytes, const std::string& where) {
  auto u32 = [&](size_t off) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + off, 4);
    return v;
  };
  if (bytes.size() < 12)
    throw FileError(where + ": truncated GLB: " + std::to_string(bytes.size()) + " bytes, the header needs 12");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0)
    throw FileError(where + ": not a GLB file: expected magic \"glTF\" in the first 4 bytes");
  if (u32(4) != 2) throw FileError(where + ": GLB version: expected 2, got " + std::to_string(u32(4)));
  const std::uint32_t total = u32(8);
  if (total > bytes.size())
    throw FileError(where + ": truncated GLB: header declares " + std::to_string(total) + " bytes, file has " +
                    std::to_string(bytes.size()));
  size_t off = 12;
  int chunk = 0;
  while (off < total) {
    if (off + 8 > total)
      throw FileError(where + ": truncated GLB: chunk " + std::to_string(chunk) + " header at byte " +
                      std::to_string(off) + " runs past the end (" + std::to_string(total) + " bytes)");
    const std::uint32_t len = u32(off);
    if (off + 8 + len > total)
      throw FileError(where + ": truncated GLB: chunk " + std::to_string(chunk) + " declares " + std::to_string(len) +
                      " bytes at byte " + std::to_string(off + 8) + ", file has " + std::to_string(total));
    off += 8 + len;
    ++chunk;
  }
}

tinygltf::Model parseModel(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where,
                           const std::string& baseDir) {
  if (binary) checkGlbContainer(bytes, where);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(
      [](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
        return true;  // textures are not part of a rig; skip decoding
      },
      nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    if (binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                       baseDir);
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                      static_cast<unsigned int>(bytes.size()), baseDir);
  } catch (const std::exception& e) {
    throw FileError(where + ": invalid glTF: " + e.what());
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw FileError(where + ": invalid glTF: " + (err.empty() ? std::string("parse failed") : err));
  }
  return model;
}

/// The model in `path` (.glb or .gltf by extension; external URIs resolve beside it).
tinygltf::Model parseModelFile(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  const auto bytes = readFileBytes(path);
  std::string baseDir = std::filesystem::path(path).parent_path().string();
  if (baseDir.empty()) baseDir = ".";
  return parseModel(bytes, ext == ".glb", path, baseDir);
}

}  // namespace

// =============================================================================================================
// public API
// =============================================================================================================

Rig loadGltfFromMemory(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where,
                       const std::string& baseDir, const Progress& progress) {
  return importModel(parseModel(bytes, binary, where, baseDir), where, progress);
}

Rig loadGltf(const std::string& path, const Progress& progress) {
  return importModel(parseModelFile(path), path, progress);
}

std::vector<Clip> loadGltfClips(const std::string& path) { return importClips(parseModelFile(path), path); }

}  // namespace fplay::core
