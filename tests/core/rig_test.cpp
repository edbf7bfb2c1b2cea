// rig_test.cpp — Rig lookups, Rig::validate's error paths, allPrimaryRules and blockDensity (rig.h).
#include <catch2/catch.hpp>
#include <limits>

#include "core/error.h"
#include "core/rig.h"

using namespace fplay;

namespace {
/// A valid 4-vertex rig: two primaries, a corrective, a jaw, a clip.
core::Rig tinyRig() {
  core::Rig r;
  r.name = "tiny";
  r.n.resize(4, 3);
  r.n << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  r.triangles.resize(2, 3);
  r.triangles << 0, 1, 2, 0, 2, 3;
  r.uv = core::TexCoords::Zero(4, 2);
  r.targetNames = {"jawOpen", "smile", "jawOpen_smile"};
  r.B = Eigen::MatrixXf::Zero(12, 3);
  r.B(0, 0) = 1.0f;
  r.B(4, 1) = 0.5f;
  r.B(11, 2) = 0.25f;
  r.rules = core::allPrimaryRules({"jawOpen", "smile"});
  core::TargetRule c;
  c.kind = core::TargetKind::Corrective;
  c.drivers = {0, 1};
  r.rules.targets.push_back(c);
  r.jaw.present = true;
  r.jaw.openControl = 0;
  r.jaw.openAngle = 0.3f;
  r.jaw.skinWeights = Eigen::VectorXf::Constant(4, 0.5f);
  core::Clip clip;
  clip.name = "anim";
  clip.channels = {"smile"};
  clip.times = {0.0, 1.0};
  clip.values = Eigen::MatrixXf::Zero(2, 1);
  r.clips.push_back(clip);
  return r;
}
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}  // namespace

TEST_CASE("rig: lookups and allPrimaryRules", "[core]") {
  const core::Rig r = tinyRig();
  CHECK(r.targetIndex("smile") == 1);
  CHECK(r.targetIndex("jawOpen_smile") == 2);
  CHECK(r.targetIndex("nope") == -1);
  CHECK(r.controlIndex("jawOpen") == 0);
  CHECK(r.controlIndex("jawOpen_smile") == -1);
  const core::RigRules p = core::allPrimaryRules({"a", "b", "c"});
  REQUIRE(p.nTargets() == 3);
  CHECK(p.controls == std::vector<std::string>{"a", "b", "c"});
  for (int j = 0; j < 3; ++j) {
    CHECK(p.targets[j].kind == core::TargetKind::Primary);
    CHECK(p.targets[j].control == j);
  }
  REQUIRE_NOTHROW(r.validate("tiny.glb"));
}

TEST_CASE("rig: validate names the file, the element and the value", "[core]") {
  auto fails = [](const core::Rig& r) { return [r] { r.validate("rig.glb"); }; };
  core::Rig r = tinyRig();
  r.n.resize(0, 3);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("rig.glb: neutral: expected >= 1 vertex"));
  r = tinyRig();
  r.n(2, 1) = kNaN;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("neutral") && Catch::Contains("NaN at vertex 2 component 1"));
  r = tinyRig();
  r.triangles(1, 2) = 4;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("triangle 1") && Catch::Contains("expected 0..3, got 4"));
  r = tinyRig();
  r.triangles(0, 0) = -1;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("triangle 0") && Catch::Contains("got -1"));
  r = tinyRig();
  r.uv = core::TexCoords::Zero(3, 2);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("uv: expected 0 or 4 rows") && Catch::Contains("got 3"));
  r = tinyRig();
  r.uv(3, 0) = std::numeric_limits<float>::infinity();
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("uv") && Catch::Contains("inf at vertex 3"));
  r = tinyRig();
  r.B = Eigen::MatrixXf::Zero(9, 3);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("B: expected 3V = 12 rows, got 9"));
  r = tinyRig();
  r.B(7, 1) = kNaN;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("target 1 'smile'") && Catch::Contains("NaN at vertex 2 y"));
  r = tinyRig();
  r.targetNames.pop_back();
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("targetNames: expected 3 names") && Catch::Contains("got 2"));
  r = tinyRig();
  r.targetNames[2] = "smile";
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("target 2") && Catch::Contains("duplicate 'smile'"));
  r = tinyRig();
  r.targetNames[0] = "";
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("target 0: expected a name"));
  r = tinyRig();
  r.rules.targets.pop_back();
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("rules: expected 3 target rules") && Catch::Contains("got 2"));
  r = tinyRig();
  r.rules.targets[2].drivers = {0};
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("rig.glb") && Catch::Contains(">= 2 drivers"));  // validateRules runs
  r = tinyRig();
  r.jaw.skinWeights = Eigen::VectorXf::Zero(3);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("jaw skin weights: expected 4 values, got 3"));
  r = tinyRig();
  r.jaw.skinWeights[1] = 1.5f;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("skin weight of vertex 1") && Catch::Contains("got 1.5"));
  r = tinyRig();
  r.jaw.skinWeights[3] = kNaN;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("vertex 3") && Catch::Contains("NaN"));
  r = tinyRig();
  r.jaw.pivot.y() = kNaN;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("jaw pivot: expected finite"));
  r = tinyRig();
  r.jaw.sideAxis = Eigen::Vector3f(0, 2, 0);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("jaw sideAxis: expected a unit vector, got length 2"));
  r = tinyRig();
  r.jaw.openAngle = kNaN;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("jaw openAngle: expected a finite value"));
  r = tinyRig();
  r.jaw.rightControl = 2;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("jaw rightControl") && Catch::Contains("0..1, got 2"));
  r = tinyRig();
  r.jaw.present = false;
  r.jaw.skinWeights.resize(0);  // an absent jaw is not checked
  REQUIRE_NOTHROW(r.validate("rig.glb"));
  r = tinyRig();
  r.identity.names = {"id0"};
  r.identity.I = Eigen::MatrixXf::Zero(12, 2);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("identity basis: expected 1 columns") && Catch::Contains("got 2"));
  r.identity.I = Eigen::MatrixXf::Zero(6, 1);
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("identity basis: expected 3V = 12 rows, got 6"));
  r.identity.I = Eigen::MatrixXf::Zero(12, 1);
  r.identity.I(5, 0) = kNaN;
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("identity mode 0 'id0'") && Catch::Contains("vertex 1 z"));
  r = tinyRig();
  r.clips[0].channels = {"frown"};
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("clip 0 'anim': channel 0") && Catch::Contains("got 'frown'"));
  r = tinyRig();
  r.clips[0].times = {1.0, 0.5};
  REQUIRE_THROWS_WITH(fails(r)(), Catch::Contains("rig.glb: clip 0 'anim': key 1") && Catch::Contains("strictly increasing"));
}

TEST_CASE("rig: blockDensity counts (vertex, target) blocks with a non-zero delta", "[core]") {
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(6, 4);  // V = 2, T = 4: 8 blocks
  B(0, 0) = 1.0f;                                   // vertex 0, target 0
  B(5, 0) = -2.0f;                                  // vertex 1, target 0
  B(4, 3) = 1e-3f;                                  // vertex 1, target 3
  B(1, 2) = 1e-8f;                                  // below eps
  CHECK(core::blockDensity(B) == Approx(3.0 / 8.0));
  CHECK(core::blockDensity(B, 1e-2f) == Approx(2.0 / 8.0));
  CHECK(core::blockDensity(Eigen::MatrixXf::Zero(6, 0)) == 0.0);
  REQUIRE_THROWS_WITH(core::blockDensity(Eigen::MatrixXf::Zero(5, 2)), Catch::Contains("multiple of 3 rows") && Catch::Contains("got 5"));
}
