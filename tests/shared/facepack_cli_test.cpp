// facepack_cli_test.cpp — end-to-end test of `facepack import`, `info` and `compress` on ICT-FaceKit with a Live
// Link clip (jaw fitted by default). Bad input, on files the tests make themselves, is tests/cli's.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "facepack_run.h"
#include "test_paths.h"

using namespace fplay;

namespace {

using Result = test::FacepackResult;
using test::facepack;

std::string firstCsv() { return test::livelinkDir() + "/MySlate_161_iPhone_cal.csv"; }

}  // namespace

TEST_CASE("facepack_cli: import ICT (jaw fitted by default) with a Live Link clip, then info --json", "[shared]") {
  const std::string dir = test::tmpDir("facepack_cli_ict");
  const Result imp = facepack("import \"" + test::ictModelDir() + "\" --clip \"" + firstCsv() + "\" -o \"" + dir +
                                  "/ict.glb\" -q",
                              dir);
  INFO(imp.out << imp.err);
  REQUIRE(imp.code == 0);
  REQUIRE(imp.out.find("jaw fit") != std::string::npos);
  REQUIRE(imp.err.find("drive no rig control") != std::string::npos);  // head/eye rotations are reported
  const Result info = facepack("info \"" + dir + "/ict.glb\" --json", dir);
  INFO(info.err);
  REQUIRE(info.code == 0);
  const auto j = nlohmann::json::parse(info.out);
  REQUIRE(j["vertices"] == 26719);
  REQUIRE(j["targets"]["total"] == 57);
  REQUIRE(j["targets"]["primary"] == 57);
  REQUIRE(j["controls"] == 57);
  REQUIRE(j["identityModes"] == 100);
  REQUIRE(j["denseBytes"] == 3ull * 26719 * 57 * 4);
  REQUIRE(j["density"].get<double>() > 0.0);
  REQUIRE(j["density"].get<double>() < 1.0);
  REQUIRE(j["jaw"]["present"] == true);
  REQUIRE(j["jaw"]["fitted"] == true);
  REQUIRE(j["jaw"]["fitRmsError"].get<double>() > 0.0);
  REQUIRE(j["clips"].size() == 1);
  REQUIRE(j["clips"][0]["keys"].get<int>() > 1000);
  REQUIRE(j["clips"][0]["duration"].get<double>() > 1.0);

  // Plain-text info names the same facts.
  const Result text = facepack("info \"" + dir + "/ict.glb\"", dir);
  REQUIRE(text.code == 0);
  REQUIRE(text.out.find("vertices       26719") != std::string::npos);
  REQUIRE(text.out.find("jaw fit        residual RMS") != std::string::npos);

  // A clip.csv input adds the clip to an existing rig.
  const Result csv = facepack("import \"" + firstCsv() + "\" --rig \"" + dir + "/ict.glb\" -o \"" + dir + "/two.glb\" -q", dir);
  INFO(csv.err);
  REQUIRE(csv.code == 0);
  const auto j2 = nlohmann::json::parse(facepack("info \"" + dir + "/two.glb\" --json", dir).out);
  REQUIRE(j2["clips"].size() == 2);

  // info on a .hss blob: header, options, and the storage of each level adding up to the payload
  const Result comp = facepack("compress \"" + dir + "/ict.glb\" --banded all -q -o \"" + dir + "/ict.hss\"", dir);
  INFO(comp.err);
  REQUIRE(comp.code == 0);
  const Result bi = facepack("info \"" + dir + "/ict.hss\" --json", dir);
  INFO(bi.err);
  REQUIRE(bi.code == 0);
  const auto jb = nlohmann::json::parse(bi.out);
  REQUIRE(jb["fingerprint"]["vertices"] == 26719);
  REQUIRE(jb["fingerprint"]["targets"] == 57);
  REQUIRE(jb["banded"] == "all");
  REQUIRE(jb["reorder"] == "kl");
  REQUIRE(jb["levels"] == 10);  // default depth for banded bases: leaves of ~16 vertices
  REQUIRE(jb["per_level"].size() == 11);
  std::uint64_t floats = 0;
  for (const auto& l : jb["per_level"])
    floats += l["D_floats"].get<std::uint64_t>() + l["U_floats"].get<std::uint64_t>() +
              l["V_floats"].get<std::uint64_t>() + l["B_floats"].get<std::uint64_t>();
  REQUIRE(4 * floats + 4ull * (26719 + 57) == jb["payload_bytes"].get<std::uint64_t>());
  REQUIRE(jb["payload_bytes"].get<std::uint64_t>() < jb["file_bytes"].get<std::uint64_t>());
  REQUIRE(jb["per_level"][10]["leaves_without_columns"].get<int>() > 0);
  const Result bt = facepack("info \"" + dir + "/ict.hss\"", dir);
  REQUIRE(bt.code == 0);
  REQUIRE(bt.out.find("% of dense") != std::string::npos);
  REQUIRE(bt.out.find("hold rows only") != std::string::npos);
}
