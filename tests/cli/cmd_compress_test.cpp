// cmd_compress_test.cpp — `facepack compress` and `facepack verify` (app/facepack/cmd_compress.cpp, cmd_verify.cpp)
// on a small rig the test writes: a blob that verifies, the same bytes on a second run, and the errors for a
// missing rig, a bad option value and a blob made for another rig.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/rig_io.h"
#include "facepack_run.h"
#include "gltf_corpus.h"
#include "io_test_rig.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;
using test::arg;
using test::facepack;
using test::FacepackResult;

TEST_CASE("facepack compress: the blob verifies against its rig and is the same bytes every run", "[cli]") {
  const std::string dir = test::tmpDir("cli_compress");
  core::saveRig(test::makeIoTestRig(), dir + "/rig.glb");
  for (const char* banded : {"none", "all"}) {
    CAPTURE(banded);
    const std::string a = dir + "/a-" + banded + ".hss", b = dir + "/b-" + banded + ".hss";
    FacepackResult r = facepack("compress " + arg(dir + "/rig.glb") + " --banded " + banded + " -q -o " + arg(a), dir);
    INFO(r.err);
    REQUIRE(r.code == 0);
    REQUIRE_THAT(r.out, Contains("wrote      " + a));
    REQUIRE(facepack("compress " + arg(dir + "/rig.glb") + " --banded " + banded + " -q -o " + arg(b), dir).code == 0);
    REQUIRE(core::readFileBytes(a) == core::readFileBytes(b));
    r = facepack("verify " + arg(dir + "/rig.glb") + " " + arg(a) + " -q", dir);
    INFO(r.err);
    REQUIRE(r.code == 0);
    REQUIRE_THAT(r.out, Contains("relative error"));
  }
}

TEST_CASE("facepack compress / verify: bad input exits nonzero naming the file or the option and the value", "[cli]") {
  const std::string dir = test::tmpDir("cli_compress_bad");
  FacepackResult r = facepack("compress " + arg(dir + "/none.glb") + " -q -o " + arg(dir + "/x.hss"), dir);
  REQUIRE(r.code == 1);
  REQUIRE_THAT(r.err, Contains(dir + "/none.glb: cannot open"));
  core::saveRig(test::makeIoTestRig(), dir + "/rig.glb");
  r = facepack("compress " + arg(dir + "/rig.glb") + " --banded sometimes -q -o " + arg(dir + "/x.hss"), dir);
  REQUIRE(r.code != 0);
  REQUIRE_THAT(r.err, Contains("--banded") && Contains("sometimes") && Contains("transfer"));
  r = facepack("compress " + arg(dir + "/rig.glb") + " --tau 2 -q -o " + arg(dir + "/x.hss"), dir);
  REQUIRE(r.code != 0);
  REQUIRE_THAT(r.err, Contains("--tau") && Contains("2"));
  for (const char* bad : {"nan", "inf", "-inf"}) {  // CLI::Range alone lets NaN through
    r = facepack("compress " + arg(dir + "/rig.glb") + " --tau " + bad + " -q -o " + arg(dir + "/x.hss"), dir);
    REQUIRE(r.code != 0);
    REQUIRE_THAT(r.err, Contains("--tau") && Contains(std::string("expected a finite number, got \"") + bad + "\""));
  }
  {  // a mesh without morph targets: said in words, no blob
    test::GltfFile f;
    const int pos = f.positions(test::gridPositions());
    f.mesh("statue", nlohmann::json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", f.indices(test::gridIndices())}}}));
    f.node({{"mesh", 0}});
    f.scene({0});
    core::writeFileAtomic(dir + "/static.glb", f.glb());
    r = facepack("compress " + arg(dir + "/static.glb") + " -q -o " + arg(dir + "/x.hss"), dir);
    REQUIRE(r.code == 1);
    REQUIRE_THAT(r.err, Contains(dir + "/static.glb: the rig has no morph targets (blendshapes), so there is nothing "
                                       "to compress"));
  }
  REQUIRE_FALSE(std::filesystem::exists(dir + "/x.hss"));
  // A blob checked against another rig: both fingerprints are named.
  core::Rig other = test::makeIoTestRig();
  other.B(0, 0) += 1.0f;
  core::saveRig(other, dir + "/other.glb");
  REQUIRE(facepack("compress " + arg(dir + "/other.glb") + " -q -o " + arg(dir + "/other.hss"), dir).code == 0);
  r = facepack("verify " + arg(dir + "/rig.glb") + " " + arg(dir + "/other.hss") + " -q", dir);
  REQUIRE(r.code == 1);
  const std::string size = "V=" + std::to_string(other.nVertices()) + ", T=" + std::to_string(other.nTargets());
  REQUIRE_THAT(r.err, Contains(dir + "/other.hss: made for another rig: blob has " + size + ", hash=") &&
                          Contains("; rig has " + size + ", hash="));
}

TEST_CASE("facepack compress --rel-error / --max-error-mm: the blob meets the budget and verify says so", "[cli]") {
  const std::string dir = test::tmpDir("cli_compress_budget");
  core::saveRig(test::makeIoTestRig(), dir + "/rig.glb");
  const std::string rig = arg(dir + "/rig.glb");
  // relative error budget
  // --precision fp32: the version-2 blob (the default, auto, may choose fp16: version 3, tested below)
  FacepackResult r = facepack("compress " + rig + " --rel-error 5e-3 --precision fp32 --json -o " + arg(dir + "/rel.hss"), dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json c = nlohmann::json::parse(r.out);
  REQUIRE(c["budget"]["relative_error"].get<double>() <= 5e-3);
  REQUIRE(c["budget"]["trials"].size() >= 2);
  r = facepack("verify " + rig + " " + arg(dir + "/rel.hss") + " --json", dir);
  REQUIRE(r.code == 0);
  nlohmann::json v = nlohmann::json::parse(r.out);
  REQUIRE(v["version"] == 2);
  REQUIRE(v["relative_error"].get<double>() <= 5e-3);  // verify's own measurement
  REQUIRE(v["budget"]["met"].get<bool>());
  REQUIRE(v["budget"]["relative_error_limit"].get<double>() == Approx(5e-3));
  REQUIRE(v["budget"]["recorded_relative_error"].get<double>() == Approx(v["relative_error"].get<double>()).epsilon(1e-4));
  r = facepack("verify " + rig + " " + arg(dir + "/rel.hss") + " -q", dir);
  REQUIRE_THAT(r.out, Contains("error budget        relative error <= 0.005: MET"));
  // mm budget: the test rig's unit is unknown, so --mesh-unit is required
  r = facepack("compress " + rig + " --max-error-mm 0.5 -q -o " + arg(dir + "/mm.hss"), dir);
  REQUIRE(r.code != 0);
  REQUIRE_THAT(r.err, Contains("--max-error-mm") && Contains("--mesh-unit"));
  REQUIRE_FALSE(std::filesystem::exists(dir + "/mm.hss"));
  r = facepack("compress " + rig + " --max-error-mm 0.5 --mesh-unit cm -q -o " + arg(dir + "/mm.hss"), dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  v = nlohmann::json::parse(facepack("verify " + rig + " " + arg(dir + "/mm.hss") + " --json", dir).out);
  REQUIRE(v["budget"]["met"].get<bool>());
  REQUIRE(v["max_vertex_error"].get<double>() * 10.0 <= 0.5);  // cm → mm
  REQUIRE(v["budget"]["mm_per_mesh_unit"].get<double>() == 10.0);
  // no budget: version 1, none recorded
  REQUIRE(facepack("compress " + rig + " -q -o " + arg(dir + "/plain.hss"), dir).code == 0);
  v = nlohmann::json::parse(facepack("verify " + rig + " " + arg(dir + "/plain.hss") + " --json", dir).out);
  REQUIRE(v["version"] == 1);
  REQUIRE(v["budget"].is_null());
  REQUIRE(v["precision"] == "fp32");
}

TEST_CASE("facepack compress --precision: fp16 / bf16 blobs (version 3) meet the budget they record", "[cli]") {
  const std::string dir = test::tmpDir("cli_compress_precision");
  core::saveRig(test::makeIoTestRig(), dir + "/rig.glb");
  const std::string rig = arg(dir + "/rig.glb");
  // the default with a budget: the smaller of the fp16 and fp32 searches
  FacepackResult r = facepack("compress " + rig + " --rel-error 5e-3 --json -o " + arg(dir + "/auto.hss"), dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json c = nlohmann::json::parse(r.out);
  bool fp16Tried = false;
  for (const auto& t : c["budget"]["trials"]) fp16Tried = fp16Tried || t["precision"] == "fp16";
  REQUIRE(fp16Tried);
  nlohmann::json v = nlohmann::json::parse(facepack("verify " + rig + " " + arg(dir + "/auto.hss") + " --json", dir).out);
  REQUIRE(v["budget"]["met"].get<bool>());
  REQUIRE(v["relative_error"].get<double>() <= 5e-3);
  REQUIRE(v["precision"] == c["precision"]);
  REQUIRE(v["version"] == (c["precision"] == "fp32" ? 2 : 3));
  // explicit precisions without a budget
  for (const char* p : {"fp16", "bf16"}) {
    r = facepack("compress " + rig + " --precision " + p + " -q -o " + arg(dir + "/p.hss"), dir);
    INFO(r.err);
    REQUIRE(r.code == 0);
    v = nlohmann::json::parse(facepack("verify " + rig + " " + arg(dir + "/p.hss") + " --json", dir).out);
    REQUIRE(v["version"] == 3);
    REQUIRE(v["precision"] == p);
    REQUIRE(v["budget"].is_null());
    REQUIRE(v["relative_error"].get<double>() < 2e-2);
  }
  r = facepack("compress " + rig + " --precision fp8 -q -o " + arg(dir + "/x.hss"), dir);
  REQUIRE(r.code != 0);
  REQUIRE_THAT(r.err, Contains("--precision") && Contains("fp8"));
}

TEST_CASE("facepack compress --global-tau: the blob records it (version 4); verify and info report it", "[cli]") {
  const std::string dir = test::tmpDir("cli_compress_global_tau");
  core::saveRig(test::makeIoTestRig(), dir + "/rig.glb");
  const std::string rig = arg(dir + "/rig.glb"), blob = arg(dir + "/g.hss");
  FacepackResult r = facepack("compress " + rig + " --global-tau 1e-3 -q -o " + blob, dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  nlohmann::json v = nlohmann::json::parse(facepack("verify " + rig + " " + blob + " --json", dir).out);
  CHECK(v["version"] == 4);
  CHECK(v["global_tau"].get<double>() == Approx(1e-3));
  CHECK(v["tau"].get<double>() == Approx(1e-3));
  r = facepack("verify " + rig + " " + blob + " -q", dir);
  CHECK_THAT(r.out, Contains("version 4") && Contains("tau 1.0e-03, global tau 0.001"));
  v = nlohmann::json::parse(facepack("info " + blob + " --json", dir).out);
  CHECK(v["global_tau"].get<double>() == Approx(1e-3));
  CHECK_THAT(facepack("info " + blob, dir).out, Contains("global tau 0.001"));
  // without it: the older version and 0
  REQUIRE(facepack("compress " + rig + " -q -o " + arg(dir + "/p.hss"), dir).code == 0);
  v = nlohmann::json::parse(facepack("verify " + rig + " " + arg(dir + "/p.hss") + " --json", dir).out);
  CHECK(v["version"] == 1);
  CHECK(v["global_tau"].get<double>() == 0.0);
}
