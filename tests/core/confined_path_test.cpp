// confined_path_test.cpp — core/confined_path.h: references inside a file resolve inside its folder; absolute
// paths, ".." escapes, symlinks out, FIFOs and devices are refused with the reference and the reason.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "core/confined_path.h"
#include "core/error.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Contains;

TEST_CASE("confined_path: relative names inside the folder resolve beside the file", "[core]") {
  const std::string dir = test::tmpDir("confined_ok");
  std::filesystem::create_directories(dir + "/sub");
  core::writeFileAtomic(dir + "/sub/a.bin", std::string("x"));
  REQUIRE(core::confinedPath(dir, "sub/a.bin", "r.gltf: uri") == dir + "/sub/a.bin");
  REQUIRE(core::confinedPath(dir, "sub/../sub/a.bin", "r.gltf: uri") == dir + "/sub/a.bin");
  REQUIRE(core::confinedPath(dir, "missing.bin", "r.gltf: uri") == dir + "/missing.bin");  // the reader says so
}

TEST_CASE("confined_path: a relative folder (\".\", a script run from its own folder) and new files in it", "[core]") {
  const std::string dir = test::tmpDir("confined_relative");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  // a name none of whose parts exists yet (a screenshot the script will write): inside, not "through a symlink"
  CHECK(core::confinedPath(".", "shot.png", "events.json: path") == "shot.png");
  CHECK(core::confinedPath(".", "new/deeper/shot.png", "events.json: path") == "new/deeper/shot.png");
  CHECK_THROWS_WITH(core::confinedPath(".", "../x.png", "events.json: path"), Contains("climbs out"));
  std::filesystem::current_path(cwd);
}

TEST_CASE("confined_path: absolute, escaping, symlinked-out and special files are refused", "[core]") {
  const std::string dir = test::tmpDir("confined_bad");
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "/etc/passwd", "r.gltf: uri"),
                      "r.gltf: uri \"/etc/passwd\": refused: absolute paths are not allowed (expected a path "
                      "relative to its folder)");
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "../../../../etc/passwd", "r.gltf: uri"),
                      "r.gltf: uri \"../../../../etc/passwd\": refused: it climbs out of the folder \"" + dir +
                          "\" with \"..\"");
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "a/../../x", "u"), Contains("climbs out"));
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "", "u"), "u \"\": refused: empty path");
  REQUIRE_THROWS_WITH(core::confinedPath("", "a.bin", "u"), Contains("there is no folder to resolve it in"));
  std::filesystem::create_directory_symlink("/etc", dir + "/out");
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "out/passwd", "u"), Contains("leads outside the folder") &&
                                                                      Contains("through a symlink"));
  REQUIRE(::mkfifo((dir + "/pipe").c_str(), 0600) == 0);
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "pipe", "r.gltf: uri"),
                      "r.gltf: uri \"pipe\": refused: it names a FIFO, expected a regular file");
  std::filesystem::create_directory(dir + "/folder");
  REQUIRE_THROWS_WITH(core::confinedPath(dir, "folder", "u"), Contains("it names a directory"));
  REQUIRE_THROWS_AS(core::confinedPath(dir, "/dev/zero", "u"), FileError);
}
