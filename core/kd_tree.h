// kd_tree.h — nearest-point queries over a fixed 3D point set (mesh vertices): the mirror-vertex search of
// rig_symmetry.h. A balanced kd-tree: each node splits its points at the median of its widest axis, leaves hold
// <= 8 points; a query descends to the query's leaf, then visits the other side of a split only when the
// splitting plane is closer than the best distance so far (exact nearest neighbour).
// Cost: build O(n log n); nearest() O(log n) typical, O(n) worst case. Thread-safe queries (const).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "core/rig.h"

namespace fplay::core {

class KdTree {
 public:
  KdTree() = default;
  /// points: n x 3 (finite, else InvalidInput naming the row); copied.
  explicit KdTree(const Positions& points);

  struct Hit {
    int index = -1;          ///< -1 only for an empty tree
    double distance = 0.0;   ///< Euclidean
  };
  /// The point nearest to q (the lowest index among equidistant points is not guaranteed).
  Hit nearest(const Eigen::Vector3d& q) const;

  int nPoints() const { return static_cast<int>(points_.rows()); }

 private:
  struct Node {
    int begin = 0, end = 0;   ///< range in order_
    int axis = -1;            ///< -1: leaf
    float split = 0.0f;
    int child[2] = {-1, -1};
  };
  int build(int begin, int end);
  void search(int node, const Eigen::Vector3d& q, Hit& best, double& best2) const;

  Positions points_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace fplay::core
