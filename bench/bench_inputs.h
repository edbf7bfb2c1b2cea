// bench_inputs.h — the benchmarks' inputs: the extracted ICT folder, the paper-scale synthetic rig, and the one
// parsing of the rig options the bench mains share (--ict, --synth, --no-synth, --tau; --vertices, --targets,
// --density, --seed of a generated matrix).
#pragma once
#include <CLI/CLI.hpp>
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

/// The real rigs a bench runs on: ICT-FaceKit and the paper-scale synthetic rig built from it.
struct RigInputs {
  std::string ict = defaultIctDir();  ///< --ict: the FaceXModel folder
  std::string synth;                  ///< --synth: a facepack synth .glb ("" = generated from ICT in-process)
  bool noSynth = false;               ///< --no-synth: ICT only
  float tau = 1e-3f;                  ///< --tau: the HSS tolerance
};
enum RigOption : unsigned { kIctOption = 1, kSynthOption = 2, kNoSynthOption = 4, kTauOption = 8 };
inline constexpr unsigned kAllRigOptions = kIctOption | kSynthOption | kNoSynthOption | kTauOption;

/// Adds the options named in `which` (RigOption bits), one text each, to `cli`.
inline void addRigOptions(CLI::App& cli, RigInputs& in, unsigned which = kAllRigOptions) {
  if (which & kIctOption) cli.add_option("--ict", in.ict, "ICT-FaceKit FaceXModel folder");
  if (which & kSynthOption)
    cli.add_option("--synth", in.synth, "paper-scale synthetic rig (.glb from facepack synth); default: generated "
                                        "in-process from ICT");
  if (which & kNoSynthOption) cli.add_flag("--no-synth", in.noSynth, "ICT only");
  if (which & kTauOption) cli.add_option("--tau", in.tau, "HSS tolerance");
}

/// A generated blendshape-like matrix: 3V x T, each target moving about `density` of the vertices.
struct MatrixInputs {
  int vertices = 45000;  ///< --vertices: V (rows = 3V)
  int targets = 720;     ///< --targets: T (columns)
  double density = 0.3;  ///< --density: fraction of vertices (nonzero 3-row blocks) each target moves
  unsigned seed = 1;     ///< --seed: the generator's seed
};

/// Adds --vertices, --targets, --density and --seed (checked: V, T >= 1, density in [0, 1]).
inline void addMatrixOptions(CLI::App& cli, MatrixInputs& in) {
  cli.add_option("--vertices", in.vertices, "V (rows = 3V)")->check(CLI::PositiveNumber);
  cli.add_option("--targets", in.targets, "T (columns)")->check(CLI::PositiveNumber);
  cli.add_option("--density", in.density, "fraction of vertices each target moves")->check(CLI::Range(0.0, 1.0));
  cli.add_option("--seed", in.seed, "generator seed");
}

}  // namespace fplay::bench
