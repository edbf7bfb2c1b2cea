// main_gpu.cpp — Catch2 main for the CUDA-vs-CPU-reference tests. Without a usable CUDA device it says why and
// exits 77, which CTest reports as "Skipped" (SKIP_RETURN_CODE 77): these tests never pass silently.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdio>

#include "gpu/device_info.h"

int main(int argc, char* argv[]) {
  const fplay::gpu::DeviceInfo d = fplay::gpu::deviceInfo();
  if (!d.available) {
    std::fprintf(stderr, "SKIPPED: no CUDA device: %s. The GPU tests compare the CUDA kernels with their CPU "
                         "references in core/ and need a GPU.\n", d.reason.c_str());
    return 77;
  }
  std::fprintf(stderr, "GPU tests on %s (compute %d.%d, %.1f GiB)\n", d.name.c_str(), d.computeMajor, d.computeMinor,
               d.memoryGiB);
  return Catch::Session().run(argc, argv);
}
