// gltf_decode.cpp — EXT_meshopt_compression and KHR_draco_mesh_compression decoded into plain bufferViews, the
// required-extension check (gltf_decode.h).
#include "core/gltf_decode.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/gltf_extras.h"
#include "core/text.h"

namespace fplay::core {
namespace {

using nlohmann::json;

constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kDraco = "KHR_draco_mesh_compression";
constexpr const char* kQuantization = "KHR_mesh_quantization";
/// prepareForTinygltf renames a primitive's KHR_draco_mesh_compression object to this key (tinygltf never sees
/// the extension: whether it decodes Draco itself depends on the order the dynamic linker loaded libdraco) and
/// keeps the primitive's index accessor in it under kDracoIndicesKey until decodeDracoPrimitive.
constexpr const char* kDracoHidden = "FPLAY_draco_mesh_compression";
constexpr const char* kDracoIndicesKey = "indices";

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

/// Appends `data` as a new buffer of the model; returns its index.
int addBuffer(tinygltf::Model& m, std::vector<unsigned char> data) {
  tinygltf::Buffer b;
  b.data = std::move(data);
  m.buffers.push_back(std::move(b));
  return static_cast<int>(m.buffers.size()) - 1;
}

/// A new tightly packed bufferView over a new buffer holding `data`.
int addView(tinygltf::Model& m, std::vector<unsigned char> data) {
  tinygltf::BufferView bv;
  bv.byteLength = data.size();
  bv.buffer = addBuffer(m, std::move(data));
  m.bufferViews.push_back(bv);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

std::size_t jsonSize(const json& o, const char* key, const std::string& ctx, bool required) {
  auto it = o.find(key);
  if (it == o.end()) {
    if (required) throw InvalidInput(ctx + ": expected \"" + key + "\", found none");
    return 0;
  }
  if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<long long>() >= 0))
    throw InvalidInput(ctx + "." + key + ": expected a non-negative integer, got " + it->dump());
  return it->get<std::size_t>();
}

// ---- EXT_meshopt_compression -----------------------------------------------------------------------------------

void decodeMeshoptView(tinygltf::Model& m, int viewIndex, const json& ext, const std::string& where) {
  const std::string ctx = where + ": bufferView " + std::to_string(viewIndex) + ": " + kMeshopt;
  const std::size_t buffer = jsonSize(ext, "buffer", ctx, true);
  const std::size_t offset = jsonSize(ext, "byteOffset", ctx, false);
  const std::size_t length = jsonSize(ext, "byteLength", ctx, true);
  const std::size_t stride = jsonSize(ext, "byteStride", ctx, true);
  const std::size_t count = jsonSize(ext, "count", ctx, true);
  const std::string mode = ext.value("mode", std::string());
  const std::string filter = ext.value("filter", std::string("NONE"));
  if (buffer >= m.buffers.size())
    throw InvalidInput(ctx + ".buffer: " + std::to_string(buffer) + " out of range [0, " +
                       std::to_string(m.buffers.size()) + ")");
  const auto& src = m.buffers[buffer].data;
  if (offset > src.size() || length > src.size() - offset)
    throw InvalidInput(ctx + ": bytes [" + std::to_string(offset) + ", " + std::to_string(offset + length) +
                       ") exceed buffer " + std::to_string(buffer) + " of " + std::to_string(src.size()) + " bytes");
  if (stride == 0 || stride > 256 || count > (std::size_t{1} << 32) / stride)
    throw InvalidInput(ctx + ": byteStride " + std::to_string(stride) + " and count " + std::to_string(count) +
                       " out of range");
  std::vector<unsigned char> out(count * stride);
  const unsigned char* p = src.data() + offset;
  int rc = 0;
  if (mode == "ATTRIBUTES") {
    if (stride % 4 != 0) throw InvalidInput(ctx + ".byteStride: expected a multiple of 4, got " + std::to_string(stride));
    rc = meshopt_decodeVertexBuffer(out.data(), count, stride, p, length);
  } else if (mode == "TRIANGLES" || mode == "INDICES") {
    if (stride != 2 && stride != 4)
      throw InvalidInput(ctx + ".byteStride: expected 2 or 4 for mode " + mode + ", got " + std::to_string(stride));
    rc = mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(out.data(), count, stride, p, length)
                             : meshopt_decodeIndexSequence(out.data(), count, stride, p, length);
  } else {
    throw InvalidInput(ctx + ".mode: expected one of ATTRIBUTES, TRIANGLES, INDICES, got " + core::quoted(mode));
  }
  if (rc != 0) throw InvalidInput(ctx + ": corrupt compressed data (meshoptimizer error " + std::to_string(rc) + ")");
  if (filter == "OCTAHEDRAL") {
    if (stride != 4 && stride != 8) throw InvalidInput(ctx + ": filter OCTAHEDRAL needs byteStride 4 or 8");
    meshopt_decodeFilterOct(out.data(), count, stride);
  } else if (filter == "QUATERNION") {
    if (stride != 8) throw InvalidInput(ctx + ": filter QUATERNION needs byteStride 8");
    meshopt_decodeFilterQuat(out.data(), count, stride);
  } else if (filter == "EXPONENTIAL") {
    if (stride % 4 != 0) throw InvalidInput(ctx + ": filter EXPONENTIAL needs a byteStride multiple of 4");
    meshopt_decodeFilterExp(out.data(), count, stride);
  } else if (filter != "NONE") {
    throw InvalidInput(ctx + ".filter: expected one of NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL, got " +
                       core::quoted(filter));
  }
  tinygltf::BufferView& bv = m.bufferViews[static_cast<std::size_t>(viewIndex)];
  bv.byteOffset = 0;
  bv.byteLength = out.size();
  if (mode == "ATTRIBUTES" && bv.byteStride == 0 && stride != 0) bv.byteStride = stride;
  bv.buffer = addBuffer(m, std::move(out));
  bv.extensions.erase(kMeshopt);
}

// ---- KHR_draco_mesh_compression --------------------------------------------------------------------------------

/// The decoded attribute `id` as count x nc floats in a new view; the accessor is rewritten to read it.
void rewriteDracoAttribute(tinygltf::Model& m, int accessorIndex, const draco::Mesh& mesh, int id,
                           const std::string& ctx) {
  if (accessorIndex < 0 || accessorIndex >= static_cast<int>(m.accessors.size()))
    throw InvalidInput(ctx + ": accessor " + std::to_string(accessorIndex) + " out of range [0, " +
                       std::to_string(m.accessors.size()) + ")");
  tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessorIndex)];
  const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
  if (!att) throw InvalidInput(ctx + ": the compressed data has no attribute with id " + std::to_string(id));
  const int nc = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (nc <= 0 || nc > 16) throw InvalidInput(ctx + ": accessor " + std::to_string(accessorIndex) + ": unsupported type");
  const std::size_t n = mesh.num_points();
  if (a.count != n)
    throw InvalidInput(ctx + ": accessor " + std::to_string(accessorIndex) + ": expected " + std::to_string(n) +
                       " elements (the decoded vertices), got " + std::to_string(a.count));
  std::vector<float> values(n * static_cast<std::size_t>(nc), 0.0f);
  for (std::size_t p = 0; p < n; ++p) {
    const auto avi = att->mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
    if (!att->ConvertValue<float>(avi, static_cast<std::int8_t>(nc), values.data() + p * static_cast<std::size_t>(nc)))
      throw InvalidInput(ctx + ": attribute " + std::to_string(id) + ": value " + std::to_string(p) +
                         " cannot be converted to float");
  }
  std::vector<unsigned char> bytes(values.size() * sizeof(float));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  a.bufferView = addView(m, std::move(bytes));
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.normalized = false;
  a.sparse.isSparse = false;
}

void decodeDracoPrimitive(tinygltf::Model& m, int mi, int pi, const std::string& where) {
  tinygltf::Primitive& prim = m.meshes[static_cast<std::size_t>(mi)].primitives[static_cast<std::size_t>(pi)];
  const std::string ctx = where + ": mesh " + std::to_string(mi) + " primitive " + std::to_string(pi) + ": " + kDraco;
  const json ext = toJson(prim.extensions.at(kDracoHidden));
  if (ext.contains(kDracoIndicesKey) && ext[kDracoIndicesKey].is_number_integer())
    prim.indices = ext[kDracoIndicesKey].get<int>();
  const std::size_t view = jsonSize(ext, "bufferView", ctx, true);
  if (view >= m.bufferViews.size())
    throw InvalidInput(ctx + ".bufferView: " + std::to_string(view) + " out of range [0, " +
                       std::to_string(m.bufferViews.size()) + ")");
  const tinygltf::BufferView& bv = m.bufferViews[view];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()))
    throw InvalidInput(ctx + ": bufferView " + std::to_string(view) + ": buffer out of range");
  const auto& buf = m.buffers[static_cast<std::size_t>(bv.buffer)].data;
  if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
    throw InvalidInput(ctx + ": bufferView " + std::to_string(view) + " exceeds its buffer (truncated file?)");
  draco::DecoderBuffer db;
  db.Init(reinterpret_cast<const char*>(buf.data() + bv.byteOffset), bv.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&db);
  if (!decoded.ok()) throw InvalidInput(ctx + ": corrupt compressed data (" + decoded.status().error_msg_string() + ")");
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!ext.contains("attributes") || !ext["attributes"].is_object())
    throw InvalidInput(ctx + ".attributes: expected an object of attribute ids");
  for (auto it = ext["attributes"].begin(); it != ext["attributes"].end(); ++it) {
    if (!it->is_number_integer()) throw InvalidInput(ctx + ".attributes." + it.key() + ": expected an id, got " + it->dump());
    auto at = prim.attributes.find(it.key());
    if (at == prim.attributes.end())
      throw InvalidInput(ctx + ".attributes." + it.key() + ": the primitive has no such attribute");
    rewriteDracoAttribute(m, at->second, *mesh, it->get<int>(), ctx + ".attributes." + it.key());
  }
  if (prim.indices >= 0) {
    if (prim.indices >= static_cast<int>(m.accessors.size()))
      throw InvalidInput(ctx + ": indices accessor " + std::to_string(prim.indices) + " out of range");
    std::vector<std::uint32_t> idx(static_cast<std::size_t>(mesh->num_faces()) * 3);
    for (std::uint32_t f = 0; f < mesh->num_faces(); ++f)
      for (int c = 0; c < 3; ++c) idx[3 * f + static_cast<std::size_t>(c)] = mesh->face(draco::FaceIndex(f))[c].value();
    tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(prim.indices)];
    if (a.count != idx.size())
      throw InvalidInput(ctx + ": indices accessor " + std::to_string(prim.indices) + ": expected " +
                         std::to_string(idx.size()) + " indices (the decoded triangles), got " + std::to_string(a.count));
    std::vector<unsigned char> bytes(idx.size() * 4);
    std::memcpy(bytes.data(), idx.data(), bytes.size());
    a.bufferView = addView(m, std::move(bytes));
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  }
  prim.extensions.erase(kDracoHidden);
}

/// The file with its JSON replaced by j (a GLB keeps its BIN chunk).
std::vector<std::uint8_t> rebuilt(const std::vector<std::uint8_t>& bytes, bool binary, const json& j,
                                  std::size_t jsonLen) {
  std::string out = j.dump();
  if (!binary) return std::vector<std::uint8_t>(out.begin(), out.end());
  while (out.size() % 4 != 0) out.push_back(' ');
  std::vector<std::uint8_t> glb(bytes.begin(), bytes.begin() + 12);
  const auto u32 = [&](std::uint32_t v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    glb.insert(glb.end(), p, p + 4);
  };
  u32(static_cast<std::uint32_t>(out.size()));
  u32(0x4E4F534Au);  // "JSON"
  glb.insert(glb.end(), out.begin(), out.end());
  const std::size_t rest = 20 + jsonLen;
  if (rest < bytes.size()) glb.insert(glb.end(), bytes.begin() + static_cast<std::ptrdiff_t>(rest), bytes.end());
  const auto total = static_cast<std::uint32_t>(glb.size());
  std::memcpy(glb.data() + 8, &total, 4);
  return glb;
}

}  // namespace

const std::vector<std::string>& readableGltfExtensions() {
  static const std::vector<std::string> names = {kQuantization, kMeshopt, kDraco};
  return names;
}

std::vector<std::uint8_t> prepareForTinygltf(std::vector<std::uint8_t> bytes, bool binary,
                                             const std::string& where) {
  // The JSON: the whole text, or the GLB's first chunk (the container was checked by the caller).
  std::size_t jsonOff = 0, jsonLen = bytes.size();
  if (binary) {
    if (bytes.size() < 20) return bytes;
    std::uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    jsonOff = 20;
    jsonLen = std::min<std::size_t>(len, bytes.size() - 20);
  }
  const char* text = reinterpret_cast<const char*>(bytes.data() + jsonOff);
  const auto mentions = [&](const char* s) {
    return std::search(text, text + jsonLen, s, s + std::strlen(s)) != text + jsonLen;
  };
  if (!mentions("extensionsRequired") && !mentions(kMeshopt) && !mentions(kDraco)) return bytes;
  json j = json::parse(text, text + jsonLen, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return bytes;  // tinygltf reports the parse error
  const auto& readable = readableGltfExtensions();
  if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array())
    for (const json& e : j["extensionsRequired"])
      if (e.is_string() && !contains(readable, e.get<std::string>()))
        throw InvalidInput(where + ": extensionsRequired: FacePlay does not read extension " +
                           core::quoted(e.get<std::string>()) + " (it reads: " + listNames(readable) + ")");
  bool changed = false;
  // Draco primitives' index accessors have no bufferView until decoded; tinygltf refuses them ("invalid
  // bufferView"), so the index accessor moves into the extension object until decodeDracoPrimitive.
  if (j.contains("meshes") && j["meshes"].is_array())
    for (json& mesh : j["meshes"]) {
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (json& prim : mesh["primitives"]) {
        if (!prim.is_object() || !prim.contains("extensions")) continue;
        json& ex = prim["extensions"];
        if (!ex.is_object() || !ex.contains(kDraco)) continue;
        ex[kDracoHidden] = ex[kDraco];
        ex.erase(kDraco);
        if (prim.contains("indices") && ex[kDracoHidden].is_object()) {
          ex[kDracoHidden][kDracoIndicesKey] = prim["indices"];
          prim.erase("indices");
        }
        changed = true;
      }
    }
  if (j.contains("buffers") && j["buffers"].is_array())
    for (std::size_t b = 0; b < j["buffers"].size(); ++b) {
      json& buf = j["buffers"][b];
      if (!buf.is_object() || buf.contains("uri") || (binary && b == 0)) continue;
      const auto ex = buf.find("extensions");
      if (ex == buf.end() || !ex->is_object() || !ex->contains(kMeshopt)) continue;
      const json& e = (*ex)[kMeshopt];
      if (!e.is_object() || !e.value("fallback", false)) continue;
      buf["uri"] = "data:application/octet-stream;base64,AA==";
      buf["byteLength"] = 1;
      changed = true;
    }
  return changed ? rebuilt(bytes, binary, j, jsonLen) : bytes;
}

void decodeGltfExtensions(tinygltf::Model& m, const std::string& where, std::vector<std::string>& unused) {
  const auto& readable = readableGltfExtensions();
  for (const auto& e : m.extensionsUsed)
    if (!contains(readable, e)) unused.push_back("extension " + core::quoted(e) + " (not read; ignored)");
  for (std::size_t v = 0; v < m.bufferViews.size(); ++v) {
    auto it = m.bufferViews[v].extensions.find(kMeshopt);
    if (it != m.bufferViews[v].extensions.end())
      decodeMeshoptView(m, static_cast<int>(v), toJson(it->second), where);
  }
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi)
      if (m.meshes[mi].primitives[pi].extensions.count(kDracoHidden))
        decodeDracoPrimitive(m, static_cast<int>(mi), static_cast<int>(pi), where);
}

}  // namespace fplay::core
