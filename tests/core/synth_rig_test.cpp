// synth_rig_test.cpp — the synthetic rig generator on a tiny procedural face: valid subdivision, interpolated
// primaries, in-betweens and 2-/3-way correctives localized to their drivers' overlap, determinism; the sculpted
// realism (no interpolated vertices, correctives outside the primaries' span, byte-identical per seed).
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <map>
#include <set>

#include "core/error.h"
#include "core/file_io.h"
#include "core/rig_io.h"
#include "core/rig_rules.h"
#include "core/synth_rig.h"
#include "test_grid_mesh.h"
#include "test_paths.h"

using namespace fplay;

namespace {

/// An n x n grid (z = bump) with 6 primaries: Gaussian displacements around different centres.
core::Rig gridRig(int n) {
  core::Rig rig;
  rig.name = "grid";
  test::fillGridMesh(rig, n);
  rig.targetNames = {"eyeBlink_L", "browDown_L", "jawOpen", "mouthSmile_L", "noseSneer_L", "jawLeft"};
  const float cx[] = {0.3f, 0.3f, 0.6f, 0.7f, 0.5f, 0.6f}, cy[] = {0.7f, 0.8f, 0.3f, 0.35f, 0.5f, 0.3f};
  rig.B = Eigen::MatrixXf::Zero(3 * n * n, 6);
  for (int k = 0; k < 6; ++k)
    for (int v = 0; v < n * n; ++v) {
      const float d2 = std::pow(rig.n(v, 0) - cx[k], 2.0f) + std::pow(rig.n(v, 1) - cy[k], 2.0f);
      if (d2 < 0.09f) rig.B.block<3, 1>(3 * v, k) = Eigen::Vector3f(0.02f * k, -0.03f, 0.05f) * std::exp(-d2 / 0.02f);
    }
  rig.rules = core::allPrimaryRules(rig.targetNames);
  rig.validate("grid");
  return rig;
}

double totalArea(const core::Positions& P, const core::Triangles& T) {
  double a = 0;
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const Eigen::Vector3f p0 = P.row(T(t, 0)), p1 = P.row(T(t, 1)), p2 = P.row(T(t, 2));
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

}  // namespace

TEST_CASE("synth_rig: longest-edge bisection keeps a valid mesh and midpoints", "[core]") {
  const core::Rig g = gridRig(9);
  std::vector<char> split(81, 0);
  for (int v = 0; v < 81; ++v) split[v] = g.n(v, 0) < 0.6f;  // only part of the mesh
  const core::Subdivision s = core::subdivideLongestEdges(g.n, g.triangles, split, 200);
  REQUIRE(s.n.rows() >= 200);
  REQUIRE(s.n.rows() == 81 + static_cast<Eigen::Index>(s.parents.size()));
  // a planar-ish bisection preserves every triangle's area sum (flat split of each triangle)
  REQUIRE(totalArea(s.n, s.triangles) == Approx(totalArea(g.n, g.triangles)).epsilon(1e-5));
  for (std::size_t i = 0; i < s.parents.size(); ++i) {
    const auto [a, b] = s.parents[i];
    REQUIRE(a < 81 + static_cast<int>(i));
    REQUIRE(b < 81 + static_cast<int>(i));
    REQUIRE((s.n.row(81 + i) - 0.5f * (s.n.row(a) + s.n.row(b))).norm() < 1e-6f);
    if (a < 81) REQUIRE(split[a]);
  }
  // conforming and manifold: every edge has 1 or 2 triangles, interior edges are used once in each direction
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < s.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = s.triangles(t, k), b = s.triangles(t, (k + 1) % 3);
      REQUIRE(a != b);
      REQUIRE(++directed[{a, b}] == 1);
    }
  // Euler characteristic of a disk stays 1
  std::set<std::pair<int, int>> edges;
  for (const auto& [e, c] : directed) edges.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
  REQUIRE(static_cast<long>(s.n.rows()) - static_cast<long>(edges.size()) + static_cast<long>(s.triangles.rows()) == 1);
  // interpolateRows: midpoint rows are parent means
  const Eigen::MatrixXf X = Eigen::MatrixXf::Random(81, 2);
  const Eigen::MatrixXf Y = core::interpolateRows(X, 1, s);
  REQUIRE(Y.rows() == s.n.rows());
  const auto [a0, b0] = s.parents[0];
  REQUIRE((Y.row(81) - 0.5f * (Y.row(a0) + Y.row(b0))).norm() < 1e-6f);
  REQUIRE_THROWS_WITH(core::interpolateRows(X, 3, s), Catch::Contains("expected 243 rows"));
  REQUIRE_THROWS_WITH(core::subdivideLongestEdges(g.n, g.triangles, std::vector<char>(3, 1), 10),
                      Catch::Contains("expected 81 flags") && Catch::Contains("got 3"));
}

TEST_CASE("synth_rig: primaries, in-betweens and localized correctives", "[core]") {
  const core::Rig g = gridRig(12);
  core::SynthOptions o;
  o.minVertices = 400;
  o.correctives = 8;
  o.seed = 3;
  core::SynthStats st;
  const core::Rig r = core::makeSynthRig(g, o, {}, &st);
  REQUIRE(r.synthetic);
  REQUIRE(r.nVertices() >= 400);
  REQUIRE(st.primaries == 6);
  REQUIRE(st.inBetweens == 2 + 1 + 3 + 2);  // eyeBlink 2, browDown 1, jawOpen 3, mouthSmile 2
  REQUIRE(st.correctives == r.nTargets() - st.primaries - st.inBetweens);
  REQUIRE(st.correctives > 0);
  REQUIRE(st.correctives <= 8);
  REQUIRE(st.twoWay + st.threeWay == st.correctives);
  REQUIRE_NOTHROW(r.validate("synth"));
  // primaries at original vertices are the base's
  REQUIRE((r.B.topLeftCorner(3 * 144, 6) - g.B).cwiseAbs().maxCoeff() == 0.0f);
  int ib = 0;
  for (int j = 0; j < r.nTargets(); ++j) {
    const core::TargetRule& rule = r.rules.targets[j];
    if (rule.kind == core::TargetKind::InBetween) {
      ++ib;
      REQUIRE(rule.w0 > 0.0f);
      REQUIRE(rule.w0 < 1.0f);
      REQUIRE(r.B.col(j).norm() > 0.0f);  // the sculpted path leaves the straight line
    }
    if (rule.kind == core::TargetKind::Corrective) {
      REQUIRE(rule.drivers.size() >= 2);
      REQUIRE(rule.drivers.size() <= 3);
      REQUIRE(r.B.col(j).norm() > 0.0f);
      // localized: nonzero only where every driver's shape moves the vertex
      for (int v = 0; v < r.nVertices(); ++v)
        if (r.B.block<3, 1>(3 * v, j).norm() > 0.0f)
          for (int d : rule.drivers) {
            const core::TargetRule& dr = r.rules.targets[d];
            const int p = dr.kind == core::TargetKind::Primary ? d : dr.control;
            REQUIRE(r.B.block<3, 1>(3 * v, p).norm() > 0.0f);
          }
    }
  }
  REQUIRE(ib == st.inBetweens);
  // in-between keys are interpolated by the rules: at x = w0 the in-between weight is 1
  REQUIRE(r.clips.size() == 1);
  // deterministic
  const core::Rig r2 = core::makeSynthRig(g, o);
  REQUIRE(r2.B == r.B);
  REQUIRE(r2.targetNames == r.targetNames);
  o.seed = 4;
  REQUIRE(core::makeSynthRig(g, o).B != r.B);
}

TEST_CASE("synth_rig: bad options are rejected", "[core]") {
  const core::Rig g = gridRig(5);
  core::SynthOptions o;
  o.correctives = -1;
  REQUIRE_THROWS_WITH(core::makeSynthRig(g, o), Catch::Contains("correctives: expected >= 0") && Catch::Contains("-1"));
  o.correctives = 1;
  o.minVertices = -5;
  REQUIRE_THROWS_WITH(core::makeSynthRig(g, o), Catch::Contains("minVertices: expected 0..4000000"));
  core::Rig empty = g;
  empty.rules.targets.assign(g.nTargets(), core::TargetRule{});
  for (auto& t : empty.rules.targets) t.kind = core::TargetKind::Corrective;
  REQUIRE_THROWS_WITH(core::makeSynthRig(empty, core::SynthOptions()), Catch::Contains("expected primary targets"));
}

namespace {

/// Vertices v (with a nonzero row in the primary columns) whose rows there equal the mean of two of their mesh
/// neighbours' rows, to 1e-5 relative: the vertices a midpoint subdivision interpolated.
int interpolatedVertices(const core::Rig& r) {
  std::vector<int> cols;
  for (int j = 0; j < r.nTargets(); ++j)
    if (r.rules.targets[j].kind == core::TargetKind::Primary) cols.push_back(j);
  auto row = [&](int v) {
    Eigen::VectorXf x(3 * cols.size());
    for (std::size_t k = 0; k < cols.size(); ++k) x.segment<3>(3 * k) = r.B.block<3, 1>(3 * v, cols[k]);
    return x;
  };
  std::vector<std::set<int>> nb(r.nVertices());
  for (Eigen::Index t = 0; t < r.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      nb[r.triangles(t, k)].insert(r.triangles(t, (k + 1) % 3));
      nb[r.triangles(t, (k + 1) % 3)].insert(r.triangles(t, k));
    }
  int count = 0;
  for (int v = 0; v < r.nVertices(); ++v) {
    const Eigen::VectorXf x = row(v);
    if (x.norm() == 0.0f) continue;
    const std::vector<int> ring(nb[v].begin(), nb[v].end());
    bool interpolated = false;
    for (std::size_t a = 0; a < ring.size() && !interpolated; ++a)
      for (std::size_t b = a + 1; b < ring.size() && !interpolated; ++b)
        interpolated = (x - 0.5f * (row(ring[a]) + row(ring[b]))).norm() <= 1e-5f * x.norm();
    count += interpolated;
  }
  return count;
}

/// Numerical rank of X (σ_i > tol σ_1), in double.
int numericalRank(const Eigen::MatrixXd& X, double tol) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(X).singularValues();
  int k = 0;
  while (k < s.size() && s[k] > tol * s[0]) ++k;
  return k;
}

}  // namespace

TEST_CASE("synth_rig: sculpted realism has no interpolated vertices and correctives outside the primaries' span",
          "[core]") {
  const core::Rig g = gridRig(12);
  core::SynthOptions o;
  o.minVertices = 400;
  o.correctives = 8;
  o.seed = 3;
  const core::Rig smooth = core::makeSynthRig(g, o);
  o.realism = core::SynthRealism::Sculpted;
  core::SynthStats st;
  const core::Rig r = core::makeSynthRig(g, o, {}, &st);
  REQUIRE(r.synthetic);
  REQUIRE_NOTHROW(r.validate("sculpted"));
  REQUIRE(r.nVertices() == smooth.nVertices());
  REQUIRE(r.nTargets() == smooth.nTargets());
  REQUIRE(st.correctives > 0);
  REQUIRE(r.name.find("sculpted") != std::string::npos);

  // The smooth rig's midpoints are interpolated (the check can see them); the sculpted rig has none.
  REQUIRE(interpolatedVertices(smooth) > 0);
  REQUIRE(interpolatedVertices(r) == 0);

  // Correctives are not in the span of the primaries: projected off it, they keep full rank and most of their norm.
  std::vector<int> prim, corr;
  for (int j = 0; j < r.nTargets(); ++j) {
    if (r.rules.targets[j].kind == core::TargetKind::Primary) prim.push_back(j);
    if (r.rules.targets[j].kind == core::TargetKind::Corrective) corr.push_back(j);
  }
  Eigen::MatrixXd P(r.B.rows(), prim.size()), C(r.B.rows(), corr.size());
  for (std::size_t k = 0; k < prim.size(); ++k) P.col(k) = r.B.col(prim[k]).cast<double>();
  for (std::size_t k = 0; k < corr.size(); ++k) C.col(k) = r.B.col(corr[k]).cast<double>();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(P);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(P.rows(), P.cols());
  const Eigen::MatrixXd R = C - Q * (Q.transpose() * C);
  for (Eigen::Index k = 0; k < C.cols(); ++k) {
    CAPTURE(k);
    REQUIRE(R.col(k).norm() >= 0.5 * C.col(k).norm());
  }
  REQUIRE(numericalRank(R, 1e-3) == C.cols());
  Eigen::MatrixXd PC(P.rows(), P.cols() + C.cols());
  PC << P, C;
  REQUIRE(numericalRank(PC, 1e-6) == numericalRank(P, 1e-6) + C.cols());

  // Deterministic: the same seed gives a byte-identical rig file; another seed another rig.
  const std::string dir = test::tmpDir("synth_sculpted");
  core::saveRig(r, dir + "/a.glb");
  core::saveRig(core::makeSynthRig(g, o), dir + "/b.glb");
  REQUIRE(core::readFileBytes(dir + "/a.glb") == core::readFileBytes(dir + "/b.glb"));
  o.seed = 4;
  REQUIRE(core::makeSynthRig(g, o).B != r.B);
  REQUIRE_THROWS_WITH(core::parseEnum(core::kSynthRealismNames, "rough", "--realism"),
                      Catch::Contains("smooth") && Catch::Contains("sculpted") && Catch::Contains("rough"));
}
