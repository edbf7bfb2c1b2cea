// test_paths.h — where tests find shared data and scratch space (from CMake defines; see tests/CMakeLists.txt).
#pragma once
#include <filesystem>
#include <string>

namespace fplay::test {
inline std::string ictDir() { return FPLAY_ICT_DIR; }             ///< extracted ICT-FaceKit root (has FaceXModel/)
inline std::string ictModelDir() { return std::string(FPLAY_ICT_DIR) + "/FaceXModel"; }
inline std::string livelinkDir() { return FPLAY_LIVELINK_DIR; }   ///< folder of Live Link Face CSVs
inline std::string sourceDir() { return FPLAY_SOURCE_DIR; }
/// A fresh scratch directory for one test: <build>/_test_tmp/<name>, emptied first.
inline std::string tmpDir(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path p = fs::path(FPLAY_TEST_TMP_DIR) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}
}  // namespace fplay::test
