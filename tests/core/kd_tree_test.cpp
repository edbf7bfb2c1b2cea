// kd_tree_test.cpp — core/kd_tree.h: nearest() equals brute force on random clouds (with duplicates and a flat
// cloud), for sizes around the leaf size; empty tree; bad input.
#include <catch2/catch.hpp>
#include <random>

#include "core/error.h"
#include "core/kd_tree.h"

using namespace fplay;

TEST_CASE("kd_tree: nearest equals brute force", "[core]") {
  const int n = GENERATE(1, 7, 8, 9, 100, 2001);
  const bool flat = GENERATE(false, true);
  CAPTURE(n, flat);
  std::mt19937 rng(static_cast<unsigned>(n) * 3 + flat);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  core::Positions P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), flat ? 0.5f : u(rng);
  if (n > 10) P.row(5) = P.row(3);  // a duplicate point
  const core::KdTree tree(P);
  REQUIRE(tree.nPoints() == n);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d x(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) best = std::min(best, (P.row(i).transpose().cast<double>() - x).norm());
    const core::KdTree::Hit h = tree.nearest(x);
    REQUIRE(h.index >= 0);
    REQUIRE(h.distance == Approx(best).epsilon(1e-12));
    REQUIRE((P.row(h.index).transpose().cast<double>() - x).norm() == Approx(best).epsilon(1e-12));
  }
}

TEST_CASE("kd_tree: empty tree and bad input", "[core]") {
  REQUIRE(core::KdTree().nearest(Eigen::Vector3d::Zero()).index == -1);
  REQUIRE(core::KdTree(core::Positions(0, 3)).nearest(Eigen::Vector3d::Zero()).index == -1);
  core::Positions P = core::Positions::Zero(3, 3);
  P(2, 1) = std::numeric_limits<float>::infinity();
  REQUIRE_THROWS_WITH(core::KdTree(P), Catch::Contains("point 2: expected finite coordinates"));
}
