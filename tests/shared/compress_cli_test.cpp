// compress_cli_test.cpp — facepack compress / verify / table end to end on a small synthetic rig (a reduced
// `synth` of a procedural face, written with saveRig): verify --json parses and is within the tolerance,
// compressing twice gives identical bytes, a corrupted blob makes verify fail naming the problem.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include "core/file_io.h"
#include "core/rig_io.h"
#include "core/hss_blob.h"
#include "core/synth_rig.h"
#include "test_grid_mesh.h"
#include "test_paths.h"

using namespace fplay;

namespace {

core::Rig proceduralFace(int n) {
  core::Rig rig;
  rig.name = "cli-face";
  test::fillGridMesh(rig, n);
  rig.targetNames = {"eyeBlink_L", "eyeBlink_R", "browDown_L", "jawOpen", "mouthSmile_L", "mouthSmile_R",
                     "noseSneer_L", "cheekPuff_L", "mouthFunnel", "browInnerUp_R"};
  const int T = static_cast<int>(rig.targetNames.size());
  rig.B = Eigen::MatrixXf::Zero(3 * n * n, T);
  for (int k = 0; k < T; ++k) {
    const float cx = 0.2f + 0.6f * std::fmod(0.37f * k, 1.0f), cy = 0.2f + 0.6f * std::fmod(0.61f * k + 0.1f, 1.0f);
    for (int v = 0; v < n * n; ++v) {
      const float d2 = std::pow(rig.n(v, 0) - cx, 2.0f) + std::pow(rig.n(v, 1) - cy, 2.0f);
      if (d2 < 0.12f) rig.B.block<3, 1>(3 * v, k) = Eigen::Vector3f(0.01f * k, -0.03f, 0.05f) * std::exp(-d2 / 0.03f);
    }
  }
  rig.rules = core::allPrimaryRules(rig.targetNames);
  return rig;
}

int run(const std::string& args, const std::string& out) {
  const std::string cmd = std::string(FPLAY_FACEPACK_EXE) + " " + args + " > " + out + " 2> " + out + ".err";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("compress_cli: compress, verify --json, determinism, corruption", "[shared]") {
  const std::string dir = test::tmpDir("compress_cli");
  core::SynthOptions so;
  so.minVertices = 2500;
  so.correctives = 40;
  const core::Rig rig = core::makeSynthRig(proceduralFace(40), so);
  const std::string glb = dir + "/small.glb";
  core::saveRig(rig, glb);

  REQUIRE(run("compress " + glb + " -t 1e-3 --banded all -q -o " + dir + "/a.hss", dir + "/c1.txt") == 0);
  REQUIRE(run("compress " + glb + " -t 1e-3 --banded all -q --json -o " + dir + "/b.hss", dir + "/c2.txt") == 0);
  REQUIRE(core::readFileBytes(dir + "/a.hss") == core::readFileBytes(dir + "/b.hss"));
  // --weight-exponent reaches the reordering and is recorded in the blob header.
  REQUIRE(run("compress " + glb + " -t 1e-3 -q --weight-exponent 0.5 -o " + dir + "/e.hss", dir + "/ce.txt") == 0);
  REQUIRE(core::loadHssBlob(dir + "/a.hss").options.reorder.weightExponent == 1.0f);
  REQUIRE(core::loadHssBlob(dir + "/e.hss").options.reorder.weightExponent == 0.5f);
  REQUIRE(run("compress " + glb + " -q --weight-exponent 0 -o " + dir + "/z.hss", dir + "/cz.txt") != 0);
  const nlohmann::json c = nlohmann::json::parse(slurp(dir + "/c2.txt"));
  REQUIRE(c["synthetic"].get<bool>());
  REQUIRE(c["timing"].contains("reorder_seconds"));
  REQUIRE(c["blob_bytes"].get<double>() > 0);

  REQUIRE(run("verify " + glb + " " + dir + "/a.hss --json", dir + "/v.txt") == 0);
  const nlohmann::json v = nlohmann::json::parse(slurp(dir + "/v.txt"));
  for (const char* k : {"relative_error", "max_vertex_error", "p99_vertex_error", "dense_bytes", "blob_bytes"})
    REQUIRE(v.contains(k));
  CAPTURE(v.dump());
  REQUIRE(v["relative_error"].get<double>() < 1e-2);  // τ = 1e-3 per block, a few levels
  REQUIRE(v["relative_error"].get<double>() >= 0.0);
  REQUIRE(v["max_vertex_error"].get<double>() >= v["p99_vertex_error"].get<double>());
  REQUIRE(v["dense_bytes"].get<double>() == Approx(4.0 * rig.B.size()));
  REQUIRE(v["synthetic"].get<bool>());

  // corrupt one byte in the middle of the blob
  std::vector<std::uint8_t> bytes = core::readFileBytes(dir + "/a.hss");
  bytes[bytes.size() / 2] ^= 0x5a;
  core::writeFileAtomic(dir + "/bad.hss", bytes);
  REQUIRE(run("verify " + glb + " " + dir + "/bad.hss --json", dir + "/bad.txt") != 0);
  const std::string err = slurp(dir + "/bad.txt.err");
  CAPTURE(err);
  REQUIRE(err.find("bad.hss") != std::string::npos);
  // a truncated blob, and a blob for another rig
  bytes.resize(bytes.size() / 3);
  core::writeFileAtomic(dir + "/short.hss", bytes);
  REQUIRE(run("verify " + glb + " " + dir + "/short.hss", dir + "/short.txt") != 0);
  REQUIRE(slurp(dir + "/short.txt.err").find("short.hss") != std::string::npos);
}

TEST_CASE("compress_cli: table --json lists every representation", "[shared]") {
  const std::string dir = test::tmpDir("table_cli");
  core::SynthOptions so;
  so.minVertices = 1200;
  so.correctives = 12;
  const core::Rig rig = core::makeSynthRig(proceduralFace(30), so);
  const std::string glb = dir + "/t.glb";
  core::saveRig(rig, glb);
  REQUIRE(run("compress " + glb + " -q --banded none -o " + dir + "/t.hss", dir + "/c.txt") == 0);
  REQUIRE(run("table " + glb + " --hss " + dir + "/t.hss --runs 3 --json", dir + "/t.txt") == 0);
  const nlohmann::json t = nlohmann::json::parse(slurp(dir + "/t.txt"));
  REQUIRE(t["synthetic"].get<bool>());
  std::set<std::string> names;
  for (const auto& r : t["representations"]) {
    names.insert(r["name"].get<std::string>());
    REQUIRE(r["storage_bytes"].get<double>() > 0);
    REQUIRE(r["matvec_ms"].get<double>() >= 0);
  }
  for (const char* n : {"dense", "csr", "vblock", "vblock-fp16", "pca", "local-pca", "active-dense", "hss"})
    REQUIRE(names.count(n) == 1);
  double hssError = 0;
  std::set<std::string> tuned;
  for (const auto& r : t["representations"])
    if (r["name"] == "hss") hssError = r["relative_error"].get<double>();
  REQUIRE(hssError > 0);
  for (const auto& r : t["representations"]) {
    const std::string n = r["name"];
    CAPTURE(n);
    if (r.contains("tuned_to")) {  // the lossy baselines at the HSS row's error (issue 14)
      tuned.insert(n);
      REQUIRE(r["tuned_to"] == "hss");
      REQUIRE(r["target_error"].get<double>() == Approx(hssError).epsilon(1e-9));
      if (r["target_met"].get<bool>()) REQUIRE(r["relative_error"].get<double>() == Approx(hssError).epsilon(0.02));
      continue;
    }
    if (n == "dense" || n == "csr" || n == "vblock" || n == "active-dense") REQUIRE(r["relative_error"].get<double>() < 1e-6);
    if (n == "pca" || n == "local-pca") REQUIRE(r["relative_error"].get<double>() <= 1.001e-2);
  }
  REQUIRE(tuned == std::set<std::string>{"vblock", "vblock-fp16", "pca", "local-pca"});
  REQUIRE(run("table " + glb + " --only nosuch", dir + "/bad.txt") != 0);
  REQUIRE(slurp(dir + "/bad.txt.err").find("expected one of dense, csr") != std::string::npos);
  REQUIRE(run("compress " + glb + " -o " + dir + "/x.hss --banded sideways", dir + "/bad2.txt") != 0);
}

TEST_CASE("compress_cli: a 2000-target sculpted synth rig compresses and verifies (small-scale 100000 x 2000)",
          "[shared]") {
  // The path of issue 14 item 7 at 2,000 targets but only ~1,200 vertices: facepack synth --realism sculpted from
  // a 64-primary base, then compress (dense bases: the banded build and its error sweep cost several times more
  // here) and verify. T = 2,000 is also the default --max-targets of the readers.
  const std::string dir = test::tmpDir("compress_cli_2000");
  core::Rig base;
  base.name = "cli-face-64";
  const int n = 26;
  test::fillGridMesh(base, n);
  const int P = 64;
  base.B = Eigen::MatrixXf::Zero(3 * n * n, P);
  for (int k = 0; k < P; ++k) {
    base.targetNames.push_back("shape" + std::to_string(k));
    const float cx = 0.2f + 0.6f * std::fmod(0.37f * k, 1.0f), cy = 0.2f + 0.6f * std::fmod(0.61f * k + 0.1f, 1.0f);
    for (int v = 0; v < n * n; ++v) {
      const float d2 = std::pow(base.n(v, 0) - cx, 2.0f) + std::pow(base.n(v, 1) - cy, 2.0f);
      if (d2 < 0.12f)
        base.B.block<3, 1>(3 * v, k) = Eigen::Vector3f(0.01f * (k % 7), -0.03f, 0.05f) * std::exp(-d2 / 0.03f);
    }
  }
  base.rules = core::allPrimaryRules(base.targetNames);
  core::saveRig(base, dir + "/base.glb");
  const std::string glb = dir + "/big.glb";
  REQUIRE(run("synth " + dir + "/base.glb --vertices 1200 --correctives " + std::to_string(2000 - P) +
                  " --realism sculpted --no-checks -q --json -o " + glb,
              dir + "/s.txt") == 0);
  const nlohmann::json s = nlohmann::json::parse(slurp(dir + "/s.txt"));
  CAPTURE(s.dump());
  REQUIRE(s["realism"] == "sculpted");
  REQUIRE(s["vertices"].get<int>() >= 1200);
  REQUIRE(s["targets"]["total"].get<int>() == 2000);

  REQUIRE(run("compress " + glb + " -t 1e-3 --banded none -q --json -o " + dir + "/big.hss", dir + "/c.txt") == 0);
  const nlohmann::json c = nlohmann::json::parse(slurp(dir + "/c.txt"));
  REQUIRE(c["cols"].get<int>() == 2000);
  REQUIRE(c["storage_bytes"].get<double>() < c["dense_bytes"].get<double>());
  REQUIRE(run("verify " + glb + " " + dir + "/big.hss --json", dir + "/v.txt") == 0);
  const nlohmann::json v = nlohmann::json::parse(slurp(dir + "/v.txt"));
  CAPTURE(v.dump());
  REQUIRE(v["relative_error"].get<double>() >= 0.0);
  REQUIRE(v["relative_error"].get<double>() < 2e-2);
  REQUIRE(v["dense_bytes"].get<double>() == Approx(4.0 * 3.0 * s["vertices"].get<double>() * 2000.0));
}
