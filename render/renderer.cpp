// renderer.cpp — what every Renderer shares: the wireframe's unique edges and the mesh index checks.
#include "render/renderer.h"

#include <algorithm>

#include "core/error.h"

namespace fplay::render {

std::vector<std::uint32_t> uniqueEdges(int nVertices, const core::Triangles& triangles, const char* where) {
  if (nVertices <= 0)
    throw InvalidInput(std::string(where) + ": nVertices: expected > 0, got " + std::to_string(nVertices));
  const int nTriangles = static_cast<int>(triangles.rows());
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * static_cast<std::size_t>(nTriangles));
  for (int f = 0; f < nTriangles; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(f, k), b = triangles(f, (k + 1) % 3);
      if (a < 0 || a >= nVertices)
        throw InvalidInput(std::string(where) + ": triangle " + std::to_string(f) + ": vertex index: expected 0.." +
                           std::to_string(nVertices - 1) + ", got " + std::to_string(a));
      edges.push_back((std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b)));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::uint32_t> pairs;
  pairs.reserve(2 * edges.size());
  for (std::uint64_t e : edges) {
    pairs.push_back(std::uint32_t(e >> 32));
    pairs.push_back(std::uint32_t(e & 0xffffffffu));
  }
  return pairs;
}

}  // namespace fplay::render
