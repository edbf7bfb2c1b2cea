// player_session_test.cpp — the player's model without GL: symmetry lock, undo/redo of slider and key edits,
// keying / deleting at the playhead, clip playback sampling, bad input keeping the current rig, clip import from a
// .glb and clip export.
#include <catch2/catch.hpp>
#include <sstream>

#include "app/faceplay/player_session.h"
#include "app_test_rig.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/livelink_csv.h"
#include "core/rig_io.h"
#include "test_paths.h"

using namespace fplay;

using test::tinySession;

TEST_CASE("player_session: the symmetry lock mirrors _L/_R edits", "[app]") {
  app::PlayerSession s = tinySession();
  REQUIRE(s.mirrorOf(1) == 2);
  REQUIRE(s.mirrorOf(2) == 1);
  REQUIRE(s.mirrorOf(0) == -1);
  s.setControl("eyeBlink_L", 0.7f);
  REQUIRE(s.controls()[2] == 0.0f);
  s.symmetryLock = true;
  s.setControl("eyeBlink_R", 0.4f);
  REQUIRE(s.controls()[1] == Approx(0.4f));
  REQUIRE(s.controls()[2] == Approx(0.4f));
  s.setControl("jawOpen", 0.2f);  // no partner: only itself
  REQUIRE(s.controls()[0] == Approx(0.2f));
  REQUIRE_THROWS_WITH(s.setControl("nope", 1.0f), Catch::Contains("expected a name of the rig \"tiny\", got \"nope\""));
  REQUIRE_THROWS_WITH(s.setControl(9, 1.0f), Catch::Contains("expected index 0..3, got 9"));
  REQUIRE_THROWS_WITH(s.setControl(0, std::nanf("")), Catch::Contains("control \"jawOpen\": expected a finite value"));
}

TEST_CASE("player_session: undo and redo restore slider edits in order", "[app]") {
  app::PlayerSession s = tinySession();
  s.setActiveClip(-1);
  s.beginEdit("a");
  s.setControl(0, 0.5f);
  s.beginEdit("b");
  s.setControl(3, 1.0f);
  REQUIRE(s.history().nextUndoLabel() == "b");
  REQUIRE(s.undo());
  REQUIRE(s.controls()[3] == 0.0f);
  REQUIRE(s.controls()[0] == Approx(0.5f));
  REQUIRE(s.undo());
  REQUIRE(s.controls().isZero());
  REQUIRE_FALSE(s.undo());
  REQUIRE(s.redo());
  REQUIRE(s.controls()[0] == Approx(0.5f));
  REQUIRE(s.redo());
  REQUIRE(s.controls()[3] == Approx(1.0f));
  REQUIRE_FALSE(s.redo());
  s.undo();
  s.beginEdit("c");  // a new edit clears the redo list
  REQUIRE_FALSE(s.history().canRedo());
}

TEST_CASE("player_session: the rig's clip drives x at the playhead; keys are undoable", "[app]") {
  app::PlayerSession s = tinySession();
  REQUIRE(s.clip() != nullptr);
  REQUIRE(s.clip()->channels == s.rig().rules.controls);
  s.seek(0.5);
  REQUIRE(s.controls()[0] == Approx(0.5f));
  REQUIRE(s.controls()[1] == Approx(0.25f));
  s.playback().play();
  REQUIRE(s.tick(0.5));
  REQUIRE(s.playback().time() == Approx(1.0));
  REQUIRE(s.controls()[0] == Approx(1.0f));
  s.playback().pause();

  s.seek(1.5);
  s.setControl("mouthSmile", 0.8f);
  const int k = s.keyCurrentPose();
  REQUIRE(k == 2);
  REQUIRE(s.clip()->nKeys() == 4);
  REQUIRE(s.clip()->values(2, 3) == Approx(0.8f));
  REQUIRE(s.undo());
  REQUIRE(s.clip()->nKeys() == 3);
  REQUIRE(s.redo());
  REQUIRE(s.clip()->nKeys() == 4);
  s.seek(1.0);
  REQUIRE(s.deleteKeyAtPlayhead());
  REQUIRE(s.clip()->times == std::vector<double>{0.0, 1.5, 2.0});
  s.seek(0.7);
  REQUIRE_FALSE(s.deleteKeyAtPlayhead());  // no key there
  REQUIRE(s.undo());
  REQUIRE(s.clip()->nKeys() == 4);
}

TEST_CASE("player_session: keying without a clip creates one; undo removes it", "[app]") {
  app::PlayerSession s = tinySession();
  s.setActiveClip(-1);
  const std::size_t before = s.clips().size();
  s.setControl(0, 0.3f);
  s.keyCurrentPose();
  REQUIRE(s.clips().size() == before + 1);
  REQUIRE(s.clip()->nKeys() == 1);
  REQUIRE(s.clip()->values(0, 0) == Approx(0.3f));
  REQUIRE(s.undo());
  REQUIRE(s.clips().size() == before);
  REQUIRE(s.clip() == nullptr);
}

TEST_CASE("player_session: bad input keeps the current rig and representation", "[app]") {
  app::PlayerSession s = tinySession();
  s.setControl(0, 0.4f);
  REQUIRE_THROWS_WITH(s.openRig("/nonexistent/rig.glb"), Catch::Contains("/nonexistent/rig.glb"));
  REQUIRE(s.rig().name == "tiny");
  REQUIRE(s.controls()[0] == Approx(0.4f));
  REQUIRE_THROWS_WITH(s.setRepresentation(core::parseRepresentation("zip")), Catch::Contains("\"zip\"") && Catch::Contains("hss-banded"));
  REQUIRE(s.representation() == core::Representation::Dense);
  REQUIRE_THROWS_WITH(s.importClip("clip.txt"), Catch::Contains("expected a .csv (Live Link Face) or .glb/.gltf"));
  REQUIRE_THROWS_WITH(s.attachBlob("/nonexistent/x.hss"), Catch::Contains("/nonexistent/x.hss"));
  core::Rig bad = test::tinyRig();
  bad.n(0, 0) = std::nanf("");
  REQUIRE_THROWS(s.openRig(bad, "bad.glb"));
  REQUIRE(s.rig().name == "tiny");
  s.setRepresentation(core::Representation::Csr);
  REQUIRE(s.representation() == core::Representation::Csr);
  REQUIRE(s.representations().get(core::Representation::Csr).name() == "csr");
}

TEST_CASE("player_session: exported clip loads back as a glTF animation with the keyed values", "[app]") {
  app::PlayerSession s = tinySession();
  s.seek(0.5);
  s.setControl("mouthSmile", 0.6f);
  s.keyCurrentPose();
  const std::string path = test::tmpDir("session_export") + "/out.glb";
  s.exportClip(path);
  const core::Rig back = core::loadRig(path);
  REQUIRE(back.clips.size() == 1);
  const core::Clip& c = back.clips[0];
  REQUIRE(c.nKeys() == 4);
  const Eigen::VectorXf x = c.sample(0.5);
  const int smile = static_cast<int>(std::find(c.channels.begin(), c.channels.end(), "mouthSmile") - c.channels.begin());
  REQUIRE(smile < c.nChannels());
  REQUIRE(x[smile] == Approx(0.6f).margin(1e-5));
}

TEST_CASE("player_session: importing a .glb's clips adds them as control clips of the session's rig", "[app]") {
  app::PlayerSession s = tinySession();
  const std::size_t before = s.clips().size();
  const std::string dir = test::tmpDir("session_import_glb");
  core::Rig other = test::tinyRig();
  other.clips[0].name = "fromFile";
  core::saveRig(other, dir + "/other.glb");
  REQUIRE(s.importClip(dir + "/other.glb").empty());  // every channel drives a control
  REQUIRE(s.clips().size() == before + 1);
  const core::Clip& c = *s.clip();
  REQUIRE(c.name == "fromFile");
  REQUIRE(c.channels == s.rig().rules.controls);
  REQUIRE(c.times == other.clips[0].times);
  REQUIRE(c.values(1, 0) == Approx(1.0f));  // jawOpen at t=1
  REQUIRE(c.values(2, 1) == Approx(1.0f));  // eyeBlink_L at t=2
  REQUIRE(c.values.col(2).isZero());         // eyeBlink_R undriven
  other.clips.clear();
  core::saveRig(other, dir + "/still.glb");
  REQUIRE_THROWS_WITH(s.importClip(dir + "/still.glb"), dir + "/still.glb: expected at least one animation, got none");
  REQUIRE(s.clips().size() == before + 1);
}

TEST_CASE("player_session: pose files round-trip through the session", "[app]") {
  app::PlayerSession s = tinySession();
  s.setActiveClip(-1);
  s.setControl("eyeBlink_L", 0.9f);
  const std::string path = test::tmpDir("session_pose") + "/pose.json";
  s.savePose(path);
  s.resetControls();
  REQUIRE(s.controls().isZero());
  REQUIRE(s.loadPose(path).empty());
  REQUIRE(s.controls()[1] == Approx(0.9f));
  REQUIRE(s.undo());
  REQUIRE(s.controls().isZero());
}

TEST_CASE("player_session: blobPathBeside replaces the extension", "[app]") {
  REQUIRE(app::blobPathBeside("/a/b/face.glb") == "/a/b/face.hss");
  REQUIRE(app::blobPathBeside("face.gltf") == "face.hss");
}

TEST_CASE("player_session: the startup pose is the pose file, else the clip at --time or its midpoint", "[app]") {
  app::PlayerSession s = tinySession();
  REQUIRE(s.applyStartupPose("", "", std::nullopt).empty());
  REQUIRE(s.playback().time() == Approx(1.0));  // the rig's clip (0..2 s) at its midpoint
  REQUIRE(s.controls()[0] == Approx(1.0f));     // jawOpen keys 0, 1, 0
  REQUIRE(s.applyStartupPose("", "", 2.0).empty());
  REQUIRE(s.playback().time() == Approx(2.0));
  REQUIRE(s.controls()[1] == Approx(1.0f));  // eyeBlink_L keys 0, 0.5, 1

  const std::string path = test::tmpDir("session_startup") + "/pose.json";
  core::writeFileAtomic(path, R"({"version": 1, "rig": "tiny", "controls": {"mouthSmile": 0.3, "nose": 1}})");
  const auto warnings = s.applyStartupPose(path, "", 0.5);  // a pose wins over the clip and --time
  REQUIRE(warnings == std::vector<std::string>{path + ": control \"nose\" is not in the rig; ignored"});
  REQUIRE(s.controls()[3] == Approx(0.3f));
  REQUIRE(s.controls()[0] == 0.0f);

  app::AppOptions o;
  o.demoResolution = 0;
  o.representation = "csr";
  o.posePath = path;
  std::ostringstream err;
  app::PlayerSession demo;
  app::startSession(demo, o, err);
  REQUIRE(demo.rig().name == "demo-small");
  REQUIRE(demo.representation() == core::Representation::Csr);
  REQUIRE_THAT(err.str(), Catch::Contains("faceplay: warning: " + path + ": control \"nose\" is not in the rig"));
  o.representation = "zip";
  REQUIRE_THROWS_WITH(app::startSession(demo, o, err), Catch::Contains("unknown operator \"zip\""));
}

TEST_CASE("player_session: a new clip has the length set; a key past the end extends it", "[app]") {
  app::PlayerSession s = tinySession();
  s.newClip("take", 1.0, 30.0);
  REQUIRE(s.timelineClip()->length == 1.0);
  REQUIRE(s.clip()->nKeys() == 0);
  s.seek(0.5);
  REQUIRE(s.playback().time() == Approx(0.5));
  s.seek(2.0);  // paused: the playhead may go past the end
  REQUIRE(s.playback().time() == Approx(2.0));
  s.setControl(0, 0.7f);
  s.keyCurrentPose();
  REQUIRE(s.clip()->nKeys() == 1);
  REQUIRE(s.timelineClip()->length == Approx(2.0));
  REQUIRE(s.clipsEdited());
  REQUIRE(s.undo());
  REQUIRE(s.clip()->nKeys() == 0);
  REQUIRE(s.timelineClip()->length == 1.0);
  REQUIRE_THROWS_WITH(s.newClip("bad", 2.0, 31.0), Catch::Contains("frame rate"));
}

TEST_CASE("player_session: three keys at 0, 1, 2 s export alone as a glTF clip file and as Live Link CSV", "[app]") {
  app::PlayerSession s = tinySession();
  s.setActiveClip(-1);
  const float jaw[3] = {0.2f, 0.9f, 0.4f};
  for (int k = 0; k < 3; ++k) {
    s.seek(k);
    s.setControl("jawOpen", jaw[k]);
    s.keyCurrentPose();
  }
  REQUIRE(s.clip()->nKeys() == 3);
  REQUIRE(s.timelineClip()->length == app::kDefaultClipLength);
  s.setClipLength(2.0);
  const std::string dir = test::tmpDir("session_export_clip");
  REQUIRE(s.exportClipOnly(dir + "/take.glb").empty());
  REQUIRE_FALSE(s.clipsEdited());
  REQUIRE(s.clipPath() == dir + "/take.glb");
  const std::vector<core::Clip> back = core::loadGltfClips(dir + "/take.glb");
  REQUIRE(back.size() == 1);
  REQUIRE(back[0].times == std::vector<double>{0.0, 1.0, 2.0});
  REQUIRE(back[0].sample(1.0)[0] == Approx(0.9f).margin(1e-6));
  const std::vector<std::string> notCarried = s.exportClipOnly(dir + "/take.csv");
  REQUIRE(notCarried == std::vector<std::string>{"mouthSmile"});  // no Live Link column reads an unsided smile
  const core::Clip csv = core::loadLiveLinkCsv(dir + "/take.csv");
  REQUIRE(csv.nKeys() == 61);  // 2 s at 30 fps
  REQUIRE(csv.sample(2.0)[17] == Approx(0.4f).margin(1e-6));  // JawOpen is column 17
  REQUIRE_THROWS_WITH(s.exportClipOnly(dir + "/take.txt"), Catch::Contains("expected .glb / .gltf"));
}

TEST_CASE("player_session: editing a dense capture adds an eased offset, not a one-frame pop", "[app]") {
  app::PlayerSession s = tinySession();
  core::Clip dense;
  dense.name = "capture";
  dense.channels = {"jawOpen"};
  for (int k = 0; k <= 60; ++k) dense.times.push_back(k / 30.0);
  dense.values = Eigen::MatrixXf::Constant(61, 1, 0.1f);
  core::Rig rig = test::tinyRig();
  rig.clips = {dense};
  s.openRig(rig, "dense");
  REQUIRE(s.timelineClip()->dense);
  s.easeFrames = 5;
  s.seek(1.0);
  s.setControl("jawOpen", 0.6f);
  s.keyCurrentPose();
  REQUIRE(s.clip()->nKeys() == 61);  // the keys stay the capture's
  REQUIRE(s.timelineClip()->layer.edits.size() == 1);
  s.seek(1.0);
  REQUIRE(s.controls()[0] == Approx(0.6f));
  s.seek(1.0 + 1.0 / 30);
  REQUIRE(s.controls()[0] > 0.45f);  // eased, not popped back to 0.1
  s.seek(1.0 + 5.0 / 30);
  REQUIRE(s.controls()[0] == Approx(0.1f));
  const std::string path = test::tmpDir("session_dense") + "/take.glb";
  s.exportClipOnly(path);  // the layer is baked into the exported keys
  const core::Clip back = core::loadGltfClips(path)[0];
  REQUIRE(back.sample(1.0)[0] == Approx(0.6f).margin(1e-5));
  s.seek(1.0);
  REQUIRE(s.deleteKeyAtPlayhead());  // the offset there goes first, the capture's keys stay
  REQUIRE(s.timelineClip()->layer.empty());
  REQUIRE(s.clip()->nKeys() == 61);
}
