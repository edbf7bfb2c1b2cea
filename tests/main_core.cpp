// main_core.cpp — Catch2 main for the core tests: configures only (FP traps in Debug builds, STYLE.md §6).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#if !defined(NDEBUG) && defined(__linux__)
#include <fenv.h>
#endif

int main(int argc, char* argv[]) {
#if !defined(NDEBUG) && defined(__linux__)
  feenableexcept(FE_INVALID | FE_DIVBYZERO);
#endif
  return Catch::Session().run(argc, argv);
}
