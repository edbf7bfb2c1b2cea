// demo_rig_test.cpp — the procedural demo rig (demo_rig.h): minimum counts, bit-identical regeneration, a valid rig,
// localized primaries, correctives and in-betweens triggered by the demo clip, a clean outward-facing mesh.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstring>

#include "core/demo_rig.h"
#include "core/error.h"
#include "core/jaw.h"
#include "core/rig_eval.h"
#include "core/rig_rules.h"

using namespace fplay;
using core::TargetKind;

namespace {
const core::Rig& demo(int resolution) {
  static const core::Rig small = core::makeDemoRig({0});
  static const core::Rig full = core::makeDemoRig({1});
  return resolution == 0 ? small : full;
}
int countKind(const core::Rig& rig, TargetKind k) {
  return static_cast<int>(std::count_if(rig.rules.targets.begin(), rig.rules.targets.end(),
                                        [&](const core::TargetRule& r) { return r.kind == k; }));
}
template <class M>
bool sameBits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * static_cast<std::size_t>(a.size())) == 0;
}
/// The connected part of each vertex (union-find over the triangles' edges); -1 for a vertex no triangle uses.
std::vector<int> connectedParts(const core::Rig& rig) {
  std::vector<int> parent(rig.nVertices());
  for (int v = 0; v < rig.nVertices(); ++v) parent[v] = v;
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<char> used(rig.nVertices(), 0);
  for (int f = 0; f < rig.nTriangles(); ++f)
    for (int k = 0; k < 3; ++k) {
      used[rig.triangles(f, k)] = 1;
      parent[find(rig.triangles(f, k))] = find(rig.triangles(f, (k + 1) % 3));
    }
  std::vector<int> label(rig.nVertices(), -1), part(rig.nVertices(), -1);
  int next = 0;
  for (int v = 0; v < rig.nVertices(); ++v) {
    if (!used[v]) continue;
    const int root = find(v);
    if (label[root] < 0) label[root] = next++;
    part[v] = label[root];
  }
  return part;
}
}  // namespace

TEST_CASE("demo_rig: counts meet the minimums", "[core]") {
  const core::Rig& rig = demo(1);
  CHECK(rig.synthetic);
  CHECK(rig.nVertices() >= 20000);
  CHECK(countKind(rig, TargetKind::Primary) >= 40);
  CHECK(countKind(rig, TargetKind::InBetween) >= 4);
  CHECK(countKind(rig, TargetKind::Corrective) >= 100);
  CHECK(rig.nControls() == countKind(rig, TargetKind::Primary));
  CHECK(rig.uv.rows() == rig.nVertices());
  CHECK(rig.jaw.present);
  for (const char* name : {"browInnerUp_L", "eyeBlink_L", "eyeBlink_R", "jawOpen", "jawLeft", "jawRight", "jawForward",
                           "mouthSmile_L", "mouthSmile_R", "cheekPuff_L", "noseSneer_R", "mouthPucker"})
    CHECK(rig.controlIndex(name) >= 0);
  for (const std::string& c : rig.rules.controls)  // _L/_R come in pairs
    if (c.size() > 2 && c.compare(c.size() - 2, 2, "_L") == 0)
      CHECK(rig.controlIndex(c.substr(0, c.size() - 2) + "_R") >= 0);
  REQUIRE(rig.clips.size() == 1);
  const core::Clip& clip = rig.clips[0];
  CHECK(clip.interpolation == core::Interpolation::Linear);
  CHECK(clip.duration() >= 7.5);
  CHECK(clip.duration() <= 10.0);
  CHECK(clip.nKeys() / clip.duration() >= 25.0);

  const core::Rig& small = demo(0);
  CHECK(small.nVertices() >= 1500);
  CHECK(small.nVertices() <= 3000);
  CHECK(small.nTargets() >= 140);
}

TEST_CASE("demo_rig: two calls are bit-identical", "[core]") {
  for (int res : {0, 1}) {
    CAPTURE(res);
    const core::Rig a = core::makeDemoRig({res});
    const core::Rig& b = demo(res);
    CHECK(sameBits(a.n, b.n));
    CHECK(sameBits(a.uv, b.uv));
    CHECK(sameBits(a.triangles, b.triangles));
    CHECK(sameBits(a.B, b.B));
    CHECK(sameBits(a.jaw.skinWeights, b.jaw.skinWeights));
    CHECK(a.targetNames == b.targetNames);
    CHECK(a.rules.controls == b.rules.controls);
    REQUIRE(a.rules.nTargets() == b.rules.nTargets());
    for (int j = 0; j < a.rules.nTargets(); ++j) {
      CHECK(a.rules.targets[j].kind == b.rules.targets[j].kind);
      CHECK(a.rules.targets[j].control == b.rules.targets[j].control);
      CHECK(a.rules.targets[j].drivers == b.rules.targets[j].drivers);
      CHECK(a.rules.targets[j].w0 == b.rules.targets[j].w0);
    }
    CHECK(sameBits(a.clips[0].values, b.clips[0].values));
    CHECK(a.clips[0].times == b.clips[0].times);
  }
}

TEST_CASE("demo_rig: the rig validates; bad options are rejected", "[core]") {
  REQUIRE_NOTHROW(demo(0).validate("demo-small"));
  REQUIRE_NOTHROW(demo(1).validate("demo"));
  REQUIRE_THROWS_WITH(core::makeDemoRig({2}), Catch::Contains("resolution") && Catch::Contains("got 2"));
  REQUIRE_THROWS_WITH(core::makeDemoRig({-1}), Catch::Contains("got -1"));
}

TEST_CASE("demo_rig: every target moves some vertices and is localized (< 40% of vertices)", "[core]") {
  for (int res : {0, 1}) {
    CAPTURE(res);
    const core::Rig& rig = demo(res);
    const int V = rig.nVertices();
    for (int j = 0; j < rig.nTargets(); ++j) {
      CAPTURE(rig.targetNames[j]);
      int moved = 0;
      for (int v = 0; v < V; ++v) moved += rig.B.block<3, 1>(3 * v, j).norm() > 1e-6f ? 1 : 0;
      CHECK(moved > 0);
      CHECK(moved < 0.4 * V);
    }
    const double density = core::blockDensity(rig.B);
    CHECK(density > 0.0);
    CHECK(density < 0.2);
  }
}

TEST_CASE("demo_rig: the demo clip triggers correctives, in-betweens and the jaw", "[core]") {
  const core::Rig& rig = demo(0);
  const core::Clip& clip = rig.clips[0];
  Eigen::VectorXf maxW = Eigen::VectorXf::Zero(rig.nTargets());
  float maxJaw = 0;
  for (double t = clip.startTime(); t <= clip.endTime(); t += 1.0 / 60.0) {
    const Eigen::VectorXf x = clip.sample(t);  // channels are the controls, in order
    REQUIRE(x.size() == rig.nControls());
    maxW = maxW.cwiseMax(core::activate(rig.rules, x));
    maxJaw = std::max(maxJaw, core::jawParameters(rig.jaw, x).cwiseAbs().maxCoeff());
  }
  int corrOn = 0, ibOn = 0, ibDrivenCorrOn = 0;
  for (int j = 0; j < rig.nTargets(); ++j) {
    const core::TargetRule& r = rig.rules.targets[j];
    if (r.kind == TargetKind::Corrective && maxW[j] > 0.1f) {
      ++corrOn;
      for (int d : r.drivers) ibDrivenCorrOn += rig.rules.targets[d].kind == TargetKind::InBetween ? 1 : 0;
    }
    if (r.kind == TargetKind::InBetween && maxW[j] > 0.9f) ++ibOn;
  }
  CHECK(corrOn >= 10);
  CHECK(ibOn >= 4);
  CHECK(ibDrivenCorrOn >= 1);
  CHECK(maxJaw > 0.4f);
}

TEST_CASE("demo_rig: no degenerate triangles; neutral normals point outward", "[core]") {
  for (int res : {0, 1}) {
    CAPTURE(res);
    const core::Rig& rig = demo(res);
    double minArea = 1e30;
    for (int f = 0; f < rig.nTriangles(); ++f) {
      const Eigen::RowVector3f a = rig.n.row(rig.triangles(f, 0)), b = rig.n.row(rig.triangles(f, 1)),
                               c = rig.n.row(rig.triangles(f, 2));
      minArea = std::min(minArea, 0.5 * static_cast<double>((b - a).cross(c - a).norm()));
    }
    CAPTURE(minArea);
    CHECK(minArea > 1e-4);  // cm²
    core::Positions N;
    core::vertexNormals(rig.n, rig.triangles, N);
    // every connected part (the head shell, the mouth cavity, the teeth, the eyeballs) faces out of its own centre
    const std::vector<int> part = connectedParts(rig);
    const int nParts = *std::max_element(part.begin(), part.end()) + 1;
    CHECK(nParts == (res == 1 ? 6 : 1));  // the small rig is the closed shell alone
    Eigen::MatrixXf centroid = Eigen::MatrixXf::Zero(nParts, 3);
    Eigen::VectorXf count = Eigen::VectorXf::Zero(nParts);
    for (int v = 0; v < rig.nVertices(); ++v) {
      REQUIRE(part[v] >= 0);  // every vertex is used by a triangle
      centroid.row(part[v]) += rig.n.row(v);
      count[part[v]] += 1.0f;
    }
    for (int k = 0; k < nParts; ++k) centroid.row(k) /= count[k];
    int inward = 0;
    for (int v = 0; v < rig.nVertices(); ++v)
      inward += N.row(v).dot(rig.n.row(v) - Eigen::RowVector3f(centroid.row(part[v]))) <= 0.0f ? 1 : 0;
    CHECK(inward == 0);
    // Face forward: the nose tip is the frontmost vertex, near x = 0.
    Eigen::Index tip;
    rig.n.col(2).maxCoeff(&tip);
    CHECK(std::abs(rig.n(tip, 0)) < 0.6f);
  }
}

TEST_CASE("demo_rig: the jaw hinges the lower face only", "[core]") {
  const core::Rig& rig = demo(1);
  const auto& s = rig.jaw.skinWeights;
  CHECK(s.minCoeff() >= 0.0f);
  CHECK(s.maxCoeff() <= 1.0f);
  // Chin (frontmost vertex below the mouth) fully skinned; forehead and back of head not at all.
  Eigen::Index chin = -1, brow = -1;
  for (int v = 0; v < rig.nVertices(); ++v) {
    if (rig.n(v, 1) < -7.0f && (chin < 0 || rig.n(v, 2) > rig.n(chin, 2))) chin = v;
    if (rig.n(v, 1) > 3.0f && (brow < 0 || rig.n(v, 2) > rig.n(brow, 2))) brow = v;
  }
  CHECK(s[chin] == Approx(1.0f));
  CHECK(s[brow] == 0.0f);
  for (int v = 0; v < rig.nVertices(); ++v)
    if (rig.n(v, 2) < -3.0f || rig.n(v, 1) > -2.0f) REQUIRE(s[v] == 0.0f);
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
  x[rig.controlIndex("jawOpen")] = 1.0f;
  core::Positions P = rig.n;
  core::applyJawLbs(rig.jaw, x, P);
  CHECK(P(chin, 1) < rig.n(chin, 1) - 2.0f);  // the chin drops by centimetres
  CHECK(P.row(brow) == rig.n.row(brow));
}

TEST_CASE("demo_rig: jawOpen opens a mouth; eyeballs, teeth and a mouth cavity in their own colours", "[core]") {
  CHECK(demo(0).colors.rows() == 0);  // the small rig (tests) stays the closed shell
  for (int res : {1}) {
    CAPTURE(res);
    const core::Rig& rig = demo(res);
    REQUIRE(rig.colors.rows() == rig.nVertices());
    // the mouth cut: vertex pairs at one neutral position, split by jawOpen
    std::vector<std::pair<int, int>> twins;
    for (int a = 0; a < rig.nVertices(); ++a)
      if (std::abs(rig.n(a, 1) + 4.6f) < 0.6f && rig.n(a, 2) > 5.0f)
        for (int b = a + 1; b < rig.nVertices(); ++b)
          if (rig.n.row(a) == rig.n.row(b)) twins.emplace_back(a, b);
    CAPTURE(twins.size());
    REQUIRE(twins.size() >= 5);  // the cut between the mouth corners
    Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
    x[rig.controlIndex("jawOpen")] = 1.0f;
    core::Positions P = rig.n;
    core::applyJawLbs(rig.jaw, x, P);
    float gap = 0.0f;
    for (const auto& [a, b] : twins) gap = std::max(gap, (P.row(a) - P.row(b)).norm());
    CHECK(gap > 0.8f);  // cm: the lips part
    // colours: skin, white sclera, a dark pupil at each eye, teeth, a dark red cavity
    int sclera = 0, pupilL = 0, pupilR = 0, redCavity = 0;
    for (int v = 0; v < rig.nVertices(); ++v) {
      const Eigen::RowVector3f c = rig.colors.row(v);
      if (c.minCoeff() > 0.85f) ++sclera;
      if (c.maxCoeff() < 0.1f) (rig.n(v, 0) > 0 ? pupilL : pupilR) += 1;
      if (c[0] > 3.0f * c[1] && c[0] < 0.5f) ++redCavity;
    }
    CHECK(sclera > 20);
    CHECK(pupilL >= 1);
    CHECK(pupilR >= 1);
    CHECK(redCavity > 20);
  }
}
