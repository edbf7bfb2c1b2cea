// ict_import_test.cpp — tests core/obj_folder_io.h on ICT-FaceKit (../shared): sizes, target names against the
// folder's file list, identity modes, deltas against an independent parse of the OBJ text, glb round trip.
#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/gltf_io.h"
#include "core/obj_folder_io.h"
#include "core/rig_io.h"
#include "test_paths.h"

using namespace fplay;
namespace fs = std::filesystem;

namespace {

/// The `v x y z` lines of an OBJ, read with iostreams (independent of tinyobjloader).
std::vector<float> objVertices(const std::string& path) {
  std::ifstream in(path);
  std::vector<float> v;
  std::string line;
  while (std::getline(in, line))
    if (line.size() > 2 && line[0] == 'v' && line[1] == ' ') {
      std::istringstream ls(line.substr(2));
      float x, y, z;
      ls >> x >> y >> z;
      v.insert(v.end(), {x, y, z});
    }
  return v;
}

int objTriangles(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int tris = 0;
  while (std::getline(in, line))
    if (line.rfind("f ", 0) == 0) {
      std::istringstream ls(line.substr(2));
      std::string corner;
      int k = 0;
      while (ls >> corner) ++k;
      tris += k - 2;
    }
  return tris;
}

const core::Rig& ictRig() {
  static const core::Rig rig = core::loadRig(test::ictModelDir());
  return rig;
}

}  // namespace

TEST_CASE("ict_import: ICT-FaceKit has 26,719 vertices, 57 named expression targets, 100 identity modes", "[shared]") {
  const core::Rig& rig = ictRig();
  const std::string dir = test::ictModelDir();
  REQUIRE(core::isIctFolder(dir));
  REQUIRE(rig.nVertices() == 26719);
  REQUIRE(rig.nTargets() == 57);
  REQUIRE(rig.nTriangles() == objTriangles(dir + "/generic_neutral_mesh.obj"));
  REQUIRE(rig.nTriangles() == 52220);
  REQUIRE(rig.identity.nModes() == 100);
  REQUIRE(rig.identity.names.front() == "identity000");
  REQUIRE(rig.identity.names.back() == "identity099");
  // Target names = the expression OBJs of the folder (everything but the neutral and identityNNN).
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() != ".obj" || f == "generic_neutral_mesh.obj" || f.rfind("identity", 0) == 0) continue;
    files.insert(e.path().stem().string());
  }
  REQUIRE(std::set<std::string>(rig.targetNames.begin(), rig.targetNames.end()) == files);
  for (const char* name : {"jawOpen", "jawLeft", "eyeBlink_L", "eyeBlink_R", "mouthSmile_L", "browInnerUp_R",
                           "cheekPuff_L", "noseSneer_R", "PupilDilate_L", "cheekRaiser_R"}) {
    CAPTURE(name);
    REQUIRE(rig.targetIndex(name) >= 0);
    REQUIRE(rig.controlIndex(name) == rig.targetIndex(name));  // all primaries
  }
  REQUIRE_FALSE(rig.jaw.present);  // loadRig imports; the jaw is fitted by facepack import (jaw_fit.h)
  REQUIRE(rig.name == "ICT-FaceKit");
}

TEST_CASE("ict_import: deltas equal target - neutral from an independent parse of the OBJ text", "[shared]") {
  const core::Rig& rig = ictRig();
  const std::string dir = test::ictModelDir();
  const auto n = objVertices(dir + "/generic_neutral_mesh.obj");
  REQUIRE(n.size() == 3 * 26719u);
  for (const char* name : {"jawOpen", "mouthSmile_L", "eyeBlink_R"}) {
    CAPTURE(name);
    const auto t = objVertices(dir + "/" + name + ".obj");
    const int j = rig.targetIndex(name);
    REQUIRE(rig.B.col(j).norm() > 0.1f);
    double maxErr = 0;
    for (size_t i = 0; i < n.size(); ++i) maxErr = std::max(maxErr, std::abs(double(t[i] - n[i]) - rig.B(Eigen::Index(i), j)));
    REQUIRE(maxErr < 1e-5);
  }
  for (size_t i = 0; i < n.size(); i += 997) REQUIRE(rig.n(Eigen::Index(i / 3), Eigen::Index(i % 3)) == n[i]);
  const auto id7 = objVertices(dir + "/identity007.obj");
  double maxErr = 0;
  for (size_t i = 0; i < n.size(); ++i)
    maxErr = std::max(maxErr, std::abs(double(id7[i] - n[i]) - rig.identity.I(Eigen::Index(i), 7)));
  REQUIRE(maxErr < 1e-5);
  REQUIRE(rig.identity.I.col(7).norm() > 0.1f);
  // The paper's observation: blendshape deltas are local (density well below 1).
  const double density = core::blockDensity(rig.B);
  REQUIRE(density > 0.01);
  REQUIRE(density < 0.9);
}

TEST_CASE("ict_import: ICT rig survives a .glb round trip exactly", "[shared]") {
  const core::Rig& rig = ictRig();
  const std::string path = test::tmpDir("ict_import_glb") + "/ict.glb";
  core::saveRig(rig, path);
  const core::Rig back = core::loadRig(path);
  REQUIRE(back.nVertices() == rig.nVertices());
  REQUIRE(back.triangles == rig.triangles);
  REQUIRE(back.n == rig.n);
  REQUIRE(back.B == rig.B);
  REQUIRE(back.targetNames == rig.targetNames);
  REQUIRE(back.identity.names == rig.identity.names);
  REQUIRE(back.identity.I == rig.identity.I);
}

TEST_CASE("ict_import: a missing folder is a FileError naming it", "[shared]") {
  REQUIRE_THROWS_WITH(core::loadObjFolder(test::ictModelDir() + "/nope"), Catch::Contains("/nope: expected a folder"));
}
