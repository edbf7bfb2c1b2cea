// file_hash_test.cpp — core/file_hash.h: the hash is xxhash64 of the bytes (known value of the empty input),
// follows the content, not the name, and a missing file is an error naming it.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/file_hash.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("file_hash: content hash, hex form, missing file", "[core]") {
  const std::string dir = test::tmpDir("file_hash");
  core::writeFileAtomic(dir + "/empty", std::string());
  REQUIRE(core::fileHash64(dir + "/empty") == 0xEF46DB3751D8E999ull);  // XXH64("", seed 0), the reference value
  std::string big(3 << 20, 'x');  // spans several read chunks
  big[2 << 20] = 'y';
  core::writeFileAtomic(dir + "/a", big);
  core::writeFileAtomic(dir + "/b", big);
  REQUIRE(core::fileHash64(dir + "/a") == core::fileHash64(dir + "/b"));
  big[5] = 'z';
  core::writeFileAtomic(dir + "/b", big);
  REQUIRE(core::fileHash64(dir + "/a") != core::fileHash64(dir + "/b"));
  REQUIRE(core::hex64(0xEF46DB3751D8E999ull) == "ef46db3751d8e999");
  REQUIRE(core::hex64(1) == "0000000000000001");
  REQUIRE_THROWS_WITH(core::fileHash64(dir + "/missing"), Catch::Contains("missing: cannot open"));
}
