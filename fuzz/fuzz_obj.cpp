// fuzz_obj.cpp — the OBJ folder reader (core/obj_folder_io.h): the input is written as neutral.obj and a.obj (one
// target: the reader's delta path runs too) of a scratch folder, which is then loaded.
#include <cstdio>

#include "core/obj_folder_io.h"
#include "fuzz/fuzz_harness.h"

namespace {
void put(const std::string& path, const std::uint8_t* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& dir = fplay::fuzz::scratchDir("obj");
  put(dir + "/neutral.obj", data, size);
  put(dir + "/a.obj", data, size);
  return fplay::fuzz::runHarness([&] { fplay::core::loadObjFolder(dir); });
}
