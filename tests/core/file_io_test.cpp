// file_io_test.cpp — atomic writes leave either the old or the new file, never a partial one.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

TEST_CASE("file_io: the temporary is created exclusively and a symlink planted beside the file is never followed",
          "[core]") {
  namespace fs = std::filesystem;
  const std::string dir = test::tmpDir("file_io_symlink");
  const std::string victim = dir + "/victim.txt", path = dir + "/out.glb";
  core::writeFileAtomic(victim, std::string("precious"));
  // the old predictable names, and a symlink at the path itself: the rename replaces the link, not its target
  fs::create_symlink(victim, path + ".tmp-" + std::to_string(::getpid()));
  fs::create_symlink(victim, dir + "/" + core::atomicTempPrefix(path) + std::to_string(::getpid()));
  fs::create_symlink(victim, path);
  core::writeFileAtomic(path, std::string("new"));
  REQUIRE(core::readFileText(victim) == "precious");
  REQUIRE(core::readFileText(path) == "new");
  REQUIRE_FALSE(fs::is_symlink(path));
  REQUIRE(core::atomicTempPrefix(dir + "/x/y.hss") == ".y.hss.tmp-");
}

TEST_CASE("file_io: leftovers of killed writes are removed by the next write; a live writer's are kept", "[core]") {
  namespace fs = std::filesystem;
  const std::string dir = test::tmpDir("file_io_stale");
  const std::string path = dir + "/rig.hss";
  // pid 2^22 + 7 > pid_max on Linux (4194304): no such process
  const std::string dead = "4194311";
  core::writeFileAtomic(dir + "/" + core::atomicTempPrefix(path) + dead + "-0123456789abcdef", std::string("part"));
  core::writeFileAtomic(dir + "/rig.hss.tmp-" + dead, std::string("part"));  // the name earlier versions used
  const std::string live = dir + "/" + core::atomicTempPrefix(path) + std::to_string(::getpid()) + "-0123456789abcdef";
  core::writeFileAtomic(live, std::string("mine"));
  const std::string other = dir + "/" + core::atomicTempPrefix(dir + "/other.hss") + dead + "-0123456789abcdef";
  core::writeFileAtomic(other, std::string("not ours"));
  core::writeFileAtomic(path, std::string("blob"));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  REQUIRE(names == std::vector<std::string>{fs::path(other).filename().string(), fs::path(live).filename().string(),
                                            "rig.hss"});
}

TEST_CASE("file_io: FIFOs and devices are refused as input without blocking", "[core]") {
  const std::string dir = test::tmpDir("file_io_fifo");
  REQUIRE(::mkfifo((dir + "/pipe.glb").c_str(), 0600) == 0);
  REQUIRE_THROWS_WITH(core::readFileBytes(dir + "/pipe.glb"), dir + "/pipe.glb: expected a file, got a FIFO");
  REQUIRE_THROWS_WITH(core::readFileBytes("/dev/zero"), "/dev/zero: expected a file, got a character device");
  REQUIRE_THROWS_WITH(core::readFileBytes(dir), dir + ": expected a file, got a directory");
}

TEST_CASE("file_io: an output that is one of the inputs is refused", "[core]") {
  const std::string dir = test::tmpDir("file_io_same");
  core::writeFileAtomic(dir + "/rig.glb", std::string("rig"));
  REQUIRE_THROWS_WITH(core::checkOutputIsNotInput(dir + "/rig.glb", {dir + "/./rig.glb"}),
                      dir + "/rig.glb: refusing to overwrite the input " + dir +
                          "/./rig.glb (choose another output path)");
  std::filesystem::create_hard_link(dir + "/rig.glb", dir + "/link.hss");
  REQUIRE_THROWS_AS(core::checkOutputIsNotInput(dir + "/link.hss", {dir + "/rig.glb"}), InvalidInput);
  REQUIRE_NOTHROW(core::checkOutputIsNotInput(dir + "/new.hss", {dir + "/rig.glb"}));
  REQUIRE_NOTHROW(core::checkOutputIsNotInput(dir + "/rig.glb", {dir + "/missing.glb", ""}));
}

// A child process rewrites a 16 MB file in a loop (alternating two contents) and is killed with SIGKILL at spread
// moments: the file is always exactly one of the contents, never a mix or a truncation, and the next write removes
// the temporaries the killed writes left.
TEST_CASE("file_io: SIGKILL in the middle of writes leaves the old or the new file", "[core]") {
  namespace fs = std::filesystem;
  const std::string dir = test::tmpDir("file_io_kill");
  const std::string path = dir + "/big.bin";
  const std::size_t n = 16u << 20;
  std::string a(n, 'a'), b(n, 'b');
  core::writeFileAtomic(path, a);
  int leftovers = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // only writeFileAtomic here: no OpenMP, no Catch
      try {
        for (int i = 0;; ++i) core::writeFileAtomic(path, i % 2 ? a : b);
      } catch (...) {
        ::_exit(3);
      }
    }
    ::usleep(static_cast<useconds_t>(20'000 + 17'000 * trial));
    REQUIRE(::kill(child, SIGKILL) == 0);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFSIGNALED(status));
    const std::string now = core::readFileText(path);
    CAPTURE(trial, now.size());
    REQUIRE((now == a || now == b));
    for (const auto& e : fs::directory_iterator(dir)) leftovers += e.path().filename() != "big.bin";
  }
  WARN("killed writes that left a temporary behind: " << leftovers << " of 12");
  core::writeFileAtomic(path, std::string("done"));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  REQUIRE(names == std::vector<std::string>{"big.bin"});
}
