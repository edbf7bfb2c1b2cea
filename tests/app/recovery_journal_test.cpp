// recovery_journal_test.cpp — the crash journal (app/faceplay/recovery_journal.h): a session's unsaved work (pose,
// clips with keys, length, rate, interpolation and tangents, offset layer and joint tracks) round-trips exactly; the journal is written after
// a change, removed when nothing is unsaved, and a file for another rig or a broken one is refused by name.
#include <catch2/catch.hpp>
#include <filesystem>

#include "app/faceplay/recovery_journal.h"
#include "app_test_rig.h"
#include "core/error.h"
#include "core/file_io.h"
#include "gltf_corpus.h"
#include "test_paths.h"

using namespace fplay;

using test::tinySession;

TEST_CASE("recovery_journal: the unsaved work round-trips through the journal", "[app]") {
  app::PlayerSession s = tinySession();
  s.newClip("take", 2.0, 24.0);
  s.seek(0.5);
  s.setControl("jawOpen", 0.375f);
  s.keyCurrentPose();
  s.seek(1.5);
  s.setControl("mouthSmile", 0.8125f);
  s.keyCurrentPose();
  s.setInterpolation(core::Interpolation::CubicSpline);
  s.setControl("eyeBlink_L", 0.25f);  // a pose edit after the keys
  const app::RecoveredWork r = app::parseRecovery(app::recoveryJson(s), "journal", s.rig());
  REQUIRE(r.rigName == "tiny");
  const app::PlayerSession::Work& w = r.work;
  REQUIRE(w.x == s.controls());
  REQUIRE(w.clips.size() == s.clips().size());
  REQUIRE(w.active == s.activeClip());
  REQUIRE(w.time == Approx(1.5));
  const app::TimelineClip& c = w.clips[static_cast<std::size_t>(w.active)];
  REQUIRE(c.keys.times == s.clip()->times);
  REQUIRE(c.keys.values == s.clip()->values);
  REQUIRE(c.keys.interpolation == core::Interpolation::CubicSpline);
  REQUIRE(c.keys.outTangents == s.clip()->outTangents);
  REQUIRE(c.fps == 24.0);
  REQUIRE(c.length == 2.0);
  // restoring it into a fresh session gives the same work
  app::PlayerSession fresh = tinySession();
  fresh.restoreWork(r.work);
  REQUIRE(fresh.controls() == s.controls());
  REQUIRE(fresh.clip()->values == s.clip()->values);
  REQUIRE(fresh.unsaved());
  REQUIRE(fresh.undo());  // the restore is undoable
}

TEST_CASE("recovery_journal: written after a change, removed when nothing is unsaved", "[app]") {
  const std::string dir = test::tmpDir("recovery_journal_update");
  app::RecoveryJournal j(dir + "/state/recovery.json");
  app::PlayerSession s = tinySession();
  REQUIRE_FALSE(j.update(s));  // nothing unsaved: no file
  REQUIRE_FALSE(std::filesystem::exists(j.path()));
  s.setControl(0, 0.5f);
  REQUIRE(j.update(s));
  REQUIRE(std::filesystem::exists(j.path()));
  REQUIRE_FALSE(j.update(s));  // no change since
  const auto back = j.pending(s);
  REQUIRE(back);
  REQUIRE(back->work.x[0] == 0.5f);
  j.paused = true;  // a restore offer is on screen: the file stays as it is
  s.setControl(0, 0.75f);
  REQUIRE_FALSE(j.update(s));
  REQUIRE(j.pending(s)->work.x[0] == 0.5f);
  j.paused = false;
  s.savePose(dir + "/pose.json");  // saved: nothing to recover
  REQUIRE_FALSE(j.update(s));
  REQUIRE_FALSE(std::filesystem::exists(j.path()));
  REQUIRE_FALSE(j.pending(s));
  REQUIRE_FALSE(app::RecoveryJournal().on());
}

TEST_CASE("recovery_journal: a journal of another rig or a broken one is refused with its field", "[app]") {
  app::PlayerSession s = tinySession();
  s.setControl(0, 0.5f);
  const std::string text = app::recoveryJson(s);
  core::Rig other = test::tinyRig();
  other.name = "other";
  REQUIRE_THROWS_WITH(app::parseRecovery(text, "j.json", other),
                      Catch::Contains("j.json: \"rig\": the work of rig \"tiny\", but rig \"other\" is open"));
  REQUIRE_THROWS_WITH(app::parseRecovery("{", "j.json", s.rig()),
                      Catch::Contains("j.json") && Catch::Contains("recovery file"));
  // the guarded parse (core::parseCheckedJson): nesting past its depth is refused before nlohmann sees it
  REQUIRE_THROWS_WITH(app::parseRecovery(std::string(100000, '[') + std::string(100000, ']'), "j.json", s.rig()),
                      Catch::Contains("j.json"));
  // integer fields are range-checked, never cast: an "active" of 1e20 (a float, past int) is refused with its value
  std::string huge = text;
  const std::size_t at = huge.find("\"active\":");
  REQUIRE(at != std::string::npos);
  huge.replace(at, huge.find_first_of(",}", at) - at, "\"active\":1e20");
  REQUIRE_THROWS_WITH(app::parseRecovery(huge, "j.json", s.rig()),
                      Catch::Contains("j.json: \"active\": expected an integer in [-1, 1048576], got 1e+20"));
  std::string bad = text;
  bad.replace(bad.find("\"version\":1"), 11, "\"version\":7");
  REQUIRE_THROWS_WITH(app::parseRecovery(bad, "j.json", s.rig()), Catch::Contains("\"version\": expected 1, got 7"));
}

TEST_CASE("recovery_journal: a clip's joint tracks (a head turn) and cubic tangents survive the journal", "[app]") {
  core::Rig file = test::makeSkinnedTestRig();  // joints neck, head; "turn": head rotation LINEAR, neck STEP
  file.clips.clear();
  app::PlayerSession s;
  s.openRig(file, "skel");
  REQUIRE(s.timelineClip()->skeletal.tracks.size() == 2);
  s.seek(0.25);
  s.setControl("jawOpen", 0.5f);
  s.keyCurrentPose();
  s.seek(0.75);
  s.setControl("jawOpen", 0.25f);
  s.keyCurrentPose();
  s.setInterpolation(core::Interpolation::CubicSpline);
  const app::RecoveredWork r = app::parseRecovery(app::recoveryJson(s), "journal", s.rig());
  const app::TimelineClip& c = r.work.clips[static_cast<std::size_t>(r.work.active)];
  REQUIRE(c.keys.interpolation == core::Interpolation::CubicSpline);
  REQUIRE(c.keys.inTangents == s.clip()->inTangents);
  const core::SkeletalClip& want = s.timelineClip()->skeletal;
  REQUIRE(c.skeletal.tracks.size() == want.tracks.size());
  for (std::size_t i = 0; i < want.tracks.size(); ++i) {
    CAPTURE(i);
    REQUIRE(c.skeletal.tracks[i].node == want.tracks[i].node);
    REQUIRE(c.skeletal.tracks[i].path == want.tracks[i].path);
    REQUIRE(c.skeletal.tracks[i].keys.interpolation == want.tracks[i].keys.interpolation);
    REQUIRE(c.skeletal.tracks[i].keys.times == want.tracks[i].keys.times);
    REQUIRE(c.skeletal.tracks[i].keys.values == want.tracks[i].keys.values);
  }
  // restored into a fresh session, the head turns at the playhead as before
  app::PlayerSession fresh;
  fresh.openRig(file, "skel");
  fresh.restoreWork(r.work);
  fresh.seek(0.4);
  s.seek(0.4);
  REQUIRE(fresh.skinPose() != nullptr);
  REQUIRE((*fresh.skinPose())[2].r.angularDistance((*s.skinPose())[2].r) < 1e-6f);
  REQUIRE(fresh.controls() == s.controls());
  // a journal naming a joint the rig lacks is refused by name
  std::string bad = app::recoveryJson(s);
  bad.replace(bad.find("\"node\":\"head\""), 13, "\"node\":\"tail\"");
  REQUIRE_THROWS_WITH(app::parseRecovery(bad, "j.json", s.rig()),
                      Catch::Contains("j.json: clip 0: joint track 0: \"node\": expected a skeleton node of rig "
                                      "\"io-test\", got \"tail\""));
}
