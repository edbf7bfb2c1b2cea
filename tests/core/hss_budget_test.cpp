// hss_budget_test.cpp — buildHssToBudget (core/hss_budget.h): the HSS it returns meets the budget (measured again
// independently), is the smallest trial that did, and a larger τ that was tried missed it; bad budgets are refused.
#include <catch2/catch.hpp>
#include <limits>

#include "core/error.h"
#include "core/hss_budget.h"
#include "core/hss_operator.h"
#include "core/hss_precision.h"
#include "core/report.h"
#include "hss_test_matrices.h"
#include "matrix_rig.h"

using namespace fplay;

namespace {

core::Rig budgetRig() {
  return test::matrixRig(test::localizedTargets(300, 12, 5, 0.3f) + 1e-3f * test::randomMatrix(900, 12, 6), "budget");
}

core::HssOptions options(float tau, core::BandedMode banded) {
  core::HssOptions o;
  o.tau = tau;
  o.banded = banded;
  o.levels = 2;
  return o;
}

void checkResult(const core::Rig& rig, const core::BudgetedHss& b, const core::HssBudget& budget) {
  // Independent measurement of the returned matrix.
  const core::ErrorReport e = core::compareToDense(rig, *core::makeHssOperator(b.H));
  REQUIRE(budget.metBy(e));
  REQUIRE(e.relativeError == Approx(b.error.relativeError).epsilon(1e-6));
  REQUIRE(b.options.tau == b.H.tau);
  bool missedAbove = false;
  for (const core::BudgetTrial& t : b.trials) {
    if (t.met) REQUIRE(b.H.storageBytes() <= t.storageBytes);
    if (!t.met && t.tau > b.options.tau) missedAbove = true;
  }
  REQUIRE((missedAbove || b.options.tau >= 0.5f));
}

}  // namespace

TEST_CASE("hss_budget: a relative-error budget is met with the least storage tried", "[core]") {
  const core::Rig rig = budgetRig();
  const core::HssOptions base = options(1e-3f, core::BandedMode::None);
  for (double rel : {2e-2, 3e-3}) {
    CAPTURE(rel);
    core::HssBudget budget;
    budget.relativeError = rel;
    const core::BudgetedHss b = core::buildHssToBudget(rig, base, budget, 3);
    REQUIRE(b.trials.size() >= 4);
    checkResult(rig, b, budget);
  }
}

TEST_CASE("hss_budget: a vertex-error budget, alone and with a relative one", "[core]") {
  const core::Rig rig = budgetRig();
  const core::HssOptions base = options(1e-2f, core::BandedMode::All);
  const core::ErrorReport at = core::compareToDense(rig, *core::makeHssOperator(core::buildHss(rig.B, base)));
  REQUIRE(at.maxVertexError > 0);
  core::HssBudget budget;
  budget.maxVertexError = 0.25 * at.maxVertexError;  // tighter than the starting τ gives: the search goes down
  const core::BudgetedHss b = core::buildHssToBudget(rig, base, budget, 2);
  checkResult(rig, b, budget);
  REQUIRE(b.options.tau < base.tau);
  budget.relativeError = 0.5 * b.error.relativeError;
  checkResult(rig, core::buildHssToBudget(rig, base, budget, 2), budget);
}

TEST_CASE("hss_budget: bad budgets are refused with the values", "[core]") {
  const core::Rig rig = budgetRig();
  core::HssOptions base;
  REQUIRE_THROWS_WITH(core::buildHssToBudget(rig, base, core::HssBudget()),
                      Catch::Contains("budget") && Catch::Contains("relative error 0"));
  core::HssBudget bad;
  bad.relativeError = 1.5;
  REQUIRE_THROWS_AS(core::buildHssToBudget(rig, base, bad), InvalidInput);
  bad.relativeError = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(core::buildHssToBudget(rig, base, bad), Catch::Contains("NaN"));
  core::HssBudget ok;
  ok.relativeError = 1e-2;
  base.tau = 0;
  REQUIRE_THROWS_WITH(core::buildHssToBudget(rig, base, ok), Catch::Contains("tau"));
}

TEST_CASE("hss_budget: over candidate precisions the smallest trial that meets the budget wins", "[core]") {
  const core::Rig rig = budgetRig();
  const core::HssOptions base = options(1e-3f, core::BandedMode::All);
  core::HssBudget budget;
  budget.relativeError = 3e-3;
  const core::BudgetedHss b =
      core::buildHssToBudget(rig, base, budget, 3, {}, {core::Precision::F16, core::Precision::F32});
  checkResult(rig, b, budget);
  bool tried16 = false, tried32 = false;
  for (const core::BudgetTrial& t : b.trials) {
    tried16 = tried16 || t.precision == core::Precision::F16;
    tried32 = tried32 || t.precision == core::Precision::F32;
  }
  REQUIRE(tried16);
  REQUIRE(tried32);
  REQUIRE(core::storedPrecision(b.H) == b.options.precision);
  REQUIRE(b.options.precision == core::Precision::F16);  // half the bytes; its rounding (~5e-4) fits in 3e-3
  // a budget below what fp16 rounding alone costs: only fp32 can meet it, and it is chosen
  budget.relativeError = 2e-5;
  const core::BudgetedHss c =
      core::buildHssToBudget(rig, base, budget, 1, {}, {core::Precision::BF16, core::Precision::F32});
  checkResult(rig, c, budget);
  REQUIRE(c.options.precision == core::Precision::F32);
}

TEST_CASE("hss_budget: a blob's ErrorBudget::met and the search's HssBudget::metBy apply one rule", "[core]") {
  // limits 0 (none) or set; measurements under, at and over them: the record and the search never disagree
  for (const float relLimit : {0.0f, 1e-3f})
    for (const float maxLimit : {0.0f, 0.05f})
      for (const float rel : {5e-4f, 1e-3f, 2e-3f})
        for (const float vmax : {0.01f, 0.05f, 0.5f}) {
          core::ErrorBudget record{relLimit, maxLimit, rel, vmax, 0.0f};
          core::HssBudget search{relLimit, maxLimit};
          core::ErrorReport e;
          e.relativeError = rel;
          e.maxVertexError = vmax;
          CAPTURE(relLimit, maxLimit, rel, vmax);
          REQUIRE(record.met() == search.metBy(e));
          REQUIRE(record.met() == ((relLimit == 0 || rel <= relLimit) && (maxLimit == 0 || vmax <= maxLimit)));
        }
}
