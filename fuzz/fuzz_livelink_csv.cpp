// fuzz_livelink_csv.cpp — the Live Link Face CSV reader (core/livelink_csv.h) on text from memory.
#include "core/livelink_csv.h"
#include "fuzz/fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fplay::fuzz::runHarness([&] {
    fplay::core::parseLiveLinkCsv(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv", "fuzz");
  });
}
