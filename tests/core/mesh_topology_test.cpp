// mesh_topology_test.cpp — core/mesh_topology.h: index validation, the vertex→triangle and vertex→vertex CSR and the
// unique edges on hand-built meshes (against brute force on a grid), and area-weighted normals with hand-computed
// values, summed in the CSR's order.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "core/error.h"
#include "core/mesh_topology.h"
#include "test_grid_mesh.h"

using namespace fplay;
using core::Positions;
using core::Triangles;

TEST_CASE("mesh_topology: area-weighted normals of a corner tetrahedron", "[core]") {
  // O, X, Y, Z with outward (counter-clockwise seen from outside) faces.
  Positions P(4, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Triangles T(4, 3);
  T << 0, 2, 1,   // -z, area 1/2
      0, 1, 3,    // -y, area 1/2
      0, 3, 2,    // -x, area 1/2
      1, 2, 3;    // (1,1,1)/√3, area √3/2
  Positions N;
  core::vertexNormals(P, T, N);
  REQUIRE(N.rows() == 4);
  const float s = 1.0f / std::sqrt(3.0f);
  CHECK((N.row(0) - Eigen::RowVector3f(-s, -s, -s)).norm() < 1e-6f);
  // X: ½(-z) + ½(-y) + (√3/2)(1,1,1)/√3 = (½, 0, 0). Unweighted unit normals would give a different direction.
  CHECK((N.row(1) - Eigen::RowVector3f(1, 0, 0)).norm() < 1e-6f);
  CHECK((N.row(2) - Eigen::RowVector3f(0, 1, 0)).norm() < 1e-6f);
  CHECK((N.row(3) - Eigen::RowVector3f(0, 0, 1)).norm() < 1e-6f);
}

TEST_CASE("mesh_topology: flat quad normals, zero-area fans and isolated vertices get +z", "[core]") {
  Positions P(6, 3);
  P << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  // quad in z = 0
      5, 5, 5,                               // isolated
      2, 0, 0;                               // only in a degenerate triangle
  Triangles T(3, 3);
  T << 0, 1, 2, 0, 2, 3, 1, 5, 1;
  Positions N;
  core::vertexNormals(P, T, N);
  for (int v = 0; v < 4; ++v) CHECK((N.row(v) - Eigen::RowVector3f(0, 0, 1)).norm() < 1e-6f);
  CHECK(N.row(4) == Eigen::RowVector3f(0, 0, 1));
  CHECK(N.row(5) == Eigen::RowVector3f(0, 0, 1));
  Positions Pflip = P;
  Pflip.col(0) *= -1;  // mirroring x reverses the winding seen from +z: the normal is -z
  core::vertexNormals(Pflip, T, N);
  CHECK((N.row(0) - Eigen::RowVector3f(0, 0, -1)).norm() < 1e-6f);
  Triangles bad(1, 3);
  bad << 0, 1, 6;
  REQUIRE_THROWS_WITH(core::vertexNormals(P, bad, N), Catch::Contains("triangle 0") && Catch::Contains("got 6"));
}

TEST_CASE("mesh_topology: vertexNormals adds each vertex's triangles in vertexTriangles' order", "[core]") {
  core::Rig rig;
  test::fillGridMesh(rig, 9);
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (Eigen::Index i = 0; i < rig.n.size(); ++i) rig.n.data()[i] += 0.05f * g(rng);  // uneven areas
  Positions N;
  core::vertexNormals(rig.n, rig.triangles, N);
  // the gather over the CSR that gpu/frame_gpu.cu's vertexNormalsKernel does, in the same order: bit-identical
  const core::VertexAdjacency c = core::vertexTriangles(rig.triangles, static_cast<int>(rig.n.rows()));
  for (int v = 0; v < rig.n.rows(); ++v) {
    Eigen::RowVector3f s = Eigen::RowVector3f::Zero();
    for (int i = c.offsets[v]; i < c.offsets[v + 1]; ++i) {
      const auto t = rig.triangles.row(c.items[i]);
      const Eigen::RowVector3f pa = rig.n.row(t[0]);
      s += (rig.n.row(t[1]) - pa).cross(rig.n.row(t[2]) - pa);
    }
    REQUIRE(s.norm() > 0.0f);
    REQUIRE(N.row(v) == s / s.norm());
  }
}

TEST_CASE("mesh_topology: requireTriangleIndices names the caller, the triangle and the index", "[core]") {
  Triangles t(2, 3);
  t << 0, 1, 2, 2, 1, 3;
  REQUIRE_NOTHROW(core::requireTriangleIndices(t, 4, "mesh"));
  REQUIRE_NOTHROW(core::requireTriangleIndices(Triangles(0, 3), 0, "mesh"));
  REQUIRE_THROWS_WITH(core::requireTriangleIndices(t, 3, "mesh"),
                      Catch::Equals("mesh: triangle 1: vertex index: expected 0..2, got 3"));
  t(0, 1) = -1;
  REQUIRE_THROWS_WITH(core::requireTriangleIndices(t, 4, "rig.glb"),
                      Catch::Equals("rig.glb: triangle 0: vertex index: expected 0..3, got -1"));
  REQUIRE_THROWS_WITH(core::requireTriangleIndices(t, 0, "empty"), Catch::Contains("expected none (0 vertices), got 0"));
}

TEST_CASE("mesh_topology: vertexTriangles lists each vertex's triangles in increasing order", "[core]") {
  Triangles t(3, 3);
  t << 0, 1, 2, 2, 1, 3, 3, 4, 2;
  const core::VertexAdjacency c = core::vertexTriangles(t, 6);
  REQUIRE(c.offsets == std::vector<int>{0, 1, 3, 6, 8, 9, 9});  // vertex 5: no triangle
  REQUIRE(c.items == std::vector<int>{0, 0, 1, 0, 1, 2, 1, 2, 2});
  Triangles twice(1, 3);
  twice << 1, 1, 0;  // degenerate: listed twice for vertex 1, as vertexNormals adds it twice
  REQUIRE(core::vertexTriangles(twice, 2).items == std::vector<int>{0, 0, 0});
  t(1, 2) = 6;
  REQUIRE_THROWS_WITH(core::vertexTriangles(t, 6), Catch::Contains("triangle 1: vertex index: expected 0..5, got 6"));
}

TEST_CASE("mesh_topology: uniqueEdges and vertexNeighbours on a hand-built mesh", "[core]") {
  Triangles t(3, 3);
  t << 0, 1, 2, 2, 1, 3, 4, 4, 3;  // the last one degenerate: edges {3, 4} and {4, 4}
  using E = std::array<int, 2>;
  REQUIRE(core::uniqueEdges(t, 6) == std::vector<E>{{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}, {3, 4}, {4, 4}});
  const core::VertexAdjacency n = core::vertexNeighbours(t, 6);
  REQUIRE(n.offsets == std::vector<int>{0, 2, 5, 8, 11, 13, 13});  // vertex 5: isolated
  REQUIRE(n.items == std::vector<int>{1, 2, 0, 2, 3, 0, 1, 3, 1, 2, 4, 3, 4});
  REQUIRE(core::uniqueEdges(Triangles(0, 3), 3).empty());
  t(2, 0) = 7;
  REQUIRE_THROWS_WITH(core::uniqueEdges(t, 6), Catch::Contains("uniqueEdges: triangle 2: vertex index: expected 0..5, got 7"));
  REQUIRE_THROWS_WITH(core::vertexNeighbours(t, 6), Catch::Contains("triangle 2"));
}

TEST_CASE("mesh_topology: uniqueEdges and vertexNeighbours match brute force on a grid", "[core]") {
  for (int g : {2, 3, 10}) {
    CAPTURE(g);
    core::Rig rig;
    test::fillGridMesh(rig, g);
    const int V = static_cast<int>(rig.n.rows());
    std::set<std::array<int, 2>> expect;
    std::vector<std::set<int>> nb(static_cast<std::size_t>(V));
    for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = rig.triangles(f, k), b = rig.triangles(f, (k + 1) % 3);
        expect.insert({std::min(a, b), std::max(a, b)});
        nb[a].insert(b);
        nb[b].insert(a);
      }
    const auto edges = core::uniqueEdges(rig.triangles, V);
    REQUIRE(edges == std::vector<std::array<int, 2>>(expect.begin(), expect.end()));
    REQUIRE(static_cast<int>(edges.size()) == 3 * (g - 1) * (g - 1) + 2 * (g - 1));  // a triangulated grid
    const core::VertexAdjacency n = core::vertexNeighbours(rig.triangles, V);
    for (int v = 0; v < V; ++v)
      REQUIRE(std::vector<int>(n.items.begin() + n.offsets[v], n.items.begin() + n.offsets[v + 1]) ==
              std::vector<int>(nb[v].begin(), nb[v].end()));
  }
}
