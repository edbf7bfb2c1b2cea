// main_shared.cpp — Catch2 main for tests that read ../shared. When the data is absent it says so and exits 77,
// which CTest reports as "Skipped" (SKIP_RETURN_CODE 77): these tests never pass silently.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>

#include "test_paths.h"

int main(int argc, char* argv[]) {
  namespace fs = std::filesystem;
  const bool ict = !fplay::test::ictDir().empty() && fs::exists(fplay::test::ictDir() + "/FaceXModel");
  const bool livelink = !fplay::test::livelinkDir().empty() && fs::exists(fplay::test::livelinkDir());
  if (!ict || !livelink) {
    std::fprintf(stderr,
                 "SKIPPED: shared data not found (FPLAY_SHARED_DIR=%s; ICT extracted: %s, Live Link CSVs: %s). "
                 "These tests need ../shared beside the checkout.\n",
                 FPLAY_SHARED_DIR, ict ? "yes" : "no", livelink ? "yes" : "no");
    return 77;
  }
  return Catch::Session().run(argc, argv);
}
