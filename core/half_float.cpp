// half_float.cpp — fp16 / bf16 encode and decode (half_float.h); the bulk fp16 decode has F16C and AVX-512 builds.
#include "core/half_float.h"

#include <cstring>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/error.h"

namespace fplay::core {

std::uint16_t floatToHalf(float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u;
  const std::uint32_t absx = x & 0x7fffffffu;
  if (absx >= 0x7f800000u) return static_cast<std::uint16_t>(sign | (absx > 0x7f800000u ? 0x7e00u : 0x7c00u));
  if (absx >= 0x477ff000u) return static_cast<std::uint16_t>(sign | 0x7c00u);  // rounds to >= 65520: inf
  if (absx < 0x38800000u) {                                                     // below 2^-14: subnormal half
    if (absx < 0x33000000u) return static_cast<std::uint16_t>(sign);            // below 2^-25: rounds to 0
    const std::uint32_t e = absx >> 23;
    const std::uint32_t m = (absx & 0x7fffffu) | 0x800000u;
    const int shift = static_cast<int>(126 - e);  // 14..24+
    std::uint32_t h = m >> shift;
    const std::uint32_t rem = m & ((1u << shift) - 1u), half = 1u << (shift - 1);
    if (rem > half || (rem == half && (h & 1u))) ++h;
    return static_cast<std::uint16_t>(sign | h);
  }
  std::uint32_t h = absx - 0x38000000u;  // rebias exponent 127 → 15 (mantissa stays in the low 23 bits)
  h = (h + 0xfffu + ((h >> 13) & 1u)) >> 13;
  return static_cast<std::uint16_t>(sign | h);
}

float halfToFloat(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  const std::uint32_t e = (h >> 10) & 0x1fu, m = h & 0x3ffu;
  std::uint32_t x;
  if (e == 0) {
    if (m == 0) {
      x = sign;
    } else {
      const float f = static_cast<float>(m) * 5.9604644775390625e-08f;  // m · 2^-24
      std::memcpy(&x, &f, 4);
      x |= sign;
    }
  } else if (e == 31) {
    x = sign | 0x7f800000u | (m << 13);
  } else {
    x = sign | ((e + 112u) << 23) | (m << 13);
  }
  float f;
  std::memcpy(&f, &x, 4);
  return f;
}

std::uint16_t floatToBf16(float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  if ((x & 0x7fffffffu) > 0x7f800000u) return static_cast<std::uint16_t>((x >> 16) | 0x40u);  // quiet NaN
  x += 0x7fffu + ((x >> 16) & 1u);  // round to nearest even (overflow carries into inf)
  return static_cast<std::uint16_t>(x >> 16);
}

namespace {
/// halfToFloat without the subnormal branch's int → float conversion (F. Giesen's exact decode): rebias the exponent,
/// then fix up inf / NaN, and zero / subnormals by one exact float subtraction of 2^-14. Same bits as halfToFloat.
inline float halfToFloatFast(std::uint16_t h) {
  constexpr std::uint32_t kShiftedExp = 0x7c00u << 13;
  std::uint32_t o = (static_cast<std::uint32_t>(h) & 0x7fffu) << 13;
  const std::uint32_t exp = kShiftedExp & o;
  o += (127u - 15u) << 23;
  if (exp == kShiftedExp) {
    o += (128u - 16u) << 23;  // inf / NaN
  } else if (exp == 0) {      // zero / subnormal: (1.m · 2^-14) − 2^-14 = 0.m · 2^-14, exact
    o += 1u << 23;
    constexpr std::uint32_t kMagic = 113u << 23;
    float f, magic;
    std::memcpy(&f, &o, 4);
    std::memcpy(&magic, &kMagic, 4);
    f -= magic;
    std::memcpy(&o, &f, 4);
  }
  o |= (static_cast<std::uint32_t>(h) & 0x8000u) << 16;
  float out;
  std::memcpy(&out, &o, 4);
  return out;
}

void decodeHalfScalar(const std::uint16_t* in, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = halfToFloatFast(in[i]);
}

#if defined(__x86_64__)
__attribute__((target("avx,f16c"))) void decodeHalfF16c(const std::uint16_t* in, float* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
  decodeHalfScalar(in + i, out + i, n - i);
}
// _mm512_cvtph_ps starts from GCC 12's self-initialized _mm512_undefined_ps: a false maybe-uninitialized warning.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((target("avx512f"))) void decodeHalfAvx512(const std::uint16_t* in, float* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16)
    _mm512_storeu_ps(out + i, _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + i))));
  decodeHalfScalar(in + i, out + i, n - i);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif
}  // namespace

void decodeHalf(SimdLevel level, const std::uint16_t* in, float* out, std::size_t n) {
  requireSimd(level, "decodeHalf");
#if defined(__x86_64__)
  if (level == SimdLevel::Avx512) return decodeHalfAvx512(in, out, n);
  if (level == SimdLevel::Avx2) return decodeHalfF16c(in, out, n);
#endif
  decodeHalfScalar(in, out, n);
}

void decodeHalf(const std::uint16_t* in, float* out, std::size_t n) {
#if defined(__x86_64__)
  const SimdLevel level = simdLevel();
  if (level == SimdLevel::Avx512) return decodeHalfAvx512(in, out, n);
  if (level == SimdLevel::Avx2) return decodeHalfF16c(in, out, n);
#endif
  decodeHalfScalar(in, out, n);
}

void decodeBf16(const std::uint16_t* in, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = bf16ToFloat(in[i]);
}

std::uint16_t encodeHalf(Precision p, float f) {
  FPLAY_ASSERT(p != Precision::F32, "encodeHalf: a half precision");
  return p == Precision::F16 ? floatToHalf(f) : floatToBf16(f);
}

float decodeHalf(Precision p, std::uint16_t h) {
  FPLAY_ASSERT(p != Precision::F32, "decodeHalf: a half precision");
  return p == Precision::F16 ? halfToFloat(h) : bf16ToFloat(h);
}

bool halfIsFinite(Precision p, std::uint16_t h) {
  return p == Precision::F16 ? ((h >> 10) & 0x1fu) != 0x1fu : ((h >> 7) & 0xffu) != 0xffu;
}

void decodeHalves(Precision p, const void* src, std::size_t n, float* dst) {
  FPLAY_ASSERT(p != Precision::F32, "decodeHalves: a half precision");
  if (reinterpret_cast<std::uintptr_t>(src) % alignof(std::uint16_t) == 0) {
    const auto* h = static_cast<const std::uint16_t*>(src);
    return p == Precision::F16 ? decodeHalf(h, dst, n) : decodeBf16(h, dst, n);
  }
  const unsigned char* s = static_cast<const unsigned char*>(src);
  for (std::size_t i = 0; i < n; ++i) {
    const auto h = static_cast<std::uint16_t>(s[2 * i] | s[2 * i + 1] << 8);
    dst[i] = decodeHalf(p, h);
  }
}

}  // namespace fplay::core
