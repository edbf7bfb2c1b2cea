// gltf_quantize_test.cpp — KHR_mesh_quantization of sparse morph targets (core/gltf_quantize.h): targets within
// [-1, 1] read back within 1/65534 of a mesh unit through the reader, others stay exact, the file is smaller and
// deterministic, the extension is required, bad tolerances are refused.
#include <catch2/catch.hpp>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/gltf_quantize.h"
#include "core/rig_io.h"
#include "io_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using nlohmann::json;

namespace {
json glbJson(const std::vector<std::uint8_t>& glb) {
  std::uint32_t len = 0;
  std::memcpy(&len, glb.data() + 12, 4);
  return json::parse(std::string(glb.begin() + 20, glb.begin() + 20 + len));
}
}  // namespace

TEST_CASE("gltf_quantize: normalized SHORT morph targets read back within 1/65534 of a unit; others stay float",
          "[core]") {
  core::Rig rig = test::makeIoTestRig();  // deltas uniform in [-1, 1]
  rig.B.col(3) *= 1.5f;                   // a target beyond [-1, 1] mesh units: stays float
  rig.B(5, 3) = 1.25f;
  const std::vector<std::uint8_t> plain = core::gltfBytes(rig, true, {true});
  core::TargetQuantizationReport q;
  const std::vector<std::uint8_t> glb = core::quantizeMorphTargets(plain, 1e-4f, &q);
  CHECK(q.targets == rig.nTargets());
  CHECK(q.quantizedTargets == rig.nTargets() - 1);
  CHECK(q.maxError > 0.0);
  CHECK(q.maxError <= 0.5 / 32767.0 + 1e-9);
  CHECK(glb.size() < plain.size());
  CHECK(core::quantizeMorphTargets(plain, 1e-4f) == glb);  // deterministic
  const std::string dir = test::tmpDir("gltf_quantize");
  core::writeFileAtomic(dir + "/q.glb", glb);
  const core::Rig back = core::loadRig(dir + "/q.glb");
  REQUIRE(back.B.rows() == rig.B.rows());
  REQUIRE(back.B.cols() == rig.B.cols());
  const double err = (back.B.leftCols(3) - rig.B.leftCols(3)).cwiseAbs().maxCoeff();
  CHECK(err > 0.0);
  CHECK(err <= q.maxError + 1e-9);
  CHECK(back.B.col(3) == rig.B.col(3));  // float: exact
  CHECK(back.n == rig.n);                 // positions stay float
  CHECK(back.rules.controls == rig.rules.controls);
  CHECK(back.clips.size() == rig.clips.size());
  const json j = glbJson(glb);
  CHECK(j["extensionsRequired"] == json::array({"KHR_mesh_quantization"}));
  const auto& prim = j["meshes"][0]["primitives"][0];
  const auto& a0 = j["accessors"][prim["targets"][1]["POSITION"].get<std::size_t>()];
  CHECK(a0["componentType"] == 5122);  // SHORT
  CHECK(a0["normalized"] == true);
  CHECK(j["accessors"][prim["targets"][3]["POSITION"].get<std::size_t>()]["componentType"] == 5126);  // FLOAT
}

TEST_CASE("gltf_quantize: a tolerance under the 16-bit step keeps the file; bad tolerances are refused", "[core]") {
  const std::vector<std::uint8_t> plain = core::gltfBytes(test::makeIoTestRig(), true, {true});
  core::TargetQuantizationReport q;
  CHECK(core::quantizeMorphTargets(plain, 1e-7f, &q) == plain);
  CHECK(q.quantizedTargets == 0);
  CHECK(q.targets > 0);
  for (float bad : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()})
    REQUIRE_THROWS_WITH(core::quantizeMorphTargets(plain, bad), Catch::Contains("tolerance"));
  REQUIRE_THROWS_AS(core::quantizeMorphTargets({1, 2, 3, 4}, 1e-4f), FileError);
}
