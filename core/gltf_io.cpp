// gltf_io.cpp — glTF 2.0 import/export of a Rig through tinygltf (formats and schema: gltf_io.h, docs/rig-format.md).
//
// Index: [SECTION] helpers (extras <-> json, messages) · [SECTION] accessor reading · [SECTION] import
//        · [SECTION] export
#include "core/gltf_io.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/clip_binding.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/rig_rules.h"
#include "core/text.h"

namespace fplay::core {
namespace {

using nlohmann::json;

// =============================================================================================================
// [SECTION] helpers
// =============================================================================================================

json toJson(const tinygltf::Value& v) {
  switch (v.Type()) {
    case tinygltf::NULL_TYPE: return nullptr;
    case tinygltf::BOOL_TYPE: return v.Get<bool>();
    case tinygltf::INT_TYPE: return v.Get<int>();
    case tinygltf::REAL_TYPE: return v.Get<double>();
    case tinygltf::STRING_TYPE: return v.Get<std::string>();
    case tinygltf::ARRAY_TYPE: {
      json a = json::array();
      for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(toJson(v.Get(static_cast<int>(i))));
      return a;
    }
    case tinygltf::OBJECT_TYPE: {
      json o = json::object();
      for (const auto& k : v.Keys()) o[k] = toJson(v.Get(k));
      return o;
    }
    default: return nullptr;
  }
}

tinygltf::Value toValue(const json& j) {
  if (j.is_null()) return tinygltf::Value();
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_number_integer() || j.is_number_unsigned()) {
    const auto i = j.get<long long>();
    if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max())
      return tinygltf::Value(static_cast<int>(i));
    return tinygltf::Value(static_cast<double>(i));
  }
  if (j.is_number()) return tinygltf::Value(j.get<double>());
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  if (j.is_array()) {
    tinygltf::Value::Array a;
    a.reserve(j.size());
    for (const auto& e : j) a.push_back(toValue(e));
    return tinygltf::Value(std::move(a));
  }
  tinygltf::Value::Object o;
  for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = toValue(it.value());
  return tinygltf::Value(std::move(o));
}

const char* typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "unknown type";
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
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0f : static_cast<float>(p[0]);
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
      default: return 0.0f;
    }
  }

  static std::uint32_t indexComponent(const unsigned char* p, int componentType) {
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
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
    if (cs <= 0 || nc <= 0)
      throw InvalidInput(ctx + ": unsupported componentType " + std::to_string(a.componentType));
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
    if (a.type != TINYGLTF_TYPE_SCALAR)
      throw InvalidInput(ctx + ": expected type SCALAR, got " + typeName(a.type));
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
// [SECTION] import
// =============================================================================================================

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
    if (!tn.is_array()) throw InvalidInput(ctx + ": extras.targetNames: expected an array of strings, got " + tn.dump());
    for (size_t i = 0; i < tn.size(); ++i) {
      if (!tn[i].is_string())
        throw InvalidInput(ctx + ": extras.targetNames[" + std::to_string(i) + "]: expected a string, got " +
                           tn[i].dump());
      names.push_back(tn[i].get<std::string>());
    }
  }
  return names;
}

struct PrimRef {
  int mesh = -1, prim = -1;
};

Rig importModel(const tinygltf::Model& m, const std::string& where, const Progress& progress) {
  Reader rd{m, where};
  report(progress, "import glTF", 0.0);

  // ---- extras.fplay ---------------------------------------------------------------------------------------
  json fx = json::object();
  {
    const json root = toJson(m.extras);
    if (root.is_object() && root.contains("fplay")) {
      fx = root["fplay"];
      if (!fx.is_object()) throw InvalidInput(where + ": extras.fplay: expected an object, got " + fx.dump());
      const int version = jsonGet<int>(fx, "version", where + ": extras.fplay", -1);
      if (version < 1 || version > kRigSchemaVersion)
        throw InvalidInput(where + ": extras.fplay.version: expected 1.." + std::to_string(kRigSchemaVersion) +
                           ", got " + (fx.contains("version") ? fx["version"].dump() : std::string("none")));
    }
  }
  const std::string fxw = where + ": extras.fplay";

  // ---- choose primitives ------------------------------------------------------------------------------------
  std::vector<std::vector<std::string>> namesOfMesh(m.meshes.size());
  int bestMesh = -1, bestCount = -1;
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
        bestMesh = static_cast<int>(mi);
      }
    }
  }
  if (bestMesh < 0) throw InvalidInput(where + ": expected at least one TRIANGLES mesh primitive, found none");
  const int T = bestCount;
  std::vector<std::string> targetNames = namesOfMesh[static_cast<size_t>(bestMesh)];
  if (targetNames.empty())
    for (int j = 0; j < T; ++j) targetNames.push_back("target" + std::to_string(j));
  std::vector<PrimRef> prims;
  std::vector<bool> meshIncluded(m.meshes.size(), false);
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    const auto& mesh = m.meshes[mi];
    std::vector<std::string> names = namesOfMesh[mi];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const auto& prim = mesh.primitives[pi];
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      const int nt = static_cast<int>(prim.targets.size());
      bool same = nt == 0;
      if (nt == T) {
        if (names.empty())
          for (int j = 0; j < T; ++j) names.push_back("target" + std::to_string(j));
        same = names == targetNames;
      }
      if (!same) continue;
      prims.push_back({static_cast<int>(mi), static_cast<int>(pi)});
      meshIncluded[mi] = true;
    }
  }

  // ---- mesh node and skin -----------------------------------------------------------------------------------
  std::vector<bool> nodeIsMesh(m.nodes.size(), false);
  int meshNode = -1;
  for (size_t ni = 0; ni < m.nodes.size(); ++ni) {
    const int mi = m.nodes[ni].mesh;
    if (mi >= 0 && mi < static_cast<int>(m.meshes.size()) && meshIncluded[static_cast<size_t>(mi)]) {
      nodeIsMesh[ni] = true;
      const bool better = meshNode < 0 || (mi == bestMesh && m.nodes[static_cast<size_t>(meshNode)].mesh != bestMesh);
      if (better) meshNode = static_cast<int>(ni);
    }
  }
  const json fxJaw = fx.contains("jaw") ? fx["jaw"] : json();
  int jawNode = -1;
  const tinygltf::Skin* skin = nullptr;
  if (meshNode >= 0) {
    const int si = m.nodes[static_cast<size_t>(meshNode)].skin;
    if (si >= static_cast<int>(m.skins.size()))
      throw InvalidInput(where + ": node " + std::to_string(meshNode) + ": skin " + std::to_string(si) +
                         " out of range [0, " + std::to_string(m.skins.size()) + ")");
    if (si >= 0) skin = &m.skins[static_cast<size_t>(si)];
  }
  int jawSlot = -1;  // index into skin->joints
  if (skin) {
    if (fxJaw.is_object() && fxJaw.contains("joint")) jawNode = jsonGet<int>(fxJaw, "joint", fxw + ".jaw", -1);
    for (size_t k = 0; k < skin->joints.size(); ++k) {
      const int jn = skin->joints[k];
      if (jn < 0 || jn >= static_cast<int>(m.nodes.size()))
        throw InvalidInput(where + ": skin joint " + std::to_string(k) + ": node " + std::to_string(jn) +
                           " out of range [0, " + std::to_string(m.nodes.size()) + ")");
      if (jawNode >= 0) {
        if (jn == jawNode) jawSlot = static_cast<int>(k);
      } else {
        const std::string lower = toLower(m.nodes[static_cast<size_t>(jn)].name);
        if (lower.find("jaw") != std::string::npos && lower.find("root") == std::string::npos && jawSlot < 0)
          jawSlot = static_cast<int>(k);
      }
    }
    if (jawNode >= 0 && jawSlot < 0)
      throw InvalidInput(fxw + ".jaw.joint: node " + std::to_string(jawNode) + " is not a joint of the mesh's skin");
    if (jawSlot >= 0) jawNode = skin->joints[static_cast<size_t>(jawSlot)];
  }

  // ---- geometry ---------------------------------------------------------------------------------------------
  size_t V = 0, F = 0;
  std::vector<std::vector<float>> P(prims.size());
  std::vector<std::vector<std::uint32_t>> I(prims.size());
  bool allUv = true;
  for (size_t k = 0; k < prims.size(); ++k) {
    const auto& prim = m.meshes[static_cast<size_t>(prims[k].mesh)].primitives[static_cast<size_t>(prims[k].prim)];
    const std::string pctx = "mesh " + std::to_string(prims[k].mesh) + " primitive " + std::to_string(prims[k].prim);
    auto it = prim.attributes.find("POSITION");
    if (it == prim.attributes.end()) throw InvalidInput(where + ": " + pctx + ": expected a POSITION attribute");
    P[k] = rd.floats(it->second, "POSITION", TINYGLTF_TYPE_VEC3);
    const size_t nv = P[k].size() / 3;
    if (prim.indices >= 0) {
      I[k] = rd.indices(prim.indices, "indices", nv);
    } else {
      I[k].resize(nv);
      for (size_t i = 0; i < nv; ++i) I[k][i] = static_cast<std::uint32_t>(i);
    }
    if (I[k].size() % 3 != 0)
      throw InvalidInput(where + ": " + pctx + ": expected a multiple of 3 indices for TRIANGLES, got " +
                         std::to_string(I[k].size()));
    if (prim.attributes.find("TEXCOORD_0") == prim.attributes.end()) allUv = false;
    V += nv;
    F += I[k].size() / 3;
  }
  report(progress, "import glTF", 0.2);

  Rig rig;
  rig.n.resize(static_cast<Eigen::Index>(V), 3);
  rig.triangles.resize(static_cast<Eigen::Index>(F), 3);
  rig.B = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(3 * V), T);
  if (allUv) rig.uv.resize(static_cast<Eigen::Index>(V), 2);
  Eigen::VectorXf skinW = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(V));
  bool anySkin = false;
  size_t v0 = 0, f0 = 0;
  for (size_t k = 0; k < prims.size(); ++k) {
    const auto& prim = m.meshes[static_cast<size_t>(prims[k].mesh)].primitives[static_cast<size_t>(prims[k].prim)];
    const size_t nv = P[k].size() / 3;
    for (size_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c) rig.n(static_cast<Eigen::Index>(v0 + i), c) = P[k][3 * i + static_cast<size_t>(c)];
    for (size_t t = 0; t < I[k].size() / 3; ++t)
      for (int c = 0; c < 3; ++c)
        rig.triangles(static_cast<Eigen::Index>(f0 + t), c) =
            static_cast<int>(v0 + I[k][3 * t + static_cast<size_t>(c)]);
    if (allUv) {
      const auto uv = rd.floats(prim.attributes.at("TEXCOORD_0"), "TEXCOORD_0", TINYGLTF_TYPE_VEC2, nv);
      for (size_t i = 0; i < nv; ++i)
        for (int c = 0; c < 2; ++c) rig.uv(static_cast<Eigen::Index>(v0 + i), c) = uv[2 * i + static_cast<size_t>(c)];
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
        skinW(static_cast<Eigen::Index>(v0 + i)) = s;
      }
      anySkin = true;
    }
    v0 += nv;
    f0 += I[k].size() / 3;
    report(progress, "import glTF", 0.2 + 0.6 * static_cast<double>(k + 1) / static_cast<double>(prims.size()));
  }
  rig.targetNames = targetNames;

  // ---- rules ------------------------------------------------------------------------------------------------
  if (fx.contains("targets") || fx.contains("controls")) {
    const json& ctl = fx.contains("controls") ? fx["controls"] : json::array();
    if (!ctl.is_array()) throw InvalidInput(fxw + ".controls: expected an array of strings, got " + ctl.dump());
    for (size_t i = 0; i < ctl.size(); ++i) {
      if (!ctl[i].is_string())
        throw InvalidInput(fxw + ".controls[" + std::to_string(i) + "]: expected a string, got " + ctl[i].dump());
      rig.rules.controls.push_back(ctl[i].get<std::string>());
    }
    const json& tg = fx.contains("targets") ? fx["targets"] : json::array();
    if (!tg.is_array() || static_cast<int>(tg.size()) != T)
      throw InvalidInput(fxw + ".targets: expected " + std::to_string(T) + " rules (one per morph target), got " +
                         (tg.is_array() ? std::to_string(tg.size()) : tg.dump()));
    for (size_t j = 0; j < tg.size(); ++j) {
      const std::string ctx = fxw + ".targets[" + std::to_string(j) + "]";
      if (!tg[j].is_object()) throw InvalidInput(ctx + ": expected an object, got " + tg[j].dump());
      TargetRule r;
      r.kind = parseEnum(kTargetKindNames, jsonGet<std::string>(tg[j], "kind", ctx, "primary"), ctx + ".kind");
      r.control = jsonGet<int>(tg[j], "control", ctx, -1);
      r.w0 = jsonGet<float>(tg[j], "w0", ctx, 0.5f);
      r.drivers = jsonGet<std::vector<int>>(tg[j], "drivers", ctx, {});
      rig.rules.targets.push_back(r);
    }
  } else {
    rig.rules = allPrimaryRules(targetNames);
  }

  // ---- jaw --------------------------------------------------------------------------------------------------
  if (jawSlot >= 0 || fxJaw.is_object()) {
    JawRig& jaw = rig.jaw;
    if (!anySkin)
      throw InvalidInput(where + ": jaw: expected JOINTS_0/WEIGHTS_0 on the mesh primitives for the jaw joint" +
                         (jawNode >= 0 ? " (node " + std::to_string(jawNode) + ")" : std::string()) + ", found none");
    jaw.present = true;
    jaw.skinWeights = skinW;
    if (skin && skin->inverseBindMatrices >= 0 && jawSlot >= 0) {
      const auto ibm = rd.floats(skin->inverseBindMatrices, "inverseBindMatrices", TINYGLTF_TYPE_MAT4,
                                 skin->joints.size());
      Eigen::Matrix4f M;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) M(r, c) = ibm[static_cast<size_t>(jawSlot) * 16 + static_cast<size_t>(c * 4 + r)];
      jaw.pivot = M.inverse().block<3, 1>(0, 3);
    } else if (jawNode >= 0) {
      jaw.pivot = nodeLocalMatrix(m.nodes[static_cast<size_t>(jawNode)]).block<3, 1>(0, 3);
    }
    if (fxJaw.is_object()) {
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
        const int c = rig.controlIndex(name);
        if (c < 0)
          throw InvalidInput(jw + "." + key + ": " + quoted(name) + " names no rig control (controls: " +
                             listNames(rig.rules.controls) + ")");
        return c;
      };
      jaw.openControl = control("openControl");
      jaw.leftControl = control("leftControl");
      jaw.rightControl = control("rightControl");
      jaw.forwardControl = control("forwardControl");
    } else {
      jaw.openControl = rig.controlIndex("jawOpen");
      jaw.leftControl = rig.controlIndex("jawLeft");
      jaw.rightControl = rig.controlIndex("jawRight");
      jaw.forwardControl = rig.controlIndex("jawForward");
    }
  }

  // ---- identity ---------------------------------------------------------------------------------------------
  if (fx.contains("identity")) {
    const json& id = fx["identity"];
    const std::string iw = fxw + ".identity";
    const auto names = jsonGet<std::vector<std::string>>(id, "names", iw, {});
    const auto accs = jsonGet<std::vector<int>>(id, "accessors", iw, {});
    if (names.size() != accs.size())
      throw InvalidInput(iw + ": expected as many accessors as names (" + std::to_string(names.size()) + "), got " +
                         std::to_string(accs.size()));
    rig.identity.names = names;
    rig.identity.I.resize(static_cast<Eigen::Index>(3 * V), static_cast<Eigen::Index>(names.size()));
    for (size_t k = 0; k < accs.size(); ++k) {
      const auto d = rd.floats(accs[k], "identity " + quoted(names[k]), TINYGLTF_TYPE_VEC3, V);
      std::memcpy(rig.identity.I.col(static_cast<Eigen::Index>(k)).data(), d.data(), d.size() * sizeof(float));
    }
  }

  // ---- clips ------------------------------------------------------------------------------------------------
  std::map<int, json> clipDecl;
  if (fx.contains("clips")) {
    const json& cl = fx["clips"];
    if (!cl.is_array()) throw InvalidInput(fxw + ".clips: expected an array, got " + cl.dump());
    for (size_t i = 0; i < cl.size(); ++i) {
      const std::string cw = fxw + ".clips[" + std::to_string(i) + "]";
      const int a = jsonGet<int>(cl[i], "animation", cw, -1);
      if (a < 0 || a >= static_cast<int>(m.animations.size()))
        throw InvalidInput(cw + ".animation: expected an animation index in [0, " +
                           std::to_string(m.animations.size()) + "), got " + std::to_string(a));
      clipDecl[a] = cl[i];
    }
  }
  std::vector<int> primaryOf(static_cast<size_t>(rig.nControls()), -1);
  for (int j = 0; j < rig.rules.nTargets(); ++j) {
    const auto& r = rig.rules.targets[static_cast<size_t>(j)];
    if (r.kind == TargetKind::Primary && r.control >= 0 && r.control < rig.nControls() &&
        primaryOf[static_cast<size_t>(r.control)] < 0)
      primaryOf[static_cast<size_t>(r.control)] = j;
  }
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    const auto& anim = m.animations[ai];
    const std::string aw = where + ": animation " + std::to_string(ai) + " (" + quoted(anim.name) + ")";
    const tinygltf::AnimationChannel* ch = nullptr;
    for (const auto& c : anim.channels)
      if (c.target_path == "weights" && c.target_node >= 0 && c.target_node < static_cast<int>(m.nodes.size()) &&
          nodeIsMesh[static_cast<size_t>(c.target_node)]) {
        ch = &c;
        break;
      }
    if (!ch) continue;
    if (ch->sampler < 0 || ch->sampler >= static_cast<int>(anim.samplers.size()))
      throw InvalidInput(aw + ": channel sampler " + std::to_string(ch->sampler) + " out of range [0, " +
                         std::to_string(anim.samplers.size()) + ")");
    const auto& smp = anim.samplers[static_cast<size_t>(ch->sampler)];
    Clip clip;
    clip.interpolation = parseInterpolation(smp.interpolation, aw);
    const auto times = rd.floats(smp.input, "animation input", TINYGLTF_TYPE_SCALAR);
    const size_t K = times.size();
    const size_t per = clip.interpolation == Interpolation::CubicSpline ? 3 : 1;
    const auto out = rd.floats(smp.output, "animation output (weights)", TINYGLTF_TYPE_SCALAR, K * per * static_cast<size_t>(T));
    json decl = clipDecl.count(static_cast<int>(ai)) ? clipDecl[static_cast<int>(ai)] : json::object();
    clip.name = jsonGet<std::string>(decl, "name", aw, anim.name.empty() ? "animation" + std::to_string(ai) : anim.name);
    std::vector<int> ctrl;
    if (decl.contains("channels")) {
      clip.channels = jsonGet<std::vector<std::string>>(decl, "channels", aw + ": extras.fplay.clips", {});
    } else {
      clip.channels = rig.rules.controls;
    }
    for (const auto& name : clip.channels) {
      const int c = rig.controlIndex(name);
      if (c < 0)
        throw InvalidInput(aw + ": clip channel " + quoted(name) + " names no rig control (controls: " +
                           listNames(rig.rules.controls) + ")");
      if (primaryOf[static_cast<size_t>(c)] < 0)
        throw InvalidInput(aw + ": clip channel " + quoted(name) +
                           ": the control has no primary target, so its value cannot be read from the weights");
      ctrl.push_back(primaryOf[static_cast<size_t>(c)]);
    }
    const Eigen::Index C = static_cast<Eigen::Index>(ctrl.size());
    clip.times.assign(times.begin(), times.end());
    clip.values.resize(static_cast<Eigen::Index>(K), C);
    if (per == 3) {
      clip.inTangents.resize(static_cast<Eigen::Index>(K), C);
      clip.outTangents.resize(static_cast<Eigen::Index>(K), C);
    }
    const size_t Ts = static_cast<size_t>(T);
    for (size_t k = 0; k < K; ++k)
      for (Eigen::Index c = 0; c < C; ++c) {
        const size_t j = static_cast<size_t>(ctrl[static_cast<size_t>(c)]);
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
    rig.clips.push_back(std::move(clip));
  }

  rig.name = jsonGet<std::string>(fx, "name", fxw, "");
  if (rig.name.empty()) rig.name = m.meshes[static_cast<size_t>(bestMesh)].name;
  if (rig.name.empty()) rig.name = std::filesystem::path(where).stem().string();
  rig.synthetic = jsonGet<bool>(fx, "synthetic", fxw, false);
  report(progress, "import glTF", 0.9);
  rig.validate(where);
  report(progress, "import glTF", 1.0);
  return rig;
}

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

// =============================================================================================================
// [SECTION] export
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
};

json rulesJson(const Rig& rig) {
  json targets = json::array();
  for (const auto& r : rig.rules.targets) {
    json t = {{"kind", enumName(kTargetKindNames, r.kind)}};
    if (r.kind != TargetKind::Corrective) t["control"] = r.control;
    if (r.kind == TargetKind::InBetween) t["w0"] = r.w0;
    if (r.kind == TargetKind::Corrective) t["drivers"] = r.drivers;
    targets.push_back(t);
  }
  return targets;
}

tinygltf::Model buildModel(const Rig& rig) {
  rig.validate("saveGltf: rig " + quoted(rig.name));
  Builder b;
  const size_t V = static_cast<size_t>(rig.nVertices());
  const int T = rig.nTargets();
  b.m.asset.version = "2.0";
  b.m.asset.generator = "FacePlay facepack";
  json fx = {{"version", kRigSchemaVersion}, {"name", rig.name}, {"synthetic", rig.synthetic}};
  fx["controls"] = rig.rules.controls;
  fx["targets"] = rulesJson(rig);

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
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
  for (int j = 0; j < T; ++j)
    prim.targets.push_back({{"POSITION", b.addFloats(rig.B.col(j).data(), V, TINYGLTF_TYPE_VEC3,
                                                       TINYGLTF_TARGET_ARRAY_BUFFER, true,
                                                       rig.targetNames[static_cast<size_t>(j)])}});

  tinygltf::Node meshNode;
  meshNode.name = rig.name.empty() ? "face" : rig.name;
  meshNode.mesh = 0;
  b.m.nodes.push_back(meshNode);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);

  if (rig.jaw.present) {
    const JawRig& jaw = rig.jaw;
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
    const float ibm[32] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                           1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -jaw.pivot.x(), -jaw.pivot.y(), -jaw.pivot.z(), 1};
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
    auto ctlName = [&](int c) -> json {
      return c >= 0 ? json(rig.rules.controls[static_cast<size_t>(c)]) : json(nullptr);
    };
    auto v3 = [](const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); };
    fx["jaw"] = {{"joint", 2},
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

  tinygltf::Mesh mesh;
  mesh.name = rig.name;
  mesh.primitives.push_back(prim);
  mesh.weights.assign(static_cast<size_t>(T), 0.0);
  if (T > 0) mesh.extras = toValue(json{{"targetNames", rig.targetNames}});
  b.m.meshes.push_back(mesh);
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;

  if (rig.identity.nModes() > 0) {
    json accs = json::array();
    for (int k = 0; k < rig.identity.nModes(); ++k)
      accs.push_back(b.addFloats(rig.identity.I.col(k).data(), V, TINYGLTF_TYPE_VEC3, 0, false,
                                 "identity " + rig.identity.names[static_cast<size_t>(k)]));
    fx["identity"] = {{"names", rig.identity.names}, {"accessors", accs}};
  }

  // ---- clips: sampler output = f(x) for all T targets, x from the clip's control clip (clip_binding.h) ----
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
    clipsJson.push_back({{"animation", static_cast<int>(b.m.animations.size()) - 1},
                         {"name", clip.name},
                         {"channels", ctl.channels}});
  }
  if (!clipsJson.empty()) fx["clips"] = clipsJson;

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

Rig loadGltfFromMemory(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where,
                       const std::string& baseDir, const Progress& progress) {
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
  return importModel(model, where, progress);
}

Rig loadGltf(const std::string& path, const Progress& progress) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  const auto bytes = readFileBytes(path);
  std::string baseDir = std::filesystem::path(path).parent_path().string();
  if (baseDir.empty()) baseDir = ".";
  return loadGltfFromMemory(bytes, ext == ".glb", path, baseDir, progress);
}

std::vector<std::uint8_t> gltfBytes(const Rig& rig, bool binary) {
  const tinygltf::Model model = buildModel(rig);
  tinygltf::TinyGLTF writer;
  std::ostringstream os(std::ios::binary);
  if (!writer.WriteGltfSceneToStream(&model, os, false, binary))
    throw FileError("saveGltf: tinygltf failed to serialize rig " + quoted(rig.name));
  const std::string s = os.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

void saveGltf(const Rig& rig, const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  writeFileAtomic(path, gltfBytes(rig, ext == ".glb"));
}

}  // namespace fplay::core
