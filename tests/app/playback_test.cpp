// playback_test.cpp — the playhead follows wall-clock time (speed, loop, clamp) and counts dropped frames.
#include <catch2/catch.hpp>

#include "app/faceplay/playback.h"

using namespace fplay;

TEST_CASE("playback: advances by speed times wall time, loops and clamps", "[app]") {
  app::Playback p;
  p.setRange(1.0, 3.0);
  p.seek(1.0);
  REQUIRE_FALSE(p.advance(0.5));  // paused: no motion
  REQUIRE(p.time() == 1.0);
  p.play();
  REQUIRE(p.advance(0.5));
  REQUIRE(p.time() == Approx(1.5));
  p.speed = 2.0;
  p.advance(0.25);
  REQUIRE(p.time() == Approx(2.0));
  p.advance(0.75);  // 2.0 + 1.5 = 3.5 → wraps to 1.5
  REQUIRE(p.time() == Approx(1.5));
  REQUIRE(p.playing());
  p.loop = false;
  p.advance(1.0);  // 1.5 + 2 → clamps at 3, stops
  REQUIRE(p.time() == Approx(3.0));
  REQUIRE_FALSE(p.playing());
  p.play();  // at the end without loop: restarts from the start
  REQUIRE(p.time() == Approx(1.0));
}

TEST_CASE("playback: slow frames are counted as dropped, clip time still follows the wall clock", "[app]") {
  app::Playback p;
  p.setRange(0.0, 10.0);
  p.targetFps = 60.0;
  p.play();
  for (int i = 0; i < 10; ++i) p.advance(1.0 / 60.0);
  REQUIRE(p.framesDropped() == 0);
  p.advance(4.0 / 60.0);  // one displayed frame took four display intervals
  REQUIRE(p.framesDropped() == 3);
  REQUIRE(p.framesShown() == 11);
  REQUIRE(p.time() == Approx(14.0 / 60.0));
}

TEST_CASE("playback: step and seek stay inside the range", "[app]") {
  app::Playback p;
  p.setRange(0.0, 1.0);
  p.play();
  p.step(3);
  REQUIRE_FALSE(p.playing());
  REQUIRE(p.time() == Approx(3.0 / 60.0));
  p.step(-10);
  REQUIRE(p.time() == 0.0);
  p.seek(5.0);
  REQUIRE(p.time() == 1.0);
  p.seek(std::nan(""));
  REQUIRE(p.time() == 0.0);
}
