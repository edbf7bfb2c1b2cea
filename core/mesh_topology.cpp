// mesh_topology.cpp — index validation, vertex→triangle and vertex→vertex CSR, unique edges, area-weighted normals
// (mesh_topology.h).
#include "core/mesh_topology.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.h"

namespace fplay::core {

void requireTriangleIndices(const Triangles& triangles, Eigen::Index nVertices, const std::string& where) {
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = triangles(f, k);
      if (v < 0 || v >= nVertices)
        throw InvalidInput(where + ": triangle " + std::to_string(f) + ": vertex index: expected " +
                           (nVertices > 0 ? "0.." + std::to_string(nVertices - 1) : std::string("none (0 vertices)")) +
                           ", got " + std::to_string(v));
    }
}

VertexAdjacency vertexTriangles(const Triangles& triangles, int nVertices) {
  requireTriangleIndices(triangles, nVertices, "vertexTriangles");
  const int F = static_cast<int>(triangles.rows());
  VertexAdjacency c;
  c.offsets.assign(static_cast<std::size_t>(nVertices) + 1, 0);
  for (int f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) ++c.offsets[triangles(f, k) + 1];
  for (int v = 0; v < nVertices; ++v) c.offsets[v + 1] += c.offsets[v];
  c.items.resize(static_cast<std::size_t>(c.offsets[nVertices]));
  std::vector<int> next(c.offsets.begin(), c.offsets.end() - 1);
  for (int f = 0; f < F; ++f)  // increasing f: each vertex's list is sorted, vertexNormals' accumulation order
    for (int k = 0; k < 3; ++k) c.items[next[triangles(f, k)]++] = f;
  return c;
}

std::vector<std::array<int, 2>> uniqueEdges(const Triangles& triangles, int nVertices) {
  requireTriangleIndices(triangles, nVertices, "uniqueEdges");
  std::vector<std::uint64_t> keys;  // (min << 32) | max: sorting the keys sorts by (a, b)
  keys.reserve(3 * static_cast<std::size_t>(triangles.rows()));
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(f, k), b = triangles(f, (k + 1) % 3);
      keys.push_back((std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b)));
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::array<int, 2>> edges(keys.size());
  for (std::size_t e = 0; e < keys.size(); ++e)
    edges[e] = {static_cast<int>(keys[e] >> 32), static_cast<int>(keys[e] & 0xffffffffu)};
  return edges;
}

VertexAdjacency vertexNeighbours(const Triangles& triangles, int nVertices) {
  const std::vector<std::array<int, 2>> edges = uniqueEdges(triangles, nVertices);
  VertexAdjacency c;
  c.offsets.assign(static_cast<std::size_t>(nVertices) + 1, 0);
  for (const auto& [a, b] : edges) {
    ++c.offsets[a + 1];
    if (b != a) ++c.offsets[b + 1];
  }
  for (int v = 0; v < nVertices; ++v) c.offsets[v + 1] += c.offsets[v];
  c.items.resize(static_cast<std::size_t>(c.offsets[nVertices]));
  std::vector<int> next(c.offsets.begin(), c.offsets.end() - 1);
  // Edges in increasing (a, b): vertex v first receives the a < v of edges {a, v} in increasing a, then the b >= v of
  // edges {v, b} in increasing b, so each list comes out sorted.
  for (const auto& [a, b] : edges) {
    c.items[next[a]++] = b;
    if (b != a) c.items[next[b]++] = a;
  }
  return c;
}

void vertexNormals(const Positions& P, const Triangles& triangles, Positions& N) {
  const Eigen::Index V = P.rows(), F = triangles.rows();
  requireTriangleIndices(triangles, V, "vertexNormals");
  N.setZero(V, 3);
  for (Eigen::Index f = 0; f < F; ++f) {
    const int a = triangles(f, 0), b = triangles(f, 1), c = triangles(f, 2);
    const Eigen::RowVector3f pa = P.row(a);
    // (p_b - p_a) × (p_c - p_a): length = 2·area, so summing it weights by area.
    const Eigen::RowVector3f m = (P.row(b) - pa).cross(P.row(c) - pa);
    N.row(a) += m;
    N.row(b) += m;
    N.row(c) += m;
  }
#pragma omp parallel for schedule(static) if (V > 16384)
  for (Eigen::Index v = 0; v < V; ++v) {
    const float len = N.row(v).norm();
    if (std::isfinite(len) && len > 0.0f)
      N.row(v) /= len;
    else
      N.row(v) << 0.0f, 0.0f, 1.0f;
  }
}

}  // namespace fplay::core
