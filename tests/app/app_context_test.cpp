// app_context_test.cpp — the stats panel's averages (app/faceplay/app_context.h: StatsState): the first frame sets
// every average, later frames mix in at α = 0.1, and the window's stages (ImGui, swap/wait, events) are part of the
// split, so the stages of a frame add up to its wall time.
#include <catch2/catch.hpp>

#include "app/faceplay/app_context.h"

using namespace fplay;

TEST_CASE("app_context: the frame-time split includes the window's stages and adds up to the frame", "[app]") {
  app::FrameTimings t;
  t.weights = 0.5;
  t.matvec = 4.0;
  t.draw = 2.0;
  t.imgui = 1.5;
  t.swap = 10.0;
  t.events = 2.0;
  REQUIRE(t.total() == Approx(6.5));
  REQUIRE(t.frame() == Approx(20.0));
  app::StatsState s;
  s.add(t, 20.0);  // the first frame: averages = that frame, no lag between stages and wall time
  REQUIRE(s.avg.frame() == Approx(s.frameMs));
  REQUIRE(s.fps == Approx(50.0));
  app::FrameTimings u = t;
  u.swap = 30.0;
  s.add(u, 40.0);
  REQUIRE(s.avg.swap == Approx(12.0));   // 0.9 · 10 + 0.1 · 30
  REQUIRE(s.frameMs == Approx(22.0));    // 0.9 · 20 + 0.1 · 40
  REQUIRE(s.avg.frame() == Approx(s.frameMs));
}
