// mesh_topology.h — connectivity and normals of a triangle mesh: V vertices, F triangles (core::Triangles, F x 3
// vertex indices, counter-clockwise seen from outside). One copy each of what the rig validation, the CPU frame
// (rig_eval.h), the synthetic rig (synth_rig.h), the GPU frame (gpu/frame_gpu.h) and the wireframe index buffer
// (render/vertex_buffers.h) need:
//
//   requireTriangleIndices  every index in [0, V)                                       O(F)
//   vertexTriangles         vertex → incident triangles (CSR), increasing triangle index O(V + F)
//   uniqueEdges             the edges {a, b}, a <= b, each once, sorted by (a, b)        O(F log F)
//   vertexNeighbours        vertex → adjacent vertices (CSR) over uniqueEdges, sorted     O(V + F log F)
//   vertexNormals           m_f = (p_b − p_a) × (p_c − p_a)   (|m_f| = 2·area(f): the sum weights by area)
//                           N_v = Σ_{f ∋ v} m_f / ‖Σ_{f ∋ v} m_f‖₂, (0, 0, 1) when zero or not finite   O(V + F)
//
// vertexNormals accumulates the triangles in increasing index into each of their vertices — the order
// vertexTriangles lists them in, so gpu/frame_gpu.cu's gather over that CSR adds the same terms in the same order.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/rig.h"

namespace fplay::core {

/// Throws InvalidInput "<where>: triangle f: vertex index: expected 0..V-1, got i" for the first index outside
/// [0, nVertices) (triangles in order, corners 0, 1, 2).
void requireTriangleIndices(const Triangles& triangles, Eigen::Index nVertices, const std::string& where);

/// Compressed rows over the vertices: the items of vertex v are items[offsets[v] .. offsets[v+1]).
struct VertexAdjacency {
  std::vector<int> offsets;  ///< V + 1, offsets[0] = 0
  std::vector<int> items;    ///< offsets[V]
};

/// The triangles of each vertex in increasing triangle index (a triangle listing v twice appears twice, as
/// vertexNormals adds it twice); items has 3F entries. Checks the indices (requireTriangleIndices).
VertexAdjacency vertexTriangles(const Triangles& triangles, int nVertices);

/// Every edge {a, b} of some triangle, a <= b (a degenerate triangle's {a, a} included), once, in increasing (a, b).
/// Checks the indices.
std::vector<std::array<int, 2>> uniqueEdges(const Triangles& triangles, int nVertices);

/// The vertices sharing an edge with each vertex, increasing, each once (v itself only for a degenerate {v, v}).
/// Checks the indices.
VertexAdjacency vertexNeighbours(const Triangles& triangles, int nVertices);

/// Area-weighted vertex normals of positions P (V x 3) into N (resized to V x 3); vertices in no triangle or in
/// zero-area fans get (0, 0, 1). Checks the indices against P.rows().
void vertexNormals(const Positions& P, const Triangles& triangles, Positions& N);

}  // namespace fplay::core
