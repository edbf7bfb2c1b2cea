// simd_level.cpp — CPU feature detection and the process-wide kernel level (simd_level.h).
#include "core/simd_level.h"

#include <atomic>
#include <cstdlib>
#include <string>
#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

#include "core/error.h"

namespace fplay::core {

#if defined(__x86_64__) || defined(__i386__)
namespace {
/// F16C from CPUID leaf 1 (ECX bit 29): clang 14's __builtin_cpu_supports has no "f16c" (the fuzz build is clang).
bool hasF16c() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  return __get_cpuid(1, &a, &b, &c, &d) != 0 && (c & bit_F16C) != 0;
}
}  // namespace
#endif

bool simdSupported(SimdLevel l) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  switch (l) {
    case SimdLevel::Portable: return true;
    case SimdLevel::Avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && hasF16c();
    case SimdLevel::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  }
  return false;
#else
  return l == SimdLevel::Portable;
#endif
}

std::vector<SimdLevel> supportedSimdLevels() {
  std::vector<SimdLevel> out;
  for (const auto& e : kSimdLevelNames)
    if (simdSupported(e.value)) out.push_back(e.value);
  return out;
}

namespace {
SimdLevel initialLevel() {
  if (const char* env = std::getenv("FPLAY_SIMD")) {
    const SimdLevel l = parseEnum(kSimdLevelNames, env, "FPLAY_SIMD");
    if (simdSupported(l)) return l;
  }
  return supportedSimdLevels().back();
}
std::atomic<int>& levelSlot() {
  static std::atomic<int> slot{static_cast<int>(initialLevel())};
  return slot;
}
}  // namespace

SimdLevel simdLevel() { return static_cast<SimdLevel>(levelSlot().load(std::memory_order_relaxed)); }

void requireSimd(SimdLevel l, const std::string& who) {
  if (!simdSupported(l))
    throw InvalidInput(who + ": level \"" + enumName(kSimdLevelNames, l) + "\": not supported by this CPU");
}

void setSimdLevel(SimdLevel l) {
  requireSimd(l, "setSimdLevel");
  levelSlot().store(static_cast<int>(l), std::memory_order_relaxed);
}

}  // namespace fplay::core
