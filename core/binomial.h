// binomial.h — the exact binomial test a blind A/B review is judged by (facepack review-summary, docs/review.md):
// did reviewers pick the original more (or less) often than chance?
//
//   P(i) = C(n,i) p^i (1-p)^(n-i)                     probability of i successes in n trials (the pmf)
//   p-value(k) = Σ_{i : P(i) ≤ P(k)·(1 + 1e-7)} P(i)   two-sided: every outcome no more likely than the observed k
//
// The second line is the "minimum likelihood" two-sided test (R's binom.test, SciPy's binomtest); the relative
// slack 1e-7 keeps outcomes of equal probability (i and n-i when p = 1/2) from being split by rounding. For p = 1/2
// it equals min(1, 2·P(X ≥ max(k, n-k))) unless k = n/2 (then 1). Example: 9 of 12 → 2·299/4096 = 0.1460.
// Computed in double from log-gamma: log C(n,i) = lgamma(n+1) - lgamma(i+1) - lgamma(n-i+1); the qualifying terms
// are summed from the smallest up. Cost O(n log n).
#pragma once

namespace fplay::core {

/// P(X = k) for X ~ Binomial(n, p). n >= 0, 0 <= k <= n, 0 < p < 1, else InvalidInput naming the argument.
double binomialPmf(int k, int n, double p);

/// Two-sided exact p-value of k successes in n trials against success probability p (default: chance, 1/2).
/// n = 0 gives 1. Same argument checks as binomialPmf. Result in (0, 1].
double binomialTwoSidedP(int k, int n, double p = 0.5);

}  // namespace fplay::core
