// gpu_bench.h — what every GPU benchmark does first: find the CUDA device and say which card the figures are for;
// and the median they report.
#pragma once
#include <algorithm>
#include <cstdio>
#include <optional>
#include <vector>

#include "gpu/device_info.h"

namespace fplay::bench {

/// The device, after printing "<prog>: <card> (compute x.y, z GiB), tau t, median of n <what>"; nullopt (after
/// printing why to stderr) when there is no CUDA device — the caller exits 2.
inline std::optional<gpu::DeviceInfo> announceDevice(const char* prog, float tau, int n, const char* what) {
  const gpu::DeviceInfo d = gpu::deviceInfo();
  if (!d.available) {
    std::fprintf(stderr, "%s: no CUDA device: %s\n", prog, d.reason.c_str());
    return std::nullopt;
  }
  std::printf("%s: %s (compute %d.%d, %.1f GiB), tau %.0e, median of %d %s\n", prog, d.name.c_str(), d.computeMajor,
              d.computeMinor, d.memoryGiB, tau, n, what);
  return d;
}

/// The median of the samples (the upper one of an even count; 0 for none): what every GPU figure reports.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace fplay::bench
