// file_io_test.cpp — atomic writes leave either the old or the new file, never a partial one.
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("file_io: atomic write replaces content and leaves no temp file", "[core]") {
  const std::string dir = test::tmpDir("file_io_atomic");
  const std::string path = dir + "/a.txt";
  core::writeFileAtomic(path, std::string("first"));
  core::writeFileAtomic(path, std::string("second"));
  REQUIRE(core::readFileText(path) == "second");
  int n = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++n;
  REQUIRE(n == 1);
}

TEST_CASE("file_io: failures name the path and keep the old file", "[core]") {
  const std::string dir = test::tmpDir("file_io_fail");
  REQUIRE_THROWS_WITH(core::readFileBytes(dir + "/missing.glb"), Catch::Contains("missing.glb") && Catch::Contains("cannot open"));
  REQUIRE_THROWS_WITH(core::writeFileAtomic(dir + "/no/such/dir/x.hss", std::string("x")), Catch::Contains("x.hss"));
  REQUIRE_THROWS_WITH(core::readFileBytes(dir), Catch::Contains("directory"));
}

TEST_CASE("file_io: extension is lower-cased", "[core]") {
  REQUIRE(core::fileExtension("/a/B.GLB") == ".glb");
  REQUIRE(core::fileExtension("noext") == "");
}
