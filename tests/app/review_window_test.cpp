// review_window_test.cpp — `faceplay --review` in the real window under Xvfb (app/faceplay/review_window.h), driven
// by --script: a scripted session writes the rows the plan and the answers imply and ends on the final screen; a
// windowed session killed with SIGKILL mid-way leaves a valid file holding every answer it reported, and `--resume`
// finishes it; and the window's pixels outside the two views are the same whether A is on the left or on the right
// (the views themselves swap). The test starts Xvfb itself on a display derived from its pid.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/faceplay/review_view.h"
#include "app_test_util.h"
#include "core/file_io.h"
#include "core/review_plan.h"
#include "core/review_results.h"
#include "render/image.h"
#include "review_test_fixture.h"
#include "review_test_script.h"

using namespace fplay;

namespace {

constexpr int kW = 1280, kH = 800;

/// A review_answer event for trial `trial`'s scripted answer (review_test_script.h), side-by-side words.
std::string answerEvent(double t, int trial) {
  const test::ScriptedAnswer a = test::scriptedAnswer(trial);
  nlohmann::json e = {{"t", t},
                      {"do", "review_answer"},
                      {"answer", core::reviewAnswerWord(a.answer, core::ReviewMode::SideBySide)},
                      {"confidence", a.confidence},
                      {"comment", a.comment}};
  return e.dump();
}

std::string script(const std::vector<std::string>& events) {
  std::string s = "{\"events\": [";
  for (std::size_t i = 0; i < events.size(); ++i) s += (i ? ",\n" : "\n") + events[i];
  return s + "]}\n";
}

std::string event(double t, const std::string& what, const std::string& path = "") {
  nlohmann::json e = {{"t", t}, {"do", what}};
  // script paths are relative to the script's folder (confined: docs/player.md), and every script here sits beside
  // the files it names
  if (!path.empty()) e["path"] = std::filesystem::path(path).filename().string();
  return e.dump();
}

/// Rows trial..: the scripted answers to the plan's trials (random source: one stimulus per trial).
void requireWindowRows(const core::ReviewResults& r, std::uint64_t seed, int trials) {
  const auto plan = core::planReviewTrials(trials, trials, seed);
  std::set<int> seen;
  for (const core::ReviewRow& row : r.rows) {
    CAPTURE(row.trial);
    REQUIRE(seen.insert(row.trial).second);
    const core::ReviewTrialPlan& p = plan.at(static_cast<std::size_t>(row.trial - 1));
    const test::ScriptedAnswer a = test::scriptedAnswer(row.trial);
    REQUIRE(row.seed == seed);
    REQUIRE(row.poseId == "random:1:" + std::to_string(p.stimulus));
    REQUIRE(row.aFirst == p.aFirst);
    REQUIRE(row.answer == a.answer);
    REQUIRE(row.confidence == a.confidence);
    REQUIRE(row.comment == a.comment);
    REQUIRE(row.reviewer == "xvfb");
    REQUIRE(row.responseSeconds > 0.0);  // measured from the trial's first frame, not scripted
    REQUIRE(row.responseSeconds < 60.0);
    REQUIRE(row.maxVertexError > 0.0);
  }
}

/// RGB of pixel (x, y), y from the top.
std::array<int, 3> rgb(const render::Image& im, int x, int y) {
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * im.width + x);
  return {im.pixels[i], im.pixels[i + 1], im.pixels[i + 2]};
}

/// True when pixel (x, y from the top) lies in one of the views of the side-by-side layout.
bool inView(const app::ReviewLayout& l, int x, int y) {
  const int glY = kH - 1 - y;
  for (int v = 0; v < l.nViews; ++v) {
    const render::Viewport& p = l.views[v];
    if (x >= p.x && x < p.x + p.width && glY >= p.y && glY < p.y + p.height) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("review_window: a scripted review in the real window writes the expected rows and ends complete", "[app]") {
  const test::ReviewFixture& f = test::reviewFixture();
  const std::string dir = test::tmpDir("review_window_rows");
  test::Xvfb x(90 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const int N = 4;
  const std::uint64_t seed = 5;
  std::vector<std::string> ev = {event(0.4, "screenshot", dir + "/trial1.png"),
                                 event(0.5, "dump_state", dir + "/trial1.json")};
  for (int t = 1; t <= N; ++t) ev.push_back(answerEvent(0.6 + 0.3 * (t - 1), t));
  ev.push_back(event(1.9, "screenshot", dir + "/final.png"));
  ev.push_back(event(2.0, "dump_state", dir + "/final.json"));
  core::writeFileAtomic(dir + "/events.json", script(ev));
  const std::string out = dir + "/results.csv";
  const int rc = test::runFaceplay("--review \"" + f.glb + "\" dense \"" + f.coarse + "\" --trials 4 --seed 5 " +
                                       "--reviewer xvfb --device cpu --out \"" + out + "\" --script \"" + dir +
                                       "/events.json\" --size 1280x800",
                                   dir + "/run.log", x.env());
  const std::string log = test::slurp(dir + "/run.log");
  INFO(log);
  REQUIRE(rc == 0);
  REQUIRE(log.find("faceplay: review complete: 4 answers in " + out) != std::string::npos);
  // nothing the process printed names A, B or a side
  for (const char* word : {"dense", "coarse", "hss", "A-left", "B-left"}) REQUIRE(log.find(word) == std::string::npos);

  const core::ReviewResults r = core::loadReviewResults(out);
  REQUIRE(static_cast<int>(r.rows.size()) == N);
  requireWindowRows(r, seed, N);
  for (int t = 1; t <= N; ++t) REQUIRE(r.rows[static_cast<std::size_t>(t - 1)].trial == t);
  REQUIRE(r.header.a == "dense");
  REQUIRE(r.header.b == f.coarse);
  REQUIRE(r.header.rigPath == f.glb);

  const auto s1 = nlohmann::json::parse(test::slurp(dir + "/trial1.json"));
  REQUIRE(s1["phase"] == "trial");
  REQUIRE(s1["trial"] == 1);
  REQUIRE(s1["answered"] == 0);
  const auto s2 = nlohmann::json::parse(test::slurp(dir + "/final.json"));
  REQUIRE(s2["phase"] == "finished");
  REQUIRE(s2["answered"] == N);
  REQUIRE(s2["errors"].empty());

  // the trial screenshot shows two faces (skin where the views' centres are), the final screen none
  const render::Image trial = render::loadPng(dir + "/trial1.png");
  const render::Image fin = render::loadPng(dir + "/final.png");
  REQUIRE(trial.width == kW);
  REQUIRE(trial.height == kH);
  const app::ReviewLayout l = app::reviewLayout({kW, kH, kW, kH}, core::ReviewMode::SideBySide);
  const std::array<int, 3> background = rgb(trial, l.views[0].x + 2, kH - 1 - (l.views[0].y + 2));
  for (int v = 0; v < 2; ++v) {
    const int cx = l.views[v].x + l.views[v].width / 2, cy = kH - 1 - (l.views[v].y + l.views[v].height / 2);
    CAPTURE(v);
    REQUIRE(rgb(trial, cx, cy) != background);
    REQUIRE(rgb(fin, cx, l.views[v].height / 4 + (kH - l.views[v].y - l.views[v].height)) == background);
  }

  // no display: exit 1, and the header already written is a file to resume, which the last line says
  const int noDisplay = test::runFaceplay("--review \"" + f.glb + "\" dense \"" + f.coarse + "\" --device cpu --out \"" +
                                              dir + "/nodisplay.csv\"",
                                          dir + "/nodisplay.log", "env -u DISPLAY -u WAYLAND_DISPLAY");
  const std::string nd = test::slurp(dir + "/nodisplay.log");
  INFO(nd);
  REQUIRE(noDisplay == 1);
  REQUIRE(nd.find("faceplay: error: cannot initialise GLFW") != std::string::npos);
  REQUIRE(nd.find("review paused after 0 of 20 answers; continue with: faceplay --resume " + dir + "/nodisplay.csv") !=
          std::string::npos);
  REQUIRE(core::loadReviewResults(dir + "/nodisplay.csv").rows.empty());
}

TEST_CASE("review_window: SIGKILL mid-session keeps every answer given; --resume finishes it in the window",
          "[app]") {
  const test::ReviewFixture& f = test::reviewFixture();
  const std::string dir = test::tmpDir("review_window_kill");
  test::Xvfb x(120 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  const int N = 8;
  const std::uint64_t seed = 17;
  const std::string out = dir + "/results.csv", log = dir + "/run.log";
  std::vector<std::string> ev;
  for (int t = 1; t <= N; ++t) ev.push_back(answerEvent(0.5 + 0.6 * (t - 1), t));  // 0.6 s apart: killed between
  core::writeFileAtomic(dir + "/events.json", script(ev));

  // everything the child needs is built before fork(): it only calls async-signal-safe functions before exec
  const std::string exe = test::faceplayExe(), display = x.env();
  const std::vector<std::string> args = {exe,         "--review",   f.glb,    "dense",      f.coarse, "--trials",
                                         std::to_string(N), "--seed", std::to_string(seed), "--reviewer", "xvfb",
                                         "--device",  "cpu",        "--out",  out,          "--script",
                                         dir + "/events.json"};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> envStore = {display};  // this process's environment with the Xvfb display
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("DISPLAY=", 0) != 0) envStore.push_back(*e);
  std::vector<char*> envp;
  for (const std::string& e : envStore) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  REQUIRE(fd >= 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    execve(exe.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  ::close(fd);
  // wait until it reported two answers, then kill it at once (the next answer is due 0.6 s later)
  auto reported = [&] {
    std::set<int> trials;
    std::istringstream in(test::slurp(log));
    std::string line;
    const std::string tag = "faceplay: review: trial ";
    while (std::getline(in, line))
      if (line.rfind(tag, 0) == 0) trials.insert(std::stoi(line.substr(tag.size())));
    return trials;
  };
  for (int i = 0; i < 600 && reported().size() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  INFO(test::slurp(log));
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  const std::set<int> given = reported();
  REQUIRE(given.size() >= 2);

  // the file parses and holds every answer the window reported, and the session was cut short
  const core::ReviewResults cut = core::loadReviewResults(out);
  std::set<int> inFile;
  for (const auto& row : cut.rows) inFile.insert(row.trial);
  for (int t : given) REQUIRE(inFile.count(t) == 1);
  const int k = static_cast<int>(cut.rows.size());
  REQUIRE(k < N);
  requireWindowRows(cut, seed, N);

  // --resume alone (rig, A, B, seed, trials and the reviewer from the file) answers the rest in the window
  std::vector<std::string> rest;
  for (int t = k + 1; t <= N; ++t) rest.push_back(answerEvent(0.5 + 0.3 * (t - k - 1), t));
  core::writeFileAtomic(dir + "/resume.json", script(rest));
  const int rc = test::runFaceplay("--resume \"" + out + "\" --device cpu --script \"" + dir +
                                       "/resume.json\"",
                                   dir + "/resume.log", x.env());
  INFO(test::slurp(dir + "/resume.log"));
  REQUIRE(rc == 0);
  REQUIRE(test::slurp(dir + "/resume.log").find("review complete: " + std::to_string(N) + " answers") !=
          std::string::npos);
  const core::ReviewResults done = core::loadReviewResults(out);
  REQUIRE(static_cast<int>(done.rows.size()) == N);
  requireWindowRows(done, seed, N);
  // the rows from before the kill are kept byte for byte
  REQUIRE(done.header.created == cut.header.created);
  for (int i = 0; i < k; ++i) REQUIRE(done.rows[static_cast<std::size_t>(i)].answeredAt == cut.rows[static_cast<std::size_t>(i)].answeredAt);
}

TEST_CASE("review_window: pixels outside the two views are the same with A on the left and on the right", "[app]") {
  const test::ReviewFixture& f = test::reviewFixture();
  const std::string dir = test::tmpDir("review_window_pixels");
  test::Xvfb x(150 + static_cast<int>(getpid() % 30));
  REQUIRE(x.ready());
  // one pose, so the first trial of both sessions shows the same stimulus and only the sides differ
  core::writeFileAtomic(dir + "/poses.json", R"({"version": 1, "poses": [
      {"name": "smile", "controls": {"mouthSmile_L": 1.0, "jawOpen": 0.6}}]})");
  const int N = 4;
  std::uint64_t seeds[2] = {0, 0};  // [0]: A left on trial 1, [1]: B left
  bool found[2] = {false, false};
  for (std::uint64_t seed = 1; seed < 100 && !(found[0] && found[1]); ++seed) {
    const int i = core::planReviewTrials(1, N, seed)[0].aFirst ? 0 : 1;
    if (!found[i]) seeds[i] = seed, found[i] = true;
  }
  REQUIRE((found[0] && found[1]));
  render::Image shot[2];
  for (int i = 0; i < 2; ++i) {
    const std::string tag = std::to_string(i);
    // an orbit (both views follow), a typed comment and a chosen answer: the same input in both sessions
    core::writeFileAtomic(dir + "/events" + tag + ".json",
                          script({R"({"t": 0.3, "do": "mouse_drag", "button": "left", "from": [300, 300], "to": [360, 320]})",
                                  R"({"t": 0.4, "do": "review_comment", "text": "chin"})",
                                  R"({"t": 0.4, "do": "press_key", "key": "Down"})",
                                  event(0.8, "screenshot", dir + "/shot" + tag + ".png"), event(1.0, "quit")}));
    const std::string out = dir + "/r" + tag + ".csv";
    const int rc = test::runFaceplay("--review \"" + f.glb + "\" dense \"" + f.coarse + "\" --source \"" + dir +
                                         "/poses.json\" --trials 4 --seed " + std::to_string(seeds[i]) +
                                         " --device cpu --out \"" + out + "\" --script \"" + dir + "/events" + tag +
                                         ".json\" --size 1280x800",
                                     dir + "/run" + tag + ".log", x.env());
    INFO(test::slurp(dir + "/run" + tag + ".log"));
    REQUIRE(rc == 0);
    shot[i] = render::loadPng(dir + "/shot" + tag + ".png");
    REQUIRE(shot[i].width == kW);
    REQUIRE(shot[i].height == kH);
  }
  const app::ReviewLayout l = app::reviewLayout({kW, kH, kW, kH}, core::ReviewMode::SideBySide);
  int outside = 0, differing = 0;
  for (int y = 0; y < kH; ++y)
    for (int xx = 0; xx < kW; ++xx) {
      if (inView(l, xx, y)) continue;
      ++outside;
      differing += rgb(shot[0], xx, y) != rgb(shot[1], xx, y);
    }
  REQUIRE(outside > kW * kH / 4);  // the bars and the margins: a good part of the window
  REQUIRE(differing == 0);
  // the views themselves: A's view moved from left to right (the same pixels, shifted by the views' distance), and
  // the two sides do differ somewhere, so the comparison above is not of two identical frames
  const int shift = l.views[1].x - l.views[0].x;
  long swappedDiffer = 0, sidesDiffer = 0;
  for (int y = kH - l.views[0].y - l.views[0].height; y < kH - l.views[0].y; ++y)
    for (int xx = l.views[0].x; xx < l.views[0].x + l.views[0].width; ++xx) {
      swappedDiffer += rgb(shot[0], xx, y) != rgb(shot[1], xx + shift, y);
      swappedDiffer += rgb(shot[1], xx, y) != rgb(shot[0], xx + shift, y);
      sidesDiffer += rgb(shot[0], xx, y) != rgb(shot[0], xx + shift, y);
    }
  CAPTURE(swappedDiffer, sidesDiffer);
  REQUIRE(sidesDiffer > 0);
  REQUIRE(swappedDiffer * 20 <= sidesDiffer);
}
