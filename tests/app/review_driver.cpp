// review_driver.cpp — a blind review session driven in its own process (review_session_test.cpp kills it with
// SIGKILL mid-session). Answers every trial by a rule of its number (scriptedAnswer in review_test_script.h) and
// prints "answered <trial>" on stdout, flushed, after each answer() has returned.
//   fplay_review_driver RIG A B RESULTS SEED TRIALS DELAY_MS new|resume
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <thread>

#include "app/faceplay/review_session.h"
#include "core/rig_io.h"
#include "review_test_script.h"

int main(int argc, char** argv) {
  using namespace fplay;
  if (argc != 9) {
    std::fprintf(stderr, "usage: %s RIG A B RESULTS SEED TRIALS DELAY_MS new|resume\n", argv[0]);
    return 2;
  }
  try {
    auto rig = std::make_shared<const core::Rig>(core::loadRig(argv[1]));
    app::ReviewOptions o;
    o.a = argv[2];
    o.b = argv[3];
    (std::string(argv[8]) == "resume" ? o.resume : o.out) = argv[4];
    o.seed = std::stoull(argv[5]);
    o.trials = std::stoi(argv[6]);
    o.reviewer = "driver";
    o.rigPath = argv[1];
    const int delayMs = std::stoi(argv[7]);
    app::ReviewSession s(rig, o);
    while (!s.finished()) {
      const int t = s.trialNumber();
      const test::ScriptedAnswer a = test::scriptedAnswer(t);
      s.answer(a.answer, a.confidence, a.seconds, a.comment);
      std::printf("answered %d\n", t);
      std::fflush(stdout);
      if (delayMs > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fplay_review_driver: error: %s\n", e.what());
    return 1;
  }
}
