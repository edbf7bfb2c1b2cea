// material.cpp — Surface helpers and validation (material.h).
#include "core/material.h"

#include <cmath>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

Surface Surface::single(const Material& m, int nTriangles) {
  Surface s;
  s.materials.push_back(m);
  s.ranges.push_back({0, nTriangles, 0});
  return s;
}

void validateSurface(const Surface& s, long V, long F, long uvRows, const std::string& where) {
  (void)V;
  if (s.materials.empty()) {
    if (!s.ranges.empty() || !s.textures.empty())
      throw InvalidInput(where + ": surface: expected no ranges or textures without materials, got " +
                         std::to_string(s.ranges.size()) + " ranges, " + std::to_string(s.textures.size()) +
                         " textures");
    return;
  }
  const long M = static_cast<long>(s.materials.size()), X = static_cast<long>(s.textures.size());
  for (size_t k = 0; k < s.textures.size(); ++k) {
    const Texture& t = s.textures[k];
    const std::string ctx = where + ": texture " + std::to_string(k) + " (" + quoted(t.name) + ")";
    if (t.width <= 0 || t.height <= 0 ||
        t.rgba.size() != static_cast<size_t>(t.width) * static_cast<size_t>(t.height) * 4)
      throw InvalidInput(ctx + ": expected width x height x 4 RGBA bytes, got " + std::to_string(t.rgba.size()) +
                         " for " + std::to_string(t.width) + "x" + std::to_string(t.height));
    if (t.mimeType != "image/png" && t.mimeType != "image/jpeg")
      throw InvalidInput(ctx + ": mimeType: expected \"image/png\" or \"image/jpeg\", got " + quoted(t.mimeType));
  }
  for (size_t k = 0; k < s.materials.size(); ++k) {
    const Material& m = s.materials[k];
    const std::string ctx = where + ": material " + std::to_string(k) + " (" + quoted(m.name) + ")";
    for (int c = 0; c < 4; ++c)
      if (!(m.baseColor(c) >= 0.0f && m.baseColor(c) <= 1.0f))
        throw InvalidInput(ctx + ": baseColorFactor: expected values in [0, 1], got " + describe(m.baseColor(c)));
    if (m.baseColorTexture < -1 || m.baseColorTexture >= X)
      throw InvalidInput(ctx + ": baseColorTexture: expected -1 or a texture in [0, " + std::to_string(X) + "), got " +
                         std::to_string(m.baseColorTexture));
    if (m.baseColorTexture >= 0 && uvRows == 0)
      throw InvalidInput(ctx + ": baseColorTexture: expected texture coordinates (TEXCOORD_0), the mesh has none");
    if (m.alphaMode != "OPAQUE" && m.alphaMode != "MASK" && m.alphaMode != "BLEND")
      throw InvalidInput(ctx + ": alphaMode: expected OPAQUE, MASK or BLEND, got " + quoted(m.alphaMode));
    if (!std::isfinite(m.alphaCutoff) || m.alphaCutoff < 0.0f)
      throw InvalidInput(ctx + ": alphaCutoff: expected a finite value >= 0, got " + describe(m.alphaCutoff));
  }
  long next = 0;
  for (size_t r = 0; r < s.ranges.size(); ++r) {
    const MaterialRange& mr = s.ranges[r];
    const std::string ctx = where + ": material range " + std::to_string(r);
    if (mr.firstTriangle != next || mr.nTriangles < 0 || mr.firstTriangle + static_cast<long>(mr.nTriangles) > F)
      throw InvalidInput(ctx + ": expected triangles from " + std::to_string(next) + " within [0, " +
                         std::to_string(F) + "), got " + std::to_string(mr.firstTriangle) + " + " +
                         std::to_string(mr.nTriangles));
    if (mr.material < -1 || mr.material >= M)
      throw InvalidInput(ctx + ": material: expected -1 or [0, " + std::to_string(M) + "), got " +
                         std::to_string(mr.material));
    next = mr.firstTriangle + mr.nTriangles;
  }
  if (next != F)
    throw InvalidInput(where + ": material ranges: expected them to cover the " + std::to_string(F) +
                       " triangles, they cover " + std::to_string(next));
}

}  // namespace fplay::core
