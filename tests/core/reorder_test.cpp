// reorder_test.cpp — recursive row–column bisection (core/reorder.h): crossing weight against a brute-force
// reference, hidden block structure recovered by KL and METIS, valid permutations, determinism, validation.
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/hss_build.h"
#include "core/progress.h"
#include "core/reorder.h"
#include "core/reorder_metis.h"

using namespace fplay;

namespace {

std::vector<int> identity(int n) {
  std::vector<int> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), 0);
  return v;
}

bool isPermutation(const std::vector<int>& p, int n) {
  if (static_cast<int>(p.size()) != n) return false;
  std::vector<int> s = p;
  std::sort(s.begin(), s.end());
  return s == identity(n);
}

// Side taken at each depth by position `pos` of a range of n items split with splitPoint().
std::vector<int> path(int pos, int n, int levels) {
  std::vector<int> out;
  int lo = 0;
  for (int d = 0; d < levels; ++d) {
    const int h = core::splitPoint(n);
    if (pos - lo < h) {
      out.push_back(0);
      n = h;
    } else {
      out.push_back(1);
      lo += h;
      n -= h;
    }
  }
  return out;
}

// Brute force: a permuted pair (i, j) crosses iff its row and column paths first differ at a depth < levels.
double bruteCrossing(const Eigen::MatrixXf& A, const std::vector<int>& p, const std::vector<int>& q, int levels) {
  const int V = static_cast<int>(A.rows()), T = static_cast<int>(A.cols());
  double e = 0.0;
  for (int i = 0; i < V; ++i)
    for (int j = 0; j < T; ++j) {
      if (path(i, V, levels) != path(j, T, levels)) e += std::abs(A(p[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(j)]));
    }
  return e;
}

// 2^levels dense random blocks on the diagonal (block sizes by the same split rule), hidden by random permutations.
// *ideal receives the crossing weight of the un-hidden order.
Eigen::MatrixXf hiddenBlocks(int V, int T, int levels, unsigned seed, float offDiag = 0.0f, double* ideal = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.5f, 1.5f), Small(0.0f, 1.0f);
  Eigen::MatrixXf A0(V, T);
  for (int i = 0; i < V; ++i)
    for (int j = 0; j < T; ++j)
      A0(i, j) = path(i, V, levels) == path(j, T, levels) ? U(rng) : offDiag * Small(rng);
  std::vector<int> pr = identity(V), pc = identity(T);
  std::shuffle(pr.begin(), pr.end(), rng);
  std::shuffle(pc.begin(), pc.end(), rng);
  Eigen::MatrixXf A(V, T);
  for (int i = 0; i < V; ++i)
    for (int j = 0; j < T; ++j) A(i, j) = A0(pr[static_cast<std::size_t>(i)], pc[static_cast<std::size_t>(j)]);
  if (ideal) {
    std::vector<int> ir(static_cast<std::size_t>(V)), ic(static_cast<std::size_t>(T));
    for (int i = 0; i < V; ++i) ir[static_cast<std::size_t>(pr[static_cast<std::size_t>(i)])] = i;
    for (int j = 0; j < T; ++j) ic[static_cast<std::size_t>(pc[static_cast<std::size_t>(j)])] = j;
    *ideal = core::crossingWeight(A, ir, ic, levels);
  }
  return A;
}

Eigen::MatrixXf randomSparse(int V, int T, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  Eigen::MatrixXf A(V, T);
  for (int j = 0; j < T; ++j)
    for (int i = 0; i < V; ++i) A(i, j) = U(rng) < density ? U(rng) : 0.0f;
  return A;
}

}  // namespace

TEST_CASE("reorder: crossingWeight matches a brute-force reference", "[core]") {
  const auto shape = GENERATE(std::make_pair(1, 1), std::make_pair(7, 3), std::make_pair(16, 16), std::make_pair(33, 10));
  const int V = shape.first, T = shape.second;
  CAPTURE(V, T);
  const Eigen::MatrixXf A = randomSparse(V, T, 0.5, 3u + static_cast<unsigned>(V));
  std::mt19937 rng(5);
  std::vector<int> p = identity(V), q = identity(T);
  std::shuffle(p.begin(), p.end(), rng);
  std::shuffle(q.begin(), q.end(), rng);
  for (int levels = 0; levels <= 4; ++levels) {
    CAPTURE(levels);
    CHECK(core::crossingWeight(A, p, q, levels) == Approx(bruteCrossing(A, p, q, levels)).margin(1e-9));
  }
  // hand example: [1 2; 3 4], one level: A(R1,C2) + A(R2,C1) = 2 + 3
  Eigen::MatrixXf B(2, 2);
  B << 1, 2, 3, 4;
  CHECK(core::crossingWeight(B, {0, 1}, {0, 1}, 1) == 5.0);
  CHECK(core::crossingWeight(B, {0, 1}, {1, 0}, 1) == 5.0);  // 1 + 4
  CHECK(core::crossingWeight(B, {0, 1}, {0, 1}, 0) == 0.0);
}

TEST_CASE("reorder: KL recovers hidden block-diagonal structure", "[core]") {
  // Sizes whose leaf blocks are equal (so the top split can take any half of the blocks); KL can stall in a local
  // minimum when unequal leaves must be combined in one particular way (docs/hss-reorder.md, "Limitations").
  const auto cfg = GENERATE(std::make_tuple(256, 32, 2), std::make_tuple(512, 64, 3), std::make_tuple(200, 24, 3),
                            std::make_tuple(1024, 64, 4), std::make_tuple(129, 17, 1));
  const int V = std::get<0>(cfg), T = std::get<1>(cfg), L = std::get<2>(cfg);
  CAPTURE(V, T, L);
  const Eigen::MatrixXf A = hiddenBlocks(V, T, L, 42u + static_cast<unsigned>(V));
  core::ReorderOptions o;
  o.levels = L;
  const core::Reordering r = core::reorder(A, o);
  REQUIRE(isPermutation(r.p, V));
  REQUIRE(isPermutation(r.q, T));
  REQUIRE(r.crossingBefore > 0.0);
  CHECK(r.crossingAfter == Approx(core::crossingWeight(A, r.p, r.q, L)));
  CHECK(r.crossingAfter <= 1e-6 * A.sum());
}

TEST_CASE("reorder: KL and METIS lower the crossing weight of a noisy block matrix", "[core]") {
  const int V = 400, T = 64, L = 3;
  double ideal = 0.0;
  const Eigen::MatrixXf A = hiddenBlocks(V, T, L, 7u, 0.15f, &ideal);
  for (core::ReorderMethod m : {core::ReorderMethod::KernighanLin, core::ReorderMethod::Metis}) {
    CAPTURE(core::toString(m));
    core::ReorderOptions o;
    o.method = m;
    o.levels = L;
    const core::Reordering r = core::reorder(A, o);
    REQUIRE(isPermutation(r.p, V));
    REQUIRE(isPermutation(r.q, T));
    CHECK(r.crossingAfter == Approx(core::crossingWeight(A, r.p, r.q, L)));
    CHECK(r.crossingAfter < 0.6 * r.crossingBefore);
    // close to the hidden order, in which only the noise crosses
    CHECK(r.crossingAfter < 1.05 * ideal);
  }
}

TEST_CASE("reorder: METIS recovers hidden blocks and is deterministic", "[core]") {
  const Eigen::MatrixXf A = hiddenBlocks(256, 32, 2, 11u);
  core::ReorderOptions o;
  o.method = core::ReorderMethod::Metis;
  o.levels = 2;
  const core::Reordering r1 = core::reorder(A, o), r2 = core::reorder(A, o);
  REQUIRE(isPermutation(r1.p, 256));
  REQUIRE(isPermutation(r1.q, 32));
  CHECK(r1.p == r2.p);
  CHECK(r1.q == r2.q);
  CHECK(r1.crossingAfter <= 1e-6 * A.sum());
}

TEST_CASE("reorder: deterministic, default levels, method none, progress", "[core]") {
  const Eigen::MatrixXf A = randomSparse(500, 48, 0.3, 9);
  core::ReorderOptions o;
  std::vector<double> fr;
  const core::Reordering a = core::reorder(A, o, [&](const std::string& s, double f) {
    CHECK(s == "reorder");
    fr.push_back(f);
  });
  const core::Reordering b = core::reorder(A, o);
  CHECK(a.p == b.p);
  CHECK(a.q == b.q);
  CHECK(a.crossingAfter == b.crossingAfter);
  const int L = core::hssLevels(500, 48);
  REQUIRE(L >= 1);
  CHECK(a.crossingBefore == Approx(core::crossingWeight(A, identity(500), identity(48), L)));
  CHECK(a.crossingAfter < a.crossingBefore);
  REQUIRE(!fr.empty());
  CHECK(std::is_sorted(fr.begin(), fr.end()));
  CHECK(fr.back() == 1.0);
  CHECK(fr.front() >= 0.0);

  o.method = core::ReorderMethod::None;
  const core::Reordering n = core::reorder(A, o);
  CHECK(n.p == identity(500));
  CHECK(n.q == identity(48));
  CHECK(n.crossingAfter == n.crossingBefore);

  o.method = core::ReorderMethod::KernighanLin;
  o.maxPasses = 0;  // no pass: the input order
  CHECK(core::reorder(A, o).p == identity(500));
}

TEST_CASE("reorder: weightExponent reorders A^e", "[core]") {
  const Eigen::MatrixXf A = randomSparse(300, 40, 0.3, 21);
  core::ReorderOptions o;
  o.levels = 3;
  o.weightExponent = 0.5f;
  const core::Reordering r = core::reorder(A, o);
  o.weightExponent = 1.0f;
  // scalar sqrt: Eigen's packet sqrt (rsqrt + Newton) computes 0 * inf on zeros, which traps in Debug tests
  const Eigen::MatrixXf S = A.unaryExpr([](float a) { return std::sqrt(a); });
  const core::Reordering s = core::reorder(S, o);
  CHECK(r.p == s.p);
  CHECK(r.q == s.q);
  CHECK(r.crossingAfter == Approx(s.crossingAfter));
  CHECK(r.crossingAfter < r.crossingBefore);
}

TEST_CASE("reorder: degenerate sizes", "[core]") {
  for (auto [V, T] : {std::make_pair(0, 0), std::make_pair(1, 5), std::make_pair(5, 1), std::make_pair(3, 2)}) {
    CAPTURE(V, T);
    const Eigen::MatrixXf A = randomSparse(V, T, 0.7, 1);
    for (core::ReorderMethod m : {core::ReorderMethod::KernighanLin, core::ReorderMethod::Metis}) {
      core::ReorderOptions o;
      o.method = m;
      o.levels = 3;
      const core::Reordering r = core::reorder(A, o);
      CHECK(isPermutation(r.p, V));
      CHECK(isPermutation(r.q, T));
      CHECK(r.crossingAfter <= r.crossingBefore + 1e-9);
    }
  }
}

TEST_CASE("reorder: METIS rebalancing gives exact halves and moves the cheapest items", "[core]") {
  Eigen::MatrixXf A = Eigen::MatrixXf::Zero(5, 2);
  A(0, 0) = 1, A(1, 0) = 1, A(2, 0) = 0.2f, A(3, 1) = 1, A(4, 1) = 1;
  std::vector<std::uint8_t> rs = {0, 0, 0, 1, 1}, cs = {0, 1};
  core::detail::rebalanceExact(A, rs, cs);  // splitPoint(5) = 2: one of rows 0..2 must leave; row 2 is cheapest
  CHECK(rs == std::vector<std::uint8_t>{0, 0, 1, 1, 1});
  CHECK(cs == std::vector<std::uint8_t>{0, 1});
  std::vector<std::uint8_t> rs2 = {1, 1, 1, 1, 1}, cs2 = {1, 1};
  core::detail::rebalanceExact(A, rs2, cs2);
  CHECK(std::count(rs2.begin(), rs2.end(), 0) == 2);
  CHECK(std::count(cs2.begin(), cs2.end(), 0) == 1);
}

TEST_CASE("reorder: blockNorms", "[core]") {
  Eigen::MatrixXf B(6, 2);
  B << 3, 0, 4, 0, 0, 1, 1, 2, 2, 2, 2, 1;
  const Eigen::MatrixXf A = core::blockNorms(B);
  REQUIRE(A.rows() == 2);
  CHECK(A(0, 0) == Approx(5.0f));
  CHECK(A(0, 1) == Approx(1.0f));
  CHECK(A(1, 0) == Approx(3.0f));
  CHECK(A(1, 1) == Approx(3.0f));
}

TEST_CASE("reorder: rejects bad input", "[core]") {
  Eigen::MatrixXf A = Eigen::MatrixXf::Ones(4, 3);
  A(2, 1) = -1.0f;
  REQUIRE_THROWS_WITH(core::reorder(A), Catch::Contains("expected finite non-negative") && Catch::Contains("(2, 1)"));
  A(2, 1) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_WITH(core::reorder(A), Catch::Contains("nan") && Catch::Contains("(2, 1)"));
  A(2, 1) = 1.0f;
  core::ReorderOptions o;
  o.levels = -2;
  REQUIRE_THROWS_WITH(core::reorder(A, o), Catch::Contains("levels: expected -1 (default) or 0..30, got -2"));
  o.levels = 1;
  o.weightExponent = 0.0f;
  REQUIRE_THROWS_WITH(core::reorder(A, o), Catch::Contains("weightExponent: expected (0, 4], got 0"));
  o.weightExponent = 1.0f;
  o.maxPasses = -1;
  REQUIRE_THROWS_WITH(core::reorder(A, o), Catch::Contains("maxPasses: expected >= 0, got -1"));
  REQUIRE_THROWS_WITH(core::crossingWeight(A, {0, 1, 2}, {0, 1, 2}, 1), Catch::Contains("p: expected 4 entries, got 3"));
  REQUIRE_THROWS_WITH(core::crossingWeight(A, {0, 1, 2, 2}, {0, 1, 2}, 1), Catch::Contains("entry 3 = 2"));
  REQUIRE_THROWS_WITH(core::crossingWeight(A, {0, 1, 2, 3}, {0, 1, 5}, 1), Catch::Contains("q: expected a permutation"));
  REQUIRE_THROWS_WITH(core::crossingWeight(A, {0, 1, 2, 3}, {0, 1, 2}, -1), Catch::Contains("levels: expected 0..30"));
  REQUIRE_THROWS_WITH(core::parseReorderMethod("spectral"), Catch::Contains("none, kl, metis") && Catch::Contains("spectral"));
  CHECK(core::parseReorderMethod("metis") == core::ReorderMethod::Metis);
  CHECK(core::toString(core::parseReorderMethod("kl")) == "kl");
  REQUIRE_THROWS_WITH(core::blockNorms(Eigen::MatrixXf::Zero(4, 2)), Catch::Contains("a multiple of 3), got 4"));
}

TEST_CASE("reorder: a cancelled reordering throws Cancelled promptly; an uncancelled token changes nothing", "[core]") {
  const Eigen::MatrixXf A = randomSparse(700, 60, 0.3, 13);
  const auto method = GENERATE(core::ReorderMethod::KernighanLin, core::ReorderMethod::Metis);
  CAPTURE(core::toString(method));
  core::ReorderOptions o;
  o.method = method;
  o.levels = 5;  // 31 bisections

  core::CancelToken before;
  before.cancel();
  int calls = 0;
  REQUIRE_THROWS_AS(core::reorder(A, o, [&](const std::string&, double) { ++calls; }, &before), core::Cancelled);
  CHECK(calls == 0);
  REQUIRE_THROWS_WITH(core::reorder(A, o, {}, &before), Catch::Contains("cancelled during reorder"));

  // cancelled from the first progress report (one bisection done): only bisections already running on other
  // threads may still finish and report; none starts after the token is set
  core::CancelToken during;
  int after = -1;
  REQUIRE_THROWS_AS(core::reorder(A, o,
                                  [&](const std::string&, double) {
                                    if (after >= 0) ++after;
                                    if (!during.cancelled()) {
                                      during.cancel();
                                      after = 0;
                                    }
                                  },
                                  &during),
                    core::Cancelled);
  CHECK(after >= 0);
  CHECK(after < omp_get_max_threads());

  core::CancelToken idle;
  const core::Reordering a = core::reorder(A, o, {}, &idle), b = core::reorder(A, o);
  CHECK(a.p == b.p);
  CHECK(a.q == b.q);
  CHECK(a.crossingAfter == b.crossingAfter);
  CHECK(a.crossingBefore == b.crossingBefore);
}
