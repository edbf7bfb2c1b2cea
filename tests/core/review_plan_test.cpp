// review_plan_test.cpp — core/review_plan.h: the plan is a function of the seed, balanced within one session, in
// random order, and every stimulus is shown before any repeats; random poses depend only on (pose seed, k).
#include <catch2/catch.hpp>
#include <algorithm>
#include <map>
#include <set>

#include "core/error.h"
#include "core/review_plan.h"

using namespace fplay;

namespace {
int countAFirst(const std::vector<core::ReviewTrialPlan>& p) {
  return static_cast<int>(std::count_if(p.begin(), p.end(), [](const auto& t) { return t.aFirst; }));
}
bool samePlan(const std::vector<core::ReviewTrialPlan>& a, const std::vector<core::ReviewTrialPlan>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].stimulus != b[i].stimulus || a[i].aFirst != b[i].aFirst) return false;
  return true;
}
}  // namespace

TEST_CASE("review_plan: the same seed gives the same plan, another seed another", "[core]") {
  const auto a = core::planReviewTrials(10, 20, 42), b = core::planReviewTrials(10, 20, 42);
  REQUIRE(samePlan(a, b));
  REQUIRE(!samePlan(a, core::planReviewTrials(10, 20, 43)));
  // the generator is ours, so plans cannot change with the standard library: SplitMix64's first output for seed 0
  // (computed independently with python3)
  core::SeededRandom r(0);
  REQUIRE(r.next() == 0xE220A8397B1DCDAFull);
}

TEST_CASE("review_plan: exactly half A-first for an even count, within one for an odd count", "[core]") {
  for (std::uint64_t seed : {1ull, 2ull, 3ull, 99ull, 123456789ull}) {
    for (int n : {1, 2, 3, 7, 10, 20, 31, 100}) {
      CAPTURE(seed, n);
      const auto p = core::planReviewTrials(5, n, seed);
      REQUIRE(static_cast<int>(p.size()) == n);
      const int a = countAFirst(p);
      if (n % 2 == 0)
        REQUIRE(a == n / 2);
      else
        REQUIRE((a == n / 2 || a == n / 2 + 1));
    }
  }
  // both odd outcomes occur over seeds (the odd trial's side is a coin, not always A)
  std::set<int> odd;
  for (std::uint64_t s = 0; s < 64; ++s) odd.insert(countAFirst(core::planReviewTrials(3, 3, s)));
  REQUIRE(odd == std::set<int>{1, 2});
}

TEST_CASE("review_plan: random order, each stimulus once per round, no back-to-back repeat", "[core]") {
  const int S = 6, N = 20;
  const auto p = core::planReviewTrials(S, N, 7);
  std::map<int, int> count;
  for (const auto& t : p) ++count[t.stimulus];
  for (int s = 0; s < S; ++s) REQUIRE((count[s] == N / S || count[s] == N / S + 1));
  for (int r = 0; r + S <= N; r += S) {  // each complete round is a permutation
    std::set<int> round;
    for (int i = r; i < r + S; ++i) round.insert(p[i].stimulus);
    REQUIRE(static_cast<int>(round.size()) == S);
  }
  for (int i = 1; i < N; ++i) REQUIRE(p[i].stimulus != p[i - 1].stimulus);
  // the order is not the identity for most seeds, and assignments are not alternating or sorted
  int identity = 0;
  for (std::uint64_t s = 0; s < 50; ++s) {
    const auto q = core::planReviewTrials(8, 8, s);
    bool id = true;
    for (int i = 0; i < 8; ++i) id = id && q[i].stimulus == i;
    identity += id;
  }
  REQUIRE(identity <= 1);
  int firstHalfA = 0;
  for (std::uint64_t s = 0; s < 50; ++s) {
    const auto q = core::planReviewTrials(8, 8, s);
    firstHalfA += countAFirst({q.begin(), q.begin() + 4});
  }
  REQUIRE(firstHalfA > 50);   // not all A in the second half
  REQUIRE(firstHalfA < 150);  // nor all in the first (expected 100)
}

TEST_CASE("review_plan: random poses depend only on the pose seed and index", "[core]") {
  const Eigen::VectorXf a = core::seededRandomPose(40, 1, 3);
  REQUIRE(a == core::seededRandomPose(40, 1, 3));
  REQUIRE(a != core::seededRandomPose(40, 1, 4));
  REQUIRE(a != core::seededRandomPose(40, 2, 3));
  int on = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXf x = core::seededRandomPose(40, 1, k);
    REQUIRE(x.minCoeff() >= 0.0f);
    REQUIRE(x.maxCoeff() <= 1.0f);
    on += static_cast<int>((x.array() > 0.0f).count());
  }
  REQUIRE(on > 1000);  // about 0.3 · 4000
  REQUIRE(on < 1400);
}

TEST_CASE("review_plan: bad counts are refused", "[core]") {
  REQUIRE_THROWS_WITH(core::planReviewTrials(0, 5, 1), Catch::Contains("stimuli: expected >= 1, got 0"));
  REQUIRE_THROWS_WITH(core::planReviewTrials(3, 0, 1), Catch::Contains("trials: expected >= 1, got 0"));
  REQUIRE_THROWS_AS(core::seededRandomPose(4, 1, -1), InvalidInput);
}
