// progress.h — how long-running core work (import, reordering, HSS build, synth) reports progress.
// core never prints: callers pass a Progress; the CLI draws a bar, the app a progress popup, tests pass nothing.
// Long work can also be cancelled cooperatively: the caller owns a CancelToken and passes a pointer to it; the work
// polls it at safe points (between levels or passes, never inside an OpenMP region) and throws Cancelled.
#pragma once
#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace fplay::core {

/// Called with the current stage name and the fraction done in that stage, in [0,1]. May be empty.
using Progress = std::function<void(const std::string& stage, double fraction)>;

inline void report(const Progress& progress, const std::string& stage, double fraction) {
  if (progress) progress(stage, fraction);
}

/// Set from any thread (a Cancel button, the window closing); read by the work at its safe points.
class CancelToken {
 public:
  void cancel() { flag_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return flag_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> flag_{false};
};

/// Thrown by cancelled work; what() names the stage it stopped in.
class Cancelled : public std::runtime_error {
 public:
  explicit Cancelled(const std::string& stage) : std::runtime_error("cancelled during " + stage) {}
};

/// The safe-point check: throws Cancelled(stage) when `token` is non-null and cancelled.
inline void throwIfCancelled(const CancelToken* token, const std::string& stage) {
  if (token && token->cancelled()) throw Cancelled(stage);
}

}  // namespace fplay::core
