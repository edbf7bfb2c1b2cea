// half_float.h — IEEE binary16 (fp16) and bfloat16 (bf16) scalar codecs and the bulk decode the HSS sweeps use for
// generators stored in half precision (hss_precision.h; issue 11 item 4).
//
//   fp16: 1 sign, 5 exponent, 10 mantissa bits. Round to nearest even; |x| >= 65520 → ±inf; subnormals kept.
//         Relative rounding error <= 2^-11 for normal values (|x| >= 2^-14), absolute <= 2^-25 below.
//   bf16: the top 16 bits of the float32 (1 sign, 8 exponent, 7 mantissa bits), rounded to nearest even.
//         Same range as float32; relative rounding error <= 2^-8.
// decodeHalves is a plain loop of integer ops and one multiply per value (no lookup table, no branch), written so
// the compiler vectorizes it; a build with F16C (cpuspeed's -DFPLAY_NATIVE / dispatch) may replace it with
// _mm256_cvtph_ps. Both decode to exactly the same floats.
#pragma once
#include <cstddef>
#include <cstdint>

namespace fplay::core {

/// Storage precision of a block of values: float32, IEEE binary16, or bfloat16.
enum class Precision : std::uint8_t { F32, F16, BF16 };

/// IEEE binary16 encode (round to nearest even, overflow → ±inf) and decode.
std::uint16_t floatToHalf(float f);
float halfToFloat(std::uint16_t h);
/// bfloat16 encode (round to nearest even; NaN stays NaN) and decode (exact).
std::uint16_t floatToBf16(float f);
float bf16ToFloat(std::uint16_t h);

/// Encode / decode in the given half precision (F16 or BF16; F32 is not a half precision → AssertionError).
std::uint16_t encodeHalf(Precision p, float f);
float decodeHalf(Precision p, std::uint16_t h);

/// dst[i] = value i of the n little-endian 16-bit values at src (any alignment), in precision p (F16 or BF16).
void decodeHalves(Precision p, const void* src, std::size_t n, float* dst);

/// Whether a stored half value is finite (fp16: exponent != 31; bf16: exponent != 255).
bool halfIsFinite(Precision p, std::uint16_t h);

}  // namespace fplay::core
