// bounded_read_test.cpp — core/bounded_read.h: size arithmetic that reports overflow instead of wrapping, float →
// integer conversions that refuse what does not fit, ReadLimits' own checks.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/bounded_read.h"
#include "core/error.h"

using namespace fplay;

TEST_CASE("bounded_read: checked products, sums and spans report overflow", "[core]") {
  const std::size_t big = std::numeric_limits<std::size_t>::max();
  REQUIRE(core::checkedMul(3, 4) == std::optional<std::size_t>(12));
  REQUIRE_FALSE(core::checkedMul(big / 2, 3).has_value());
  REQUIRE(core::checkedAdd(big - 1, 1) == std::optional<std::size_t>(big));
  REQUIRE_FALSE(core::checkedAdd(big, 1).has_value());
  // span = offset + (count - 1) stride + elem
  REQUIRE(core::checkedSpan(8, 10, 12, 6) == std::optional<std::size_t>(8 + 9 * 12 + 6));
  REQUIRE(core::checkedSpan(8, 0, 12, 6) == std::optional<std::size_t>(8));
  // issue 15: UNSIGNED_SHORT VEC3 (6 bytes) with a count whose product wraps
  REQUIRE_FALSE(core::checkedSpan(0, big / 3 + 2, 6, 6).has_value());
  REQUIRE(core::rangeInside(2, 3, 5));
  REQUIRE_FALSE(core::rangeInside(3, 3, 5));
  REQUIRE_FALSE(core::rangeInside(std::numeric_limits<std::uint64_t>::max() - 1, 4, 10));  // offset + size wraps
}

TEST_CASE("bounded_read: integral values in range only, never an undefined conversion", "[core]") {
  REQUIRE(core::integralValue(7.0, 0, 10) == std::optional<long long>(7));
  REQUIRE(core::integralValue(-3.0, -5, 10) == std::optional<long long>(-3));
  REQUIRE_FALSE(core::integralValue(1e30, 0, 2147483647).has_value());   // issue 15: control index 1e30
  REQUIRE_FALSE(core::integralValue(2.5, 0, 10).has_value());
  REQUIRE_FALSE(core::integralValue(11.0, 0, 10).has_value());
  REQUIRE_FALSE(core::integralValue(std::nan(""), 0, 10).has_value());
  REQUIRE_FALSE(core::integralValue(std::numeric_limits<double>::infinity(), 0, 10).has_value());
  REQUIRE(core::fitsFloat(3.0e38));
  REQUIRE_FALSE(core::fitsFloat(1e300));
  REQUIRE_FALSE(core::fitsFloat(std::nan("")));
}

TEST_CASE("bounded_read: ReadLimits defaults fit 24 GB and bad limits are refused", "[core]") {
  const core::ReadLimits d;
  REQUIRE(d.matrixBytes() == 24'000'000'000ull);
  REQUIRE_NOTHROW(d.validate("x"));
  core::ReadLimits z;
  z.maxVertices = 0;
  REQUIRE_THROWS_WITH(z.validate("r.glb"), "r.glb: max vertices: expected 1..1000000000, got 0");
  core::ReadLimits w;
  w.maxTargets = 2'000'000'000;
  REQUIRE_THROWS_WITH(w.validate("r.glb"), "r.glb: max targets: expected 1..1000000000, got 2000000000");
}
