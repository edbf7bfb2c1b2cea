// cluster_tree.h — the HSS cluster tree (paper 3.2, Fig. 5; the model is STRUMPACK's ClusterTree): a binary tree
// over the rows and the columns of a matrix, shared by the reordering (3.1: one row–column bisection per inner
// node), the HSS build (3.2: generators per node), the CPU sweep plans and the GPU launch plan (3.3).
//
//   node k:   rows [row0, row0 + nRows), columns [col0, col0 + nCols); 0 or 2 children
//   children: child(0) takes the first splitPoint(n) items of each range, child(1) the rest, so a node's ranges are
//             the concatenation of its children's. Rows move in whole items of rowsPerItem rows (1: the V rows of
//             the block-norm matrix A; 3: the scalar rows x, y, z of a vertex in B), columns one by one.
//   depth:    every node above depth `levels` is split, except a node of at most one row item and at most one
//             column (nothing to bisect). With 2^levels <= V (the HSS build's rule) all leaves are at depth `levels`
//             and each holds >= 1 vertex; below floor(log2 T) levels the column ranges run out and leaves hold rows
//             only (nCols = 0).
//   order:    breadth first — node 0 is the root, each level's nodes are contiguous and in left-to-right order,
//             siblings are adjacent (child(1) = child(0) + 1) and children come after their parent.
//
// The block (r_k, c_k) of leaf k plays the diagonal of the rectangular matrix (docs/hss.md). Cost: O(nodes) to
// build, nodes <= min(2^(levels+1), 2(nRows/rowsPerItem + nCols)).
#pragma once
#include <vector>

#include "core/progress.h"

namespace fplay::core {

/// The one split rule of the reordering and the HSS tree: a range of n items (vertices or rows of a node's row
/// range, columns of its column range) splits into a first half (child(0)) of splitPoint(n) = floor(n / 2) items
/// and a second half (child(1)) of n - splitPoint(n).
inline int splitPoint(int n) { return n / 2; }

/// Vertices per leaf the default depth aims for: dense bases (fewest nodes at full bandwidth: fastest matvec) and
/// banded bases (a banded basis costs n(m − n) floats, so short leaf blocks pay off). Measured: docs/hss.md.
constexpr int kDenseLeafVertices = 256;
constexpr int kBandedLeafVertices = 16;

/// Default depth for V vertices and T columns: L = floor(log2(V / leafVertices)), at least 1, so 2^L <= V; 0 when
/// V < 2 or T < 2 (nothing to split off the diagonal). leafVertices >= 1.
int defaultTreeLevels(int nVertices, int nTargets, int leafVertices = kDenseLeafVertices);

/// One node's place in the tree (HssNode adds the generators, hss_matrix.h).
struct ClusterNode {
  int child[2] = {-1, -1};
  int parent = -1;
  int level = 0;            ///< root = 0
  int row0 = 0, nRows = 0;  ///< rows (in the tree's row unit: a multiple of rowsPerItem)
  int col0 = 0, nCols = 0;  ///< columns

  bool isLeaf() const { return child[0] < 0; }
};

class ClusterTree {
 public:
  ClusterTree() = default;
  /// The balanced tree of an nRows x nCols matrix split `levels` times (rules above). nRows a multiple of
  /// rowsPerItem; throws InvalidInput naming the argument otherwise, or for negative sizes, levels outside 0..30 or
  /// rowsPerItem < 1.
  static ClusterTree balanced(int nRows, int nCols, int levels, int rowsPerItem = 1);

  int nNodes() const { return static_cast<int>(nodes_.size()); }
  const ClusterNode& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  /// Child i (0 or 1) of inner node id.
  const ClusterNode& child(int id, int i) const { return node(node(id).child[i]); }
  const ClusterNode& root() const { return nodes_.front(); }
  /// Depth + 1 (a single leaf: 1).
  int nLevels() const { return static_cast<int>(levels_.size()); }
  /// Node ids of level l, left to right (independent work in every pass over the tree).
  const std::vector<int>& level(int l) const { return levels_[static_cast<std::size_t>(l)]; }
  const std::vector<ClusterNode>& nodes() const { return nodes_; }
  const std::vector<std::vector<int>>& levels() const { return levels_; }
  int rowsPerItem() const { return rowsPerItem_; }

 private:
  std::vector<ClusterNode> nodes_;
  std::vector<std::vector<int>> levels_;
  int rowsPerItem_ = 1;
};

/// fn(id) for every node id of `ids` (typically one level) over the OpenMP team, one node at a time (dynamic
/// schedule: node costs differ). Once `cancel` is set the remaining nodes are skipped; nothing is thrown inside the
/// region, so the caller polls throwIfCancelled(cancel, stage) after it. fn should not throw (an exception that
/// leaves an OpenMP region terminates the program).
template <class F>
void forEachNode(const std::vector<int>& ids, const CancelToken* cancel, F&& fn) {
  const int n = static_cast<int>(ids.size());
#ifdef _OPENMP  // also included by translation units built without OpenMP (nvcc's gpu/): those never call it
#pragma omp parallel for schedule(dynamic, 1)
#endif
  for (int i = 0; i < n; ++i) {
    if (cancel && cancel->cancelled()) continue;
    fn(ids[static_cast<std::size_t>(i)]);
  }
}

}  // namespace fplay::core
