// evaluator_device.h — which FrameEvaluator the player builds for a representation: `--device cpu|cuda|auto`
// (docs/player.md, "Evaluation interface"). The window, the headless renderer and the benchmark all go through
// makeFrameEvaluator, so they choose alike.
//   cpu    CpuFrameEvaluator, always
//   cuda   CudaFrameEvaluator for the representations it runs (core/representation.h cudaRuns: dense, hss,
//          hss-banded); an error when the build has
//          no CUDA or there is no device. Other representations run on the CPU (device() and *note say so).
//   auto   (default) CUDA when the build has it, a device is present and the representation runs there; else CPU —
//          and CPU too when building the CUDA evaluator fails (the reason goes to *note)
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/representation_set.h"

namespace fplay::app {

/// "cpu", "cuda", "auto": the values --device accepts.
const std::vector<std::string>& deviceChoices();

/// True when makeFrameEvaluator(device, ..., representation) would build a CudaFrameEvaluator (or try to).
bool wantsCuda(const std::string& device, core::Representation representation);

/// Builds the evaluator of reps.get(representation) (with the dense heatmap reference). rig and reps must outlive
/// it. Throws InvalidInput for a device outside deviceChoices(), std::runtime_error for --device cuda without CUDA
/// (build or device), and what the evaluators throw. note (optional): why CUDA was wanted and not used, else "".
std::unique_ptr<FrameEvaluator> makeFrameEvaluator(const std::string& device, const core::Rig& rig,
                                                   RepresentationSet& reps, core::Representation representation,
                                                   std::string* note = nullptr);

}  // namespace fplay::app
