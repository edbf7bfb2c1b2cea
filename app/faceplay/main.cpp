// main.cpp — faceplay entry: CLI → AppOptions → headless render or the windowed player (app_window.h).
// Key bindings are printed by --help and listed in docs/player.md.
#include <iostream>

#include "app/faceplay/app_options.h"
#include "app/faceplay/app_window.h"
#include "app/faceplay/headless.h"

int main(int argc, char** argv) {
  const fplay::app::ParsedArgs args = fplay::app::parseAppOptions(argc, argv);
  if (args.exitCode) {
    (*args.exitCode == 0 ? std::cout : std::cerr) << args.message;
    return *args.exitCode;
  }
  if (args.options.headless) return fplay::app::runHeadless(args.options, std::cout, std::cerr);
  return fplay::app::runWindow(args.options, std::cerr);
}
