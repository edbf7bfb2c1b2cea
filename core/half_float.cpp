// half_float.cpp — fp16 / bf16 codecs (half_float.h).
#include "core/half_float.h"

#include <cstring>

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
  x += 0x7fffu + ((x >> 16) & 1u);  // round to nearest even (overflow rounds to inf)
  return static_cast<std::uint16_t>(x >> 16);
}

float bf16ToFloat(std::uint16_t h) {
  const std::uint32_t x = static_cast<std::uint32_t>(h) << 16;
  float f;
  std::memcpy(&f, &x, 4);
  return f;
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
  const unsigned char* s = static_cast<const unsigned char*>(src);
  if (p == Precision::BF16) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t x = (static_cast<std::uint32_t>(s[2 * i]) | static_cast<std::uint32_t>(s[2 * i + 1]) << 8) << 16;
      std::memcpy(dst + i, &x, 4);
    }
    return;
  }
  // fp16 → fp32 without branches: the magnitude bits shifted into a float's exponent/mantissa position are the
  // value times 2^-112 (normal and subnormal halves alike, exactly), so one multiply by 2^112 rebiases them. Finite
  // halves only (validated on load); inf / NaN would decode to large finite values.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t h = static_cast<std::uint32_t>(s[2 * i]) | static_cast<std::uint32_t>(s[2 * i + 1]) << 8;
    const std::uint32_t mag = (h & 0x7fffu) << 13;
    float f;
    std::memcpy(&f, &mag, 4);
    f *= 5.192296858534828e+33f;  // 2^112
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    bits |= (h & 0x8000u) << 16;
    std::memcpy(dst + i, &bits, 4);
  }
}

}  // namespace fplay::core
