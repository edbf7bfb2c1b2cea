// gltf_import_test.cpp — gltf_io.h on files as other tools write them (made by the test, tests/gltf_corpus.h) and
// on what FacePlay's writer makes of the rig features they bring: node transforms (TRS, matrix, a hierarchy) applied
// to the neutral and the deltas (no translation) and kept on export; a mesh whose primitives differ in target count
// refused naming them; several meshes with morph targets merged by target name; a skin with a skeletal clip, the
// rest pose and the base colour written and read back.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/gltf_io.h"
#include "core/rig_eval.h"
#include "core/dense_operator.h"
#include "gltf_corpus.h"
#include "io_test_rig.h"

using namespace fplay;
using Catch::Contains;
using nlohmann::json;

namespace {

/// One mesh of the grid with one morph target `delta` (18 floats), named `targets`.
int gridMesh(test::GltfFile& f, const std::string& name, const std::vector<float>& delta,
             const std::vector<std::string>& targets) {
  const int pos = f.positions(test::gridPositions());
  const int idx = f.indices(test::gridIndices());
  json prim = {{"attributes", {{"POSITION", pos}}}, {"indices", idx}};
  if (!delta.empty()) prim["targets"] = json::array({{{"POSITION", f.floats(delta, "VEC3")}}});
  return f.mesh(name, json::array({prim}), targets);
}

std::vector<float> rampDelta(float scale) {
  std::vector<float> d(18);
  for (size_t i = 0; i < d.size(); ++i) d[i] = scale * static_cast<float>(i % 7) - 0.5f;
  return d;
}

}  // namespace

TEST_CASE("gltf import: node transforms (parent TRS x child matrix) place the neutral; deltas get no translation",
          "[core]") {
  test::GltfFile f;
  const std::vector<float> delta = rampDelta(0.25f);
  gridMesh(f, "face", delta, {"blink"});
  // parent: translation (1, 2, 3), rotation 90° about +x; child: a matrix scaling by 2 (column-major)
  const float h = std::sqrt(0.5f);
  f.node({{"name", "root"}, {"translation", {1, 2, 3}}, {"rotation", {h, 0, 0, h}}, {"children", {1}}});
  f.node({{"name", "face"}, {"mesh", 0}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1}}});
  f.scene({0});
  const core::Rig rig = core::loadGltfFromMemory(f.glb(), true, "placed.glb");
  // R_x(90°): (x, y, z) → (x, -z, y)
  const auto place = [](float x, float y, float z, bool translate) {
    Eigen::Vector3f q(2 * x, -2 * z, 2 * y);
    if (translate) q += Eigen::Vector3f(1, 2, 3);
    return q;
  };
  const std::vector<float> p = test::gridPositions();
  for (int v = 0; v < 6; ++v) {
    CAPTURE(v);
    const Eigen::Vector3f en = place(p[3 * v], p[3 * v + 1], p[3 * v + 2], true);
    const Eigen::Vector3f ed = place(delta[3 * v], delta[3 * v + 1], delta[3 * v + 2], false);
    REQUIRE((rig.n.row(v).transpose() - en).norm() < 1e-5f);
    REQUIRE((Eigen::Vector3f(rig.B(3 * v, 0), rig.B(3 * v + 1, 0), rig.B(3 * v + 2, 0)) - ed).norm() < 1e-5f);
  }
  SECTION("a re-export keeps the node's transform and the same world geometry") {
    const std::vector<std::uint8_t> bytes = core::gltfBytes(rig, true);
    const core::Rig back = core::loadGltfFromMemory(bytes, true, "again.glb");
    REQUIRE((back.n - rig.n).cwiseAbs().maxCoeff() < 1e-5f);
    REQUIRE((back.B - rig.B).cwiseAbs().maxCoeff() < 1e-5f);
    REQUIRE((back.meshTransform - rig.meshTransform).cwiseAbs().maxCoeff() < 1e-5f);
    REQUIRE(!rig.meshTransform.isIdentity(1e-3f));
  }
}

TEST_CASE("gltf import: a mirroring node transform keeps the triangles facing out", "[core]") {
  test::GltfFile f;
  gridMesh(f, "face", {}, {});
  f.node({{"mesh", 0}, {"scale", {-1, 1, 1}}});
  f.scene({0});
  const core::Rig rig = core::loadGltfFromMemory(f.glb(), true, "mirror.glb");
  const std::vector<std::uint32_t> idx = test::gridIndices();
  for (int t = 0; t < 4; ++t) {
    REQUIRE(rig.triangles(t, 0) == static_cast<int>(idx[3 * t]));
    REQUIRE(rig.triangles(t, 1) == static_cast<int>(idx[3 * t + 2]));
    REQUIRE(rig.triangles(t, 2) == static_cast<int>(idx[3 * t + 1]));
  }
  REQUIRE(rig.n(1, 0) == -1.0f);
}

TEST_CASE("gltf import: primitives of one mesh with different target counts are refused naming them", "[core]") {
  test::GltfFile f;
  const int pos = f.positions(test::gridPositions());
  const int idx = f.indices(test::gridIndices());
  const int d = f.floats(rampDelta(0.1f), "VEC3");
  json p0 = {{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"targets", {{{"POSITION", d}}, {{"POSITION", d}}}}};
  json p1 = {{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"targets", {{{"POSITION", d}}}}};
  f.mesh("head", json::array({p0, p1}));
  f.node({{"mesh", 0}});
  f.scene({0});
  REQUIRE_THROWS_WITH(core::loadGltfFromMemory(f.glb(), true, "prims.glb"),
                      "prims.glb: mesh 0 (\"head\"): primitives have different morph target counts (primitive 0: 2, "
                      "primitive 1: 1); glTF requires the same count in every primitive of a mesh");
}

TEST_CASE("gltf import: head, teeth and eyes meshes become one rig, targets matched by name", "[core]") {
  test::GltfFile f;
  const std::vector<float> dh = rampDelta(0.1f), dt = rampDelta(0.2f), de = rampDelta(0.3f);
  // head: smile, blink; teeth: jawOpen, smile (shared with the head); eyes: blink
  const int pos = f.positions(test::gridPositions());
  const int idx = f.indices(test::gridIndices());
  const int ah = f.floats(dh, "VEC3"), ah2 = f.floats(dt, "VEC3"), at = f.floats(dt, "VEC3"), ae = f.floats(de, "VEC3");
  f.mesh("head", json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx},
                               {"targets", {{{"POSITION", ah}}, {{"POSITION", ah2}}}}}}),
         {"smile", "blink"});
  f.mesh("teeth", json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx},
                                {"targets", {{{"POSITION", at}}, {{"POSITION", ah}}}}}}),
         {"jawOpen", "smile"});
  f.mesh("eyes", json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx},
                               {"targets", {{{"POSITION", ae}}}}}}),
         {"blink"});
  f.node({{"mesh", 0}});
  f.node({{"mesh", 1}, {"translation", {0, 0, 1}}});
  f.node({{"mesh", 2}});
  f.scene({0, 1, 2});
  const core::Rig rig = core::loadGltfFromMemory(f.glb(), true, "face.glb");
  REQUIRE(rig.nVertices() == 18);
  REQUIRE(rig.nTriangles() == 12);
  REQUIRE(rig.targetNames == std::vector<std::string>{"smile", "blink", "jawOpen"});
  REQUIRE(rig.rules.controls == rig.targetNames);
  for (int v = 0; v < 6; ++v)
    for (int c = 0; c < 3; ++c) {
      const size_t i = static_cast<size_t>(3 * v + c);
      // head rows 0..5, teeth 6..11, eyes 12..17
      REQUIRE(rig.B(3 * v + c, 0) == dh[i]);
      REQUIRE(rig.B(3 * v + c, 1) == dt[i]);
      REQUIRE(rig.B(3 * v + c, 2) == 0.0f);
      REQUIRE(rig.B(3 * (6 + v) + c, 0) == dh[i]);
      REQUIRE(rig.B(3 * (6 + v) + c, 1) == 0.0f);
      REQUIRE(rig.B(3 * (6 + v) + c, 2) == dt[i]);
      REQUIRE(rig.B(3 * (12 + v) + c, 1) == de[i]);
      REQUIRE(rig.B(3 * (12 + v) + c, 0) == 0.0f);
    }
  REQUIRE(rig.n(6, 2) == 1.0f);  // the teeth node's translation
  REQUIRE(rig.triangles(4, 0) == 6 + static_cast<int>(test::gridIndices()[0]));
}

TEST_CASE("gltf import: a skin with a skeletal clip, the rest pose and the base colour round-trip", "[core]") {
  core::Rig rig = test::makeSkinnedTestRig();
  rig.restPose = Eigen::VectorXf::Zero(rig.nControls());
  rig.restPose(0) = 0.5f;
  core::Material skin;
  skin.name = "skin";
  skin.baseColor = Eigen::Vector4f(0.75f, 0.5f, 0.25f, 1.0f);
  rig.surface = core::Surface::single(skin, rig.nTriangles());
  for (const bool binary : {true, false}) {
    CAPTURE(binary);
    const core::Rig back = core::loadGltfFromMemory(core::gltfBytes(rig, binary), binary, "skinned");
    REQUIRE(back.skin.present());
    REQUIRE(back.skin.nJoints() == 2);
    REQUIRE(back.skin.nodes.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
      REQUIRE(back.skin.nodes[i].name == rig.skin.nodes[i].name);
      REQUIRE(back.skin.nodes[i].parent == rig.skin.nodes[i].parent);
    }
    for (int j = 0; j < 2; ++j) REQUIRE(back.skin.inverseBind[static_cast<size_t>(j)] == rig.skin.inverseBind[static_cast<size_t>(j)]);
    // per vertex and joint (the reader orders each vertex's influences strongest first)
    const auto perJoint = [](const core::Skin& s) {
      Eigen::MatrixXf W = Eigen::MatrixXf::Zero(s.vertexWeights.rows(), s.nJoints());
      for (Eigen::Index v = 0; v < W.rows(); ++v)
        for (int k = 0; k < 4; ++k) W(v, s.vertexJoints(v, k)) += s.vertexWeights(v, k);
      return W;
    };
    REQUIRE((perJoint(back.skin) - perJoint(rig.skin)).cwiseAbs().maxCoeff() < 1e-6f);
    REQUIRE(back.skeletalClips.size() == 1);
    REQUIRE(back.skeletalClips[0].name == "turn");
    REQUIRE(back.skeletalClips[0].tracks.size() == 2);
    REQUIRE(back.restPose.size() == rig.nControls());
    REQUIRE(back.restPose(0) == 0.5f);
    REQUIRE(back.surface.materials.size() == 1);
    REQUIRE(back.surface.materials[0].baseColor == skin.baseColor);
    // the same frame, skinned, from both
    const core::DenseOperator M(std::make_shared<const Eigen::MatrixXf>(rig.B)),
        Mb(std::make_shared<const Eigen::MatrixXf>(back.B));
    const core::SkinPose pose = core::sampleSkinPose(rig.skin, rig.skeletalClips[0], 0.4);
    const core::SkinPose poseB = core::sampleSkinPose(back.skin, back.skeletalClips[0], 0.4);
    const Eigen::VectorXf x = Eigen::VectorXf::Constant(rig.nControls(), 0.3f);
    REQUIRE((core::evaluateFrame(rig, M, x, &pose).positions - core::evaluateFrame(back, Mb, x, &poseB).positions)
                .cwiseAbs()
                .maxCoeff() < 1e-5f);
  }
}
