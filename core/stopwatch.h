// stopwatch.h — wall-clock intervals in milliseconds (per-stage frame timings, benchmarks, progress).
//   Stopwatch sw;  ...;  double ms = sw.ms();  sw.restart();
#pragma once
#include <chrono>

namespace fplay::core {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;
  Stopwatch() : t0_(Clock::now()) {}
  void restart() { t0_ = Clock::now(); }
  /// Milliseconds since construction or the last restart().
  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - t0_).count(); }
  double seconds() const { return ms() * 1e-3; }
  /// ms(), then restart(): consecutive stages timed back to back.
  double lap() {
    const auto now = Clock::now();
    const double t = std::chrono::duration<double, std::milli>(now - t0_).count();
    t0_ = now;
    return t;
  }

 private:
  Clock::time_point t0_;
};

}  // namespace fplay::core
