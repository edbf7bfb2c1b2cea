// cluster_tree_test.cpp — ClusterTree (core/cluster_tree.h): the split rule, breadth-first layout, leaves that
// partition rows and columns, the depth rules (2^L <= V, deeper than log2 T, nothing to bisect), the default depth,
// forEachNode and validation.
#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <tuple>
#include <vector>

#include "core/cluster_tree.h"
#include "core/error.h"
#include "core/progress.h"

using namespace fplay;

namespace {

/// Checks the structural contract of cluster_tree.h on t and returns the number of leaves.
int checkTree(const core::ClusterTree& t, int nRows, int nCols, int rowsPerItem) {
  REQUIRE(t.nNodes() >= 1);
  REQUIRE(t.root().row0 == 0);
  REQUIRE(t.root().nRows == nRows);
  REQUIRE(t.root().col0 == 0);
  REQUIRE(t.root().nCols == nCols);
  REQUIRE(t.root().parent == -1);
  // breadth first: level l lists consecutive ids, left to right, and together the levels list every node once
  int next = 0;
  for (int l = 0; l < t.nLevels(); ++l) {
    CAPTURE(l);
    REQUIRE(!t.level(l).empty());
    for (int id : t.level(l)) {
      REQUIRE(id == next++);
      REQUIRE(t.node(id).level == l);
    }
  }
  REQUIRE(next == t.nNodes());
  std::vector<int> rowLeaf(static_cast<std::size_t>(nRows), 0), colLeaf(static_cast<std::size_t>(nCols), 0);
  int leaves = 0;
  for (int id = 0; id < t.nNodes(); ++id) {
    CAPTURE(id);
    const core::ClusterNode& n = t.node(id);
    REQUIRE(n.nRows % rowsPerItem == 0);
    REQUIRE(n.row0 % rowsPerItem == 0);
    if (n.isLeaf()) {
      REQUIRE(n.child[1] == -1);
      ++leaves;
      for (int r = n.row0; r < n.row0 + n.nRows; ++r) ++rowLeaf[static_cast<std::size_t>(r)];
      for (int c = n.col0; c < n.col0 + n.nCols; ++c) ++colLeaf[static_cast<std::size_t>(c)];
      continue;
    }
    const int a = n.child[0], b = n.child[1];
    REQUIRE(a > id);
    REQUIRE(b == a + 1);  // siblings adjacent
    const core::ClusterNode &A = t.child(id, 0), &B = t.child(id, 1);
    REQUIRE(&A == &t.node(a));
    REQUIRE(A.parent == id);
    REQUIRE(B.parent == id);
    REQUIRE(A.level == n.level + 1);
    // child(0) takes splitPoint of each range, child(1) the rest
    REQUIRE(A.row0 == n.row0);
    REQUIRE(A.nRows == rowsPerItem * core::splitPoint(n.nRows / rowsPerItem));
    REQUIRE(B.row0 == A.row0 + A.nRows);
    REQUIRE(A.nRows + B.nRows == n.nRows);
    REQUIRE(A.col0 == n.col0);
    REQUIRE(A.nCols == core::splitPoint(n.nCols));
    REQUIRE(B.col0 == A.col0 + A.nCols);
    REQUIRE(A.nCols + B.nCols == n.nCols);
    // only nodes with something to bisect are split
    REQUIRE((n.nRows / rowsPerItem > 1 || n.nCols > 1));
  }
  // the leaves partition the rows and the columns
  for (int c : rowLeaf) REQUIRE(c == 1);
  for (int c : colLeaf) REQUIRE(c == 1);
  return leaves;
}

}  // namespace

TEST_CASE("cluster_tree: splitPoint is floor(n / 2)", "[core]") {
  CHECK(core::splitPoint(0) == 0);
  CHECK(core::splitPoint(1) == 0);
  CHECK(core::splitPoint(2) == 1);
  CHECK(core::splitPoint(7) == 3);
  CHECK(core::splitPoint(720) == 360);
}

TEST_CASE("cluster_tree: balanced trees with 2^L <= V are complete; the leaves partition rows and columns",
          "[core]") {
  // (vertices, columns, levels, rowsPerItem): HSS trees (3 rows per vertex) and reorder trees (1 row per vertex);
  // odd sizes, a single vertex, L = 0, deeper than log2 T (leaves without columns)
  const auto cfg = GENERATE(std::make_tuple(1, 1, 0, 3), std::make_tuple(1, 7, 0, 1), std::make_tuple(2, 2, 1, 3),
                            std::make_tuple(45, 13, 3, 3), std::make_tuple(257, 20, 8, 1),
                            std::make_tuple(700, 20, 7, 3), std::make_tuple(1000, 720, 2, 3));
  const int V = std::get<0>(cfg), T = std::get<1>(cfg), L = std::get<2>(cfg), per = std::get<3>(cfg);
  CAPTURE(V, T, L, per);
  const core::ClusterTree t = core::ClusterTree::balanced(per * V, T, L, per);
  REQUIRE(t.rowsPerItem() == per);
  const int leaves = checkTree(t, per * V, T, per);
  REQUIRE(t.nLevels() == L + 1);
  REQUIRE(leaves == (1 << L));
  REQUIRE(t.nNodes() == (2 << L) - 1);
  bool emptyLeaf = false;
  for (int id : t.level(L)) {
    REQUIRE(t.node(id).isLeaf());
    REQUIRE(t.node(id).nRows >= per);  // every leaf holds a vertex
    emptyLeaf = emptyLeaf || t.node(id).nCols == 0;
  }
  int log2T = 0;
  while ((2 << log2T) <= T) ++log2T;
  if (L > log2T) REQUIRE(emptyLeaf);
}

TEST_CASE("cluster_tree: a node with at most one row item and one column is not split", "[core]") {
  const auto cfg = GENERATE(std::make_tuple(1, 1, 5), std::make_tuple(3, 1, 30), std::make_tuple(5, 9, 30),
                            std::make_tuple(0, 4, 3), std::make_tuple(6, 0, 10));
  const int V = std::get<0>(cfg), T = std::get<1>(cfg), L = std::get<2>(cfg);
  CAPTURE(V, T, L);
  const core::ClusterTree t = core::ClusterTree::balanced(V, T, L);
  const int leaves = checkTree(t, V, T, 1);
  REQUIRE(t.nLevels() <= L + 1);
  REQUIRE(leaves <= std::max(1, V + T));
  for (int id = 0; id < t.nNodes(); ++id) {
    const core::ClusterNode& n = t.node(id);
    if (n.isLeaf() && n.level < L) {
      REQUIRE(n.nRows <= 1);
      REQUIRE(n.nCols <= 1);
    }
    REQUIRE(n.nRows + n.nCols >= 1);  // no empty node
  }
}

TEST_CASE("cluster_tree: the default depth aims for leaves of leafVertices vertices", "[core]") {
  CHECK(core::defaultTreeLevels(1, 1) == 0);
  CHECK(core::defaultTreeLevels(1000, 1) == 0);
  CHECK(core::defaultTreeLevels(1, 1000) == 0);
  CHECK(core::defaultTreeLevels(2, 2) == 1);
  CHECK(core::defaultTreeLevels(40, 1000) == 1);
  CHECK(core::defaultTreeLevels(511, 720) == 1);
  CHECK(core::defaultTreeLevels(512, 720) == 1);
  CHECK(core::defaultTreeLevels(1024, 720) == 2);
  CHECK(core::defaultTreeLevels(100000, 720) == 8);  // floor(log2(100000 / 256))
  CHECK(core::defaultTreeLevels(100000, 720, core::kBandedLeafVertices) == 12);
  for (int V : {2, 3, 17, 300, 4097, 70000})
    for (int leaf : {1, core::kBandedLeafVertices, core::kDenseLeafVertices}) {
      CAPTURE(V, leaf);
      const int L = core::defaultTreeLevels(V, 57, leaf);
      REQUIRE(L >= 1);
      REQUIRE((1 << L) <= V);
      if (L > 1) REQUIRE((static_cast<long long>(leaf) << L) <= V);
      REQUIRE((static_cast<long long>(leaf) << (L + 1)) > V);
    }
  REQUIRE_THROWS_WITH(core::defaultTreeLevels(10, 10, 0), Catch::Contains("leafVertices: expected >= 1, got 0"));
}

TEST_CASE("cluster_tree: forEachNode visits each node once and stops once cancelled", "[core]") {
  const core::ClusterTree t = core::ClusterTree::balanced(3 * 600, 48, 6, 3);
  const std::vector<int>& ids = t.level(6);
  std::vector<std::atomic<int>> visits(static_cast<std::size_t>(t.nNodes()));
  for (auto& v : visits) v = 0;
  core::forEachNode(ids, nullptr, [&](int id) { ++visits[static_cast<std::size_t>(id)]; });
  for (int id = 0; id < t.nNodes(); ++id) REQUIRE(visits[static_cast<std::size_t>(id)] == (t.node(id).level == 6 ? 1 : 0));

  core::CancelToken token;
  token.cancel();
  std::atomic<int> n{0};
  core::forEachNode(ids, &token, [&](int) { ++n; });
  REQUIRE(n == 0);
  REQUIRE_THROWS_AS(core::throwIfCancelled(&token, "test"), core::Cancelled);

  core::CancelToken during;
  core::forEachNode(ids, &during, [&](int) {
    ++n;
    during.cancel();
  });
  REQUIRE(n >= 1);
  REQUIRE(n < static_cast<int>(ids.size()));  // 64 nodes; at most one per thread runs after the first
}

TEST_CASE("cluster_tree: rejects bad sizes", "[core]") {
  REQUIRE_THROWS_WITH(core::ClusterTree::balanced(10, 4, 1, 3), Catch::Contains("nRows: expected a multiple of rowsPerItem = 3") && Catch::Contains("got 10"));
  REQUIRE_THROWS_WITH(core::ClusterTree::balanced(-3, 4, 1, 3), Catch::Contains("nRows") && Catch::Contains("got -3"));
  REQUIRE_THROWS_WITH(core::ClusterTree::balanced(6, -1, 1), Catch::Contains("nCols: expected >= 0, got -1"));
  REQUIRE_THROWS_WITH(core::ClusterTree::balanced(6, 4, 31), Catch::Contains("levels: expected 0..30, got 31"));
  REQUIRE_THROWS_WITH(core::ClusterTree::balanced(6, 4, -1), Catch::Contains("levels: expected 0..30, got -1"));
  REQUIRE_THROWS_WITH(core::ClusterTree::balanced(6, 4, 1, 0), Catch::Contains("rowsPerItem: expected >= 1, got 0"));
}
