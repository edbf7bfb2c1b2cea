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
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <nlohmann/json.hpp>

#include "core/bounded_read.h"
#include "core/clip_binding.h"
#include "core/confined_path.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_decode.h"
#include "core/gltf_extras.h"
#include "core/gltf_io.h"
#include "core/json_guard.h"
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
  if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::vector<int>>) {
    // no undefined float -> int conversion, no truncation of wider integers (bounded_read.h)
    auto asInt = [&](const json& v) {
      std::optional<long long> i;
      if (v.is_number_integer() || v.is_number_unsigned() || v.is_number_float())
        i = integralValue(v.get<double>(), std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
      if (!i) throw InvalidInput(where + "." + key + ": expected an integer in the 32-bit range, got " + v.dump());
      return static_cast<int>(*i);
    };
    if constexpr (std::is_same_v<T, int>) {
      return asInt(*it);
    } else {
      if (!it->is_array()) throw InvalidInput(where + "." + key + ": expected an array of integers, got " + it->dump());
      std::vector<int> out;
      for (const json& v : *it) out.push_back(asInt(v));
      return out;
    }
  }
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

/// The node's local matrix: `matrix` (column-major), else T · R · S (glTF 2.0 §3.5.3), in double precision.
Eigen::Matrix4d nodeLocalMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) M(r, c) = n.matrix[static_cast<size_t>(c * 4 + r)];
    return M;
  }
  Eigen::Affine3d A = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) A.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    A.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
  if (n.scale.size() == 3) A.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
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
  ReadLimits limits;  ///< caps on what an accessor without bufferView (zeros) and the rig's V, T may ask for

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

  /// count elements of elemBytes every stride bytes from byteOffset lie inside a bufferView of viewLength bytes
  /// (computed without overflow).
  static void checkAccessorSpan(const std::string& ctx, const tinygltf::Accessor& a, size_t stride, size_t elemBytes,
                                size_t viewLength) {
    const auto need = checkedSpan(a.byteOffset, a.count, stride, elemBytes);
    if (!need || *need > viewLength)
      throw InvalidInput(ctx + ": " + std::to_string(a.count) + " elements of " + std::to_string(elemBytes) +
                         " bytes (stride " + std::to_string(stride) + ", byteOffset " + std::to_string(a.byteOffset) +
                         ") need " + (need ? std::to_string(*need) : std::string("more than 2^64")) +
                         " bytes of bufferView " + std::to_string(a.bufferView) + ", which has " +
                         std::to_string(viewLength));
  }

  /// An accessor without bufferView is count zeros: capped, since the file does not pay for them.
  void checkZeroAccessor(const std::string& ctx, size_t count) const {
    if (count > limits.maxVertices)
      throw InvalidInput(ctx + ": " + std::to_string(count) + " elements without a bufferView (all zeros) exceed the " +
                         "limit of " + std::to_string(limits.maxVertices) + " elements (--max-vertices)");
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
    // every size is checked against the file (or ReadLimits) before anything is allocated
    const unsigned char* base = nullptr;
    size_t stride = elemBytes;
    if (a.bufferView >= 0 && a.count > 0) {
      size_t len = 0;
      base = viewBytes(a.bufferView, ctx, len, stride);
      if (stride == 0) stride = elemBytes;
      if (stride < elemBytes)
        throw InvalidInput(ctx + ": byteStride " + std::to_string(stride) + " smaller than the element size " +
                           std::to_string(elemBytes));
      checkAccessorSpan(ctx, a, stride, elemBytes, len);
    } else {
      checkZeroAccessor(ctx, a.count);
    }
    std::vector<float> out(a.count * static_cast<size_t>(nc), 0.0f);  // count <= bytes of the file, or the cap
    if (base) {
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
      if (sc > a.count)
        throw InvalidInput(ctx + ": sparse.count " + std::to_string(sc) + " exceeds the accessor's count " +
                           std::to_string(a.count));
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
      const auto iend = checkedSpan(ioff, sc, static_cast<size_t>(ics), static_cast<size_t>(ics));
      const auto vend = checkedSpan(voff, sc, elemBytes, elemBytes);
      if (!iend || *iend > ilen || !vend || *vend > vlen)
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
    if (a.count == 0) return {};
    size_t len = 0, stride = 0;
    const unsigned char* base = viewBytes(a.bufferView, ctx, len, stride);
    if (stride == 0) stride = cs;
    checkAccessorSpan(ctx, a, stride, cs, len);
    std::vector<std::uint32_t> out(a.count);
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

/// Parent and world matrix G = G_parent · L of every node (double precision: a quantized file's dequantization
/// scale is applied to integers of up to 16 bits).
struct NodeGraph {
  std::vector<int> parent;
  std::vector<Eigen::Matrix4d> world;
};

/// Phase 2a: the node hierarchy; a child out of range, a node with two parents or a cycle is an InvalidInput.
NodeGraph nodeGraph(const tinygltf::Model& m, const std::string& where) {
  const size_t N = m.nodes.size();
  NodeGraph g;
  g.parent.assign(N, -1);
  for (size_t i = 0; i < N; ++i)
    for (const int c : m.nodes[i].children) {
      if (c < 0 || c >= static_cast<int>(N))
        throw InvalidInput(where + ": node " + std::to_string(i) + ": child " + std::to_string(c) +
                           " out of range [0, " + std::to_string(N) + ")");
      if (g.parent[static_cast<size_t>(c)] >= 0)
        throw InvalidInput(where + ": node " + std::to_string(c) + " is a child of both node " +
                           std::to_string(g.parent[static_cast<size_t>(c)]) + " and node " + std::to_string(i));
      g.parent[static_cast<size_t>(c)] = static_cast<int>(i);
    }
  g.world.assign(N, Eigen::Matrix4d::Identity());
  std::vector<char> done(N, 0);
  for (size_t i = 0; i < N; ++i) {
    std::vector<size_t> chain;
    for (size_t n = i; !done[n]; n = static_cast<size_t>(g.parent[n])) {
      chain.push_back(n);
      if (chain.size() > N)
        throw InvalidInput(where + ": node " + std::to_string(i) + ": the node hierarchy has a cycle");
      if (g.parent[n] < 0) break;
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int p = g.parent[*it];
      const Eigen::Matrix4d L = nodeLocalMatrix(m.nodes[*it]);
      g.world[*it] = p >= 0 ? Eigen::Matrix4d(g.world[static_cast<size_t>(p)] * L) : L;
      done[*it] = 1;
    }
  }
  return g;
}

/// One placement of a mesh: the node that instances it (or -1 for a mesh no node instances, taken as is).
struct MeshInstance {
  int mesh = -1, node = -1;
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
  int skin = -1;  ///< the node's skin: a skinned mesh ignores the node's transform (glTF 2.0 §3.7.3.3)
  /// The transform applied to the instance's positions (identity for skinned meshes).
  Eigen::Matrix4d placement() const { return skin >= 0 ? Eigen::Matrix4d::Identity() : world; }
};

struct PrimRef {
  int mesh = -1, prim = -1;
  size_t instance = 0;  ///< into PrimitiveSet::instances
};

/// The primitives merged into the rig and the rig's targets: every TRIANGLES primitive of every mesh instance;
/// morph targets matched by name across meshes.
struct PrimitiveSet {
  int bestMesh = -1;                       ///< the mesh with the most morph targets
  int T = 0;                               ///< the rig's targets: bestMesh's, then new names of the other meshes
  std::vector<std::string> targetNames;    ///< T names (mesh.extras.targetNames, else "target<j>")
  std::vector<MeshInstance> instances;
  std::vector<PrimRef> prims;
  std::vector<std::vector<int>> columns;   ///< per mesh: the rig target (column of B) of each of its morph targets
  std::vector<bool> meshIncluded;          ///< per mesh: holds one of prims
  std::vector<std::string> unused;         ///< primitives that are not read
};

const char* modeName(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return "POINTS";
    case TINYGLTF_MODE_LINE:
      return "LINES";
    case TINYGLTF_MODE_LINE_LOOP:
      return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP:
      return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return "TRIANGLE_FAN";
    default:
      return "unknown";
  }
}

bool isTriangles(const tinygltf::Primitive& p) { return p.mode == TINYGLTF_MODE_TRIANGLES || p.mode == -1; }

/// Phase 2b: choose the primitives and the rig's targets (gltf_io.h, "Import"). A mesh whose primitives have
/// different morph-target counts is refused (glTF requires one count per mesh).
PrimitiveSet choosePrimitives(const tinygltf::Model& m, const std::string& where, const NodeGraph& graph) {
  PrimitiveSet s;
  std::vector<std::vector<std::string>> namesOfMesh(m.meshes.size());
  std::vector<int> countOfMesh(m.meshes.size(), 0);
  std::vector<bool> hasTriangles(m.meshes.size(), false);
  int bestCount = -1;
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    const auto& mesh = m.meshes[mi];
    const std::string ctx = where + ": mesh " + std::to_string(mi) + " (" + core::quoted(mesh.name) + ")";
    namesOfMesh[mi] = meshTargetNames(mesh, ctx);
    std::string counts;
    bool differ = false;
    int firstWithTargets = -1;
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const int nt = static_cast<int>(mesh.primitives[pi].targets.size());
      if (pi > 0 && nt != countOfMesh[mi]) differ = true;
      if (pi == 0) countOfMesh[mi] = nt;
      if (nt > 0 && firstWithTargets < 0) firstWithTargets = static_cast<int>(pi);
      counts += (pi ? ", primitive " : "primitive ") + std::to_string(pi) + ": " + std::to_string(nt);
      if (isTriangles(mesh.primitives[pi])) hasTriangles[mi] = true;
    }
    if (differ)
      throw InvalidInput(ctx + ": primitives have different morph target counts (" + counts +
                         "); glTF requires the same count in every primitive of a mesh");
    const int nt = countOfMesh[mi];
    if (!namesOfMesh[mi].empty() && nt > 0 && static_cast<int>(namesOfMesh[mi].size()) != nt)
      throw InvalidInput(ctx + ": extras.targetNames: expected " + std::to_string(nt) +
                         " names (one per morph target of primitive " + std::to_string(firstWithTargets) + "), got " +
                         std::to_string(namesOfMesh[mi].size()));
    if (namesOfMesh[mi].empty())
      for (int j = 0; j < nt; ++j) namesOfMesh[mi].push_back("target" + std::to_string(j));
    if (hasTriangles[mi] && nt > bestCount) {
      bestCount = nt;
      s.bestMesh = static_cast<int>(mi);
    }
  }
  if (s.bestMesh < 0) throw InvalidInput(where + ": expected at least one TRIANGLES mesh primitive, found none");
  // The rig's targets: the best mesh's in its order, then the names the other meshes add.
  s.targetNames = namesOfMesh[static_cast<size_t>(s.bestMesh)];
  std::map<std::string, int> column;
  for (size_t j = 0; j < s.targetNames.size(); ++j) column.emplace(s.targetNames[j], static_cast<int>(j));
  s.columns.resize(m.meshes.size());
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    if (!hasTriangles[mi]) continue;
    for (size_t j = 0; j < namesOfMesh[mi].size(); ++j) {
      const std::string& name = namesOfMesh[mi][j];
      if (static_cast<int>(mi) == s.bestMesh) {
        s.columns[mi].push_back(static_cast<int>(j));
        continue;
      }
      auto it = column.find(name);
      if (it == column.end()) {
        it = column.emplace(name, static_cast<int>(s.targetNames.size())).first;
        s.targetNames.push_back(name);
      }
      s.columns[mi].push_back(it->second);
    }
  }
  s.T = static_cast<int>(s.targetNames.size());
  // Instances: each node with a mesh, then each mesh no node instances (in mesh space).
  std::vector<bool> instanced(m.meshes.size(), false);
  for (size_t ni = 0; ni < m.nodes.size(); ++ni) {
    const int mi = m.nodes[ni].mesh;
    if (mi < 0) continue;
    if (mi >= static_cast<int>(m.meshes.size()))
      throw InvalidInput(where + ": node " + std::to_string(ni) + ": mesh " + std::to_string(mi) +
                         " out of range [0, " + std::to_string(m.meshes.size()) + ")");
    instanced[static_cast<size_t>(mi)] = true;
    s.instances.push_back({mi, static_cast<int>(ni), graph.world[ni], m.nodes[ni].skin});
  }
  for (size_t mi = 0; mi < m.meshes.size(); ++mi)
    if (!instanced[mi]) s.instances.push_back({static_cast<int>(mi), -1, Eigen::Matrix4d::Identity(), -1});
  s.meshIncluded.assign(m.meshes.size(), false);
  std::vector<bool> reported(m.meshes.size(), false);
  for (size_t k = 0; k < s.instances.size(); ++k) {
    const int mi = s.instances[k].mesh;
    const auto& mesh = m.meshes[static_cast<size_t>(mi)];
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      if (!isTriangles(mesh.primitives[pi])) {
        if (!reported[static_cast<size_t>(mi)])
          s.unused.push_back("mesh " + std::to_string(mi) + " (" + core::quoted(mesh.name) + ") primitive " +
                             std::to_string(pi) + ": mode " + modeName(mesh.primitives[pi].mode) +
                             " (only TRIANGLES is read)");
        continue;
      }
      s.prims.push_back({mi, static_cast<int>(pi), k});
      s.meshIncluded[static_cast<size_t>(mi)] = true;
    }
    reported[static_cast<size_t>(mi)] = true;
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
  int skinIndex = -1;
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
    if (si >= 0) {
      jj.skin = &m.skins[static_cast<size_t>(si)];
      jj.skinIndex = si;
    }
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
      if (jj.slot < 0 && isJawJointName(m.nodes[static_cast<size_t>(jn)].name)) jj.slot = static_cast<int>(k);
    }
  }
  if (jj.node >= 0 && jj.slot < 0)
    throw InvalidInput(fxw + ".jaw.joint: node " + std::to_string(jj.node) + " is not a joint of the mesh's skin");
  if (jj.slot >= 0) jj.node = jj.skin->joints[static_cast<size_t>(jj.slot)];
  return jj;
}

bool isIdentity(const Eigen::Matrix4d& M) { return M == Eigen::Matrix4d::Identity(); }

/// Positions and triangle indices of each chosen primitive, read, placed and checked before anything is allocated.
struct PrimitiveGeometry {
  std::vector<std::vector<float>> P;          ///< per primitive: nv x 3, placed (MeshInstance::placement)
  std::vector<std::vector<std::uint32_t>> I;  ///< per primitive: 3 F_k local vertex indices
  /// per primitive: an earlier primitive of the same instance with the very same attribute and target accessors
  /// (one vertex block drawn with several materials, as FacePlay's writer and other tools write it), whose vertices
  /// it indexes; -1 = its own vertices
  std::vector<int> sharedWith;
  std::vector<size_t> firstVertex;            ///< per primitive: its vertex block's first rig vertex
  size_t V = 0, F = 0;                        ///< totals
  bool anyUv = false;                         ///< some primitive has TEXCOORD_0 (the others get (0, 0))
  bool allColor = true;                       ///< every primitive has COLOR_0
};

/// Phase 4a: POSITION and indices of every chosen primitive (non-indexed primitives get 0..nv-1); positions go
/// through the instance's placement p' = G p; a mirroring placement (det < 0) reverses the triangles' winding, as
/// glTF requires, so that normals keep pointing out.
PrimitiveGeometry readPrimitiveGeometry(const Reader& rd, const PrimitiveSet& ps) {
  const tinygltf::Model& m = rd.m;
  PrimitiveGeometry g;
  g.P.resize(ps.prims.size());
  g.I.resize(ps.prims.size());
  g.sharedWith.assign(ps.prims.size(), -1);
  g.firstVertex.assign(ps.prims.size(), 0);
  for (size_t k = 0; k < ps.prims.size(); ++k) {
    const PrimRef& pr = ps.prims[k];
    const auto& prim = m.meshes[static_cast<size_t>(pr.mesh)].primitives[static_cast<size_t>(pr.prim)];
    const std::string pctx = "mesh " + std::to_string(pr.mesh) + " primitive " + std::to_string(pr.prim);
    for (size_t o = 0; o < k && g.sharedWith[k] < 0; ++o) {
      const PrimRef& po = ps.prims[o];
      const auto& other = m.meshes[static_cast<size_t>(po.mesh)].primitives[static_cast<size_t>(po.prim)];
      if (g.sharedWith[o] < 0 && po.instance == pr.instance && other.attributes == prim.attributes &&
          other.targets == prim.targets)
        g.sharedWith[k] = static_cast<int>(o);
    }
    const bool shared = g.sharedWith[k] >= 0;  // then only its indices, into the owner's vertices
    const size_t owner = shared ? static_cast<size_t>(g.sharedWith[k]) : k;
    g.firstVertex[k] = shared ? g.firstVertex[owner] : g.V;
    auto it = prim.attributes.find("POSITION");
    if (it == prim.attributes.end()) throw InvalidInput(rd.where + ": " + pctx + ": expected a POSITION attribute");
    if (!shared) g.P[k] = rd.floats(it->second, "POSITION", TINYGLTF_TYPE_VEC3);
    const size_t nv = g.P[owner].size() / 3;
    const Eigen::Matrix4d G = ps.instances[pr.instance].placement();
    if (!shared && !isIdentity(G))
      for (size_t i = 0; i < nv; ++i) {
        const Eigen::Vector4d p(g.P[k][3 * i], g.P[k][3 * i + 1], g.P[k][3 * i + 2], 1.0);
        const Eigen::Vector4d q = G * p;
        for (int c = 0; c < 3; ++c) g.P[k][3 * i + static_cast<size_t>(c)] = static_cast<float>(q(c));
      }
    if (prim.indices >= 0) {
      g.I[k] = rd.indices(prim.indices, "indices", nv);
    } else {
      g.I[k].resize(nv);
      for (size_t i = 0; i < nv; ++i) g.I[k][i] = static_cast<std::uint32_t>(i);
    }
    if (g.I[k].size() % 3 != 0)
      throw InvalidInput(rd.where + ": " + pctx + ": expected a multiple of 3 indices for TRIANGLES, got " +
                         std::to_string(g.I[k].size()));
    if (G.topLeftCorner<3, 3>().determinant() < 0)
      for (size_t t = 0; t + 2 < g.I[k].size(); t += 3) std::swap(g.I[k][t + 1], g.I[k][t + 2]);
    if (prim.attributes.find("TEXCOORD_0") != prim.attributes.end()) g.anyUv = true;
    if (prim.attributes.find("COLOR_0") == prim.attributes.end()) g.allColor = false;
    if (!shared) g.V += nv;
    g.F += g.I[k].size() / 3;
    if (g.V > rd.limits.maxVertices)
      throw InvalidInput(rd.where + ": " + pctx + ": " + std::to_string(g.V) + " vertices in the primitives so far " +
                         "exceed the limit of " + std::to_string(rd.limits.maxVertices) + " (--max-vertices)");
  }
  if (static_cast<size_t>(ps.T) > rd.limits.maxTargets)
    throw InvalidInput(rd.where + ": mesh " + std::to_string(ps.bestMesh) + ": " + std::to_string(ps.T) +
                       " morph targets exceed the limit of " + std::to_string(rd.limits.maxTargets) + " (--max-targets)");
  return g;
}

/// The skin weights gathered with the geometry: the jaw's s_v and the 4 strongest influences of every vertex.
struct SkinWeights {
  Eigen::VectorXf s;  ///< V values (0 on primitives without JOINTS_0/WEIGHTS_0)
  bool any = false;   ///< some primitive had them
  JointIndices joints;   ///< V x 4 glTF joint slots of the mesh node's skin (0 where unweighted)
  JointWeights weights;  ///< V x 4, renormalized to sum 1 (all 0 on primitives of no skin)
};

/// The 4 strongest (joint slot, weight) pairs of vertex i over every JOINTS_n / WEIGHTS_n set, renormalized. A
/// weighted slot that is no integer in [0, INT_MAX] (NaN, 2.5, 1e30: file data, converted range-checked) is refused
/// as InvalidInput naming the attribute, the vertex and the value; the skin check then bounds it by the joint count.
void strongestInfluences(const std::vector<std::vector<float>>& J, const std::vector<std::vector<float>>& W, size_t i,
                         const std::string& where, int* joints, float* weights) {
  std::vector<std::pair<float, int>> inf;
  for (size_t set = 0; set < J.size(); ++set)
    for (size_t c = 0; c < 4; ++c) {
      const float w = W[set][4 * i + c];
      if (!(w > 0.0f)) continue;
      const float slot = J[set][4 * i + c];
      const std::optional<long long> s = integralValue(slot, 0, std::numeric_limits<int>::max());
      if (!s)
        throw InvalidInput(where + ": JOINTS_" + std::to_string(set) + " of vertex " + std::to_string(i) + ": expected " +
                           "a joint slot (an integer >= 0), got " + describe(slot));
      inf.emplace_back(w, static_cast<int>(*s));
    }
  std::stable_sort(inf.begin(), inf.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  float sum = 0.0f;
  for (size_t c = 0; c < 4 && c < inf.size(); ++c) sum += inf[c].first;
  for (size_t c = 0; c < 4; ++c) {
    joints[c] = c < inf.size() ? inf[c].second : 0;
    weights[c] = c < inf.size() && sum > 0.0f ? inf[c].first / sum : 0.0f;
  }
}

/// Phase 4b: concatenate the primitives into rig.n, rig.triangles, rig.uv and B (morph deltas by the rig column
/// of their name, through the linear part of the placement: d' = L d, no translation); gather the skin weights of
/// the instances skinned by the mesh node's skin.
SkinWeights fillGeometry(const Reader& rd, const PrimitiveSet& ps, const PrimitiveGeometry& g, const JawJoint& jj,
                         Rig& rig, const Progress& progress) {
  const tinygltf::Model& m = rd.m;
  rig.n.resize(static_cast<Eigen::Index>(g.V), 3);
  rig.triangles.resize(static_cast<Eigen::Index>(g.F), 3);
  rig.B = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(3 * g.V), ps.T);
  if (g.anyUv) rig.uv = TexCoords::Zero(static_cast<Eigen::Index>(g.V), 2);
  if (g.allColor) rig.colors.resize(static_cast<Eigen::Index>(g.V), 3);
  SkinWeights sw;
  sw.s = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(g.V));
  sw.joints = JointIndices::Zero(static_cast<Eigen::Index>(g.V), 4);
  sw.weights = JointWeights::Zero(static_cast<Eigen::Index>(g.V), 4);
  size_t v0 = 0, f0 = 0;
  for (size_t k = 0; k < ps.prims.size(); ++k) {
    const PrimRef& pr = ps.prims[k];
    const auto& prim = m.meshes[static_cast<size_t>(pr.mesh)].primitives[static_cast<size_t>(pr.prim)];
    const MeshInstance& inst = ps.instances[pr.instance];
    if (g.sharedWith[k] >= 0) {  // the owner filled the vertices: only the triangles
      for (size_t t = 0; t < g.I[k].size() / 3; ++t)
        for (int c = 0; c < 3; ++c)
          rig.triangles(static_cast<Eigen::Index>(f0 + t), c) =
              static_cast<int>(g.firstVertex[k] + g.I[k][3 * t + static_cast<size_t>(c)]);
      f0 += g.I[k].size() / 3;
      continue;
    }
    const size_t nv = g.P[k].size() / 3;
    for (size_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c) rig.n(static_cast<Eigen::Index>(v0 + i), c) = g.P[k][3 * i + static_cast<size_t>(c)];
    for (size_t t = 0; t < g.I[k].size() / 3; ++t)
      for (int c = 0; c < 3; ++c)
        rig.triangles(static_cast<Eigen::Index>(f0 + t), c) =
            static_cast<int>(v0 + g.I[k][3 * t + static_cast<size_t>(c)]);
    if (g.anyUv && prim.attributes.count("TEXCOORD_0")) {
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
    const Eigen::Matrix3d L = inst.placement().topLeftCorner<3, 3>();
    const bool linear = !L.isIdentity(0.0);
    const std::vector<int>& column = ps.columns[static_cast<size_t>(pr.mesh)];
    for (size_t j = 0; j < prim.targets.size(); ++j) {
      auto it = prim.targets[j].find("POSITION");
      if (it == prim.targets[j].end()) continue;
      auto d = rd.floats(it->second, "target " + std::to_string(j) + " POSITION", TINYGLTF_TYPE_VEC3, nv);
      if (linear)
        for (size_t i = 0; i < nv; ++i) {
          const Eigen::Vector3d q = L * Eigen::Vector3d(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
          for (int c = 0; c < 3; ++c) d[3 * i + static_cast<size_t>(c)] = static_cast<float>(q(c));
        }
      std::memcpy(rig.B.col(column[j]).data() + 3 * v0, d.data(), d.size() * sizeof(float));
    }
    if (jj.skinIndex >= 0 && inst.skin == jj.skinIndex && prim.attributes.count("JOINTS_0") &&
        prim.attributes.count("WEIGHTS_0")) {
      std::vector<std::vector<float>> J, W;
      for (int set = 0;; ++set) {
        const std::string js = "JOINTS_" + std::to_string(set), ws = "WEIGHTS_" + std::to_string(set);
        if (!prim.attributes.count(js) || !prim.attributes.count(ws)) break;
        J.push_back(rd.floats(prim.attributes.at(js), js, TINYGLTF_TYPE_VEC4, nv));
        W.push_back(rd.floats(prim.attributes.at(ws), ws, TINYGLTF_TYPE_VEC4, nv));
      }
      for (size_t i = 0; i < nv; ++i) {
        const auto row = static_cast<Eigen::Index>(v0 + i);
        float s = 0.0f;
        for (size_t set = 0; set < J.size(); ++set)
          for (size_t c = 0; c < 4; ++c)
            // compared as float: no float-to-int conversion of file data
            if (J[set][4 * i + c] == static_cast<float>(jj.slot)) s += W[set][4 * i + c];
        sw.s(row) = s;
        strongestInfluences(J, W, i, rd.where, sw.joints.row(row).data(), sw.weights.row(row).data());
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
    jaw.pivot = nodeLocalMatrix(rd.m.nodes[static_cast<size_t>(jj.node)]).block<3, 1>(0, 3).cast<float>();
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
      throw InvalidInput(jw + "." + key + ": " + core::quoted(name) +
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
  const auto floats = checkedMul(3 * V, names.size());
  if (names.size() > rd.limits.maxTargets || !floats || *floats > rd.limits.matrixBytes() / 4)
    throw InvalidInput(iw + ": " + std::to_string(names.size()) + " identity modes of " + std::to_string(V) +
                       " vertices exceed the limit of " + std::to_string(rd.limits.maxTargets) +
                       " modes (--max-targets) or " + std::to_string(rd.limits.matrixBytes()) + " bytes");
  IdentityBasis basis;
  basis.names = names;
  basis.I.resize(static_cast<Eigen::Index>(3 * V), static_cast<Eigen::Index>(names.size()));
  for (size_t k = 0; k < accs.size(); ++k) {
    const auto d = rd.floats(accs[k], "identity " + core::quoted(names[k]), TINYGLTF_TYPE_VEC3, V);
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

/// A node's TRS; a matrix node is decomposed (T · R · S, exact for the TRS-decomposable matrices glTF allows).
NodePose nodePose(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return decomposeTrs(nodeLocalMatrix(n));
  NodePose p;
  if (n.translation.size() == 3) p.t = Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]).cast<float>();
  if (n.rotation.size() == 4)
    p.r = Eigen::Quaternionf(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                             static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
  if (n.scale.size() == 3) p.s = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]).cast<float>();
  return p;
}

/// The glTF node → Skin::nodes index of a kept skin (-1: not a skeleton node).
struct SkinNodes {
  std::vector<int> skinNodeOf;  ///< per glTF node
};

/// Animation channels on a TRS path of a skeleton node of skin `skinIndex` (which nodes they move).
bool animatesSkeleton(const tinygltf::Model& m, const std::vector<bool>& inSkeleton) {
  for (const auto& a : m.animations)
    for (const auto& c : a.channels)
      if (c.target_path != "weights" && c.target_node >= 0 && c.target_node < static_cast<int>(inSkeleton.size()) &&
          inSkeleton[static_cast<size_t>(c.target_node)])
        return true;
  return false;
}

/// Phase 6b: the mesh node's skin as a Skin (skin.h), unless it is only the jaw: kept when a joint other than the
/// jaw and its ancestors carries weight or an animation moves a skeleton node. Fills `map` (glTF node → skin node).
Skin readSkin(const Reader& rd, const NodeGraph& graph, const JawJoint& jj, const SkinWeights& sw, SkinNodes& map) {
  const tinygltf::Model& m = rd.m;
  Skin skin;
  map.skinNodeOf.assign(m.nodes.size(), -1);
  if (!jj.skin || !sw.any) return skin;
  const auto& joints = jj.skin->joints;
  // The skeleton: every joint and its ancestors.
  std::vector<bool> inSkeleton(m.nodes.size(), false);
  for (const int jn : joints)
    for (int n = jn; n >= 0 && !inSkeleton[static_cast<size_t>(n)]; n = graph.parent[static_cast<size_t>(n)])
      inSkeleton[static_cast<size_t>(n)] = true;
  // Only the jaw? (the jaw joint and its ancestors carry all the weight, and nothing is animated)
  std::vector<bool> jawChain(m.nodes.size(), false);
  for (int n = jj.node; n >= 0; n = graph.parent[static_cast<size_t>(n)]) jawChain[static_cast<size_t>(n)] = true;
  bool more = animatesSkeleton(m, inSkeleton);
  for (Eigen::Index v = 0; v < sw.weights.rows() && !more; ++v)
    for (int c = 0; c < 4; ++c) {
      const int slot = sw.joints(v, c);
      if (sw.weights(v, c) > 0.0f && slot >= 0 && slot < static_cast<int>(joints.size()) &&
          !jawChain[static_cast<size_t>(joints[static_cast<size_t>(slot)])])
        more = true;
    }
  if (!more) return skin;
  // Parents before children: by depth, then by node index.
  std::vector<std::pair<int, int>> order;  // (depth, node)
  for (size_t n = 0; n < m.nodes.size(); ++n)
    if (inSkeleton[n]) {
      int depth = 0;
      for (int p = graph.parent[n]; p >= 0; p = graph.parent[static_cast<size_t>(p)]) ++depth;
      order.emplace_back(depth, static_cast<int>(n));
    }
  std::sort(order.begin(), order.end());
  for (const auto& [depth, n] : order) {
    map.skinNodeOf[static_cast<size_t>(n)] = static_cast<int>(skin.nodes.size());
    SkinNode sn;
    sn.name = m.nodes[static_cast<size_t>(n)].name.empty() ? "node" + std::to_string(n)
                                                           : m.nodes[static_cast<size_t>(n)].name;
    const int p = graph.parent[static_cast<size_t>(n)];
    sn.parent = p >= 0 ? map.skinNodeOf[static_cast<size_t>(p)] : -1;
    sn.rest = nodePose(m.nodes[static_cast<size_t>(n)]);
    skin.nodes.push_back(sn);
  }
  skin.name = jj.skin->name.empty() ? "skin" + std::to_string(jj.skinIndex) : jj.skin->name;
  for (const int jn : joints) skin.joints.push_back(map.skinNodeOf[static_cast<size_t>(jn)]);
  skin.inverseBind.assign(joints.size(), Eigen::Matrix4f::Identity());
  if (jj.skin->inverseBindMatrices >= 0) {
    const auto ibm = rd.floats(jj.skin->inverseBindMatrices, "inverseBindMatrices", TINYGLTF_TYPE_MAT4, joints.size());
    for (size_t j = 0; j < joints.size(); ++j)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) skin.inverseBind[j](r, c) = ibm[16 * j + static_cast<size_t>(4 * c + r)];
  }
  skin.vertexJoints = sw.joints;
  skin.vertexWeights = sw.weights;
  for (Eigen::Index v = 0; v < sw.joints.rows(); ++v)
    for (int c = 0; c < 4; ++c)
      if (sw.joints(v, c) < 0 || sw.joints(v, c) >= static_cast<int>(joints.size()))
        throw InvalidInput(rd.where + ": skin " + core::quoted(skin.name) + ": vertex " + std::to_string(v) + ": joint " +
                           std::to_string(sw.joints(v, c)) + " out of range [0, " + std::to_string(joints.size()) +
                           ")");
  return skin;
}

/// Phase 8b: the translation / rotation / scale channels of each animation on the kept skin's nodes, as skeletal
/// clips (named like the animation); channels on other nodes are listed as unused.
/// The sampler of an animation channel; InvalidInput when its index is out of range.
const tinygltf::AnimationSampler& channelSampler(const tinygltf::Animation& anim, const tinygltf::AnimationChannel& ch,
                                                 const std::string& aw) {
  if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
    throw InvalidInput(aw + ": channel sampler " + std::to_string(ch.sampler) + " out of range [0, " +
                       std::to_string(anim.samplers.size()) + ")");
  return anim.samplers[static_cast<size_t>(ch.sampler)];
}

/// A sampler unpacked (the one reading of a glTF sampler: TRS and weight channels): interpolation, the K key times
/// and the output, K · per · elementsPerKey elements of `outType` (per = 3 for CUBICSPLINE: in-tangent, value,
/// out-tangent of every key; 1 otherwise).
struct SamplerKeys {
  Interpolation interpolation = Interpolation::Linear;
  std::vector<float> times, out;
  size_t per = 1;
};
SamplerKeys readSamplerKeys(const Reader& rd, const tinygltf::AnimationSampler& smp, const std::string& aw,
                            const std::string& outLabel, int outType, size_t elementsPerKey) {
  SamplerKeys k;
  k.interpolation = parseInterpolation(smp.interpolation, aw);
  k.times = rd.floats(smp.input, "animation input", TINYGLTF_TYPE_SCALAR);
  k.per = k.interpolation == Interpolation::CubicSpline ? 3 : 1;
  k.out = rd.floats(smp.output, outLabel, outType, k.times.size() * k.per * elementsPerKey);
  return k;
}

std::vector<SkeletalClip> readSkeletalClips(const Reader& rd, const Skin& skin, const SkinNodes& map,
                                            std::vector<std::string>& unused) {
  const tinygltf::Model& m = rd.m;
  std::vector<SkeletalClip> clips;
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    const auto& anim = m.animations[ai];
    const std::string aw = rd.where + ": animation " + std::to_string(ai) + " (" + core::quoted(anim.name) + ")";
    SkeletalClip sc;
    sc.name = anim.name.empty() ? "animation" + std::to_string(ai) : anim.name;
    size_t other = 0;
    for (const auto& ch : anim.channels) {
      if (ch.target_path == "weights") continue;
      const int sn = ch.target_node >= 0 && ch.target_node < static_cast<int>(map.skinNodeOf.size())
                         ? map.skinNodeOf[static_cast<size_t>(ch.target_node)]
                         : -1;
      if (sn < 0) {  // every node -1 without a kept skin (readSkin)
        ++other;
        continue;
      }
      const tinygltf::AnimationSampler& smp = channelSampler(anim, ch, aw);
      NodeTrack tr;
      tr.node = sn;
      tr.path = parseEnum(kNodePathNames, ch.target_path, aw + ": channel target path");
      Clip& k = tr.keys;
      k.name = sc.name;
      const int nc = tr.path == NodePath::Rotation ? 4 : 3;
      const SamplerKeys sk = readSamplerKeys(rd, smp, aw, "animation output (" + ch.target_path + ")",
                                             nc == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, 1);
      k.interpolation = sk.interpolation;
      const std::vector<float>& times = sk.times;
      const std::vector<float>& out = sk.out;
      const size_t K = times.size(), per = sk.per;
      k.channels = nc == 4 ? std::vector<std::string>{"x", "y", "z", "w"} : std::vector<std::string>{"x", "y", "z"};
      k.times.assign(times.begin(), times.end());
      k.values.resize(static_cast<Eigen::Index>(K), nc);
      if (per == 3) {
        k.inTangents.resize(static_cast<Eigen::Index>(K), nc);
        k.outTangents.resize(static_cast<Eigen::Index>(K), nc);
      }
      for (size_t e = 0; e < K; ++e)
        for (int c = 0; c < nc; ++c) {
          const auto ek = static_cast<Eigen::Index>(e);
          const size_t nc_ = static_cast<size_t>(nc), cc = static_cast<size_t>(c);
          if (per == 3) {
            k.inTangents(ek, c) = out[(3 * e + 0) * nc_ + cc];
            k.values(ek, c) = out[(3 * e + 1) * nc_ + cc];
            k.outTangents(ek, c) = out[(3 * e + 2) * nc_ + cc];
          } else {
            k.values(ek, c) = out[e * nc_ + cc];
          }
        }
      sc.tracks.push_back(std::move(tr));
    }
    if (other > 0)
      unused.push_back("animation " + std::to_string(ai) + " (" + core::quoted(anim.name) + "): " + std::to_string(other) +
                       " channel(s) on nodes outside the rig's skeleton (node animation is not played)");
    if (sc.tracks.empty()) continue;
    sc.validate(skin, aw);
    clips.push_back(std::move(sc));
  }
  return clips;
}

/// Phase 9: the rest pose from the default weights (the mesh node's `weights`, else the mesh's): x_c = the
/// default weight of control c's primary target; empty when every default is 0.
Eigen::VectorXf readRestPose(const tinygltf::Model& m, const PrimitiveSet& ps, const MeshNodes& mn,
                             const RigRules& rules, const std::string& where) {
  std::vector<double> w = m.meshes[static_cast<size_t>(ps.bestMesh)].weights;
  if (mn.meshNode >= 0 && !m.nodes[static_cast<size_t>(mn.meshNode)].weights.empty())
    w = m.nodes[static_cast<size_t>(mn.meshNode)].weights;
  if (w.empty()) return Eigen::VectorXf();
  const size_t nt = ps.columns[static_cast<size_t>(ps.bestMesh)].size();
  if (w.size() != nt)
    throw InvalidInput(where + ": mesh " + std::to_string(ps.bestMesh) + ": weights: expected " + std::to_string(nt) +
                       " default weights (one per morph target), got " + std::to_string(w.size()));
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rules.nControls());
  bool any = false;
  for (int j = 0; j < rules.nTargets() && j < static_cast<int>(nt); ++j) {
    const auto& r = rules.targets[static_cast<size_t>(j)];
    if (r.kind != TargetKind::Primary || r.control < 0 || r.control >= rules.nControls()) continue;
    if (!std::isfinite(w[static_cast<size_t>(j)]))
      throw InvalidInput(where + ": mesh " + std::to_string(ps.bestMesh) + ": weights[" + std::to_string(j) +
                         "]: expected a finite value, got " + describe(w[static_cast<size_t>(j)]));
    x(r.control) = static_cast<float>(w[static_cast<size_t>(j)]);
    any = any || x(r.control) != 0.0f;
  }
  return any ? x : Eigen::VectorXf();
}

/// The encoded bytes of each image tinygltf loaded (data: uri, bufferView or confined file) and why the ones that
/// did not decode failed; filled by captureImage while tinygltf parses.
struct ImageCapture {
  std::map<int, std::vector<std::uint8_t>> encoded;
  std::map<int, std::string> errors;
};

/// tinygltf's image callback: keeps the bytes and decodes them to RGBA (tinygltf::LoadImageData, stb: PNG, JPEG);
/// an image that does not decode is recorded, never a failed file (readSurface lists it as unused).
bool captureImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void* self) {
  auto& cap = *static_cast<ImageCapture*>(self);
  cap.encoded[index].assign(bytes, bytes + std::max(size, 0));
  std::string err, warn;
  if (!tinygltf::LoadImageData(image, index, &err, &warn, 0, 0, bytes, size, nullptr)) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    cap.errors[index] = err.empty() ? std::string("stb_image cannot decode it") : err;
    image->image.clear();
  }
  return true;
}

/// "image/png" or "image/jpeg" from the bytes' signature, else "".
std::string imageMimeType(const std::vector<std::uint8_t>& b) {
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0) return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  return "";
}

/// glTF texture `ti` as a decoded Texture, or a reason why it cannot be drawn.
std::optional<Texture> readTexture(const tinygltf::Model& m, const ImageCapture& cap, int ti, std::string& why) {
  const auto& gt = m.textures[static_cast<size_t>(ti)];
  const int si = gt.source;
  if (si < 0 || si >= static_cast<int>(m.images.size())) {
    why = "texture " + std::to_string(ti) + ": source " + std::to_string(si) + " out of range [0, " +
          std::to_string(m.images.size()) + ")";
    return std::nullopt;
  }
  const auto& im = m.images[static_cast<size_t>(si)];
  const std::string ictx = "image " + std::to_string(si) + " (" + quoted(im.name.empty() ? im.uri : im.name) + ")";
  const auto enc = cap.encoded.find(si);
  if (enc == cap.encoded.end()) {
    why = ictx + ": not loaded (uri " + quoted(im.uri) + " not found beside the file)";
    return std::nullopt;
  }
  if (const auto e = cap.errors.find(si); e != cap.errors.end()) {
    why = ictx + ": does not decode: " + e->second;
    return std::nullopt;
  }
  Texture t;
  t.mimeType = imageMimeType(enc->second);
  if (t.mimeType.empty()) {
    why = ictx + ": expected a PNG or JPEG image (glTF 2.0 core), got other bytes";
    return std::nullopt;
  }
  const size_t px = static_cast<size_t>(std::max(im.width, 0)) * static_cast<size_t>(std::max(im.height, 0));
  const size_t bytesPer = im.bits == 16 ? 2 : 1;
  if (im.component != 4 || px == 0 || im.image.size() != px * 4 * bytesPer) {
    why = ictx + ": decoded to an unexpected layout (" + std::to_string(im.width) + "x" + std::to_string(im.height) +
          ", " + std::to_string(im.component) + " components of " + std::to_string(im.bits) + " bits)";
    return std::nullopt;
  }
  t.name = gt.name.empty() ? im.name : gt.name;
  t.encoded = enc->second;
  t.width = im.width;
  t.height = im.height;
  t.rgba.resize(px * 4);
  for (size_t i = 0; i < px * 4; ++i) t.rgba[i] = im.image[i * bytesPer + bytesPer - 1];  // 16-bit: the high byte
  if (gt.sampler >= 0 && gt.sampler < static_cast<int>(m.samplers.size())) {
    const auto& sm = m.samplers[static_cast<size_t>(gt.sampler)];
    t.wrapS = sm.wrapS;
    t.wrapT = sm.wrapT;
    t.magFilter = sm.magFilter;
    t.minFilter = sm.minFilter;
  }
  return t;
}

/// Phase 10: the surface (material.h): every material of the file (base colour factor, base colour texture on
/// TEXCOORD_0, alphaMode, doubleSided) and one triangle range per merged primitive with its material. Nothing
/// when no primitive has a material. What cannot be drawn (a texture index out of range, an image that does not
/// decode or is not PNG / JPEG, another texCoord set, the other PBR textures) is listed as unused, by name.
Surface readSurface(const tinygltf::Model& m, const ImageCapture& cap, const PrimitiveSet& ps,
                    const PrimitiveGeometry& g, bool hasUv, std::vector<std::string>& unused) {
  Surface surf;
  const int M = static_cast<int>(m.materials.size());
  bool any = false;
  for (const PrimRef& pr : ps.prims)
    any = any || m.meshes[static_cast<size_t>(pr.mesh)].primitives[static_cast<size_t>(pr.prim)].material >= 0;
  if (!any) return surf;
  std::map<int, std::pair<int, std::string>> textureOf;  // glTF texture → surf.textures index, or -1 and why not
  for (int k = 0; k < M; ++k) {
    const auto& gm = m.materials[static_cast<size_t>(k)];
    const std::string mctx = "material " + std::to_string(k) + " (" + quoted(gm.name) + ")";
    Material mat;
    mat.name = gm.name;
    const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4)
      for (int c = 0; c < 4; ++c)
        mat.baseColor(c) = std::isfinite(f[static_cast<size_t>(c)])
                               ? static_cast<float>(std::clamp(f[static_cast<size_t>(c)], 0.0, 1.0))
                               : 1.0f;
    mat.alphaMode = gm.alphaMode == "MASK" || gm.alphaMode == "BLEND" ? gm.alphaMode : "OPAQUE";
    mat.alphaCutoff = std::isfinite(gm.alphaCutoff) && gm.alphaCutoff >= 0 ? static_cast<float>(gm.alphaCutoff) : 0.5f;
    mat.doubleSided = gm.doubleSided;
    const auto& bct = gm.pbrMetallicRoughness.baseColorTexture;
    const int ti = bct.index;
    if (ti >= 0) {
      std::string why;
      if (ti >= static_cast<int>(m.textures.size())) {
        why = "texture " + std::to_string(ti) + " out of range [0, " + std::to_string(m.textures.size()) + ")";
      } else if (bct.texCoord != 0) {
        why = "texCoord " + std::to_string(bct.texCoord) + " (only TEXCOORD_0 is read)";
      } else if (!hasUv) {
        why = "the mesh has no TEXCOORD_0";
      } else {
        auto it = textureOf.find(ti);
        if (it == textureOf.end()) {
          std::optional<Texture> t = readTexture(m, cap, ti, why);
          if (t) surf.textures.push_back(std::move(*t));
          it = textureOf.emplace(ti, std::make_pair(t ? static_cast<int>(surf.textures.size()) - 1 : -1, why)).first;
        }
        mat.baseColorTexture = it->second.first;
        why = it->second.second;
      }
      if (mat.baseColorTexture < 0)
        unused.push_back(mctx + ": baseColorTexture: " + why + " (drawn with its base colour factor)");
    }
    const std::pair<const char*, int> others[] = {
        {"metallicRoughnessTexture", gm.pbrMetallicRoughness.metallicRoughnessTexture.index},
        {"normalTexture", gm.normalTexture.index},
        {"occlusionTexture", gm.occlusionTexture.index},
        {"emissiveTexture", gm.emissiveTexture.index}};
    for (const auto& [what, index] : others)
      if (index >= 0) unused.push_back(mctx + ": " + what + " (only the base colour is drawn)");
    surf.materials.push_back(std::move(mat));
  }
  if (surf.materials.empty()) surf.materials.emplace_back();  // every primitive's material out of range
  int f0 = 0;
  for (size_t k = 0; k < ps.prims.size(); ++k) {
    const PrimRef& pr = ps.prims[k];
    int mi = m.meshes[static_cast<size_t>(pr.mesh)].primitives[static_cast<size_t>(pr.prim)].material;
    if (mi >= M) {
      unused.push_back("mesh " + std::to_string(pr.mesh) + " primitive " + std::to_string(pr.prim) + ": material " +
                       std::to_string(mi) + " out of range [0, " + std::to_string(M) + ") (drawn without one)");
      mi = -1;
    }
    const int nt = static_cast<int>(g.I[k].size() / 3);
    surf.ranges.push_back({f0, nt, mi});
    f0 += nt;
  }
  return surf;
}

/// The weights keys of one animation on the rig's targets: the weights channels of its mesh nodes merged by the
/// rig column of each mesh's targets (first channel wins); channels with other key times are listed as unused.
struct WeightKeys {
  Interpolation interpolation = Interpolation::Linear;
  std::vector<float> times;
  std::vector<float> out;  ///< K · per · T (per = 3 for CUBICSPLINE: in-tangent, value, out-tangent)
};

/// One animation's `weights` channels as a control clip: x_c at key k = the output weight of c's primary target.
Clip readClip(const WeightKeys& wk, const std::string& aw, const std::string& defaultName, const json& decl,
              const RigRules& rules, const std::vector<int>& primaryOf, int T) {
  Clip clip;
  clip.interpolation = wk.interpolation;
  const size_t K = wk.times.size();
  const size_t per = clip.interpolation == Interpolation::CubicSpline ? 3 : 1;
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
  clip.times.assign(wk.times.begin(), wk.times.end());
  clip.values.resize(static_cast<Eigen::Index>(K), C);
  if (per == 3) {
    clip.inTangents.resize(static_cast<Eigen::Index>(K), C);
    clip.outTangents.resize(static_cast<Eigen::Index>(K), C);
  }
  const size_t Ts = static_cast<size_t>(T);
  const auto& out = wk.out;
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

/// The merged weights keys of animation `anim` (false when it has no weights channel on a mesh node).
bool readWeightKeys(const Reader& rd, const tinygltf::Animation& anim, const std::string& aw, const PrimitiveSet& ps,
                    const MeshNodes& mn, WeightKeys& wk, std::vector<std::string>& unused) {
  const tinygltf::Model& m = rd.m;
  bool first = true;
  std::vector<char> written;
  for (const auto& ch : anim.channels) {
    if (ch.target_path != "weights" || ch.target_node < 0 || ch.target_node >= static_cast<int>(m.nodes.size()) ||
        !mn.isMesh[static_cast<size_t>(ch.target_node)])
      continue;
    const tinygltf::AnimationSampler& smp = channelSampler(anim, ch, aw);
    const int mesh = m.nodes[static_cast<size_t>(ch.target_node)].mesh;
    const std::vector<int>& column = ps.columns[static_cast<size_t>(mesh)];
    const size_t Tm = column.size();
    const SamplerKeys sk = readSamplerKeys(rd, smp, aw, "animation output (weights)", TINYGLTF_TYPE_SCALAR, Tm);
    const Interpolation interp = sk.interpolation;
    const std::vector<float>& times = sk.times;
    const std::vector<float>& out = sk.out;
    const size_t per = sk.per, K = times.size();
    if (first) {
      wk.interpolation = interp;
      wk.times = times;
      wk.out.assign(K * per * static_cast<size_t>(ps.T), 0.0f);
      written.assign(static_cast<size_t>(ps.T), 0);
      first = false;
    } else if (times != wk.times || interp != wk.interpolation) {
      unused.push_back(aw.substr(rd.where.size() + 2) + ": weights channel on node " +
                       std::to_string(ch.target_node) +
                       " has other key times or interpolation than the animation's first (not merged)");
      continue;
    }
    const size_t T = static_cast<size_t>(ps.T);
    for (size_t j = 0; j < Tm; ++j) {
      const size_t col = static_cast<size_t>(column[j]);
      if (written[col]) continue;
      written[col] = 1;
      for (size_t r = 0; r < K * per; ++r) wk.out[r * T + col] = out[r * Tm + j];
    }
  }
  return !first;
}

/// Phase 8: every animation with `weights` channels on mesh nodes becomes a control clip (readClip), named and
/// given channels by extras.fplay.clips[i] (default: the animation's name, every control). Each is validated.
std::vector<Clip> readClips(const Reader& rd, const json& fx, const std::string& fxw, const RigRules& rules,
                            const PrimitiveSet& ps, const MeshNodes& mn, std::vector<std::string>& unused) {
  const tinygltf::Model& m = rd.m;
  const std::map<int, json> decls = clipDeclarations(fx, fxw, m.animations.size());
  const std::vector<int> primaryOf = primaryTargets(rules);
  std::vector<Clip> clips;
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    const auto& anim = m.animations[ai];
    const std::string aw = rd.where + ": animation " + std::to_string(ai) + " (" + core::quoted(anim.name) + ")";
    WeightKeys wk;
    if (!readWeightKeys(rd, anim, aw, ps, mn, wk, unused)) continue;
    const auto it = decls.find(static_cast<int>(ai));
    clips.push_back(readClip(wk, aw, anim.name.empty() ? "animation" + std::to_string(ai) : anim.name,
                             it != decls.end() ? it->second : json::object(), rules, primaryOf, ps.T));
  }
  return clips;
}

/// The parsed model with what the extension decoding found unused.
struct ParsedModel {
  tinygltf::Model m;
  std::vector<std::string> unused;
  ImageCapture images;
};

Rig importModel(const ParsedModel& pm, const std::string& where, const Progress& progress, const ReadLimits& limits) {
  limits.validate(where);
  const tinygltf::Model& m = pm.m;
  const Reader rd{m, where, limits};
  report(progress, "import glTF", 0.0);
  const json fx = readExtras(m, where);
  const std::string fxw = where + ": extras.fplay";
  if (jsonGet<bool>(fx, "clipsOnly", fxw, false))
    throw InvalidInput(where + ": a clip file for rig " + quoted(jsonGet<std::string>(fx, "name", fxw, "")) +
                       " (animations only, no geometry): import it as a clip, or open the rig itself");
  const json fxJaw = fx.contains("jaw") ? fx["jaw"] : json();
  const NodeGraph graph = nodeGraph(m, where);
  const PrimitiveSet ps = choosePrimitives(m, where, graph);
  const MeshNodes mn = findMeshNodes(m, ps);
  const JawJoint jj = findJawJoint(m, mn, fxJaw, where, fxw);
  const PrimitiveGeometry g = readPrimitiveGeometry(rd, ps);
  report(progress, "import glTF", 0.2);

  Rig rig;
  rig.unused = pm.unused;
  rig.unused.insert(rig.unused.end(), ps.unused.begin(), ps.unused.end());
  const SkinWeights sw = fillGeometry(rd, ps, g, jj, rig, progress);
  rig.targetNames = ps.targetNames;
  rig.rules = readRules(fx, fxw, ps);
  if (jj.slot >= 0 || fxJaw.is_object()) rig.jaw = readJaw(rd, jj, sw, fxJaw, fxw, rig.rules);
  SkinNodes skinNodes;
  rig.skin = readSkin(rd, graph, jj, sw, skinNodes);
  if (fx.contains("identity")) rig.identity = readIdentity(rd, fx["identity"], fxw, g.V);
  rig.clips = readClips(rd, fx, fxw, rig.rules, ps, mn, rig.unused);
  rig.skeletalClips = readSkeletalClips(rd, rig.skin, skinNodes, rig.unused);
  rig.restPose = readRestPose(m, ps, mn, rig.rules, where);
  rig.surface = readSurface(m, pm.images, ps, g, rig.uv.rows() > 0, rig.unused);
  if (mn.meshNode >= 0 && m.nodes[static_cast<size_t>(mn.meshNode)].skin < 0)
    rig.meshTransform = graph.world[static_cast<size_t>(mn.meshNode)].cast<float>();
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
std::vector<Clip> importClips(const ParsedModel& pm, const std::string& where) {
  const tinygltf::Model& m = pm.m;
  const Reader rd{m, where, ReadLimits()};
  const json fx = readExtras(m, where);
  const std::string fxw = where + ": extras.fplay";
  const NodeGraph graph = nodeGraph(m, where);
  const PrimitiveSet ps = choosePrimitives(m, where, graph);
  const MeshNodes mn = findMeshNodes(m, ps);
  const RigRules rules = readRules(fx, fxw, ps);
  validateRules(rules, ps.targetNames, where);
  std::vector<std::string> unused;
  return readClips(rd, fx, fxw, rules, ps, mn, unused);
}

/// The animations alone: the clips phase, and the TRS channels on any node of the file as skeletal clips whose
/// tracks index the file's nodes (a skeleton of every node, so nothing but the node's name is needed to bind them).
GltfAnimations importAnimations(const ParsedModel& pm, const std::string& where) {
  GltfAnimations a;
  a.clips = importClips(pm, where);
  const tinygltf::Model& m = pm.m;
  const Reader rd{m, where, ReadLimits()};
  Skin nodes;
  SkinNodes map;
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    SkinNode sn;
    sn.name = m.nodes[n].name.empty() ? "node" + std::to_string(n) : m.nodes[n].name;
    nodes.nodes.push_back(sn);
    a.nodeNames.push_back(sn.name);
    map.skinNodeOf.push_back(static_cast<int>(n));
  }
  std::vector<std::string> unused;
  a.skeletal = readSkeletalClips(rd, nodes, map, unused);
  return a;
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

/// The integer fields tinygltf reads as size_t (every other integer of a glTF must fit its int).
JsonGuard gltfJsonGuard() {
  JsonGuard g;
  g.wideFields = {{"buffers", "byteLength"}, {"bufferViews", "byteOffset"}, {"bufferViews", "byteLength"},
                  {"bufferViews", "byteStride"}, {"accessors", "byteOffset"}, {"accessors", "count"}};
  return g;
}

/// JSON depth and numeric ranges (json_guard.h) before tinygltf builds anything: the JSON chunk of a GLB (chunk 0),
/// the whole text of a .gltf.
/// The JSON text of a glTF: chunk 0 of a GLB that passed checkGlbContainer (empty when it has no chunk), the whole
/// text of a .gltf.
std::string_view gltfJsonText(const std::vector<std::uint8_t>& bytes, bool binary) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!binary) return text;
  if (bytes.size() < 20) return {};
  std::uint32_t len = 0;
  std::memcpy(&len, bytes.data() + 12, 4);
  return text.substr(20, len);
}

void checkGltfJson(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where) {
  checkJsonText(gltfJsonText(bytes, binary), where + ": JSON", gltfJsonGuard());
}

/// tinygltf's file access for buffer and image uris (already percent-decoded by tinygltf), confined to the folder
/// of the glTF (confined_path.h); a refusal is kept and reported instead of tinygltf's "File not found".
struct ConfinedFs {
  std::string baseDir, where, refusal;

  /// The uri part of a path tinygltf joined as "<dir>/<uri>"; nullopt for joins with another folder (tinygltf
  /// also tries the working directory ".", never accepted unless it is the glTF's own folder).
  std::optional<std::string> uriOf(const std::string& joined) const {
    const std::string prefix = baseDir.back() == '/' ? baseDir : baseDir + "/";
    if (joined.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    return joined.substr(prefix.size());
  }
  static std::string expand(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion
  static bool exists(const std::string& joined, void* self) {
    auto& fs = *static_cast<ConfinedFs*>(self);
    if (fs.baseDir.empty()) {
      if (fs.refusal.empty())
        fs.refusal = fs.where + ": uri " + quoted(joined) + ": refused: an in-memory glTF may only use data: uris";
      return false;
    }
    const auto uri = fs.uriOf(joined);
    if (!uri) return false;
    try {
      const std::string path = confinedPath(fs.baseDir, *uri, fs.where + ": uri");
      std::error_code ec;
      return std::filesystem::is_regular_file(path, ec);
    } catch (const FileError& e) {
      if (fs.refusal.empty()) fs.refusal = e.what();
      return false;
    }
  }
  static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* self) {
    try {
      *out = readFileBytes(path);  // regular files only, never blocks (file_io.h)
      return true;
    } catch (const FileError& e) {
      if (err) *err = e.what();
      return false;
    }
  }
  static bool write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing is not supported";
    return false;
  }
};

/// tinygltf's model of the bytes, its extensions decoded into plain bufferViews (gltf_decode.h).
ParsedModel parseModel(std::vector<std::uint8_t> rawBytes, bool binary, const std::string& where,
                       const std::string& baseDir) {
  if (binary) checkGlbContainer(rawBytes, where);
  checkGltfJson(rawBytes, binary, where);
  // moved, not copied, when nothing needs rewriting: a 2.4 GB rig is held twice (file bytes, tinygltf's buffer),
  // not three times, while tinygltf parses
  const std::vector<std::uint8_t> bytes = prepareForTinygltf(std::move(rawBytes), binary, where);
  tinygltf::TinyGLTF loader;
  ConfinedFs confined{baseDir, where, {}};
  loader.SetFsCallbacks({&ConfinedFs::exists, &ConfinedFs::expand, &ConfinedFs::read, &ConfinedFs::write, &confined});
  ParsedModel pm;
  loader.SetImageLoader(&captureImage, &pm.images);
  tinygltf::Model& model = pm.m;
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
  // a refused uri fails the file even where tinygltf would go on (an image it cannot load is only a warning to it)
  if (!confined.refusal.empty()) throw FileError(confined.refusal);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw FileError(where + ": invalid glTF: " + (err.empty() ? std::string("parse failed") : err));
  }
  decodeGltfExtensions(model, where, pm.unused);
  return pm;
}

/// The model in `path` (.glb or .gltf by extension; external URIs resolve beside it). The file bytes are freed
/// when tinygltf has copied them, before the rig is decoded.
ParsedModel parseModelFile(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + core::quoted(ext));
  std::vector<std::uint8_t> bytes = readFileBytes(path);
  std::string baseDir = std::filesystem::path(path).parent_path().string();
  if (baseDir.empty()) baseDir = ".";
  return parseModel(std::move(bytes), ext == ".glb", path, baseDir);
}

}  // namespace

// =============================================================================================================
// public API
// =============================================================================================================

Rig loadGltfFromMemory(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where,
                       const std::string& baseDir, const Progress& progress, const ReadLimits& limits) {
  return importModel(parseModel(bytes, binary, where, baseDir), where, progress, limits);
}

Rig loadGltf(const std::string& path, const Progress& progress, const ReadLimits& limits) {
  return importModel(parseModelFile(path), path, progress, limits);
}

std::vector<Clip> loadGltfClips(const std::string& path) { return importClips(parseModelFile(path), path); }

GltfAnimations loadGltfAnimations(const std::string& path) {
  return importAnimations(parseModelFile(path), path);
}

bool isGltfClipFile(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": expected a .glb or .gltf extension, got " + quoted(ext));
  // the loader's own reads and checks: a regular file only, opened without blocking (a FIFO is refused, never
  // waited on), the GLB container, then the JSON through the depth and range guard
  const bool binary = ext == ".glb";
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  if (binary) {
    checkGlbContainer(bytes, path);
    if (bytes.size() < 20 || std::memcmp(bytes.data() + 16, "JSON", 4) != 0)
      throw FileError(path + ": not a GLB file: expected a JSON chunk first");
  }
  const json j = parseCheckedJson(gltfJsonText(bytes, binary), path + ": JSON", "glTF", gltfJsonGuard());
  const json* fx = j.contains("extras") && j["extras"].is_object() && j["extras"].contains("fplay")
                       ? &j["extras"]["fplay"] : nullptr;
  return fx && fx->is_object() && fx->value("clipsOnly", false) == true;
}

}  // namespace fplay::core
