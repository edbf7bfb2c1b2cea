// half_float_test.cpp — the fp16 / bf16 codecs (core/half_float.h): bf16 rounding, the bulk decoder against the
// scalar one for every 16-bit pattern, finiteness. (fp16 encoding corner cases: sparse_operators_test.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/half_float.h"

using namespace fplay;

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
