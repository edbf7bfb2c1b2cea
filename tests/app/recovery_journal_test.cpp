// recovery_journal_test.cpp — the crash journal (app/faceplay/recovery_journal.h): a session's unsaved work (pose,
// clips with keys, length, rate, interpolation and offset layer) round-trips exactly; the journal is written after
// a change, removed when nothing is unsaved, and a file for another rig or a broken one is refused by name.
#include <catch2/catch.hpp>
#include <filesystem>

#include "app/faceplay/recovery_journal.h"
#include "app_test_rig.h"
#include "core/error.h"
#include "core/file_io.h"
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
  REQUIRE_THROWS_WITH(app::parseRecovery("{", "j.json", s.rig()), Catch::Contains("j.json: not a recovery file"));
  std::string bad = text;
  bad.replace(bad.find("\"version\":1"), 11, "\"version\":7");
  REQUIRE_THROWS_WITH(app::parseRecovery(bad, "j.json", s.rig()), Catch::Contains("\"version\": expected 1, got 7"));
}
