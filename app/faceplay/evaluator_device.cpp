// evaluator_device.cpp — --device cpu|cuda|auto → CpuFrameEvaluator or CudaFrameEvaluator (evaluator_device.h).
#include "app/faceplay/evaluator_device.h"

#include <stdexcept>

#include "core/error.h"
#ifdef FPLAY_HAVE_CUDA
#include "app/faceplay/cuda_frame_evaluator.h"
#include "gpu/device_info.h"
#endif

namespace fplay::app {

namespace {
/// Why this process cannot use CUDA ("" when it can). The device query runs once.
const std::string& cudaUnavailableReason() {
#ifdef FPLAY_HAVE_CUDA
  static const std::string reason = [] {
    const gpu::DeviceInfo d = gpu::deviceInfo();
    return d.available ? std::string() : "no CUDA device: " + d.reason;
  }();
#else
  static const std::string reason = "this build has no CUDA (configured without nvcc or with FPLAY_WITH_CUDA=OFF)";
#endif
  return reason;
}

void checkDevice(const std::string& device) {
  for (const auto& d : deviceChoices())
    if (d == device) return;
  throw InvalidInput("device: expected one of cpu, cuda, auto, got \"" + device + "\"");
}
}  // namespace

const std::vector<std::string>& deviceChoices() {
  static const std::vector<std::string> c = {"cpu", "cuda", "auto"};
  return c;
}

bool wantsCuda(const std::string& device, core::Representation representation) {
  checkDevice(device);
  if (device == "cpu") return false;
#ifdef FPLAY_HAVE_CUDA
  if (!core::traits(representation).cudaRuns) return false;
  return device == "cuda" || cudaUnavailableReason().empty();
#else
  (void)representation;
  return device == "cuda";
#endif
}

std::unique_ptr<FrameEvaluator> makeFrameEvaluator(const std::string& device, const core::Rig& rig,
                                                   RepresentationSet& reps, core::Representation representation,
                                                   std::string* note) {
  if (note) note->clear();
  checkDevice(device);
  if (device == "cuda" && !cudaUnavailableReason().empty())
    throw std::runtime_error("--device cuda: " + cudaUnavailableReason());
  const core::BlendshapeOperator& M = reps.get(representation);
  if (wantsCuda(device, representation)) {
#ifdef FPLAY_HAVE_CUDA
    try {
      return std::make_unique<CudaFrameEvaluator>(rig, M, reps.hssMatrix(representation), &reps.dense());
    } catch (const std::exception& e) {
      if (device == "cuda") throw;
      if (note) *note = std::string("CUDA evaluator unavailable, using the CPU: ") + e.what();
    }
#endif
  } else if (device == "cuda" && note) {
    *note = std::string("representation \"") + core::representationName(representation) +
            "\" has no CUDA path (CUDA runs " + core::cudaRepresentationNames() + "): CPU";
  }
  return std::make_unique<CpuFrameEvaluator>(rig, M, &reps.dense());
}

}  // namespace fplay::app
