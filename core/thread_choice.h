// thread_choice.h — how many OpenMP threads a repeated computation (one matvec, one player frame) gets, chosen at
// run time from its own measured times, so that a busy core does not multiply its cost (issue 14 item 5).
//
// Why: on 2 cores with one other runnable process, a 2-thread team waits at every barrier for the thread the
// kernel descheduled — a scheduler slice (ms) per barrier. The nested HSS sweeps have ~30 barriers per product
// (hss_matvec.h) and slowed 35–60× that way; one thread on the free core runs at its uncontended speed.
//
// Policy (ThreadChoice): two candidates, 1 thread and the maximum team (omp_get_max_threads() when made). The
// current choice keeps an estimate e = 0.75 e + 0.25 t of its times t; the other candidate's estimate is its last
// measured time. Every call uses the candidate with the smaller estimate. The other one is re-measured after an
// interval of kProbeFirst calls that doubles (up to kProbeMax) each time the probe confirms the choice and starts
// again at kProbeFirst when the choice changes. A sudden busy core: the first slow call lifts e above the
// 1-thread estimate and the next call runs on one thread; afterwards one call in up to kProbeMax pays the slow
// team (the median is unaffected). When the core frees up, the next probe finds the team faster and switches back.
//
// ThreadedCall runs one call at the chosen size on the calling thread's OpenMP ICV (omp_set_num_threads, restored
// afterwards) and records its time. The operator wrapper runs any BlendshapeOperator that way: its output is the
// inner operator's at that team size (every operator in core/ gives bit-identical results at 1 and 2 threads:
// tests/core/thread_choice_test.cpp). Thread-safe: concurrent calls share the estimates under a mutex.
#pragma once
#include <memory>
#include <mutex>

#include "core/blendshape_operator.h"
#include "core/stopwatch.h"

namespace fplay::core {

class ThreadChoice {
 public:
  static constexpr int kProbeFirst = 8;
  static constexpr int kProbeMax = 512;

  /// maxThreads <= 0: omp_get_max_threads() of the calling thread. With maxThreads == 1 the choice is always 1.
  explicit ThreadChoice(int maxThreads = 0);

  /// The team size for the next call (1 or maxThreads()).
  int next();
  /// That call's wall time, milliseconds (a non-finite or negative time is ignored).
  void record(int threads, double ms);

  int maxThreads() const { return max_; }
  /// The current choice (what next() returns except when it probes).
  int current() const;
  /// The estimates, ms (0 until measured): [0] one thread, [1] maxThreads().
  double estimate(int threads) const;

 private:
  mutable std::mutex m_;
  int max_ = 1;
  int choice_ = 1;        ///< index: 0 = one thread, 1 = max
  double est_[2] = {0, 0};
  bool seen_[2] = {false, false};
  int untilProbe_ = kProbeFirst;
  int interval_ = kProbeFirst;
  bool probing_ = false;
};

/// Runs f() with omp_set_num_threads(choice.next()) on this thread (the previous value restored), times it and
/// records the time. Returns the team size it used.
template <class F>
int runThreaded(ThreadChoice& choice, F&& f);

/// An operator whose apply / applyBatch run the inner one through a ThreadChoice of its own: name(), sizes,
/// storage and vertexRows are the inner operator's. nullptr → InvalidInput.
std::unique_ptr<BlendshapeOperator> makeThreadAdaptive(std::shared_ptr<const BlendshapeOperator> inner,
                                                       int maxThreads = 0);

// ---- implementation of the template ----------------------------------------------------------------------------

/// RAII: sets this thread's OpenMP team size, restores the previous one.
class ScopedOmpThreads {
 public:
  explicit ScopedOmpThreads(int n);
  ~ScopedOmpThreads();
  ScopedOmpThreads(const ScopedOmpThreads&) = delete;
  ScopedOmpThreads& operator=(const ScopedOmpThreads&) = delete;

 private:
  int previous_;
};

template <class F>
int runThreaded(ThreadChoice& choice, F&& f) {
  const int n = choice.next();
  const Stopwatch sw;
  {
    ScopedOmpThreads scope(n);
    f();
  }
  choice.record(n, sw.ms());
  return n;
}

}  // namespace fplay::core
