// playback.h — the timeline clock. Playback follows wall-clock time: each frame advances the playhead by
// speed · (wall seconds since the previous frame), so a slow evaluation skips clip time instead of slowing the
// clip down; the frames that could not be shown at the display rate are counted as dropped.
//   t ← t + speed·Δt_wall;  loop: t wraps into [start, end);  no loop: t clamps to end and playback stops
//   dropped += max(0, round(Δt_wall / frameInterval) − 1)        (frameInterval = 1 / targetFps)
#pragma once

namespace fplay::app {

class Playback {
 public:
  void setRange(double start, double end);  ///< clip time range; keeps the playhead inside it
  double start() const { return start_; }
  double end() const { return end_; }

  void play();
  void pause() { playing_ = false; }
  bool playing() const { return playing_; }
  /// Sets the playhead (clamped to the range). Scrubbing pauses nothing.
  void seek(double t);
  double time() const { return time_; }
  /// One frame (1/targetFps seconds of clip time) forward (+1) or back (−1); pauses.
  void step(int frames);

  /// Advances by wall-clock dt (seconds, >= 0) when playing; returns true when the playhead moved.
  bool advance(double wallDt);

  bool loop = true;
  double speed = 1.0;        ///< clip seconds per wall second (> 0)
  double targetFps = 60.0;   ///< display rate used for frame steps and dropped-frame accounting

  long long framesShown() const { return shown_; }
  long long framesDropped() const { return dropped_; }

 private:
  double start_ = 0.0, end_ = 0.0, time_ = 0.0;
  bool playing_ = false;
  long long shown_ = 0, dropped_ = 0;
};

}  // namespace fplay::app
