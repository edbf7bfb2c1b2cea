// binomial.cpp — binomial pmf and the exact two-sided test (binomial.h).
#include "core/binomial.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {
namespace {

void checkArguments(int k, int n, double p, const char* where) {
  if (n < 0) throw InvalidInput(std::string(where) + ": n: expected >= 0, got " + std::to_string(n));
  if (k < 0 || k > n)
    throw InvalidInput(std::string(where) + ": k: expected 0.." + std::to_string(n) + ", got " + std::to_string(k));
  // isnan first: an ordered comparison with NaN raises FE_INVALID (the tests trap it)
  if (std::isnan(p) || p <= 0.0 || p >= 1.0)
    throw InvalidInput(std::string(where) + ": p: expected 0 < p < 1, got " + describe(p));
}

double logPmf(int k, int n, double p) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
         (n - k) * std::log1p(-p);
}

}  // namespace

double binomialPmf(int k, int n, double p) {
  checkArguments(k, n, p, "binomialPmf");
  return std::exp(logPmf(k, n, p));
}

double binomialTwoSidedP(int k, int n, double p) {
  checkArguments(k, n, p, "binomialTwoSidedP");
  if (n == 0) return 1.0;
  constexpr double kRelativeSlack = 1e-7;
  const double observed = logPmf(k, n, p) + std::log1p(kRelativeSlack);
  std::vector<double> terms;
  for (int i = 0; i <= n; ++i) {
    const double l = logPmf(i, n, p);
    if (l <= observed) terms.push_back(std::exp(l));
  }
  std::sort(terms.begin(), terms.end());
  double sum = 0.0;
  for (double t : terms) sum += t;
  return std::min(1.0, sum);
}

}  // namespace fplay::core
