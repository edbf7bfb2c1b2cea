// simd_level.h — which instruction-set build of the CPU hot kernels runs (gemv_kernels.h, half_float.h): the
// Release build is baseline x86-64 (SSE2) so the binary runs everywhere, and the kernels carry AVX2+FMA and
// AVX-512 clones chosen at run time from the CPU (GCC function target attributes + __builtin_cpu_supports).
//
//   Portable  the build's own flags (x86-64: SSE2; with -DFPLAY_NATIVE=ON: -march=native)
//   Avx2      AVX2 + FMA + F16C (x86-64-v3)
//   Avx512    AVX-512 F/BW/DQ/VL (x86-64-v4)
// On a non-x86 build only Portable exists. Every level computes the same products; they differ by float
// rounding only (FMA, summation order of the lanes): tests/core/gemv_kernels_test.cpp compares each supported
// level with Portable.
#pragma once
#include <string>
#include <vector>

#include "core/enum_names.h"

namespace fplay::core {

enum class SimdLevel { Portable, Avx2, Avx512 };

inline constexpr EnumName<SimdLevel> kSimdLevelNames[] = {
    {SimdLevel::Portable, "portable"}, {SimdLevel::Avx2, "avx2"}, {SimdLevel::Avx512, "avx512"}};

/// True when this CPU (and this build) can run level l. Portable: always.
bool simdSupported(SimdLevel l);
/// Throws InvalidInput "<who>: level \"<name>\": not supported by this CPU" unless simdSupported(l).
void requireSimd(SimdLevel l, const std::string& who);
/// Every supported level, Portable first.
std::vector<SimdLevel> supportedSimdLevels();
/// The level the kernels use: the best supported one, unless the environment variable FPLAY_SIMD names another
/// supported level (portable / avx2 / avx512; read once) or setSimdLevel chose one.
SimdLevel simdLevel();
/// Chooses the kernels' level for the whole process (tests, benchmarks). Throws InvalidInput naming the level when
/// this CPU cannot run it. Not meant to be called while other threads run kernels (they may see either level).
void setSimdLevel(SimdLevel l);

}  // namespace fplay::core
