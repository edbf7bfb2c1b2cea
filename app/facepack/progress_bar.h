// progress_bar.h — a terminal progress bar for core::Progress callbacks (stderr; plain lines when not a tty).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "core/progress.h"

namespace fplay::app {

class ProgressBar {
 public:
  explicit ProgressBar(bool quiet = false) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  ~ProgressBar() { finish(); }

  core::Progress callback() {
    return [this](const std::string& stage, double f) { update(stage, f); };
  }

  void update(const std::string& stage, double f) {
    if (quiet_) return;
    const int pct = static_cast<int>(f * 100.0 + 0.5);
    if (stage != stage_) {
      finish();
      stage_ = stage;
      lastPct_ = -1;
      start_ = std::chrono::steady_clock::now();
    }
    if (pct == lastPct_) return;
    if (!tty_ && pct != 0 && pct != 100 && pct - lastPct_ < 25) return;  // a few lines only in CI logs
    lastPct_ = pct;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int width = 30, filled = std::max(0, std::min(width, pct * width / 100));
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(static_cast<size_t>(width), '.');
    std::fprintf(stderr, tty_ ? "\r%-24s [%s] %3d%% %6.1fs" : "%-24s [%s] %3d%% %6.1fs\n", stage.c_str(), bar.c_str(),
                 pct, secs);
    std::fflush(stderr);
    open_ = tty_;
  }

  void finish() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  bool quiet_, tty_;
  bool open_ = false;
  std::string stage_;
  int lastPct_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace fplay::app
