// gltf_validator.h — runs the Khronos glTF-Validator (npm package gltf-validator, through node and
// tests/tools/gltf_validate.js) on a file and returns its counts and messages. `available()` says whether node and
// the package are there (scripts/install-deps.sh installs them); tests that need it exit 77 (Skipped) with a
// message when not, never pass silently.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/file_io.h"

namespace fplay::test {

struct ValidatorReport {
  bool ran = false;
  int errors = -1, warnings = -1;
  std::string text;  ///< the whole output (first line: counts; then one line per error / warning)
};

/// NODE_PATH=<npm root -g> node tests/tools/gltf_validate.js <path>, output captured in dir/validator.txt.
inline ValidatorReport validateGltf(const std::string& path, const std::string& dir) {
  const std::string out = dir + "/validator.txt";
  const std::string cmd = "NODE_PATH=\"$(npm root -g 2>/dev/null)\" node \"" + std::string(FPLAY_SOURCE_DIR) +
                          "/tests/tools/gltf_validate.js\" \"" + path + "\" > \"" + out + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  ValidatorReport r;
  r.text = core::readFileText(out);
  if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0) return r;
  r.ran = std::sscanf(r.text.c_str(), "errors=%d warnings=%d", &r.errors, &r.warnings) == 2;
  return r;
}

/// Whether node and gltf-validator run here (checked once).
inline bool validatorAvailable() {
  static const int ok = std::system("command -v node > /dev/null 2>&1 && NODE_PATH=\"$(npm root -g 2>/dev/null)\" "
                                    "node -e \"require('gltf-validator')\" > /dev/null 2>&1") == 0;
  return ok;
}

}  // namespace fplay::test
