// bounded_read.h — the checks that keep a reader of an untrusted file inside the file and inside its C++ types:
// size arithmetic that cannot wrap, float → integer conversions that cannot be undefined, and ReadLimits, the
// documented caps on what a file may ask for without paying for it in bytes (docs/rig-format.md "Limits").
//
//   span(offset, count, stride, elem) = offset + (count − 1)·stride + elem   bytes an accessor-like read touches
//
// Every function here is O(1); none allocates.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace fplay::core {

/// Caps on counts a file can declare without storing the data: a glTF accessor without a bufferView (all zeros, as
/// the spec allows) or one accessor shared by many morph targets costs a few bytes of JSON but V or V·T floats of
/// memory. Readers refuse more, naming the file, the element and the size (facepack: --max-vertices, --max-targets).
/// Defaults: B at both limits is 3·10⁶ x 2,000 float32 = 24 GB, the most a rig may ask for.
struct ReadLimits {
  std::size_t maxVertices = 1'000'000;  ///< V of a rig; also the elements of any accessor without a bufferView
  std::size_t maxTargets = 2'000;       ///< T (morph targets) of a rig; also its identity modes K

  /// 12 · maxVertices · maxTargets: bytes of B (3V x T float32) at both limits; the identity basis (12 · V · K
  /// bytes) must fit in it too.
  std::size_t matrixBytes() const { return 12 * maxVertices * maxTargets; }
  /// Throws InvalidInput unless both limits are in [1, 10⁹] and matrixBytes() does not overflow (names `what`).
  void validate(const std::string& what) const;
};

/// Largest |value| a reader accepts for a control value x or a clip coefficient (Live Link CSV, pose JSON): controls
/// live in [0, 1] (head and eye rotations in radians); anything this far outside is a broken file, and values of
/// 1e30 would overflow f(x)'s products to inf further down the pipeline.
constexpr float kMaxControlMagnitude = 1000.0f;

/// a · b, or nullopt when it overflows size_t.
inline std::optional<std::size_t> checkedMul(std::size_t a, std::size_t b) {
  std::size_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}
/// a + b, or nullopt when it overflows size_t.
inline std::optional<std::size_t> checkedAdd(std::size_t a, std::size_t b) {
  std::size_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

/// span(offset, count, stride, elem) above (0 when count = 0), or nullopt when it overflows size_t.
inline std::optional<std::size_t> checkedSpan(std::size_t offset, std::size_t count, std::size_t stride,
                                              std::size_t elemBytes) {
  if (count == 0) return offset;
  const auto steps = checkedMul(count - 1, stride);
  if (!steps) return std::nullopt;
  const auto last = checkedAdd(offset, *steps);
  if (!last) return std::nullopt;
  return checkedAdd(*last, elemBytes);
}

/// True when block [offset, offset + size) lies inside [0, total) (no overflow: size ≤ total and offset ≤ total − size).
inline bool rangeInside(std::uint64_t offset, std::uint64_t size, std::uint64_t total) {
  return size <= total && offset <= total - size;
}

/// v as an integer of [lo, hi] when v is finite, integral-valued and in range; nullopt otherwise (never UB, never
/// raises a floating-point exception: NaN and ±inf fail the range compare without arithmetic).
inline std::optional<long long> integralValue(double v, long long lo, long long hi) {
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi))) return std::nullopt;  // also NaN
  const auto i = static_cast<long long>(v);  // in range, so defined
  if (static_cast<double>(i) != v) return std::nullopt;
  return i;
}

/// True when the double fits a float without overflow (|v| ≤ FLT_MAX; NaN is false).
inline bool fitsFloat(double v) {
  return v >= -static_cast<double>(std::numeric_limits<float>::max()) &&
         v <= static_cast<double>(std::numeric_limits<float>::max());
}

}  // namespace fplay::core
