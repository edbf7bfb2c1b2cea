// fuzz_gltf.cpp — the glTF / GLB reader (core/gltf_io.h) on bytes from memory: GLB when they start with "glTF",
// else JSON text. No folder is given, so only data: uris can load (nothing outside the input is read).
#include <cstring>
#include <vector>

#include "core/gltf_io.h"
#include "fuzz/fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fplay::fuzz::runHarness([&] {
    const std::vector<std::uint8_t> bytes(data, data + size);
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    // small limits keep each run fast; the checks are the same at any limit
    fplay::core::ReadLimits limits;
    limits.maxVertices = 100'000;
    limits.maxTargets = 200;
    fplay::core::loadGltfFromMemory(bytes, binary, binary ? "fuzz.glb" : "fuzz.gltf", "", {}, limits);
  });
}
