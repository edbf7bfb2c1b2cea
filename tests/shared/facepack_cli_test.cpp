// facepack_cli_test.cpp — end-to-end tests of `facepack import` and `facepack info` (app/facepack/cmd_import.cpp,
// cmd_info.cpp) through std::system: ICT import with jaw fit and a Live Link clip, and exit code + message for
// each kind of bad input.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/rig_io.h"
#include "core/io_test_rig.h"
#include "test_paths.h"

using namespace fplay;

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

Result facepack(const std::string& args, const std::string& dir) {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string cmd = std::string("\"") + FPLAY_FACEPACK_EXE + "\" " + args + " > \"" + out + "\" 2> \"" + err + "\"";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  r.out = core::readFileText(out);
  r.err = core::readFileText(err);
  return r;
}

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

TEST_CASE("facepack_cli: bad input exits nonzero with a message naming the file and the value", "[shared]") {
  const std::string dir = test::tmpDir("facepack_cli_bad");
  // Missing input.
  Result r = facepack("info \"" + dir + "/none.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find(dir + "/none.glb: cannot open") != std::string::npos);
  // Truncated .glb.
  const auto glb = core::gltfBytes(test::makeIoTestRig(), true);
  core::writeFileAtomic(dir + "/cut.glb", std::vector<std::uint8_t>(glb.begin(), glb.begin() + 200));
  r = facepack("info \"" + dir + "/cut.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find(dir + "/cut.glb: truncated GLB: header declares") != std::string::npos);
  // An OBJ whose vertex count differs.
  std::filesystem::create_directories(dir + "/objs");
  core::writeFileAtomic(dir + "/objs/neutral.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  core::writeFileAtomic(dir + "/objs/smile.obj", std::string("v 0 0 0\nv 1 0 0\n"));
  r = facepack("import \"" + dir + "/objs\" -o \"" + dir + "/o.glb\" -q", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find(dir + "/objs/smile.obj: expected 3 vertices (as neutral.obj), got 2") != std::string::npos);
  REQUIRE_FALSE(std::filesystem::exists(dir + "/o.glb"));
  // NaN in an accessor (.gltf with a poked buffer is awkward; a NaN in a morph target via a glb byte edit).
  {
    auto bad = glb;
    std::uint32_t jsonLen;
    std::memcpy(&jsonLen, bad.data() + 12, 4);
    const auto j = nlohmann::json::parse(bad.begin() + 20, bad.begin() + 20 + jsonLen);
    const int a = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>();
    const size_t off = 20 + jsonLen + 8 + j["bufferViews"][j["accessors"][size_t(a)]["bufferView"].get<size_t>()].value("byteOffset", size_t(0));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(bad.data() + off + 3 * 4 * 2, &nan, 4);
    core::writeFileAtomic(dir + "/nan.glb", bad);
    r = facepack("info \"" + dir + "/nan.glb\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find(dir + "/nan.glb: accessor " + std::to_string(a) +
                       " (POSITION): expected finite values, got NaN at element 2") != std::string::npos);
  }
  // targetNames count mismatch and an unknown clip channel, in .gltf text.
  {
    const auto text = core::gltfBytes(test::makeIoTestRig(), false);
    auto j = nlohmann::json::parse(text.begin(), text.end());
    auto names = j;
    names["meshes"][0]["extras"]["targetNames"].erase(0);
    core::writeFileAtomic(dir + "/names.gltf", names.dump());
    r = facepack("info \"" + dir + "/names.gltf\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find("names.gltf: mesh 0 (\"io-test\"): extras.targetNames: expected 4 names") != std::string::npos);
    j["extras"]["fplay"]["clips"][0]["channels"][1] = "grin";
    core::writeFileAtomic(dir + "/clip.gltf", j.dump());
    r = facepack("import \"" + dir + "/clip.gltf\" -o \"" + dir + "/x.glb\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find("clip.gltf: animation 0 (\"talk-linear\"): clip channel \"grin\" names no rig control") !=
            std::string::npos);
  }
  // A Live Link CSV whose row has the wrong number of columns (the CSV parser's check, through the CLI).
  {
    std::ifstream in(firstCsv());
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    std::ostringstream csv;
    csv << header << "\n" << row << "\n" << row.substr(0, row.rfind(',')) << "\n";
    core::writeFileAtomic(dir + "/cols.csv", csv.str());
    core::saveRig(test::makeIoTestRig(), dir + "/small.glb");
    r = facepack("import \"" + dir + "/cols.csv\" --rig \"" + dir + "/small.glb\" -o \"" + dir + "/y.glb\"", dir);
    REQUIRE(r.code != 0);
    REQUIRE(r.err.find(dir + "/cols.csv") != std::string::npos);
    REQUIRE(r.err.find("3") != std::string::npos);  // the line number
  }
  // Usage errors: clip.csv without --rig, contradictory jaw flags, unknown extension.
  r = facepack("import \"" + firstCsv() + "\" -o \"" + dir + "/z.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find("needs --rig") != std::string::npos);
  r = facepack("import \"" + dir + "/small.glb\" --fit-jaw --no-jaw-fit -o \"" + dir + "/z.glb\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find("mutually exclusive") != std::string::npos);
  r = facepack("import \"" + dir + "/small.glb\" -o \"" + dir + "/z.fbx\"", dir);
  REQUIRE(r.code != 0);
  REQUIRE(r.err.find("z.fbx: cannot save a rig as \".fbx\"") != std::string::npos);
  r = facepack("import", dir);
  REQUIRE(r.code != 0);
}
