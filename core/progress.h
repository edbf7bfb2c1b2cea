// progress.h — how long-running core work (import, reordering, HSS build, synth) reports progress.
// core never prints: callers pass a Progress; the CLI draws a bar, the app a progress popup, tests pass nothing.
#pragma once
#include <functional>
#include <string>

namespace fplay::core {

/// Called with the current stage name and the fraction done in that stage, in [0,1]. May be empty.
using Progress = std::function<void(const std::string& stage, double fraction)>;

inline void report(const Progress& progress, const std::string& stage, double fraction) {
  if (progress) progress(stage, fraction);
}

}  // namespace fplay::core
