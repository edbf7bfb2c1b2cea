// bench_inputs.h — the benchmarks' default inputs: the extracted ICT folder and the paper-scale synthetic rig.
#pragma once
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/rig_io.h"
#include "core/synth_rig.h"

namespace fplay::bench {

/// The ICT-FaceKit folder the build extracted (<build>/_data/ict/ict-facekit/FaceXModel), found from this
/// executable's path (<build>/bench/<exe>); "" when /proc/self/exe cannot be read.
inline std::string defaultIctDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "" : (exe.parent_path().parent_path() / "_data/ict/ict-facekit/FaceXModel").string();
}

/// The paper-scale SYNTHETIC rig: loaded from `path` (a facepack synth .glb) when given, else generated in-process
/// from the ICT rig with the default SynthOptions (prints how long that took).
inline core::Rig loadOrMakeSynthRig(const std::string& path, const core::Rig& ict) {
  if (!path.empty()) return core::loadRig(path);
  const auto t0 = std::chrono::steady_clock::now();
  core::Rig r = core::makeSynthRig(ict);
  std::printf("\n(generated the synthetic rig in %.1f s)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

}  // namespace fplay::bench
