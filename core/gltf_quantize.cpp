// gltf_quantize.cpp — normalized SHORT sparse morph targets (gltf_quantize.h).
#include "core/gltf_quantize.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {

float dequantized(std::int16_t q) { return std::max(static_cast<float>(q) / 32767.0f, -1.0f); }

/// The codes of d, or empty when a component is outside [-1, 1] or rounds farther than tolerance; maxError = the
/// largest |d' − d|. d is finite (a file FacePlay wrote from a validated rig; a NaN fails the range test first).
std::vector<std::int16_t> quantized(const std::vector<float>& d, float tolerance, double& maxError) {
  std::vector<std::int16_t> q(d.size());
  maxError = 0.0;
  for (std::size_t e = 0; e < d.size(); ++e) {
    if (!std::isfinite(d[e]) || std::fabs(d[e]) > 1.0f) return {};
    q[e] = static_cast<std::int16_t>(std::lround(static_cast<double>(d[e]) * 32767.0));
    const double err = std::fabs(static_cast<double>(dequantized(q[e])) - static_cast<double>(d[e]));
    if (err > tolerance) return {};
    maxError = std::max(maxError, err);
  }
  return q;
}

}  // namespace

std::vector<std::uint8_t> quantizeMorphTargets(const std::vector<std::uint8_t>& glb, float tolerance,
                                               TargetQuantizationReport* report) {
  if (!std::isfinite(tolerance) || tolerance <= 0.0f)
    throw InvalidInput("quantize morph targets: tolerance " + describe(tolerance) +
                       ": expected a finite value > 0 (mesh units)");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(
      [](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
        return true;  // images are carried as bytes, not decoded
      },
      nullptr);
  tinygltf::Model m;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&m, &err, &warn, glb.data(), static_cast<unsigned int>(glb.size()), ""))
    throw FileError("quantize morph targets: invalid GLB: " + (err.empty() ? std::string("parse failed") : err));
  if (m.buffers.size() != 1)
    throw FileError("quantize morph targets: expected one buffer (a file FacePlay wrote), got " +
                    std::to_string(m.buffers.size()));
  const std::vector<unsigned char>& old = m.buffers[0].data;
  // new bytes for the value views of quantized targets
  std::vector<std::vector<unsigned char>> replaced(m.bufferViews.size());
  TargetQuantizationReport r;
  for (tinygltf::Mesh& mesh : m.meshes)
    for (tinygltf::Primitive& prim : mesh.primitives)
      for (auto& target : prim.targets) {
        const auto it = target.find("POSITION");
        if (it == target.end() || it->second < 0 || static_cast<std::size_t>(it->second) >= m.accessors.size()) continue;
        tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(it->second)];
        if (!a.sparse.isSparse || a.bufferView >= 0 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
            a.type != TINYGLTF_TYPE_VEC3)
          continue;
        ++r.targets;
        const tinygltf::BufferView& bv = m.bufferViews[static_cast<std::size_t>(a.sparse.values.bufferView)];
        const std::size_t n = static_cast<std::size_t>(a.sparse.count) * 3,
                          at = bv.byteOffset + static_cast<std::size_t>(a.sparse.values.byteOffset);
        if (at + n * 4 > old.size()) throw FileError("quantize morph targets: a sparse value view is out of bounds");
        std::vector<float> d(n);
        std::memcpy(d.data(), old.data() + at, n * 4);
        double e = 0.0;
        const std::vector<std::int16_t> q = quantized(d, tolerance, e);
        if (q.empty()) continue;
        ++r.quantizedTargets;
        r.maxError = std::max(r.maxError, e);
        auto& bytes = replaced[static_cast<std::size_t>(a.sparse.values.bufferView)];
        bytes.resize(n * 2);
        std::memcpy(bytes.data(), q.data(), n * 2);
        a.sparse.values.byteOffset = 0;
        a.componentType = TINYGLTF_COMPONENT_TYPE_SHORT;
        a.normalized = true;
        // min/max over all elements (the zeros where the accessor is not sparse, and the codes), in the accessor's
        // stored values: for a normalized accessor the integer codes, as glTF-Validator checks them
        const bool allSparse = static_cast<std::size_t>(a.sparse.count) == a.count;
        a.minValues.assign(3, allSparse ? 32767.0 : 0.0);
        a.maxValues.assign(3, allSparse ? -32767.0 : 0.0);
        for (std::size_t k = 0; k < n; ++k) {
          a.minValues[k % 3] = std::min(a.minValues[k % 3], static_cast<double>(q[k]));
          a.maxValues[k % 3] = std::max(a.maxValues[k % 3], static_cast<double>(q[k]));
        }
      }
  if (report) *report = r;
  if (r.quantizedTargets == 0) return glb;
  // re-pack the buffer in view order
  std::vector<unsigned char> buf;
  buf.reserve(old.size());
  for (std::size_t v = 0; v < m.bufferViews.size(); ++v) {
    tinygltf::BufferView& bv = m.bufferViews[v];
    while (buf.size() % 4 != 0) buf.push_back(0);
    const std::size_t start = buf.size();
    if (!replaced[v].empty()) {
      buf.insert(buf.end(), replaced[v].begin(), replaced[v].end());
    } else {
      if (bv.byteOffset + bv.byteLength > old.size()) throw FileError("quantize morph targets: a bufferView is out of bounds");
      buf.insert(buf.end(), old.begin() + static_cast<std::ptrdiff_t>(bv.byteOffset),
                 old.begin() + static_cast<std::ptrdiff_t>(bv.byteOffset + bv.byteLength));
    }
    bv.byteOffset = start;
    bv.byteLength = buf.size() - start;
  }
  while (buf.size() % 4 != 0) buf.push_back(0);
  m.buffers[0].data = std::move(buf);
  for (auto* list : {&m.extensionsUsed, &m.extensionsRequired})
    if (std::find(list->begin(), list->end(), "KHR_mesh_quantization") == list->end())
      list->push_back("KHR_mesh_quantization");
  tinygltf::TinyGLTF writer;
  std::ostringstream os(std::ios::binary);
  if (!writer.WriteGltfSceneToStream(&m, os, false, true))
    throw FileError("quantize morph targets: tinygltf failed to serialize the file");
  const std::string s = os.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

}  // namespace fplay::core
