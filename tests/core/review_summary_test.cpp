// review_summary_test.cpp — core/review_summary.h on a hand-made two-reviewer review whose statistics are worked
// out by hand below: accuracies, can't-tell rates, exact binomial p-values, pose ranking; mixing comparisons and
// counting a file twice are refused.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "core/review_summary.h"

using namespace fplay;
using Catch::Detail::Approx;
using core::ReviewAnswer;

namespace {

core::ReviewResults results(const std::string& bFingerprint = "xxh64:b") {
  core::ReviewResults r;
  r.header.rigFingerprint = "9x5:1";
  r.header.aFingerprint = "rig:1/dense";
  r.header.bFingerprint = bFingerprint;
  r.header.trials = 30;
  return r;
}

/// correct: 1 = picked A, 0 = picked B, -1 = can't tell. A is always on the left here.
void add(core::ReviewResults& r, const std::string& who, const std::string& pose, int correct, int confidence,
         double seconds, double maxErr) {
  core::ReviewRow row;
  row.trial = static_cast<int>(r.rows.size()) + 1;
  row.seed = 5;
  row.poseId = pose;
  row.aFirst = true;
  row.answer = correct < 0 ? ReviewAnswer::CantTell : correct ? ReviewAnswer::First : ReviewAnswer::Second;
  row.confidence = confidence;
  row.responseSeconds = seconds;
  row.reviewer = who;
  row.maxVertexError = maxErr;
  row.answeredAt = who + std::to_string(row.trial);
  r.rows.push_back(row);
}

}  // namespace

TEST_CASE("review_summary: statistics of a hand-computed example", "[core]") {
  // ann: 14 answers, 2 can't tell, 9 of the 12 sided ones right.  bob: 8 answers, 1 can't tell, 3 of 7 right.
  core::ReviewResults f1 = results(), f2 = results();
  const char* annPoses[] = {"p1", "p1", "p2", "p2", "p3", "p3", "p4", "p4", "p5", "p5", "p6", "p6"};
  const int annRight[] = {1, 1, 1, 1, 1, 0, 1, 0, 1, 0, 1, 1};
  for (int i = 0; i < 12; ++i) add(f1, "ann", annPoses[i], annRight[i], 3, 1.0 + i, i < 2 ? 0.5 : 0.1);
  add(f1, "ann", "p7", -1, 1, 20.0, 0.01);
  add(f1, "ann", "p7", -1, 1, 30.0, 0.01);
  const char* bobPoses[] = {"p1", "p2", "p3", "p4", "p5", "p6", "p7"};
  const int bobRight[] = {1, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 7; ++i) add(f2, "bob", bobPoses[i], bobRight[i], 2, 2.0, i == 0 ? 0.5 : 0.1);
  add(f2, "bob", "p6", -1, 1, 4.0, 0.1);

  const core::ReviewSummary s = core::summarizeReview({f1, f2}, {"ann.csv", "bob.csv"});
  REQUIRE(s.files == 2);
  REQUIRE(s.reviewers.size() == 2);
  const core::ReviewTally& ann = s.reviewers[0];
  REQUIRE(ann.reviewer == "ann");
  REQUIRE(ann.answers == 14);
  REQUIRE(ann.sided == 12);
  REQUIRE(ann.correct == 9);
  REQUIRE(ann.cantTell == 2);
  REQUIRE(ann.accuracy == Approx(0.75));
  REQUIRE(ann.cantTellRate == Approx(2.0 / 14));
  REQUIRE(ann.pValue == Approx(0.1460).margin(5e-5));                   // 2 · 299 / 4096
  REQUIRE(ann.meanConfidence == Approx((12 * 3 + 2 * 1) / 14.0));
  REQUIRE(ann.medianResponseSeconds == Approx(7.5));                    // times 1..12, 20, 30: (7 + 8) / 2
  const core::ReviewTally& bob = s.reviewers[1];
  REQUIRE(bob.answers == 8);
  REQUIRE(bob.sided == 7);
  REQUIRE(bob.correct == 3);
  REQUIRE(bob.accuracy == Approx(3.0 / 7));
  REQUIRE(bob.cantTellRate == Approx(1.0 / 8));
  REQUIRE(bob.pValue == Approx(1.0));  // 3 of 7: P(3) = P(4) = 35/128 are the most likely outcomes
  REQUIRE(bob.medianResponseSeconds == Approx(2.0));
  const core::ReviewTally& all = s.overall;
  REQUIRE(all.answers == 22);
  REQUIRE(all.sided == 19);
  REQUIRE(all.correct == 12);
  REQUIRE(all.cantTell == 3);
  REQUIRE(all.accuracy == Approx(12.0 / 19));
  REQUIRE(all.cantTellRate == Approx(3.0 / 22));
  // 12 of 19: 2 · (C(19,12) + ... + C(19,19)) / 2^19 = 2 · 94184 / 524288
  REQUIRE(all.pValue == Approx(2.0 * 94184 / 524288).epsilon(1e-12));

  // poses: p1 and p2 right 3 times (ann 2, bob 1), p6 2 of 3 sided, p7 1 of 1, p3 / p4 / p5 1 of 3
  REQUIRE(s.poses.size() == 7);
  REQUIRE(s.poses[0].poseId == "p1");  // 3 of 3, max error 0.5 beats p2's 3 of 3 at 0.1
  REQUIRE(s.poses[0].correct == 3);
  REQUIRE(s.poses[0].shown == 3);
  REQUIRE(s.poses[0].maxVertexError == Approx(0.5));
  REQUIRE(s.poses[1].poseId == "p2");
  REQUIRE(s.poses[2].poseId == "p6");  // 2 of 3 sided (one can't tell)
  REQUIRE(s.poses[2].shown == 4);
  REQUIRE(s.poses[2].sided == 3);
  REQUIRE(s.poses[3].poseId == "p7");  // 1 of 1 ranks above 1 of 3
  REQUIRE(s.poses[3].maxVertexError == Approx(0.1));
  REQUIRE(s.poses.back().poseId == "p5");
  REQUIRE(s.poses.back().correct == 1);
}

TEST_CASE("review_summary: no answers that chose a side gives accuracy NaN and p = 1", "[core]") {
  core::ReviewResults f = results();
  add(f, "cy", "p1", -1, 1, 1.0, 0.0);
  const core::ReviewSummary s = core::summarizeReview({f}, {"cy.csv"});
  REQUIRE(std::isnan(s.overall.accuracy));
  REQUIRE(s.overall.pValue == 1.0);
  REQUIRE(s.overall.cantTellRate == 1.0);
}

TEST_CASE("review_summary: different comparisons and duplicated answers are refused", "[core]") {
  core::ReviewResults f1 = results(), f2 = results("xxh64:other");
  add(f1, "ann", "p1", 1, 3, 1.0, 0.1);
  add(f2, "bob", "p1", 1, 3, 1.0, 0.1);
  REQUIRE_THROWS_WITH(core::summarizeReview({f1, f2}, {"a.csv", "b.csv"}),
                      Catch::Contains("b.csv compares something else than a.csv: B_fingerprint"));
  REQUIRE_THROWS_WITH(core::summarizeReview({f1, f1}, {"a.csv", "a2.csv"}), Catch::Contains("appears twice"));
  REQUIRE_THROWS_AS(core::summarizeReview({}, {}), InvalidInput);
}
