// half_float.h — IEEE binary16 (fp16) and bfloat16 (bf16) storage for float data: one-value encode / decode, and
// the bulk decode the matvecs use (sparse_operators.h's vblock-fp16; HSS blocks stored in fp16 / bf16), chosen at
// run time (simd_level.h): F16C (8 halves per instruction) or AVX-512 (16) where the CPU has them, else scalar.
//
//   half:  1 sign, 5 exponent (bias 15), 10 mantissa bits; normals 2^-14 .. 65504, subnormals down to 2^-24
//   bf16:  the top 16 bits of a float (8 exponent bits: the float range, 8 significant bits)
//
// Every decode here is exact (each half / bf16 is a float): the bulk decoders give bit-identical results at every
// level for all finite and infinite inputs (tests/core/half_float_test.cpp). NaNs stay NaNs, but F16C raises
// FE_INVALID on a signaling NaN half: stored data are finite.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/simd_level.h"

namespace fplay::core {

/// Storage precision of a block of values: float32, IEEE binary16, or bfloat16 (hss_precision.h; issue 11 item 4).
enum class Precision : std::uint8_t { F32, F16, BF16 };

/// Round to nearest even; overflow → ±inf; NaN → a quiet NaN.
std::uint16_t floatToHalf(float f);
/// Exact (subnormals included).
float halfToFloat(std::uint16_t h);

/// Round to nearest even (the top 16 bits of f after rounding); NaN → a quiet NaN.
std::uint16_t floatToBf16(float f);
/// Exact: the bits shifted up.
inline float bf16ToFloat(std::uint16_t b) {
  const std::uint32_t x = static_cast<std::uint32_t>(b) << 16;
  float f;
  __builtin_memcpy(&f, &x, 4);
  return f;
}

/// out[i] = halfToFloat(in[i]), i < n, at simdLevel() (or the given level; InvalidInput when unsupported).
/// Cost: n / 8 (F16C) or n / 16 (AVX-512) conversions; in and out must not overlap.
void decodeHalf(const std::uint16_t* in, float* out, std::size_t n);
void decodeHalf(SimdLevel level, const std::uint16_t* in, float* out, std::size_t n);

/// out[i] = bf16ToFloat(in[i]), i < n (a shift: the compiler vectorizes it at any level).
void decodeBf16(const std::uint16_t* in, float* out, std::size_t n);

/// Encode / decode one value in the given half precision (F16 or BF16; F32 is not a half precision → AssertionError).
std::uint16_t encodeHalf(Precision p, float f);
float decodeHalf(Precision p, std::uint16_t h);

/// dst[i] = value i of the n little-endian 16-bit values at src (any alignment), in precision p (F16 or BF16):
/// the bulk decoders above when src is 2-byte aligned, else one value at a time (same floats).
void decodeHalves(Precision p, const void* src, std::size_t n, float* dst);

/// Whether a stored half value is finite (fp16: exponent != 31; bf16: exponent != 255).
bool halfIsFinite(Precision p, std::uint16_t h);

}  // namespace fplay::core
