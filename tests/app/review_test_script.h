// review_test_script.h — the scripted reviewer of the review session tests: the answer to trial t is a rule of t,
// so a test can say which row each trial must have produced, in-process or in review_driver.cpp's child process.
#pragma once
#include <string>

#include "core/review_results.h"

namespace fplay::test {

struct ScriptedAnswer {
  core::ReviewAnswer answer;
  int confidence;
  double seconds;
  std::string comment;
};

inline ScriptedAnswer scriptedAnswer(int trial) {
  const core::ReviewAnswer a[3] = {core::ReviewAnswer::First, core::ReviewAnswer::Second, core::ReviewAnswer::CantTell};
  return {a[trial % 3], 1 + trial % 3, 0.25 * trial, "trial " + std::to_string(trial) + ", scripted"};
}

}  // namespace fplay::test
