// scripted_work_test.cpp — issue 12's animator sessions in the real window under Xvfb (`faceplay --script`):
// three poses keyed at 0, 1 and 2 s on an empty timeline export as a clip alone (glTF clip file and Live Link CSV);
// Esc with a menu open closes the menu and the window stays; quitting with unsaved work asks first; a SIGKILL after
// an edit leaves a crash journal that the next start restores; dropping each file type opens it (a rig dropped over
// unsaved work asks Save / Discard / Cancel first).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "app_test_rig.h"
#include "app_test_util.h"
#include "core/gltf_io.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/livelink_csv.h"
#include "core/rig_io.h"
#include "render/image.h"
#include "test_paths.h"

using namespace fplay;

namespace {
nlohmann::json state(const std::string& path) {
  const std::string text = test::slurp(path);
  INFO(path);
  REQUIRE_FALSE(text.empty());
  return nlohmann::json::parse(text);
}
std::string q(const std::string& path) { return "\"" + path + "\""; }
}  // namespace

TEST_CASE("scripted_work: three keys at 0, 1, 2 s on an empty timeline export as a clip of three keys over 2 s",
          "[app]") {
  const std::string dir = test::tmpDir("scripted_work_keys");
  test::Xvfb x(90 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const std::string script = dir + "/events.json";
  core::writeFileAtomic(script, R"({"events": [
    {"t": 0.1, "do": "new_clip", "length": 1.0, "fps": 30},
    {"t": 0.2, "do": "dump_state", "path": "empty.json"},
    {"t": 0.3, "do": "seek", "time": 0.0},
    {"t": 0.35, "do": "set_slider", "control": "jawOpen", "value": 0.25},
    {"t": 0.4, "do": "key"},
    {"t": 0.5, "do": "seek", "time": 1.0},
    {"t": 0.55, "do": "set_slider", "control": "jawOpen", "value": 0.75},
    {"t": 0.6, "do": "press_key", "key": "K"},
    {"t": 0.7, "do": "seek", "time": 2.0},
    {"t": 0.75, "do": "set_slider", "control": "jawOpen", "value": 0.5},
    {"t": 0.8, "do": "key"},
    {"t": 0.9, "do": "export_clip_only", "path": "take.glb"},
    {"t": 1.0, "do": "export_clip_only", "path": "take.csv"},
    {"t": 1.1, "do": "dump_state", "path": "keyed.json"},
    {"t": 1.2, "do": "screenshot", "path": "timeline.png"},
    {"t": 1.3, "do": "quit"}]})");
  const int rc = test::runFaceplay("--demo-small --script " + q(script) + " --size 1280x800", dir + "/run.log", x.env());
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);
  const auto empty = state(dir + "/empty.json");
  REQUIRE(empty["clip_keys"].empty());
  REQUIRE(empty["clip_length"] == 1.0);
  const auto keyed = state(dir + "/keyed.json");
  REQUIRE(keyed["clip_keys"] == nlohmann::json::array({0.0, 1.0, 2.0}));
  REQUIRE(keyed["clip_length"] == 2.0);  // the key past the end extended the clip
  REQUIRE(keyed["unsaved"] == false);    // exported

  // the glTF clip file: one animation, three keys over 2 s, the keyed values; it names the rig
  REQUIRE(core::isGltfClipFile(dir + "/take.glb"));
  const std::vector<core::Clip> clips = core::loadGltfClips(dir + "/take.glb");
  REQUIRE(clips.size() == 1);
  const core::Clip& c = clips[0];
  REQUIRE(c.times == std::vector<double>{0.0, 1.0, 2.0});
  REQUIRE(c.endTime() == 2.0);
  const int col = static_cast<int>(std::find(c.channels.begin(), c.channels.end(), "jawOpen") - c.channels.begin());
  REQUIRE(col < c.nChannels());
  REQUIRE(c.values(0, col) == Approx(0.25f));
  REQUIRE(c.values(1, col) == Approx(0.75f));
  REQUIRE(c.values(2, col) == Approx(0.5f));
  // the Live Link CSV: 2 s at 30 fps = 61 rows, JawOpen at the keys
  const core::Clip csv = core::loadLiveLinkCsv(dir + "/take.csv");
  REQUIRE(csv.nKeys() == 61);
  REQUIRE(csv.endTime() == Approx(2.0));
  REQUIRE(csv.sample(1.0)[17] == Approx(0.75f).margin(1e-6));  // column 17 is JawOpen
  REQUIRE(render::loadPng(dir + "/timeline.png").width == 1280);
}

TEST_CASE("scripted_work: Esc with a menu open closes it and the window stays; quitting unsaved work asks", "[app]") {
  const std::string dir = test::tmpDir("scripted_work_esc");
  test::Xvfb x(120 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const std::string script = dir + "/events.json";
  core::writeFileAtomic(script, R"({"events": [
    {"t": 0.1, "do": "open_menu", "name": "File"},
    {"t": 0.2, "do": "next_frame"}, {"t": 0.2, "do": "next_frame"},
    {"t": 0.3, "do": "dump_state", "path": "menu.json"},
    {"t": 0.35, "do": "screenshot", "path": "menu.png"},
    {"t": 0.4, "do": "press_key", "key": "Escape"},
    {"t": 0.5, "do": "next_frame"}, {"t": 0.5, "do": "next_frame"},
    {"t": 0.6, "do": "dump_state", "path": "after_esc.json"},
    {"t": 0.7, "do": "set_slider", "control": "jawOpen", "value": 0.5},
    {"t": 0.8, "do": "press_key", "key": "Escape"},
    {"t": 0.85, "do": "next_frame"},
    {"t": 0.9, "do": "request_quit"},
    {"t": 0.95, "do": "next_frame"}, {"t": 0.95, "do": "next_frame"},
    {"t": 1.0, "do": "dump_state", "path": "question.json"},
    {"t": 1.05, "do": "screenshot", "path": "question.png"},
    {"t": 1.1, "do": "answer", "button": "cancel"},
    {"t": 1.15, "do": "next_frame"}, {"t": 1.15, "do": "next_frame"},
    {"t": 1.2, "do": "dump_state", "path": "cancelled.json"},
    {"t": 1.21, "do": "press_key", "key": "O", "ctrl": true},
    {"t": 1.22, "do": "next_frame"}, {"t": 1.22, "do": "next_frame"},
    {"t": 1.23, "do": "dump_state", "path": "browser.json"},
    {"t": 1.24, "do": "press_key", "key": "Escape"},
    {"t": 1.25, "do": "next_frame"}, {"t": 1.25, "do": "next_frame"},
    {"t": 1.26, "do": "dump_state", "path": "browser_closed.json"},
    {"t": 1.3, "do": "request_quit"},
    {"t": 1.4, "do": "answer", "button": "discard"},
    {"t": 5.0, "do": "dump_state", "path": "never.json"}]})");
  const int rc = test::runFaceplay("--demo-small --script " + q(script) + " --size 1280x800", dir + "/run.log", x.env());
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);
  REQUIRE(state(dir + "/menu.json")["open_popups"].get<int>() >= 1);  // the File menu was open
  const auto esc = state(dir + "/after_esc.json");                   // the window stayed: it dumped after Esc
  REQUIRE(esc["open_popups"] == 0);                                   // and the menu closed
  REQUIRE(esc["quit_question"] == false);
  const auto question = state(dir + "/question.json");  // the second Esc did not quit either
  REQUIRE(question["unsaved"] == true);
  REQUIRE(question["quit_question"] == true);
  const auto cancelled = state(dir + "/cancelled.json");
  REQUIRE(cancelled["quit_question"] == false);
  REQUIRE(cancelled["controls"]["jawOpen"].get<float>() == Approx(0.5f));
  REQUIRE(state(dir + "/browser.json")["open_popups"] == 1);         // Ctrl+O opened the file browser
  REQUIRE(state(dir + "/browser_closed.json")["open_popups"] == 0);  // and Esc cancelled it
  REQUIRE_FALSE(std::filesystem::exists(dir + "/never.json"));  // Discard quit before the last event
}

TEST_CASE("scripted_work: SIGKILL after an edit, restart, restore: the edit is there", "[app]") {
  const std::string dir = test::tmpDir("scripted_work_sigkill");
  test::Xvfb x(150 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const std::string journal = dir + "/state/recovery.json", marker = dir + "/edited.json";
  core::writeFileAtomic(dir + "/edit.json", R"({"events": [
    {"t": 0.1, "do": "seek", "time": 0.5},
    {"t": 0.2, "do": "set_slider", "control": "jawOpen", "value": 0.625},
    {"t": 0.3, "do": "set_slider", "control": "mouthSmile_L", "value": 0.375},
    {"t": 0.4, "do": "key"},
    {"t": 0.5, "do": "next_frame"},
    {"t": 0.6, "do": "dump_state", "path": "edited.json"},
    {"t": 60.0, "do": "quit"}]})");
  // start it in the background, wait for the edit, then SIGKILL it (no chance to save or clean up); the journal is
  // written at the end of each frame, and the marker is dumped a frame after the last edit
  const std::string pidFile = dir + "/pid";
  const std::string cmd = x.env() + " " + q(test::faceplayExe()) + " --demo-small --recovery-file " + q(journal) +
                          " --script " + q(dir + "/edit.json") + " > " + q(dir + "/run1.log") + " 2>&1 & echo $! > " +
                          q(pidFile);
  REQUIRE(std::system(cmd.c_str()) == 0);
  for (int i = 0; i < 600 && !std::filesystem::exists(marker); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const pid_t pid = static_cast<pid_t>(std::stol(test::slurp(pidFile)));
  REQUIRE(std::filesystem::exists(marker));
  REQUIRE(kill(pid, SIGKILL) == 0);
  for (int i = 0; i < 100 && kill(pid, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(std::filesystem::exists(journal));
  const auto before = state(marker);

  core::writeFileAtomic(dir + "/restore.json", R"({"events": [
    {"t": 0.2, "do": "dump_state", "path": "offered.json"},
    {"t": 0.3, "do": "answer", "button": "restore"},
    {"t": 0.5, "do": "dump_state", "path": "restored.json"},
    {"t": 0.6, "do": "quit"}]})");
  const int rc = test::runFaceplay("--demo-small --recovery-file " + q(journal) + " --script " + q(dir + "/restore.json"),
                                   dir + "/run2.log", x.env());
  INFO(test::slurp(dir + "/run1.log") + test::slurp(dir + "/run2.log"));
  REQUIRE(rc == 0);
  REQUIRE(state(dir + "/offered.json")["restore_offered"] == true);
  const auto after = state(dir + "/restored.json");
  REQUIRE(after["controls"]["jawOpen"].get<float>() == Approx(0.625f));
  REQUIRE(after["controls"]["mouthSmile_L"].get<float>() == Approx(0.375f));
  REQUIRE(after["controls"] == before["controls"]);
  REQUIRE(after["clip_keys"] == before["clip_keys"]);
  REQUIRE(before["clip_offsets"] == 1);  // the demo clip is a capture: the key became an offset of its layer
  REQUIRE(after["clip_offsets"] == 1);   // and it was restored
  REQUIRE(after["unsaved"] == true);                   // restored work is still unsaved
}

TEST_CASE("scripted_work: dropping each file type opens it (rig, OBJ folder, blob, clip, pose)", "[app]") {
  const std::string dir = test::tmpDir("scripted_work_drop");
  test::Xvfb x(180 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  core::Rig rig = test::tinyRig();
  core::saveRig(rig, dir + "/tiny.glb");
  core::saveHssBlob(dir + "/tiny.hss", core::buildHss(rig.B), core::HssOptions(), core::fingerprint(rig));
  core::writeFileAtomic(dir + "/pose.json",
                        R"({"version": 1, "rig": "tiny", "controls": {"jawOpen": 0.5, "mouthSmile": 0.25}})");
  core::Clip take;
  take.name = "take";
  take.channels = {"JawOpen", "EyeBlinkLeft"};
  take.times = {0.0, 1.0};
  take.values = Eigen::MatrixXf::Constant(2, 2, 0.5f);
  core::saveLiveLinkCsv(take, 30.0, 1.0, dir + "/take.csv");
  core::saveGltfClips(rig, rig.clips, dir + "/clipfile.glb");
  std::filesystem::create_directories(dir + "/objs");
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n";
  core::writeFileAtomic(dir + "/objs/neutral.obj", tri);
  core::writeFileAtomic(dir + "/objs/jawOpen.obj", "v 0 0 0\nv 1 0 0\nv 0 1.5 0\nv 1 1 0\nf 1 2 4 3\n");
  auto drop = [&](double t, const std::string& path, const std::string& dump) {
    // the window opens dropped files after the frame's events: the dump waits a frame
    return R"({"t": )" + std::to_string(t) + R"(, "do": "drop", "path": ")" + std::filesystem::path(path).filename().string() + R"("}, {"t": )" +
           std::to_string(t) + R"(, "do": "next_frame"}, {"t": )" + std::to_string(t) + R"(, "do": "next_frame"},
    {"t": )" + std::to_string(t + 0.1) + R"(, "do": "dump_state", "path": ")" + dump + R"("},)";
  };
  core::writeFileAtomic(dir + "/events.json", R"({"events": [
    )" + drop(0.1, dir + "/tiny.glb", "rig.json") + drop(0.3, dir + "/tiny.hss", "blob.json") +
                                                   drop(0.5, dir + "/take.csv", "csv.json") +
                                                   drop(0.7, dir + "/clipfile.glb", "clipfile.json") +
                                                   drop(0.9, dir + "/pose.json", "pose.json.out") +
                                                   R"({"t": 1.05, "do": "set_slider", "control": "jawOpen", "value": 0.7},
    )" + drop(1.1, dir + "/objs", "objs_question.json") + R"(
    {"t": 1.25, "do": "answer", "button": "cancel"},
    {"t": 1.25, "do": "next_frame"}, {"t": 1.25, "do": "next_frame"},
    {"t": 1.3, "do": "dump_state", "path": "objs_cancelled.json"},
    )" + drop(1.35, dir + "/objs", "objs_question2.json") + R"(
    {"t": 1.5, "do": "answer", "button": "discard"},
    {"t": 1.5, "do": "next_frame"}, {"t": 1.5, "do": "next_frame"},
    {"t": 1.55, "do": "dump_state", "path": "objs.json"},
    {"t": 1.7, "do": "quit"}]})");
  const int rc = test::runFaceplay("--demo-small --script " + q(dir + "/events.json"), dir + "/run.log", x.env());
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);
  REQUIRE(state(dir + "/rig.json")["rig"] == "tiny");
  REQUIRE_THAT(state(dir + "/blob.json")["status"].get<std::string>(), Catch::Contains("loaded blob"));
  const auto csv = state(dir + "/csv.json");
  REQUIRE(csv["clip"] == "take");
  REQUIRE(csv["clips"] == 2);  // the rig's own clip and the take
  REQUIRE(state(dir + "/clipfile.json")["clips"] == 3);
  const auto pose = state(dir + "/pose.json.out");
  REQUIRE(pose["controls"]["jawOpen"].get<float>() == Approx(0.5f));
  REQUIRE(pose["controls"]["mouthSmile"].get<float>() == Approx(0.25f));
  // a rig dropped over unsaved work (a slider moved) asks Save / Discard / Cancel first
  const auto question = state(dir + "/objs_question.json");
  REQUIRE(question["unsaved"] == true);
  REQUIRE(question["quit_question"] == true);
  REQUIRE_THAT(question["question_opens"].get<std::string>(), Catch::EndsWith("objs"));
  REQUIRE(question["rig"] == "tiny");
  const auto cancelled = state(dir + "/objs_cancelled.json");  // Cancel keeps the rig and the work
  REQUIRE(cancelled["quit_question"] == false);
  REQUIRE(cancelled["question_opens"].is_null());
  REQUIRE(cancelled["rig"] == "tiny");
  REQUIRE(cancelled["controls"]["jawOpen"].get<float>() == Approx(0.7f));
  REQUIRE(state(dir + "/objs_question2.json")["quit_question"] == true);
  const auto objs = state(dir + "/objs.json");  // Discard opens it
  REQUIRE(objs["quit_question"] == false);
  REQUIRE(objs["errors"].empty());
  REQUIRE(objs["rig"] == "objs");  // the OBJ folder is the rig now (named after its folder)
}
