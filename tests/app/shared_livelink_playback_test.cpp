// shared_livelink_playback_test.cpp — a Live Link Face capture played on the ICT-FaceKit rig: the playhead follows
// the wall clock and, at each CSV row's own timestamp, the bound controls hold that row's values (so playback
// advances at the clip's timestamps, not at a frame counter). Needs ../shared (exits 77 = SKIPPED without it).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/player_session.h"
#include "core/livelink_csv.h"
#include "test_paths.h"

using namespace fplay;
namespace fs = std::filesystem;

namespace {
std::string firstCsv() {
  std::vector<std::string> csv;
  for (const auto& e : fs::directory_iterator(test::livelinkDir()))
    if (e.path().extension() == ".csv") csv.push_back(e.path().string());
  std::sort(csv.begin(), csv.end());
  REQUIRE_FALSE(csv.empty());
  return csv.front();
}
}  // namespace

TEST_CASE("shared_livelink_playback: ICT plays a Live Link capture at the capture's timestamps", "[app][shared]") {
  app::PlayerSession s;
  s.openRig(test::ictModelDir());
  const std::string csv = firstCsv();
  CAPTURE(csv);
  const auto unmapped = s.importClip(csv);
  REQUIRE(std::find(unmapped.begin(), unmapped.end(), "HeadYaw") != unmapped.end());  // head rotation: no control

  // reference: the raw CSV clip, read independently of the session
  const core::Clip raw = core::loadLiveLinkCsv(csv);
  const int jawCol = static_cast<int>(std::find(raw.channels.begin(), raw.channels.end(), "JawOpen") - raw.channels.begin());
  REQUIRE(jawCol < raw.nChannels());
  const int jaw = s.rig().controlIndex("jawOpen");
  REQUIRE(jaw >= 0);
  REQUIRE(raw.values.col(jawCol).maxCoeff() > 0.05f);  // the capture opens the jaw: a non-vacuous comparison

  const core::Clip* clip = s.clip();
  REQUIRE(clip != nullptr);
  REQUIRE(clip->startTime() == Approx(raw.startTime()));
  REQUIRE(clip->endTime() == Approx(raw.endTime()));

  // play from the start with wall-clock steps of 1/60 s: at each step the jaw equals the raw clip at that time
  s.seek(raw.startTime());
  app::Playback& p = s.playback();
  p.loop = false;
  p.play();
  double wall = 0.0;
  const int steps = std::min(240, static_cast<int>(raw.duration() * 60.0) - 1);
  for (int i = 0; i < steps; ++i) {
    REQUIRE(s.tick(1.0 / 60.0));
    wall += 1.0 / 60.0;
    CAPTURE(i);
    REQUIRE(p.time() == Approx(raw.startTime() + wall).margin(1e-9));
    REQUIRE(s.controls()[jaw] == Approx(raw.sample(p.time())[jawCol]).margin(1e-5));
  }

  // at the CSV rows' own timestamps the controls are the rows' values (key k sits at times[k], not k/60)
  for (int k : {1, raw.nKeys() / 3, raw.nKeys() / 2, raw.nKeys() - 2}) {
    s.seek(raw.times[k]);
    CAPTURE(k, raw.times[k]);
    REQUIRE(s.controls()[jaw] == Approx(raw.values(k, jawCol)).margin(1e-6));
  }

  // half speed: the same wall time covers half the clip time
  s.seek(raw.startTime());
  p.speed = 0.5;
  p.play();
  s.tick(1.0);
  REQUIRE(p.time() == Approx(raw.startTime() + 0.5));

  // and the frame evaluates on the ICT rig (HSS-free path: dense) with the clip's pose
  render::HostVertexSink sink(s.rig().nVertices());
  app::CpuFrameEvaluator ev(s.rig(), s.representations().dense(), nullptr);
  app::FrameTimings t;
  ev.evaluate(s.controls(), sink, t);
  REQUIRE(std::all_of(sink.positions().begin(), sink.positions().end(), [](float v) { return std::isfinite(v); }));
}
