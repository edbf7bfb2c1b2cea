// fuzz_harness.h — what every FacePlay fuzz harness shares (docs/fuzzing.md): bad input must end in
// fplay::InvalidInput or fplay::FileError (the loaders' documented errors); any other exception — std::bad_alloc,
// a json type_error, "stol" — is a finding and aborts, as do crashes and sanitizer reports.
//
// Each harness defines LLVMFuzzerTestOneInput. Built two ways (fuzz/CMakeLists.txt): with libFuzzer (clang,
// -DFPLAY_FUZZ=ON, -fsanitize=fuzzer,address,undefined) for fuzzing, and with replay_main.cpp in the normal build,
// where CTest replays the seed corpus and the regression corpus (tests/fuzz/<harness>/) through it.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "core/error.h"

namespace fplay::fuzz {

/// Runs f(); documented errors are fine, anything else aborts with its message.
template <class F>
int runHarness(F&& f) {
  try {
    f();
  } catch (const InvalidInput&) {
  } catch (const FileError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz harness: undocumented exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}

/// A scratch folder for harnesses that need files (one per process, removed by the OS's tmp cleaning).
inline const std::string& scratchDir(const char* name) {
  static const std::string dir = [&] {
    const char* base = std::getenv("TMPDIR");
    std::string d = std::string(base && *base ? base : "/tmp") + "/fplay-fuzz-" + name + "-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace fplay::fuzz
