// gltf_validator_test.cpp — every kind of file FacePlay writes passes the Khronos glTF-Validator with 0 errors and
// 0 warnings: the demo rig, the io test rig (.glb and .gltf: every schema feature), a rig without jaw, identity, UVs
// or clips, a skinned rig with a skeletal clip, a rig with a rest pose, a material and a node transform, a rig with
// three materials and an embedded texture (one primitive per material over shared accessors), and what
// `facepack import` writes. Needs node and the npm package gltf-validator (scripts/install-deps.sh); exits 77
// (Skipped) saying so when they are absent.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>

#include "core/demo_rig.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/gltf_quantize.h"
#include "core/rig_io.h"
#include "facepack_run.h"
#include "gltf_corpus.h"
#include "gltf_validator.h"
#include "io_test_rig.h"
#include "material_test_rig.h"
#include "test_paths.h"

using namespace fplay;

namespace {

void requireValidator() {
  if (test::validatorAvailable()) return;
  std::fprintf(stderr,
               "gltf_validator_test: SKIPPED: node or the npm package gltf-validator is not installed "
               "(scripts/install-deps.sh installs it)\n");
  std::exit(77);
}

void requireClean(const core::Rig& rig, const std::string& dir, const std::string& name) {
  for (const char* ext : {".glb", ".gltf"}) {
    const std::string path = dir + "/" + name + ext;
    core::saveRig(rig, path);
    const test::ValidatorReport r = test::validateGltf(path, dir);
    INFO(path << "\n" << r.text);
    REQUIRE(r.ran);
    CHECK(r.errors == 0);
    CHECK(r.warnings == 0);
  }
}

}  // namespace

TEST_CASE("glTF-Validator: the demo rig and the io test rig have no errors and no warnings", "[cli]") {
  requireValidator();
  const std::string dir = test::tmpDir("validator_rigs");
  requireClean(core::makeDemoRig({0}), dir, "demo");
  requireClean(test::makeIoTestRig(), dir, "io");
  core::Rig plain = test::makeIoTestRig();
  plain.jaw = core::JawRig();
  plain.identity = core::IdentityBasis();
  plain.uv.resize(0, 2);
  plain.clips.clear();
  requireClean(plain, dir, "plain");
}

TEST_CASE("glTF-Validator: skin, skeletal clip, rest pose, material and node transform are written cleanly", "[cli]") {
  requireValidator();
  const std::string dir = test::tmpDir("validator_features");
  requireClean(test::makeSkinnedTestRig(), dir, "skinned");
  core::Rig r = test::makeIoTestRig();
  r.restPose = Eigen::VectorXf::Constant(r.nControls(), 0.25f);
  core::Material skin;
  skin.name = "skin";
  skin.baseColor = Eigen::Vector4f(0.8f, 0.6f, 0.5f, 1.0f);
  r.surface = core::Surface::single(skin, r.nTriangles());
  r.meshTransform = test::rotationX(0.5f);
  requireClean(r, dir, "features");
}

TEST_CASE("glTF-Validator: three materials, a texture and its image in the buffer are written cleanly", "[cli]") {
  requireValidator();
  const std::string dir = test::tmpDir("validator_materials");
  requireClean(test::makeMaterialTestRig(), dir, "materials");
  // and once more after a read-back (import → export)
  requireClean(core::loadGltfFromMemory(core::gltfBytes(test::makeMaterialTestRig(), true), true, "materials.glb"),
               dir, "materials-again");
}

TEST_CASE("glTF-Validator: quantized morph targets (KHR_mesh_quantization) are written cleanly", "[cli]") {
  requireValidator();
  const std::string dir = test::tmpDir("validator_quantized");
  for (const auto& [name, rig] : {std::pair<const char*, core::Rig>{"io", test::makeIoTestRig()},
                                  {"demo", core::makeDemoRig({0})}}) {
    const std::string path = dir + "/" + name + "-quantized.glb";
    core::TargetQuantizationReport q;
    core::writeFileAtomic(path, core::quantizeMorphTargets(core::gltfBytes(rig, true, {true}), 1e-4f, &q));
    REQUIRE(q.quantizedTargets > 0);
    const test::ValidatorReport r = test::validateGltf(path, dir);
    INFO(path << "\n" << r.text);
    REQUIRE(r.ran);
    CHECK(r.errors == 0);
    CHECK(r.warnings == 0);
  }
}

TEST_CASE("glTF-Validator: facepack import output has no errors and no warnings", "[cli]") {
  requireValidator();
  const std::string dir = test::tmpDir("validator_import");
  core::saveRig(test::makeIoTestRig(), dir + "/in.gltf");
  const test::FacepackResult fr = test::facepack("import " + test::arg(dir + "/in.gltf") + " -o " +
                                                     test::arg(dir + "/out.glb") + " -q",
                                                 dir);
  INFO(fr.err);
  REQUIRE(fr.code == 0);
  const test::ValidatorReport r = test::validateGltf(dir + "/out.glb", dir);
  INFO(r.text);
  REQUIRE(r.ran);
  CHECK(r.errors == 0);
  CHECK(r.warnings == 0);
}
