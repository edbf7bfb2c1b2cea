// playback.cpp — wall-clock playhead with loop / clamp and dropped-frame accounting.
#include "app/faceplay/playback.h"

#include <algorithm>
#include <cmath>

namespace fplay::app {

void Playback::setRange(double start, double end) {
  start_ = start;
  end_ = std::max(start, end);
  time_ = std::clamp(time_, start_, end_);
}

void Playback::play() {
  if (!loop && time_ >= end_) time_ = start_;
  playing_ = true;
}

void Playback::seek(double t) { time_ = std::clamp(std::isfinite(t) ? t : start_, start_, end_); }

void Playback::step(int frames) {
  playing_ = false;
  seek(time_ + frames / std::max(targetFps, 1.0));
}

bool Playback::advance(double wallDt) {
  if (!playing_ || !(wallDt > 0.0)) return false;
  const double frameInterval = 1.0 / std::max(targetFps, 1.0);
  const long long frames = std::llround(wallDt / frameInterval);
  ++shown_;
  if (frames > 1) dropped_ += frames - 1;
  const double len = end_ - start_;
  double t = time_ + std::max(speed, 0.0) * wallDt;
  if (t >= end_) {
    if (loop && len > 0.0) {
      t = start_ + std::fmod(t - start_, len);
    } else {
      t = end_;
      playing_ = false;
    }
  }
  time_ = t;
  return true;
}

}  // namespace fplay::app
