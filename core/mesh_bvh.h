// mesh_bvh.h — picking on the drawn mesh: a bounding volume hierarchy over the triangles of the CURRENT evaluated
// positions (rig_eval.h output, jaw LBS included), so a ray from the camera hits what is on screen.
//
//   build  once per topology: triangles are split recursively at the median centroid of the node's widest axis
//          (leaves <= 4 triangles); nodes are stored depth first (a node's children follow it)
//   refit  per frame or per click, O(F): the same tree, every box recomputed bottom-up from new positions
//   raycast nearest hit with t in [0, tMax] (Möller–Trumbore, both faces: the nearest surface is the visible one)
//          → hit triangle, barycentrics, point, and the hit triangle's vertex nearest to the hit point (the handle)
// raycastBruteForce is the reference (every triangle); tests/core/mesh_bvh_test.cpp compares the two.
// Cost: build O(F log F), refit O(F) (~0.5 ms for 50k triangles on one core), raycast O(log F) typical.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <vector>

#include "core/rig.h"

namespace fplay::core {

struct RayHit {
  int triangle = -1;
  int vertex = -1;                 ///< the hit triangle's vertex nearest to `point`
  float t = 0.0f;                  ///< point = origin + t · direction
  float u = 0.0f, v = 0.0f;        ///< barycentrics of corners 1 and 2 (corner 0 has 1 − u − v)
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
};

class MeshBvh {
 public:
  MeshBvh() = default;
  /// tris: F x 3 indices into positions (V x 3, finite); InvalidInput naming the triangle otherwise.
  MeshBvh(const Triangles& tris, const Positions& positions);

  /// New positions, same topology (V rows, else InvalidInput): boxes recomputed bottom-up.
  void refit(const Positions& positions);

  /// Nearest hit of the ray origin + t·direction, t in [0, tMax]; nullopt when it misses. direction != 0.
  std::optional<RayHit> raycast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                                float tMax = std::numeric_limits<float>::infinity()) const;

  /// The reference: every triangle tested.
  static std::optional<RayHit> raycastBruteForce(const Triangles& tris, const Positions& positions,
                                                 const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                                                 float tMax = std::numeric_limits<float>::infinity());

  int nNodes() const { return static_cast<int>(nodes_.size()); }

 private:
  struct Node {
    Eigen::AlignedBox3f box;
    int begin = 0, end = 0;  ///< leaf: range in order_
    int right = -1;          ///< inner: right child (left child = this + 1); -1 for a leaf
  };
  int build(int begin, int end, const std::vector<Eigen::Vector3f>& centroids);

  Triangles tris_;
  Positions positions_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace fplay::core
