// cluster_tree.cpp — the balanced cluster tree (cluster_tree.h) and the default depth.
#include "core/cluster_tree.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace fplay::core {

int defaultTreeLevels(int nVertices, int nTargets, int leafVertices) {
  if (leafVertices < 1) throw InvalidInput("defaultTreeLevels: leafVertices: expected >= 1, got " + std::to_string(leafVertices));
  if (nVertices < 2 || nTargets < 2) return 0;
  int L = 0;
  while (L < 30 && (static_cast<long long>(leafVertices) << (L + 1)) <= nVertices) ++L;  // floor(log2(V / leaf))
  return std::max(L, 1);
}

ClusterTree ClusterTree::balanced(int nRows, int nCols, int levels, int rowsPerItem) {
  if (rowsPerItem < 1)
    throw InvalidInput("ClusterTree: rowsPerItem: expected >= 1, got " + std::to_string(rowsPerItem));
  if (nRows < 0 || nRows % rowsPerItem != 0)
    throw InvalidInput("ClusterTree: nRows: expected a multiple of rowsPerItem = " + std::to_string(rowsPerItem) +
                       ", >= 0, got " + std::to_string(nRows));
  if (nCols < 0) throw InvalidInput("ClusterTree: nCols: expected >= 0, got " + std::to_string(nCols));
  if (levels < 0 || levels > 30) throw InvalidInput("ClusterTree: levels: expected 0..30, got " + std::to_string(levels));
  ClusterTree t;
  t.rowsPerItem_ = rowsPerItem;
  ClusterNode root;
  root.nRows = nRows;
  root.nCols = nCols;
  t.nodes_.push_back(root);
  t.levels_.push_back({0});
  for (int l = 0; l < levels; ++l) {
    std::vector<int> next;
    for (int id : t.levels_.back()) {
      const ClusterNode n = t.nodes_[static_cast<std::size_t>(id)];
      const int items = n.nRows / rowsPerItem;
      if (items <= 1 && n.nCols <= 1) continue;  // nothing to bisect
      ClusterNode a, b;
      a.parent = b.parent = id;
      a.level = b.level = l + 1;
      a.row0 = n.row0;
      a.nRows = rowsPerItem * splitPoint(items);
      b.row0 = n.row0 + a.nRows;
      b.nRows = n.nRows - a.nRows;
      a.col0 = n.col0;
      a.nCols = splitPoint(n.nCols);
      b.col0 = n.col0 + a.nCols;
      b.nCols = n.nCols - a.nCols;
      const int ia = t.nNodes();
      t.nodes_[static_cast<std::size_t>(id)].child[0] = ia;
      t.nodes_[static_cast<std::size_t>(id)].child[1] = ia + 1;
      t.nodes_.push_back(a);
      t.nodes_.push_back(b);
      next.push_back(ia);
      next.push_back(ia + 1);
    }
    if (next.empty()) break;
    t.levels_.push_back(std::move(next));
  }
  return t;
}

}  // namespace fplay::core
