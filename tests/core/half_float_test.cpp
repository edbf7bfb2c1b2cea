// half_float_test.cpp — core/half_float.h: fp16 / bf16 encode rounding, the bulk fp16 decode at every level this
// CPU supports bit-identical to the scalar decode for every one of the 65,536 halves, decodeHalves (the HSS blocks'
// decode, any alignment) against the scalar decode for every pattern, finiteness.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/half_float.h"
#include "core/simd_level.h"

using namespace fplay;

namespace {
std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}
/// NaN patterns told by their bits: std::isnan of a signaling NaN raises FE_INVALID, which the sanitizer leg traps
bool halfIsNanBits(std::uint32_t h) { return (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0; }
bool bf16IsNanBits(std::uint32_t b) { return (b & 0x7f80u) == 0x7f80u && (b & 0x7fu) != 0; }
}  // namespace

TEST_CASE("half_float: bulk fp16 decode equals the scalar decode at every supported level", "[core]") {
  // every half except the NaNs (F16C raises FE_INVALID on a signaling one; the tests trap it), then 7 more: a tail
  // after the last full vector
  std::vector<std::uint16_t> all;
  for (std::uint32_t h = 0; h < 65536; ++h)
    if (!halfIsNanBits(h)) all.push_back(static_cast<std::uint16_t>(h));
  for (std::uint16_t h : {0x3c00, 0xbc00, 0x0001, 0x7bff, 0xfc00, 0x0400, 0x8000}) all.push_back(h);
  for (const core::SimdLevel level : core::supportedSimdLevels()) {
    CAPTURE(core::enumName(core::kSimdLevelNames, level));
    std::vector<float> out(all.size(), -1.0f);
    core::decodeHalf(level, all.data(), out.data(), all.size());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (bits(core::halfToFloat(all[i])) != bits(out[i])) ++mismatches;
    }
    CHECK(mismatches == 0);
  }
  std::vector<float> out(3);
  // the active level: 1, 1 + 2^-10, 1 + 2^-9 (0x3c00 is below the first NaN, so all[i] == i there)
  core::decodeHalf(all.data() + 0x3c00, out.data(), 3);
  CHECK(out[0] == 1.0f);
  CHECK(out[1] == 1.0f + 0x1p-10f);
  CHECK(out[2] == 1.0f + 0x1p-9f);
}

TEST_CASE("half_float: fp16 encode rounds to nearest even and round-trips every half", "[core]") {
  for (std::uint32_t h = 0; h < 65536; ++h) {
    if (halfIsNanBits(h)) continue;
    const float f = core::halfToFloat(static_cast<std::uint16_t>(h));
    REQUIRE(core::floatToHalf(f) == h);
  }
  CHECK(core::floatToHalf(1.0f + 0x1p-11f) == 0x3c00);  // halfway: even (down)
  CHECK(core::floatToHalf(1.0f + 3 * 0x1p-11f) == 0x3c02);  // halfway: even (up)
  CHECK(core::floatToHalf(70000.0f) == 0x7c00);  // overflow: inf
  CHECK(core::halfToFloat(0x0001) == 0x1p-24f);  // the smallest subnormal
}

TEST_CASE("half_float: bf16 encode rounds to nearest even; decode is exact", "[core]") {
  CHECK(core::floatToBf16(1.0f) == 0x3f80);
  CHECK(core::bf16ToFloat(0x3f80) == 1.0f);
  CHECK(core::floatToBf16(1.0f + 0x1p-8f) == 0x3f80);  // halfway: even (down)
  CHECK(core::floatToBf16(1.0f + 3 * 0x1p-8f) == 0x3f82);  // halfway: even (up)
  CHECK(core::floatToBf16(-2.5f) == 0xc020);
  CHECK(core::floatToBf16(3.4e38f) == 0x7f80);  // rounds past the largest bf16: inf
  CHECK(std::isnan(core::bf16ToFloat(core::floatToBf16(std::nanf("")))));
  std::vector<std::uint16_t> in = {0x3f80, 0xc020, 0x0000, 0x8000, 0x7f80, 0x0001, 0x4049};
  std::vector<float> out(in.size());
  core::decodeBf16(in.data(), out.data(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) CHECK(bits(out[i]) == static_cast<std::uint32_t>(in[i]) << 16);
  for (std::uint32_t b = 0; b < 65536; ++b) {  // every non-NaN bf16 round-trips
    if (bf16IsNanBits(b)) continue;
    const float f = core::bf16ToFloat(static_cast<std::uint16_t>(b));
    REQUIRE(core::floatToBf16(f) == b);
  }
}

// ---- decodeHalves and finiteness (the HSS blocks in half precision, hss_precision.h)
TEST_CASE("half_float: bf16 rounds to nearest even and decodes exactly", "[core]") {
  REQUIRE(core::floatToBf16(1.0f) == 0x3f80);
  REQUIRE(core::bf16ToFloat(0x3f80) == 1.0f);
  REQUIRE(core::floatToBf16(1.0f + std::ldexp(1.0f, -8)) == 0x3f80);       // tie → even
  REQUIRE(core::floatToBf16(1.0f + 3 * std::ldexp(1.0f, -8)) == 0x3f82);   // tie → even (up)
  REQUIRE(core::floatToBf16(-3.0e38f) == 0xff62);
  REQUIRE(std::isnan(core::bf16ToFloat(core::floatToBf16(std::nanf("")))));
  for (float f : {1e-30f, 0.3f, -7.25f, 123456.0f, 3e38f}) {
    const float back = core::bf16ToFloat(core::floatToBf16(f));
    REQUIRE(std::fabs(back - f) <= std::ldexp(1.0f, -8) * std::fabs(f));
  }
}

TEST_CASE("half_float: the bulk decoder gives the scalar decode of every finite pattern", "[core]") {
  for (core::Precision p : {core::Precision::F16, core::Precision::BF16}) {
    std::vector<std::uint16_t> all;
    for (std::uint32_t h = 0; h < 65536; ++h)
      if (core::halfIsFinite(p, static_cast<std::uint16_t>(h))) all.push_back(static_cast<std::uint16_t>(h));
    REQUIRE(all.size() == (p == core::Precision::F16 ? 63488u : 65280u));
    std::vector<float> out(all.size());
    core::decodeHalves(p, all.data(), all.size(), out.data());
    for (std::size_t i = 0; i < all.size(); ++i) {
      const float want = core::decodeHalf(p, all[i]);
      CAPTURE(p == core::Precision::F16, all[i]);
      REQUIRE(std::memcmp(&out[i], &want, 4) == 0);  // bitwise (signed zeros included)
      REQUIRE(core::encodeHalf(p, want) == all[i]);  // and back
    }
  }
  REQUIRE_FALSE(core::halfIsFinite(core::Precision::F16, 0x7c00));
  REQUIRE_FALSE(core::halfIsFinite(core::Precision::BF16, 0x7f80));
  REQUIRE(core::halfIsFinite(core::Precision::F16, 0x7bff));
}
