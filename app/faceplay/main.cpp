// main.cpp — faceplay entry: CLI → AppOptions → headless render or the windowed player (app_window.h).
// Key bindings are printed by --help and listed in docs/player.md.
#include <unistd.h>

#include <cstdlib>
#include <iostream>

#include "app/faceplay/app_options.h"
#include "app/faceplay/app_window.h"
#include "app/faceplay/headless.h"
#include "app/faceplay/review_window.h"

int main(int argc, char** argv) {
  // OpenMP workers that spin-wait between parallel regions starve the GL driver's threads (llvmpipe rasterizes on
  // the CPU; NVIDIA's driver has a submission thread): measured on the 2-core CI VM, demo rig hss-banded went from
  // 7 to 60 fps headless with passive waiting. libgomp reads OMP_WAIT_POLICY once at load time, so when the user
  // has not chosen a policy we set PASSIVE and re-exec ourselves (falling through if exec fails).
  if (!std::getenv("OMP_WAIT_POLICY") && setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0) execv("/proc/self/exe", argv);
  const fplay::app::ParsedArgs args = fplay::app::parseAppOptions(argc, argv);
  if (args.exitCode) {
    (*args.exitCode == 0 ? std::cout : std::cerr) << args.message;
    return *args.exitCode;
  }
  if (args.options.headless) return fplay::app::runHeadless(args.options, std::cout, std::cerr);
  if (args.options.review) return fplay::app::runReviewWindow(args.options, std::cout, std::cerr);
  return fplay::app::runWindow(args.options, std::cerr);
}
