// command_registry.h — facepack subcommands register themselves here, one .cpp per subcommand
// (cmd_import.cpp, cmd_info.cpp, cmd_compress.cpp, ...). main.cpp builds the CLI11 app from the registry.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace fplay::app {

struct Command {
  std::string name;
  std::string help;
  /// Adds options to `sub` and sets its callback. The callback throws on error (main prints and exits 1).
  std::function<void(CLI::App& sub)> setup;
};

std::vector<Command>& commandRegistry();

struct RegisterCommand {
  RegisterCommand(std::string name, std::string help, std::function<void(CLI::App&)> setup) {
    commandRegistry().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

}  // namespace fplay::app
