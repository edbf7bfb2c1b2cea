// obj_folder_io_test.cpp — materials of an OBJ folder (core/obj_folder_io.h): vertex colours from the neutral's
// usemtl groups, dropMaterials leaving out their faces and vertices (n, B, triangles renumbered), unknown names.
// The folder layout and error cases are in rig_io_errors_test.cpp.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/obj_folder_io.h"
#include "test_paths.h"

using namespace fplay;

namespace {
// Three quads: "skin" (vertices 1-4), "iris" (5-8), "overlay" (9-12, sharing no vertex with the others).
std::string objText(float dz) {
  std::string s = "mtllib m.mtl\n";
  for (int q = 0; q < 3; ++q)
    for (int k = 0; k < 4; ++k)
      s += "v " + std::to_string(q * 2 + (k == 1 || k == 2)) + " " + std::to_string(k >= 2) + " " +
           std::to_string(q == 1 ? dz : 0.0f) + "\n";
  s += "usemtl skin\nf 1 2 3 4\nusemtl iris\nf 5 6 7 8\nusemtl overlay\nf 9 10 11 12\n";
  return s;
}

std::string folder(const std::string& name) {
  const std::string dir = test::tmpDir(name);
  core::writeFileAtomic(dir + "/m.mtl",
                        "newmtl skin\nKd 0.8 0.6 0.5\nnewmtl iris\nKd 0.2 0.2 0.3\nnewmtl overlay\nKd 1.5 0.5 0.5\n");
  core::writeFileAtomic(dir + "/neutral.obj", objText(0.0f));
  core::writeFileAtomic(dir + "/look.obj", objText(0.25f));
  return dir;
}

core::ObjFolderOptions dropping(const std::string& material) {
  core::ObjFolderOptions o;
  o.dropMaterials = {material};
  return o;
}
}  // namespace

TEST_CASE("obj_folder_io: vertex colours from the neutral's materials", "[core]") {
  const core::Rig rig = core::loadObjFolder(folder("obj_colors"));
  REQUIRE(rig.nVertices() == 12);
  REQUIRE(rig.colors.rows() == 12);
  CHECK(rig.colors(0, 0) == Approx(0.8f));
  CHECK(rig.colors(3, 2) == Approx(0.5f));
  CHECK(rig.colors(5, 2) == Approx(0.3f));
  CHECK(rig.colors(9, 0) == 1.0f);  // Kd 1.5 clamped to [0, 1]
  core::ObjFolderOptions o;
  o.materialColors = {{"iris", Eigen::Vector3f(0.3f, 0.2f, 0.1f)}};
  const core::Rig tinted = core::loadObjFolder(folder("obj_colors_set"), {}, o);
  CHECK(tinted.colors(5, 0) == Approx(0.3f));
  CHECK(tinted.colors(0, 0) == Approx(0.8f));
  o.materialColors = {{"skn", Eigen::Vector3f(0.3f, 0.2f, 0.1f)}};
  REQUIRE_THROWS_WITH(core::loadObjFolder(folder("obj_colors_bad"), {}, o),
                      Catch::Contains("material colour \"skn\": no such material"));
}

TEST_CASE("obj_folder_io: dropMaterials leaves out the faces and the vertices only they use", "[core]") {
  const core::Rig rig = core::loadObjFolder(folder("obj_drop"), {}, dropping("overlay"));
  REQUIRE(rig.nVertices() == 8);
  REQUIRE(rig.nTriangles() == 4);
  REQUIRE(rig.triangles.maxCoeff() == 7);
  REQUIRE(rig.B.rows() == 24);
  REQUIRE(rig.colors.rows() == 8);
  CHECK(rig.colors(5, 0) == Approx(0.2f));
  // the iris quad (vertices 4..7) moves by 0.25 in z in look.obj; the skin does not
  for (int v = 0; v < 8; ++v) CHECK(rig.B(3 * v + 2, 0) == Approx(v >= 4 ? 0.25f : 0.0f));
  REQUIRE_THROWS_AS(core::loadObjFolder(folder("obj_drop_bad"), {}, dropping("sclera")), InvalidInput);
  REQUIRE_THROWS_WITH(core::loadObjFolder(folder("obj_drop_bad"), {}, dropping("sclera")),
                      Catch::Contains("drop material \"sclera\": no such material (materials: skin, iris, overlay)"));
}

TEST_CASE("obj_folder_io: irises paint an iris and a pupil on the front of an eyeball material", "[core]") {
  // An "eye" cap: apex (vertex 1) straight ahead of the centroid, vertex 2 about 23 degrees off, a base behind.
  const std::string dir = test::tmpDir("obj_iris");
  core::writeFileAtomic(dir + "/m.mtl", "newmtl eye\nKd 0.9 0.9 0.9\n");
  const std::string obj = "mtllib m.mtl\nv 0 0 1\nv 0.3 0 0.9\nv 1 1 0\nv -1 1 0\nv -1 -1 0\nv 1 -1 0\n"
                          "usemtl eye\nf 1 2 3\nf 1 3 4\nf 1 4 5\nf 1 5 6\nf 2 6 3\n";
  core::writeFileAtomic(dir + "/neutral.obj", obj);
  core::writeFileAtomic(dir + "/look.obj", obj);
  core::ObjFolderOptions o;
  o.irises = {{"eye", Eigen::Vector3f(0.3f, 0.2f, 0.1f)}};
  const core::Rig rig = core::loadObjFolder(dir, {}, o);
  CHECK(rig.colors.row(0).isZero());                                      // the pupil
  CHECK(rig.colors(1, 0) == Approx(0.3f));                                // the iris
  CHECK(rig.colors(2, 0) == Approx(0.9f));                                // the white, behind
  o.irises = {{"iris", Eigen::Vector3f(0.3f, 0.2f, 0.1f)}};
  REQUIRE_THROWS_WITH(core::loadObjFolder(dir, {}, o), Catch::Contains("iris \"iris\": no such material (materials: eye)"));
}
