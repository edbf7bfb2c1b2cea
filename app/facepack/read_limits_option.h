// read_limits_option.h — facepack's --max-vertices / --max-targets (core::ReadLimits, bounded_read.h): the caps on
// what a rig file may ask for without storing it (glTF accessors without bufferView, V and T). Defaults fit 24 GB.
#pragma once
#include <CLI/CLI.hpp>

#include "core/bounded_read.h"

namespace fplay::app {

inline void addReadLimitOptions(CLI::App& sub, core::ReadLimits& limits) {
  sub.add_option("--max-vertices", limits.maxVertices,
                 "refuse rigs of more vertices (and accessors without data of more elements); default 1000000")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000'000}));
  sub.add_option("--max-targets", limits.maxTargets, "refuse rigs of more morph targets or identity modes; default 2000")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000'000}));
}

}  // namespace fplay::app
