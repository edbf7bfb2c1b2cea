// fuzz_pose.cpp — pose JSON (app/faceplay/pose_io.h) against the small test rig (tests/io_test_rig.h).
#include "app/faceplay/pose_io.h"
#include "fuzz/fuzz_harness.h"
#include "io_test_rig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fplay::core::Rig rig = fplay::test::makeIoTestRig();
  return fplay::fuzz::runHarness([&] {
    fplay::app::parsePose(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", rig);
  });
}
