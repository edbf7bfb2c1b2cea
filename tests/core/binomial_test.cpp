// binomial_test.cpp — core/binomial.h: the exact two-sided test against values worked out by hand (p = 1/2: twice
// a tail of binomial coefficients over 2^n) and with exact rational arithmetic (p = 1/5, python3 fractions).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/binomial.h"
#include "core/error.h"

using namespace fplay;
using Catch::Detail::Approx;

TEST_CASE("binomial: pmf matches the binomial coefficients", "[core]") {
  REQUIRE(core::binomialPmf(9, 12, 0.5) == Approx(220.0 / 4096).epsilon(1e-12));   // C(12,9) = 220
  REQUIRE(core::binomialPmf(0, 10, 0.2) == Approx(0.107374182400).epsilon(1e-12));  // 0.8^10
  REQUIRE(core::binomialPmf(0, 0, 0.5) == Approx(1.0));
  double sum = 0;
  for (int k = 0; k <= 30; ++k) sum += core::binomialPmf(k, 30, 0.37);
  REQUIRE(sum == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("binomial: two-sided p-values worked out by hand for p = 1/2", "[core]") {
  // 9 of 12: 2 · P(X >= 9) = 2 · (C(12,9) + C(12,10) + C(12,11) + C(12,12)) / 2^12 = 2 · 299 / 4096
  REQUIRE(core::binomialTwoSidedP(9, 12) == Approx(2.0 * (220 + 66 + 12 + 1) / 4096).epsilon(1e-12));
  REQUIRE(core::binomialTwoSidedP(9, 12) == Approx(0.1460).margin(5e-5));
  REQUIRE(core::binomialTwoSidedP(3, 12) == Approx(core::binomialTwoSidedP(9, 12)).epsilon(1e-12));  // symmetric
  // 7 of 20: 2 · (1 + 20 + 190 + 1140 + 4845 + 15504 + 38760 + 77520) / 2^20
  REQUIRE(core::binomialTwoSidedP(7, 20) == Approx(2.0 * 137980 / 1048576).epsilon(1e-12));
  REQUIRE(core::binomialTwoSidedP(0, 10) == Approx(2.0 / 1024).epsilon(1e-12));
  REQUIRE(core::binomialTwoSidedP(10, 10) == Approx(2.0 / 1024).epsilon(1e-12));
  // the most likely outcome, and outcomes tied with it, give 1 (not 1 + rounding)
  REQUIRE(core::binomialTwoSidedP(6, 12) == 1.0);
  REQUIRE(core::binomialTwoSidedP(2, 4) == 1.0);
  REQUIRE(core::binomialTwoSidedP(1, 1) == 1.0);
  REQUIRE(core::binomialTwoSidedP(0, 0) == 1.0);
  // large n stays accurate in double: 60 of 100 and 520 of 1000 (exact rationals, python3 fractions)
  REQUIRE(core::binomialTwoSidedP(60, 100) == Approx(0.05688793364098079).epsilon(1e-9));
  REQUIRE(core::binomialTwoSidedP(520, 1000) == Approx(0.21744829320414094).epsilon(1e-9));
}

TEST_CASE("binomial: an asymmetric p sums the outcomes no more likely than the observed one", "[core]") {
  // p = 1/5, n = 10: P(3) = 0.201326592; outcomes with P <= P(3): k = 0 (0.1074) and 3..10
  REQUIRE(core::binomialTwoSidedP(3, 10, 0.2) == Approx(0.429574656).epsilon(1e-10));
  REQUIRE(core::binomialTwoSidedP(0, 10, 0.2) == Approx(0.228248064).epsilon(1e-10));
  REQUIRE(core::binomialTwoSidedP(9, 10, 0.2) == Approx(4.1984e-06).epsilon(1e-9));
}

TEST_CASE("binomial: bad arguments name the argument", "[core]") {
  REQUIRE_THROWS_WITH(core::binomialTwoSidedP(13, 12), Catch::Contains("k: expected 0..12, got 13"));
  REQUIRE_THROWS_WITH(core::binomialTwoSidedP(-1, 12), Catch::Contains("k: expected"));
  REQUIRE_THROWS_WITH(core::binomialTwoSidedP(0, -1), Catch::Contains("n: expected >= 0"));
  REQUIRE_THROWS_WITH(core::binomialPmf(1, 2, 1.0), Catch::Contains("p: expected 0 < p < 1, got 1"));
  REQUIRE_THROWS_AS(core::binomialPmf(1, 2, std::nan("")), InvalidInput);
}
