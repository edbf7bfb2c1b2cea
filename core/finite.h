// finite.h — finiteness checks that never raise floating-point exceptions. Eigen's allFinite() computes x - x,
// which raises FE_INVALID on ±inf and so traps in the Debug test builds (tests/main_core.cpp enables FP traps);
// these test the exponent bits instead. O(n), vectorizable.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace fplay::core {

/// True when none of the n floats is NaN or ±inf.
inline bool allFinite(const float* p, std::size_t n) {
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t u;
    std::memcpy(&u, p + i, sizeof u);
    bad |= static_cast<std::uint32_t>((u & 0x7f800000u) == 0x7f800000u);
  }
  return bad == 0;
}

/// Same for any dense Eigen float matrix or vector with contiguous storage.
template <class M>
bool allFinite(const M& m) {
  return allFinite(m.data(), static_cast<std::size_t>(m.size()));
}

}  // namespace fplay::core
