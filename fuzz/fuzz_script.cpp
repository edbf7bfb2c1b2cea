// fuzz_script.cpp — the `faceplay --script` reader (app/faceplay/script.h) with its paths confined to a scratch
// folder (nothing is opened: confinement only stats).
#include "app/faceplay/script.h"
#include "fuzz/fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& dir = fplay::fuzz::scratchDir("script");
  return fplay::fuzz::runHarness([&] {
    fplay::app::parseScript(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", dir);
  });
}
