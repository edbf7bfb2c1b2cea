// background_build_test.cpp — app::BackgroundHssBuild owns its thread (the destructor cancels and joins it) and
// passes its CancelToken to core::buildHss; PlayerSession owns the builds: a cancelled or dropped one is never
// installed, and stopBuilds() leaves no build thread behind. (Building, progress and adopt():
// representation_set_test.cpp.)
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "app/faceplay/background_build.h"
#include "app/faceplay/player_session.h"
#include "core/demo_rig.h"
#include "core/progress.h"

using namespace fplay;

namespace {
/// The small demo rig (~2k vertices): its HSS build takes far longer than the few microseconds between starting a
/// build and cancelling it, so the cancellation lands inside buildHss.
std::shared_ptr<const core::Rig> smallDemoRig() {
  core::DemoRigOptions o;
  o.resolution = 0;
  return std::make_shared<const core::Rig>(core::makeDemoRig(o));
}
void waitDone(const app::BackgroundHssBuild& b) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!b.done()) {
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}
}  // namespace

TEST_CASE("background_build: cancel() reaches buildHss, which stops with Cancelled", "[app]") {
  const auto rig = smallDemoRig();
  app::BackgroundHssBuild b(rig, core::Representation::HssBanded);
  b.cancel();
  REQUIRE(b.cancelled());
  waitDone(b);
  REQUIRE_THROWS_AS(b.result(), core::Cancelled);
  REQUIRE_THROWS_WITH(b.result(), Catch::StartsWith("cancelled during "));
}

TEST_CASE("background_build: the destructor joins the build thread", "[app]") {
  const auto rig = smallDemoRig();
  { app::BackgroundHssBuild b(rig, core::Representation::Hss); }
  REQUIRE(rig.use_count() == 1);  // no thread holds the rig any more: it was joined, not detached
}

TEST_CASE("background_build: the session owns builds; cancelled or dropped ones are never installed", "[app]") {
  using R = core::Representation;
  app::PlayerSession s;
  s.openRig("", "", 0);
  REQUIRE_THROWS_WITH(s.startBuild(R::Pca), Catch::Contains("\"pca\""));
  REQUIRE_FALSE(s.build());

  s.startBuild(R::Hss);
  const app::BackgroundHssBuild* first = s.build();
  REQUIRE(first);
  REQUIRE(first->representation() == R::Hss);
  s.startBuild(R::Hss);  // already running: the same build
  REQUIRE(s.build() == first);
  s.cancelBuild();
  REQUIRE_FALSE(s.build());
  REQUIRE_FALSE(s.pollBuild());

  s.startBuild(R::HssBanded);
  REQUIRE(s.build());
  s.openRig("", "", 0);  // another rig: the build for the old one is dropped
  REQUIRE_FALSE(s.build());
  s.stopBuilds();
  REQUIRE(s.stopBuilds() == 0);  // every thread has ended
  REQUIRE_FALSE(s.pollBuild());
  REQUIRE(s.representation() == R::Dense);
  REQUIRE_FALSE(s.representations().built(R::Hss));
  REQUIRE_FALSE(s.representations().built(R::HssBanded));
}
