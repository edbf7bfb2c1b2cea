// review_summary.h — the statistics of a blind A/B review (facepack review-summary, docs/review.md): per reviewer
// and overall, over one or more results files of the same comparison (review_results.h).
//
//   answers      rows;  sided = answers that chose a view;  correct = sided answers that chose A's (the original)
//   accuracy     correct / sided                      (NaN when sided = 0)
//   cantTellRate (answers − sided) / answers
//   pValue       binomialTwoSidedP(correct, sided, 1/2): the exact two-sided test against chance (binomial.h);
//                small p with accuracy > 1/2: reviewers can tell the original; with accuracy < 1/2: they take the
//                candidate for the original more often than chance (B looks "more right")
//   overall      all answers pooled (treats every answer as independent; per-reviewer rows show the spread)
//   poses        per pose id over all answers: shown, sided, correct, max vertex error (mesh units), ranked by
//                correct, then accuracy, then max vertex error: the stimuli reviewers spotted most often first
#pragma once
#include <string>
#include <vector>

#include "core/review_results.h"

namespace fplay::core {

struct ReviewTally {
  std::string reviewer;           ///< "" for the overall tally
  int answers = 0, sided = 0, correct = 0, cantTell = 0;
  double accuracy = 0;            ///< correct / sided; NaN when sided = 0
  double cantTellRate = 0;        ///< cantTell / answers
  double pValue = 1;              ///< exact two-sided binomial test of correct of sided against 1/2
  double meanConfidence = 0;      ///< over all answers, 1..3
  double medianResponseSeconds = 0;
};

struct PoseTally {
  std::string poseId;
  int shown = 0, sided = 0, correct = 0;
  double maxVertexError = 0;      ///< max over the rows of this pose, mesh units
};

struct ReviewSummary {
  ReviewHeader comparison;        ///< the first file's header (rig, A, B and their fingerprints are common)
  int files = 0;
  std::vector<ReviewTally> reviewers;  ///< by reviewer name
  ReviewTally overall;
  std::vector<PoseTally> poses;        ///< ranked (see above)
};

/// Summarizes results files of one comparison. `names` (same length, for messages) label the files. Throws
/// InvalidInput when no file is given, when two files compare different things (rig, A or B fingerprint; the
/// message names both files and the field) or when the same answer (seed, trial, reviewer, time) appears twice.
ReviewSummary summarizeReview(const std::vector<ReviewResults>& files, const std::vector<std::string>& names);

}  // namespace fplay::core
