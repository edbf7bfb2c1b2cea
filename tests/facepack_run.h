// facepack_run.h — runs the facepack executable (FPLAY_FACEPACK_EXE, set by the CLI test targets) through
// std::system, for the end-to-end tests in tests/cli and tests/shared: exit status, stdout and stderr.
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "core/file_io.h"

namespace fplay::test {

struct FacepackResult {
  int code = -1;         ///< exit status, or 128 + the signal that ended it
  std::string out, err;  ///< what it wrote to stdout and stderr
};

/// `facepack <args>` (args are passed to the shell as written: quote paths), with its output captured in
/// dir/stdout.txt and dir/stderr.txt.
inline FacepackResult facepack(const std::string& args, const std::string& dir) {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string cmd = std::string("\"") + FPLAY_FACEPACK_EXE + "\" " + args + " > \"" + out + "\" 2> \"" + err + "\"";
  const int rc = std::system(cmd.c_str());
  FacepackResult r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  r.out = core::readFileText(out);
  r.err = core::readFileText(err);
  return r;
}

/// "\"path\"" for a shell command line.
inline std::string arg(const std::string& path) { return "\"" + path + "\""; }

}  // namespace fplay::test
