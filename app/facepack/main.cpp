// facepack — offline tool: import rigs and clips, report on them, compress them to .hss, verify and benchmark.
// Each subcommand lives in its own cmd_*.cpp and registers itself in command_registry.h.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "app/facepack/command_registry.h"

namespace fplay::app {
std::vector<Command>& commandRegistry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace fplay::app

int main(int argc, char** argv) {
  using namespace fplay::app;
  CLI::App cli{"facepack: import, inspect and compress FacePlay blendshape rigs"};
  cli.require_subcommand(1);
  auto& registry = commandRegistry();
  std::sort(registry.begin(), registry.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  for (auto& cmd : registry) {
    CLI::App* sub = cli.add_subcommand(cmd.name, cmd.help);
    cmd.setup(*sub);
  }
  // CLI11 answers an unknown first word with "A subcommand is required"; name it and list the valid ones instead.
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(registry.begin(), registry.end(), [&](const Command& c) { return c.name == argv[1]; })) {
    std::string names;
    for (const auto& cmd : registry) names += (names.empty() ? "" : ", ") + cmd.name;
    return cli.exit(CLI::ExtrasError("unknown subcommand \"" + std::string(argv[1]) + "\": expected one of " + names,
                                     CLI::ExitCodes::ExtrasError));
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facepack: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
