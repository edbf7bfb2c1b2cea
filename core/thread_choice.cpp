// thread_choice.cpp — the run-time team-size choice and the operator wrapper (thread_choice.h).
#include "core/thread_choice.h"

#include <omp.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace fplay::core {

ThreadChoice::ThreadChoice(int maxThreads) : max_(maxThreads > 0 ? maxThreads : omp_get_max_threads()) {
  if (max_ < 1) max_ = 1;
  choice_ = max_ > 1 ? 1 : 0;
}

int ThreadChoice::next() {
  std::lock_guard<std::mutex> lock(m_);
  if (max_ == 1) return 1;
  int pick = choice_;
  if (seen_[choice_] && --untilProbe_ <= 0) pick = 1 - choice_;  // probe the other candidate
  probing_ = pick != choice_;
  return pick == 0 ? 1 : max_;
}

void ThreadChoice::record(int threads, double ms) {
  if (!std::isfinite(ms) || ms < 0) return;
  std::lock_guard<std::mutex> lock(m_);
  if (max_ == 1) return;
  const int i = threads == 1 ? 0 : 1;
  if (i == choice_) {
    est_[i] = seen_[i] ? 0.75 * est_[i] + 0.25 * ms : ms;
  } else {
    est_[i] = ms;
  }
  seen_[i] = true;
  const int before = choice_;
  if (seen_[0] && seen_[1]) choice_ = est_[0] < est_[1] ? 0 : 1;
  if (choice_ != before) {
    interval_ = kProbeFirst;
    untilProbe_ = interval_;
  } else if (probing_ && i != choice_) {  // the probe confirmed the choice: wait longer before the next
    interval_ = std::min(2 * interval_, kProbeMax);
    untilProbe_ = interval_;
  }
  if (i != choice_ || choice_ != before) probing_ = false;
}

int ThreadChoice::current() const {
  std::lock_guard<std::mutex> lock(m_);
  return choice_ == 0 ? 1 : max_;
}

double ThreadChoice::estimate(int threads) const {
  std::lock_guard<std::mutex> lock(m_);
  return est_[threads == 1 ? 0 : 1];
}

ScopedOmpThreads::ScopedOmpThreads(int n) : previous_(omp_get_max_threads()) { omp_set_num_threads(n); }
ScopedOmpThreads::~ScopedOmpThreads() { omp_set_num_threads(previous_); }

namespace {
class ThreadAdaptiveOperator final : public BlendshapeOperator {
 public:
  ThreadAdaptiveOperator(std::shared_ptr<const BlendshapeOperator> inner, int maxThreads)
      : inner_(std::move(inner)), choice_(maxThreads) {}
  std::string name() const override { return inner_->name(); }
  Eigen::Index nRows() const override { return inner_->nRows(); }
  Eigen::Index nCols() const override { return inner_->nCols(); }
  std::size_t storageBytes() const override { return inner_->storageBytes(); }
  void apply(const float* w, float* d) const override {
    runThreaded(choice_, [&] { inner_->apply(w, d); });
  }
  void applyBatch(const float* W, int k, float* D) const override {
    runThreaded(choice_, [&] { inner_->applyBatch(W, k, D); });
  }
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override { return inner_->vertexRows(vertices); }

 private:
  std::shared_ptr<const BlendshapeOperator> inner_;
  mutable ThreadChoice choice_;
};
}  // namespace

std::unique_ptr<BlendshapeOperator> makeThreadAdaptive(std::shared_ptr<const BlendshapeOperator> inner,
                                                       int maxThreads) {
  if (!inner) throw InvalidInput("makeThreadAdaptive: inner: expected an operator, got nullptr");
  return std::make_unique<ThreadAdaptiveOperator>(std::move(inner), maxThreads);
}

}  // namespace fplay::core
