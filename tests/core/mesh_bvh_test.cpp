// mesh_bvh_test.cpp — core/mesh_bvh.h: on the demo rig's evaluated frame (jaw open: the skinned region moved),
// raycast picks the same triangle, point and vertex as brute force, for rays aimed at the face and random ones;
// after refit() to another pose it still agrees (and with a freshly built tree); misses; errors.
#include <catch2/catch.hpp>
#include <random>

#include "core/error.h"
#include "core/mesh_bvh.h"
#include "core/rig_eval.h"
#include "manipulation_fixture.h"

using namespace fplay;

namespace {
core::Positions frame(const core::Rig& rig, float open) {
  Eigen::VectorXf x = test::genericPose(rig.nControls()).cast<float>();
  x[rig.jaw.openControl] = open;
  const core::Positions P = core::evaluateFrame(rig, test::smallDemoDense(), x).positions;
  return P;
}

void compare(const core::MeshBvh& bvh, const core::Rig& rig, const core::Positions& P, unsigned seed, int& hits) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int r = 0; r < 400; ++r) {
    CAPTURE(r);
    // Half the rays from a camera in front aimed at random vertices, half random.
    Eigen::Vector3f o, d;
    if (r % 2 == 0) {
      o = Eigen::Vector3f(3 * u(rng), 3 * u(rng), 40.0f);
      const int v = static_cast<int>((u(rng) + 1.0f) * 0.5f * static_cast<float>(rig.nVertices() - 1));
      d = P.row(v).transpose() - o;
    } else {
      o = Eigen::Vector3f(20 * u(rng), 20 * u(rng), 20 * u(rng));
      d = Eigen::Vector3f(u(rng), u(rng), u(rng));
    }
    const auto a = bvh.raycast(o, d);
    const auto b = core::MeshBvh::raycastBruteForce(rig.triangles, P, o, d);
    REQUIRE(a.has_value() == b.has_value());
    if (!a) continue;
    ++hits;
    REQUIRE(a->t == b->t);
    REQUIRE(a->triangle == b->triangle);
    REQUIRE(a->vertex == b->vertex);
    REQUIRE((a->point - b->point).norm() == 0.0f);
    // The vertex is a corner of the hit triangle, the nearest one to the hit point.
    const Eigen::Vector3f p = a->point;
    for (int k = 0; k < 3; ++k)
      REQUIRE((P.row(a->vertex).transpose() - p).norm() <= (P.row(rig.triangles(a->triangle, k)).transpose() - p).norm());
  }
}
}  // namespace

TEST_CASE("mesh_bvh: picks what brute force picks, before and after refit", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  const core::Positions open = frame(rig, 0.9f), closed = frame(rig, 0.0f);
  core::MeshBvh bvh(rig.triangles, open);
  REQUIRE(bvh.nNodes() > 1);
  int hits = 0;
  compare(bvh, rig, open, 1, hits);
  bvh.refit(closed);
  compare(bvh, rig, closed, 2, hits);
  const core::MeshBvh fresh(rig.triangles, closed);
  compare(fresh, rig, closed, 2, hits);
  REQUIRE(hits > 600);

  // A ray straight at the chin picks a jaw-skinned vertex where the open jaw draws it.
  const int chin = test::frontVertexNear(rig, 0.0f, -7.0f);
  REQUIRE(rig.jaw.skinWeights[chin] > 0.5f);
  bvh.refit(open);
  const Eigen::Vector3f target = open.row(chin).transpose();
  const auto hit = bvh.raycast(target + Eigen::Vector3f(0, 0, 30), Eigen::Vector3f(0, 0, -1));
  REQUIRE(hit.has_value());
  REQUIRE((open.row(hit->vertex).transpose() - target).norm() < 0.6f);  // within an edge of the chin vertex
  REQUIRE((closed.row(chin) - open.row(chin)).norm() > 1.0f);
  // Misses: pointing away, and tMax too short.
  REQUIRE_FALSE(bvh.raycast(Eigen::Vector3f(0, 0, 40), Eigen::Vector3f(0, 0, 1)).has_value());
  REQUIRE_FALSE(bvh.raycast(Eigen::Vector3f(0, 0, 40), Eigen::Vector3f(0, 0, -1), 1.0f).has_value());
  // Axis-parallel rays (zero direction components) work.
  REQUIRE(bvh.raycast(Eigen::Vector3f(0, 0, 40), Eigen::Vector3f(0, 0, -1)).has_value());
}

TEST_CASE("mesh_bvh: bad input", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  core::MeshBvh bvh(rig.triangles, rig.n);
  REQUIRE_THROWS_WITH(bvh.refit(core::Positions::Zero(3, 3)), Catch::Contains("expected " + std::to_string(rig.nVertices()) + " rows"));
  REQUIRE_THROWS_WITH(bvh.raycast(Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()), Catch::Contains("direction: expected a finite non-zero"));
  core::Triangles bad = rig.triangles;
  bad(4, 1) = rig.nVertices();
  REQUIRE_THROWS_WITH(core::MeshBvh(bad, rig.n), Catch::Contains("triangle 4: vertex index expected"));
  core::Positions nan = rig.n;
  nan(7, 0) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_WITH(bvh.refit(nan), Catch::Contains("position 7: expected finite"));
}
