// subprocess.h — run another program and collect what it prints: facepack report renders its heatmaps with
// `faceplay --headless` (the player's own EGL renderer) this way, so facepack links no GL. posix_spawn, no shell.
#pragma once
#include <string>
#include <vector>

namespace fplay::app {

struct ProcessResult {
  int exitCode = -1;     ///< the exit status; 128 + signal when killed by one
  std::string output;    ///< stdout and stderr, interleaved as written
};

/// argv[0] is the program path (not searched on PATH). Throws FileError naming it when it cannot be started.
ProcessResult runProcess(const std::vector<std::string>& argv);

/// The first executable regular file among `candidates`, else "" (no PATH search).
std::string firstExecutable(const std::vector<std::string>& candidates);

/// Directory of the running executable (/proc/self/exe), "" when unknown.
std::string selfDirectory();

}  // namespace fplay::app
