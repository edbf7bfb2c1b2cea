// thread_choice_test.cpp — core/thread_choice.h: the team-size policy on scripted times (a busy core appears and
// goes away), and the scheduler fallback's premise: every CPU operator gives bit-identical output at 1 and 2
// threads, directly and through makeThreadAdaptive.
#include <catch2/catch.hpp>

#include <omp.h>

#include <memory>
#include <vector>

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "core/sparse_operators.h"
#include "core/thread_choice.h"
#include "hss_test_matrices.h"

using namespace fplay;

TEST_CASE("thread_choice: falls back to one thread when the team is slow and returns when it is fast", "[core]") {
  core::ThreadChoice c(2);
  CHECK(c.maxThreads() == 2);
  CHECK(c.next() == 2);  // starts with the full team
  c.record(2, 1.0);
  int ones = 0;
  for (int i = 0; i < core::ThreadChoice::kProbeFirst; ++i) {  // within kProbeFirst calls it measures one thread
    const int n = c.next();
    c.record(n, n == 1 ? 1.8 : 1.0);
    ones += n == 1;
  }
  CHECK(ones == 1);
  CHECK(c.current() == 2);  // 1.8 ms > 1 ms: the team stays
  CHECK(c.estimate(1) == 1.8);

  // a busy core: the team's calls take 40 ms; one such call moves the choice to one thread
  int n = c.next();
  CHECK(n == 2);
  c.record(n, 40.0);
  CHECK(c.current() == 1);
  int probes = 0;
  for (int i = 0; i < 2000; ++i) {
    n = c.next();
    c.record(n, n == 1 ? 1.8 : 40.0);
    probes += n == 2;
  }
  CHECK(c.current() == 1);
  CHECK(probes >= 1);
  CHECK(probes <= 12);  // the probe interval doubles: 8, 16, ..., 512 calls

  // the core frees up: the next probe finds the team fast again
  for (int i = 0; i < 2 * core::ThreadChoice::kProbeMax && c.current() == 1; ++i) {
    n = c.next();
    c.record(n, n == 1 ? 1.8 : 1.0);
  }
  CHECK(c.current() == 2);
}

TEST_CASE("thread_choice: one thread available means one thread always", "[core]") {
  core::ThreadChoice c(1);
  for (int i = 0; i < 100; ++i) {
    REQUIRE(c.next() == 1);
    c.record(1, 5.0);
  }
  c.record(1, std::nan(""));  // ignored
  CHECK(c.current() == 1);
}

TEST_CASE("thread_choice: runThreaded sets the team size for the call and restores it", "[core]") {
  core::ThreadChoice c(2);
  const int before = omp_get_max_threads();
  int inside = 0;
  const int used = core::runThreaded(c, [&] { inside = omp_get_max_threads(); });
  CHECK(used == 2);
  CHECK(inside == 2);
  CHECK(omp_get_max_threads() == before);
  CHECK_THROWS_AS(core::makeThreadAdaptive(nullptr), InvalidInput);
}

TEST_CASE("thread_choice: every CPU operator gives bit-identical output at 1 and 2 threads", "[core]") {
  // 6,000 vertices: more than one dense row block (12,288 rows) and an HSS arena past the parallel threshold
  const Eigen::MatrixXf B = test::localizedTargets(6000, 40, 31, 0.2f);
  std::vector<std::shared_ptr<const core::BlendshapeOperator>> ops;
  for (const core::DenseGemv g : core::availableDenseGemvs())
    ops.push_back(core::makeDenseOperator(std::make_shared<const Eigen::MatrixXf>(B), g));
  ops.push_back(core::makeCsrOperator(B));
  ops.push_back(core::makeVertexBlockOperator(B));
  ops.push_back(core::makeVertexBlockFp16Operator(B));
  core::HssOptions o;
  for (const core::BandedMode mode : {core::BandedMode::None, core::BandedMode::All}) {
    o.banded = mode;
    const core::HssMatrix H = core::buildHss(B, o);
    ops.push_back(core::makeHssOperator(H));
    if (mode == core::BandedMode::None)
      ops.push_back(core::makeHssFlatOperator(std::make_shared<const core::HssFlat>(core::flattenHss(H))));
  }
  const Eigen::VectorXf w = test::randomMatrix(static_cast<int>(B.cols()), 1, 9);
  for (const auto& op : ops) {
    CAPTURE(op->name());
    Eigen::VectorXf d1(B.rows()), d2(B.rows()), da(B.rows());
    {
      core::ScopedOmpThreads one(1);
      op->apply(w.data(), d1.data());
    }
    {
      core::ScopedOmpThreads two(2);
      op->apply(w.data(), d2.data());
    }
    const auto adaptive = core::makeThreadAdaptive(op, 2);
    CHECK(adaptive->name() == op->name());
    CHECK(adaptive->storageBytes() == op->storageBytes());
    int mismatches = 0;
    for (int call = 0; call < 3 * core::ThreadChoice::kProbeFirst; ++call) {  // both team sizes get used
      adaptive->apply(w.data(), da.data());
      for (Eigen::Index i = 0; i < da.size(); ++i) mismatches += da[i] != d1[i];
    }
    int diff12 = 0;
    for (Eigen::Index i = 0; i < d1.size(); ++i) diff12 += d1[i] != d2[i];
    CHECK(diff12 == 0);
    CHECK(mismatches == 0);
    CHECK(d1.norm() > 0);
  }
}
