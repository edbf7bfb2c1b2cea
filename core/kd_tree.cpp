// kd_tree.cpp — median-split kd-tree and exact nearest-point search (kd_tree.h).
#include "core/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/finite.h"

namespace fplay::core {

namespace {
constexpr int kLeafSize = 8;
}

KdTree::KdTree(const Positions& points) : points_(points) {
  for (Eigen::Index i = 0; i < points_.rows(); ++i)
    if (!allFinite(points_.row(i).data(), 3))  // rows of a row-major V x 3 are contiguous
      throw InvalidInput("KdTree: point " + std::to_string(i) + ": expected finite coordinates");
  order_.resize(static_cast<std::size_t>(points_.rows()));
  std::iota(order_.begin(), order_.end(), 0);
  if (!order_.empty()) {
    nodes_.reserve(2 * order_.size() / kLeafSize + 2);
    build(0, static_cast<int>(order_.size()));
  }
}

int KdTree::build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{begin, end});
  if (end - begin <= kLeafSize) return id;
  Eigen::Array3f lo = Eigen::Array3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (int i = begin; i < end; ++i) {
    const Eigen::Array3f p = points_.row(order_[static_cast<std::size_t>(i)]).transpose().array();
    lo = lo.min(p);
    hi = hi.max(p);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  if (!(hi[axis] > lo[axis])) return id;  // all points coincide: one leaf
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return points_(a, axis) < points_(b, axis); });
  const float split = points_(order_[static_cast<std::size_t>(mid)], axis);
  const int left = build(begin, mid);
  const int right = build(mid, end);
  Node& n = nodes_[static_cast<std::size_t>(id)];
  n.axis = axis;
  n.split = split;
  n.child[0] = left;
  n.child[1] = right;
  return id;
}

void KdTree::search(int node, const Eigen::Vector3d& q, Hit& best, double& best2) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (n.axis < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      const int p = order_[static_cast<std::size_t>(i)];
      const double d2 = (points_.row(p).transpose().cast<double>() - q).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        best.index = p;
      }
    }
    return;
  }
  // Points left of the median are <= split, right ones >= split.
  const double d = q[n.axis] - static_cast<double>(n.split);
  const int nearSide = d < 0 ? 0 : 1;
  search(n.child[nearSide], q, best, best2);
  if (d * d < best2) search(n.child[1 - nearSide], q, best, best2);
}

KdTree::Hit KdTree::nearest(const Eigen::Vector3d& q) const {
  Hit best;
  if (nodes_.empty()) return best;
  double best2 = std::numeric_limits<double>::infinity();
  search(0, q, best, best2);
  best.distance = std::sqrt(best2);
  return best;
}

}  // namespace fplay::core
