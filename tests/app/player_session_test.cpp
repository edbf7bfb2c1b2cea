// player_session_test.cpp — the player's model without GL: symmetry lock, undo/redo of slider and key edits,
// keying / deleting at the playhead, clip playback sampling, bad input keeping the current rig, clip import from a
// .glb and clip export; a skinned glb's skeletal clip playing (o = LBS of the sampled joint matrices), exported
// and read back, --clip skel.glb, a clip that drives nothing.
#include <catch2/catch.hpp>
#include <iterator>
#include <sstream>

#include "app/faceplay/clip_edit.h"
#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/player_session.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "core/rig_rules.h"
#include "gltf_corpus.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/livelink_csv.h"
#include "core/rig_io.h"
#include "core/rig_symmetry.h"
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

TEST_CASE("player_session: the L/R lock pairs the controls core::mirrorControls pairs (one mirror table)", "[app]") {
  core::Rig rig = test::tinyRig();
  // suffixes and prefixes the old app-only table missed ("_l", "L_"), and a one-sided name that pairs with nothing
  rig.rules.controls = {"jawOpen", "brow_l", "brow_r", "L_cheek"};
  rig.clips[0].channels = {"jawOpen", "brow_l"};
  rig.name = "mirror";
  app::PlayerSession s;
  s.openRig(rig, "mirror");
  const std::vector<int> m = core::mirrorControls(rig.rules.controls);
  for (int c = 0; c < rig.nControls(); ++c) {
    CAPTURE(c);
    REQUIRE(s.mirrorOf(c) == (m[static_cast<size_t>(c)] == c ? -1 : m[static_cast<size_t>(c)]));
  }
  REQUIRE(s.mirrorOf(1) == 2);
  REQUIRE(s.mirrorOf(3) == -1);
  s.symmetryLock = true;
  s.setControl("brow_r", 0.6f);
  REQUIRE(s.controls()[1] == Approx(0.6f));
}

TEST_CASE("player_session: the clip frame rates are the Live Link rates, for a new clip and for setClipFps", "[app]") {
  app::PlayerSession s = tinySession();
  s.newClip("take", 1.0, 30.0);
  for (const double r : app::kClipFrameRates) {  // one list (core::kLiveLinkRates): every rate offered exports
    CAPTURE(r);
    REQUIRE(core::isLiveLinkRate(r));
    REQUIRE_NOTHROW(s.setClipFps(r));
    REQUIRE(s.timelineClip()->fps == r);
  }
  REQUIRE(std::size(app::kClipFrameRates) == std::size(core::kLiveLinkRates));
  REQUIRE_THROWS_WITH(s.setClipFps(29.97),
                      Catch::Contains("clip frame rate: expected one of 24, 25, 30, 48, 50, 60, 120, 240, got 29.97"));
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

TEST_CASE("player_session: a skinned glb's skeletal clip plays on the timeline: o is LBS of the sampled joints",
          "[app]") {
  core::Rig file = test::makeSkinnedTestRig();  // joints neck, head; clip "turn": head LINEAR, neck STEP over 1 s
  file.clips.clear();
  const std::string dir = test::tmpDir("session_skeletal");
  core::saveGltf(file, dir + "/skel.glb");
  app::PlayerSession s;
  s.openRig(dir + "/skel.glb");
  REQUIRE(s.clips().size() == 1);
  const app::TimelineClip& tc = *s.timelineClip();
  REQUIRE(tc.name() == "turn");
  REQUIRE(tc.keys.nKeys() == 0);  // joints only: a keyless clip over the controls
  REQUIRE(tc.skeletal.tracks.size() == 2);
  REQUIRE(tc.length == 1.0);  // the clip's length covers the joint tracks
  REQUIRE(s.skinPose() == nullptr);  // before the playhead moves: the rest pose

  const auto M = core::makeDenseOperator(s.rig().B);
  app::CpuFrameEvaluator ev(s.rig(), *M, nullptr);
  render::HostVertexSink sink(s.rig().nVertices());
  app::FrameTimings t;
  auto positionsAt = [&](double time) {
    s.seek(time);
    ev.setSkinPose(s.skinPose());
    ev.evaluate(s.controls(), sink, t);
    return ev.positions();
  };
  for (const double time : {0.25, 0.4, 0.8}) {
    CAPTURE(time);
    const core::Positions o = positionsAt(time);
    // the expectation from the file's own rig: n + B f(x), then LBS with the joint matrices sampled at t
    core::Positions p = file.n;
    const Eigen::VectorXf d = file.B * core::activate(file.rules, s.controls());
    for (int v = 0; v < file.nVertices(); ++v)
      for (int k = 0; k < 3; ++k) p(v, k) += d(3 * v + k);
    core::JointMatrices K;
    core::jointMatrices(file.skin, core::sampleSkinPose(file.skin, file.skeletalClips[0], time), K);
    core::applySkinLbs(file.skin, K, p);
    REQUIRE((o - p).cwiseAbs().maxCoeff() < 1e-5f);
    REQUIRE((o - file.n).cwiseAbs().maxCoeff() > 0.01f);  // the head turned
  }
  // playing moves the joints with the playhead
  s.seek(0.0);
  s.play();
  REQUIRE(s.tick(0.5));
  REQUIRE(s.skinPose() != nullptr);
  REQUIRE((*s.skinPose())[2].r.angularDistance(Eigen::Quaternionf(Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitY()))) <
          1e-4f);
  // export with the clip: the joint tracks are written and read back as they were
  s.playback().pause();
  s.exportClip(dir + "/out.glb");
  const core::Rig back = core::loadRig(dir + "/out.glb");
  REQUIRE(back.skeletalClips.size() == 1);
  REQUIRE(back.skeletalClips[0].tracks.size() == 2);
  for (std::size_t i = 0; i < 2; ++i)
    REQUIRE(back.skeletalClips[0].tracks[i].keys.values == file.skeletalClips[0].tracks[i].keys.values);
}

TEST_CASE("player_session: --clip skel.glb loads its joint tracks; a clip that drives nothing is an error", "[app]") {
  core::Rig file = test::makeSkinnedTestRig();
  file.clips.clear();
  const std::string dir = test::tmpDir("session_clip_skel");
  core::saveGltf(file, dir + "/skel.glb");
  app::AppOptions o;
  o.rigPath = dir + "/skel.glb";
  o.clipPath = dir + "/skel.glb";
  o.representation = "dense";
  std::ostringstream err;
  app::PlayerSession s;
  app::startSession(s, o, err);
  REQUIRE(s.clips().size() == 2);  // the rig's own and the imported one
  REQUIRE(s.activeClip() == 1);
  REQUIRE(s.timelineClip()->skeletal.tracks.size() == 2);
  REQUIRE(s.playback().time() == Approx(0.5));  // the midpoint of the joint tracks' 1 s
  REQUIRE(s.skinPose() != nullptr);
  REQUIRE(s.startupUnmapped().empty());
  // the same file on a rig without a skeleton drives nothing
  app::PlayerSession tiny = tinySession();
  REQUIRE_THROWS_WITH(tiny.applyStartupPose("", dir + "/skel.glb", std::nullopt),
                      Catch::Contains(dir + "/skel.glb: no clip channel drives a control of rig \"tiny\"") &&
                          Catch::Contains("clip \"turn\", channels: head rotation, neck translation"));
  // a Live Link take with a channel that drives nothing: listed for the popup
  core::writeFileAtomic(dir + "/take.csv",
                        "Timecode,BlendshapeCount,JawOpen,HeadYaw\n10:00:00:00.000,2,0.5,0.1\n10:00:00:01.000,2,0,0\n");
  app::PlayerSession t2 = tinySession();
  REQUIRE(t2.applyStartupPose("", dir + "/take.csv", std::nullopt).size() == 1);
  REQUIRE(t2.startupUnmapped() == std::vector<std::string>{"HeadYaw"});
}

TEST_CASE("player_session: a rig opens on its rest pose (a glTF file's default weights)", "[app]") {
  core::Rig rig = test::tinyRig();
  rig.restPose = Eigen::VectorXf::Zero(rig.nControls());
  rig.restPose(1) = 0.4f;
  const std::string dir = test::tmpDir("player_rest_pose");
  core::saveRig(rig, dir + "/rest.glb");
  app::PlayerSession s;
  s.openRig(dir + "/rest.glb", "", 1);
  REQUIRE(s.controls().size() == rig.nControls());
  REQUIRE(s.controls()(1) == 0.4f);
  REQUIRE(s.controls().cwiseAbs().sum() == 0.4f);
  // without one: all 0
  app::PlayerSession t = tinySession();
  REQUIRE(t.controls().isZero());
}

TEST_CASE("player_session: a clip's head turn survives the clip file and the Live Link CSV export and import",
          "[app]") {
  core::Rig file = test::makeSkinnedTestRig();  // "turn": head rotation about +y 0 → 0.6 → 0 rad (LINEAR), neck STEP
  file.clips.clear();
  app::PlayerSession s;
  s.openRig(file, "skel");
  s.seek(0.5);
  s.setControl("jawOpen", 0.5f);
  s.keyCurrentPose();
  const core::SkeletalClip want = s.timelineClip()->skeletal;
  const std::string dir = test::tmpDir("session_export_joints");
  // the clip file: weights and the joint tracks, bound back to the rig's joints by name
  REQUIRE(s.exportClipOnly(dir + "/turn.glb").empty());
  REQUIRE(core::isGltfClipFile(dir + "/turn.glb"));
  REQUIRE(s.importClip(dir + "/turn.glb").empty());
  const app::TimelineClip& back = *s.timelineClip();
  REQUIRE(back.keys.times == std::vector<double>{0.5});
  REQUIRE(back.skeletal.tracks.size() == want.tracks.size());
  for (std::size_t i = 0; i < want.tracks.size(); ++i) {
    CAPTURE(i);
    REQUIRE(back.skeletal.tracks[i].node == want.tracks[i].node);
    REQUIRE(back.skeletal.tracks[i].keys.interpolation == want.tracks[i].keys.interpolation);
    REQUIRE(back.skeletal.tracks[i].keys.times == want.tracks[i].keys.times);
    REQUIRE(back.skeletal.tracks[i].keys.values.isApprox(want.tracks[i].keys.values, 1e-6f));
  }
  // a joints-only clip exports too (no keys: no weights animation)
  app::PlayerSession jointsOnly;
  jointsOnly.openRig(file, "skel");
  REQUIRE(jointsOnly.exportClipOnly(dir + "/joints.gltf").empty());
  REQUIRE(jointsOnly.importClip(dir + "/joints.gltf").empty());
  REQUIRE(jointsOnly.timelineClip()->skeletal.tracks.size() == 2);

  // Live Link CSV: the head rotation as HeadYaw at every frame; the neck translation has no column
  REQUIRE(s.exportClipOnly(dir + "/turn.csv") == std::vector<std::string>{"smile", "neck translation"});
  const core::Clip csv = core::loadLiveLinkCsv(dir + "/turn.csv");
  const auto col = [&](const char* name) {
    return static_cast<int>(std::find(csv.channels.begin(), csv.channels.end(), name) - csv.channels.begin());
  };
  REQUIRE(csv.sample(0.5)[col("HeadYaw")] == Approx(0.6f).margin(1e-5));
  REQUIRE(csv.sample(0.25)[col("HeadYaw")] == Approx(0.3f).margin(1e-5));
  REQUIRE(csv.sample(0.5)[col("HeadPitch")] == Approx(0.0f).margin(1e-6));
  REQUIRE(csv.sample(0.5)[col("JawOpen")] == Approx(0.5f).margin(1e-6));
  s.importClip(dir + "/turn.csv");
  s.seek(0.25);
  REQUIRE(s.skinPose() != nullptr);
  const Eigen::Quaternionf expected(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()));
  REQUIRE((*s.skinPose())[2].r.angularDistance(expected) < 1e-4f);
}

TEST_CASE("player_session: the interpolation set survives undo / redo, the clip file and the rig export", "[app]") {
  app::PlayerSession s = tinySession();
  s.newClip("take", 2.0, 30.0);
  const float jaw[3] = {0.2f, 0.9f, 0.4f};
  for (int k = 0; k < 3; ++k) {
    s.seek(k);
    s.setControl("jawOpen", jaw[k]);
    s.keyCurrentPose();
  }
  s.setInterpolation(core::Interpolation::Step);
  REQUIRE(s.undo());
  REQUIRE(s.clip()->interpolation == core::Interpolation::Linear);
  REQUIRE(s.redo());
  REQUIRE(s.clip()->interpolation == core::Interpolation::Step);
  const std::string dir = test::tmpDir("session_interpolation");
  for (const core::Interpolation kind : {core::Interpolation::Step, core::Interpolation::CubicSpline}) {
    CAPTURE(core::enumName(core::kInterpolationNames, kind));
    s.setActiveClip(static_cast<int>(std::find_if(s.clips().begin(), s.clips().end(),
                                                  [](const app::TimelineClip& c) { return c.name() == "take"; }) -
                                     s.clips().begin()));
    s.setInterpolation(kind);
    const core::Clip keyed = *s.clip();
    s.exportClipOnly(dir + "/take.glb");
    s.exportClip(dir + "/rig.glb");
    s.importClip(dir + "/take.glb");  // the clip file, back on the timeline
    app::PlayerSession fromRig;
    fromRig.openRig(dir + "/rig.glb");  // the rig export, opened
    const core::Clip* rigClip = nullptr;
    for (const app::TimelineClip& c : fromRig.clips())
      if (c.name() == "take") rigClip = &c.keys;
    REQUIRE(rigClip);
    for (const core::Clip* back : {s.clip(), rigClip}) {
      REQUIRE(back->interpolation == kind);
      REQUIRE(back->times == keyed.times);
      for (const double t : {0.3, 0.5, 1.25, 1.7})
        REQUIRE(back->sample(t).isApprox(keyed.sample(t), 1e-5f));
    }
  }
}
