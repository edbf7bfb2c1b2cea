// simd_level.cpp — CPU feature detection and the process-wide kernel level (simd_level.h).
#include "core/simd_level.h"

#include <atomic>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace fplay::core {

bool simdSupported(SimdLevel l) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  switch (l) {
    case SimdLevel::Portable: return true;
    case SimdLevel::Avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c");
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
