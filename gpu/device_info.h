// device_info.h — which CUDA device (if any) FacePlay can use; the player's stats panel and the GPU tests ask.
#pragma once
#include <string>

namespace fplay::gpu {

struct DeviceInfo {
  bool available = false;   ///< a CUDA device is present and the runtime initialised
  std::string name;         ///< e.g. "NVIDIA H100 80GB HBM3"
  std::string reason;       ///< why not available (driver missing, no device, ...)
  int computeMajor = 0, computeMinor = 0;
  double memoryGiB = 0.0;
};

/// Queries device 0. Never throws: a machine without a GPU gets available = false and a reason.
DeviceInfo deviceInfo();

}  // namespace fplay::gpu
