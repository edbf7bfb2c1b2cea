// renderer.cpp — what every Renderer shares: the wireframe's unique edges and the mesh index checks.
#include "render/renderer.h"

#include "core/error.h"
#include "core/mesh_topology.h"

namespace fplay::render {

void applyRigColors(MeshBuffers& mesh, const core::Colors& colors) {
  if (colors.rows() > 0) mesh.setColors(colors);
}

void applyRigSurface(MeshBuffers& mesh, const core::Rig& rig) {
  applyRigColors(mesh, rig.colors);
  if (!rig.surface.empty()) mesh.setSurface(rig.surface, rig.uv);
}

std::vector<std::uint32_t> uniqueEdges(int nVertices, const core::Triangles& triangles, const char* where) {
  if (nVertices <= 0)
    throw InvalidInput(std::string(where) + ": nVertices: expected > 0, got " + std::to_string(nVertices));
  core::requireTriangleIndices(triangles, nVertices, where);
  const std::vector<std::array<int, 2>> edges = core::uniqueEdges(triangles, nVertices);
  std::vector<std::uint32_t> pairs;
  pairs.reserve(2 * edges.size());
  for (const auto& e : edges) {
    pairs.push_back(static_cast<std::uint32_t>(e[0]));
    pairs.push_back(static_cast<std::uint32_t>(e[1]));
  }
  return pairs;
}

}  // namespace fplay::render
