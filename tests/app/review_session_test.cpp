// review_session_test.cpp — app/faceplay/review_session.h: operands (names, blobs, two blobs of one kind), stimuli
// (random, poses file, clip segments), a session driven through the model writes the rows the plan and the
// scripted answers imply, resume skips what was answered and refuses another review's file, and a child process
// killed with SIGKILL mid-session leaves a valid file holding every answer it gave, which resume then finishes.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <thread>

#include "app/faceplay/review_session.h"
#include "core/demo_rig.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/frame_difference.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/review_plan.h"
#include "core/rig_io.h"
#include "review_test_fixture.h"
#include "review_test_script.h"
#include "test_paths.h"

using namespace fplay;
using app::ReviewSide;
using Catch::Detail::Approx;

namespace {

using Fixture = test::ReviewFixture;
const Fixture& fixture() { return test::reviewFixture(); }

app::ReviewOptions options(const std::string& out, std::uint64_t seed, int trials) {
  return test::reviewOptions(out, seed, trials);
}

/// Answers every remaining trial with the scripted answers.
void answerAll(app::ReviewSession& s) {
  while (!s.finished()) {
    const test::ScriptedAnswer a = test::scriptedAnswer(s.trialNumber());
    s.answer(a.answer, a.confidence, a.seconds, a.comment);
  }
}

/// The rows a complete scripted session of the plan must hold, checked against a file's rows (any order).
void requireScriptedRows(const core::ReviewResults& r, std::uint64_t seed, int trials, const std::string& source) {
  const auto plan = core::planReviewTrials(trials, trials, seed);  // random source: one stimulus per trial
  REQUIRE(static_cast<int>(r.rows.size()) == trials);
  std::set<int> seen;
  for (const core::ReviewRow& row : r.rows) {
    CAPTURE(row.trial);
    REQUIRE(seen.insert(row.trial).second);
    const core::ReviewTrialPlan& p = plan[static_cast<std::size_t>(row.trial - 1)];
    REQUIRE(row.seed == seed);
    REQUIRE(row.poseId == source + ":" + std::to_string(p.stimulus));
    REQUIRE(row.aFirst == p.aFirst);
    const test::ScriptedAnswer a = test::scriptedAnswer(row.trial);
    REQUIRE(row.answer == a.answer);
    REQUIRE(row.confidence == a.confidence);
    REQUIRE(row.responseSeconds == a.seconds);
    REQUIRE(row.comment == a.comment);
    REQUIRE(row.maxVertexError > 0.0);
  }
}

}  // namespace

TEST_CASE("review_session: operands resolve names and blobs; two blobs of one kind stay apart", "[app]") {
  const Fixture& f = fixture();
  const app::ReviewOperand dense = app::resolveReviewOperand(f.rig, "dense");
  const app::ReviewOperand coarse = app::resolveReviewOperand(f.rig, f.coarse);
  const app::ReviewOperand fine = app::resolveReviewOperand(f.rig, f.fine);
  const app::ReviewOperand plain = app::resolveReviewOperand(f.rig, f.plain);
  REQUIRE(dense.representation == "dense");
  REQUIRE(coarse.representation == "hss-banded");
  REQUIRE(fine.representation == "hss-banded");
  REQUIRE(plain.representation == "hss");
  REQUIRE(dense.fingerprint.rfind("rig:", 0) == 0);
  REQUIRE(coarse.fingerprint.rfind("xxh64:", 0) == 0);
  REQUIRE(coarse.fingerprint != fine.fingerprint);
  const Eigen::VectorXf x = core::seededRandomPose(f.rig->nControls(), 1, 0);
  const double eCoarse = core::frameDifference(*f.rig, dense.op(), coarse.op(), x).maxCoeff();
  const double eFine = core::frameDifference(*f.rig, dense.op(), fine.op(), x).maxCoeff();
  REQUIRE(eCoarse > 0.0);
  REQUIRE(eFine < eCoarse);  // each operand really holds its own blob
  REQUIRE_THROWS_WITH(app::resolveReviewOperand(f.rig, "hsss"), Catch::Contains("dense") && Catch::Contains("hsss"));
  REQUIRE_THROWS_WITH(app::resolveReviewOperand(f.rig, f.dir + "/missing.hss"),
                      Catch::Contains("missing.hss: cannot open"));
}

TEST_CASE("review_session: a session driven through the model writes the expected rows", "[app]") {
  const Fixture& f = fixture();
  const std::string out = test::tmpDir("review_session_rows") + "/ann.csv";
  const int N = 6;
  const std::uint64_t seed = 11;
  app::ReviewSession s(f.rig, options(out, seed, N));
  REQUIRE(s.nTrials() == N);
  REQUIRE(s.nAnswered() == 0);
  REQUIRE(core::loadReviewResults(out).rows.empty());  // the header is on disk before the first answer
  const auto plan = core::planReviewTrials(N, N, seed);
  const app::ReviewOperand A = app::resolveReviewOperand(f.rig, "dense"), B = app::resolveReviewOperand(f.rig, f.coarse);
  int aFirst = 0;
  for (int t = 1; t <= N; ++t) {
    CAPTURE(t);
    REQUIRE(s.trialNumber() == t);
    const core::ReviewTrialPlan& p = plan[t - 1];
    REQUIRE(s.stimulus().id == "random:1:" + std::to_string(p.stimulus));
    const Eigen::VectorXf x = core::seededRandomPose(f.rig->nControls(), 1, p.stimulus);
    REQUIRE(s.controls(0.0) == x);
    REQUIRE(s.controls(3.0) == x);
    REQUIRE(s.segmentDuration() == 0.0);
    // the sides follow the plan; the first view's operator is A's exactly when the plan says A first
    REQUIRE(s.representation(ReviewSide::First) == (p.aFirst ? "dense" : "hss-banded"));
    REQUIRE(s.representation(ReviewSide::Second) == (p.aFirst ? "hss-banded" : "dense"));
    REQUIRE(&s.op(ReviewSide::First) != &s.op(ReviewSide::Second));
    aFirst += p.aFirst;
    const test::ScriptedAnswer a = test::scriptedAnswer(t);
    s.answer(a.answer, a.confidence, a.seconds, a.comment);
    // flushed as given: the file holds exactly the answers so far
    const core::ReviewResults r = core::loadReviewResults(out);
    REQUIRE(static_cast<int>(r.rows.size()) == t);
    const core::ReviewRow& row = r.rows.back();
    REQUIRE(row.trial == t);
    REQUIRE(row.reviewer == "ann");
    REQUIRE(row.maxVertexError == Approx(core::frameDifference(*f.rig, A.op(), B.op(), x).maxCoeff()).epsilon(1e-6));
    const bool correct = (a.answer == core::ReviewAnswer::First) == p.aFirst;
    if (a.answer == core::ReviewAnswer::CantTell)
      REQUIRE(!row.correct());
    else
      REQUIRE(row.correct() == std::optional<bool>(correct));
  }
  REQUIRE(aFirst == N / 2);
  REQUIRE(s.finished());
  REQUIRE_THROWS_WITH(s.answer(core::ReviewAnswer::First, 1, 0.0), Catch::Contains("finished"));
  const core::ReviewResults r = core::loadReviewResults(out);
  requireScriptedRows(r, seed, N, "random:1");
  const core::ReviewHeader& h = r.header;
  REQUIRE(h.rig == "demo-small");
  REQUIRE(h.rigPath == f.glb);
  REQUIRE(h.a == "dense");
  REQUIRE(h.b == f.coarse);
  REQUIRE(h.bRepresentation == "hss-banded");
  REQUIRE(h.bFingerprint == B.fingerprint);
  REQUIRE(h.seed == seed);
  REQUIRE(h.trials == N);
  REQUIRE(h.source == "random:1");
  REQUIRE(h.mode == core::ReviewMode::SideBySide);
  REQUIRE(h.program.rfind("FacePlay ", 0) == 0);
  // a bad answer writes nothing; a new session refuses to overwrite the file
  app::ReviewSession s2(f.rig, options(out + ".2", seed, N));
  REQUIRE_THROWS_WITH(s2.answer(core::ReviewAnswer::First, 0, 1.0), Catch::Contains("confidence"));
  REQUIRE(core::loadReviewResults(out + ".2").rows.empty());
  REQUIRE(s2.trialNumber() == 1);
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, options(out, seed, N)), Catch::Contains("exists"));
}

TEST_CASE("review_session: clip segments loop and poses files give named stimuli", "[app]") {
  const Fixture& f = fixture();
  const std::string dir = test::tmpDir("review_session_sources");
  REQUIRE(!f.rig->clips.empty());
  const core::Clip& clip = f.rig->clips[0];
  auto o = options(dir + "/clip.csv", 3, 4);
  o.source = clip.name;
  o.segmentSeconds = 0.5;
  o.mode = core::ReviewMode::Flip;
  app::ReviewSession s(f.rig, o);
  const int segments = static_cast<int>(std::floor(clip.duration() / 0.5 + 1e-9));
  REQUIRE(segments >= 2);
  const app::ReviewStimulus& st = s.stimulus();
  REQUIRE(st.isSegment());
  REQUIRE(s.segmentDuration() == Approx(0.5));
  REQUIRE(st.id.rfind(clip.name + "@", 0) == 0);
  const core::ClipBinding b = core::bindClip(clip, f.rig->rules);
  REQUIRE(s.controls(0.1) == core::sampleControls(clip, b, f.rig->nControls(), st.t0 + 0.1));
  REQUIRE(s.controls(0.6).isApprox(core::sampleControls(clip, b, f.rig->nControls(), st.t0 + 0.1)));  // loops
  answerAll(s);
  const core::ReviewResults r = core::loadReviewResults(dir + "/clip.csv");
  REQUIRE(r.header.source == "clip:" + clip.name);
  REQUIRE(r.header.segmentSeconds == 0.5);
  REQUIRE(r.header.mode == core::ReviewMode::Flip);
  REQUIRE(core::readFileText(dir + "/clip.csv").find(",A-first,") != std::string::npos);

  core::writeFileAtomic(dir + "/poses.json",
                        std::string(R"({"version": 1, "poses": [{"name": "smile", "controls": {"jawOpen": 0.5}},
                                                               {"name": "rest", "controls": {}}]})"));
  o = options(dir + "/poses.csv", 3, 4);
  o.source = dir + "/poses.json";
  app::ReviewSession p(f.rig, o);
  std::set<std::string> ids;
  while (!p.finished()) {
    ids.insert(p.stimulus().id);
    p.answer(core::ReviewAnswer::CantTell, 1, 1.0);
  }
  REQUIRE(ids == std::set<std::string>{"smile", "rest"});
  REQUIRE(core::loadReviewResults(dir + "/poses.csv").header.source.rfind("poses:" + dir + "/poses.json#", 0) == 0);

  core::writeFileAtomic(dir + "/bad.json",
                        std::string(R"({"version": 1, "poses": [{"name": "x", "controls": {"jawOpne": 1}}]})"));
  o = options(dir + "/bad.csv", 3, 4);
  o.source = dir + "/bad.json";
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, o),
                      Catch::Contains("bad.json: pose \"x\": control \"jawOpne\" is not in the rig"));
  o.source = "no-such-clip";
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, o), Catch::Contains(clip.name) && Catch::Contains("no-such-clip"));
}

TEST_CASE("review_session: resume skips the answered trials and refuses another review's file", "[app]") {
  const Fixture& f = fixture();
  const std::string dir = test::tmpDir("review_session_resume");
  const std::string out = dir + "/r.csv";
  const int N = 8;
  {
    app::ReviewSession s(f.rig, options(out, 5, N));
    for (int i = 0; i < 3; ++i) {
      const test::ScriptedAnswer a = test::scriptedAnswer(s.trialNumber());
      s.answer(a.answer, a.confidence, a.seconds, a.comment);
    }
  }
  const std::string before = core::readFileText(out);
  app::ReviewOptions bad = options("", 5, N);
  bad.resume = out;
  bad.b = f.fine;
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, bad), Catch::Contains("B_fingerprint") && Catch::Contains("another review"));
  bad = options("", 6, N);
  bad.resume = out;
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, bad), Catch::Contains("seed in the file is 5, this session has 6"));
  bad = options("", 5, N + 1);
  bad.resume = out;
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, bad), Catch::Contains("trials"));
  auto otherRig = std::make_shared<core::Rig>(*f.rig);
  otherRig->B(0, 0) += 1.0f;
  bad = options("", 5, N);
  bad.resume = out;
  bad.a = "dense";
  REQUIRE_THROWS_WITH(app::ReviewSession(otherRig, options("", 5, N)), Catch::Contains("--out"));
  bad.b = "pca";
  REQUIRE_THROWS_WITH(app::ReviewSession(otherRig, bad), Catch::Contains("rig_fingerprint"));
  REQUIRE(core::readFileText(out) == before);  // refusals write nothing
  std::string edited = before;
  edited.replace(edited.rfind("random:1:"), 9, "random:9:");
  core::writeFileAtomic(dir + "/edited.csv", edited);
  bad = options("", 5, N);
  bad.resume = dir + "/edited.csv";
  REQUIRE_THROWS_WITH(app::ReviewSession(f.rig, bad), Catch::Contains("does not match the plan"));

  app::ReviewOptions o;  // only what resume needs: the rig, A, B and the file; seed and trials come from it
  o.a = "dense";
  o.b = f.coarse;
  o.resume = out;  // no reviewer: the file's last row's ("ann")
  app::ReviewSession s(f.rig, o);
  REQUIRE(s.nAnswered() == 3);
  REQUIRE(s.trialNumber() == 4);
  REQUIRE(s.header().seed == 5);
  answerAll(s);
  const std::string after = core::readFileText(out);
  REQUIRE(after.rfind(before, 0) == 0);  // appended, earlier bytes untouched
  requireScriptedRows(core::loadReviewResults(out), 5, N, "random:1");
  for (const core::ReviewRow& row : core::loadReviewResults(out).rows) REQUIRE(row.reviewer == "ann");
}

TEST_CASE("review_session: SIGKILL mid-session leaves a valid file with every answer given; resume finishes it",
          "[app]") {
  const Fixture& f = fixture();
  const std::string dir = test::tmpDir("review_session_kill");
  // Runs the driver on `trials` trials, reads its "answered <t>" lines until `killAfter` came, waits `sleepMs` more
  // (the driver keeps answering, every `delayMs`), kills it with SIGKILL and collects the lines it got out before.
  auto runAndKill = [&](const std::string& out, std::uint64_t seed, int trials, int killAfter, int delayMs,
                        int sleepMs, const char* how) {
    const std::string seedText = std::to_string(seed), n = std::to_string(trials), delay = std::to_string(delayMs);
    int fds[2];
    REQUIRE(pipe(fds) == 0);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {  // async-signal-safe calls only, then exec: this process has OpenMP threads (fork copies one)
      dup2(fds[1], 1);
      close(fds[0]);
      close(fds[1]);
      execl(FPLAY_REVIEW_DRIVER_EXE, FPLAY_REVIEW_DRIVER_EXE, f.glb.c_str(), "dense", f.coarse.c_str(), out.c_str(),
            seedText.c_str(), n.c_str(), delay.c_str(), how, static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    std::set<int> reported;
    FILE* in = fdopen(fds[0], "r");
    int t = 0;
    while (static_cast<int>(reported.size()) < killAfter && std::fscanf(in, "answered %d\n", &t) == 1)
      reported.insert(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(sleepMs));
    kill(pid, SIGKILL);
    while (std::fscanf(in, "answered %d\n", &t) == 1) reported.insert(t);
    int status = 0;
    waitpid(pid, &status, 0);
    fclose(in);
    REQUIRE(WIFSIGNALED(status));  // it was killed mid-session, not finished
    REQUIRE(WTERMSIG(status) == SIGKILL);
    REQUIRE(static_cast<int>(reported.size()) >= killAfter);
    return reported;
  };
  auto requireHolds = [&](const std::string& out, const std::set<int>& reported, int trials) {
    const core::ReviewResults r = core::loadReviewResults(out);  // parses: a valid results file
    std::set<int> inFile;
    for (const auto& row : r.rows) inFile.insert(row.trial);
    for (int t : reported) REQUIRE(inFile.count(t) == 1);  // every answer given is there
    REQUIRE(static_cast<int>(r.rows.size()) < trials);      // and the session was cut short
    return r.rows.size();
  };

  // 1. killed after 7 answers given every 100 ms; resumed in a child and killed again; finished in-process
  const int N = 40;
  std::set<int> all = runAndKill(dir + "/slow.csv", 21, N, 7, 100, 0, "new");
  REQUIRE(requireHolds(dir + "/slow.csv", all, N) >= 7);
  const std::set<int> again = runAndKill(dir + "/slow.csv", 21, N, 5, 100, 0, "resume");
  all.insert(again.begin(), again.end());
  REQUIRE(requireHolds(dir + "/slow.csv", all, N) >= 12);
  app::ReviewOptions o;
  o.a = "dense";
  o.b = f.coarse;
  o.resume = dir + "/slow.csv";
  auto rig = std::make_shared<const core::Rig>(core::loadRig(f.glb));
  app::ReviewSession s(rig, o);
  answerAll(s);
  requireScriptedRows(core::loadReviewResults(dir + "/slow.csv"), 21, N, "random:1");

  // 2. killed at an arbitrary moment while it answers as fast as it can (the file is rewritten every few ms)
  const int many = 5000;
  for (int sleepMs : {0, 37, 210, 450}) {
    CAPTURE(sleepMs);
    const std::string out = dir + "/fast" + std::to_string(sleepMs) + ".csv";
    const std::set<int> got = runAndKill(out, 33, many, 1, 0, sleepMs, "new");
    const std::size_t rows = requireHolds(out, got, many);
    o.resume = out;
    app::ReviewSession r(rig, o);
    REQUIRE(r.nAnswered() == static_cast<int>(rows));
    for (int i = 0; i < 3; ++i) {
      const test::ScriptedAnswer a = test::scriptedAnswer(r.trialNumber());
      r.answer(a.answer, a.confidence, a.seconds, a.comment);
    }
    REQUIRE(core::loadReviewResults(out).rows.size() == rows + 3);
  }
}
