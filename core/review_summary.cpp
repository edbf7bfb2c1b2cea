// review_summary.cpp — per-reviewer and pooled review statistics (review_summary.h).
#include "core/review_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "core/binomial.h"
#include "core/error.h"
#include "core/text.h"

namespace fplay::core {
namespace {

ReviewTally tally(const std::string& reviewer, const std::vector<const ReviewRow*>& rows) {
  ReviewTally t;
  t.reviewer = reviewer;
  std::vector<double> times;
  double confidence = 0;
  for (const ReviewRow* r : rows) {
    ++t.answers;
    confidence += r->confidence;
    times.push_back(r->responseSeconds);
    const auto c = r->correct();
    if (!c) {
      ++t.cantTell;
      continue;
    }
    ++t.sided;
    if (*c) ++t.correct;
  }
  t.accuracy = t.sided > 0 ? static_cast<double>(t.correct) / t.sided : std::numeric_limits<double>::quiet_NaN();
  t.cantTellRate = t.answers > 0 ? static_cast<double>(t.cantTell) / t.answers : 0.0;
  t.pValue = binomialTwoSidedP(t.correct, t.sided);
  if (t.answers > 0) {
    t.meanConfidence = confidence / t.answers;
    std::sort(times.begin(), times.end());
    const std::size_t n = times.size();
    t.medianResponseSeconds = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
  }
  return t;
}

void requireSame(const std::string& field, const std::string& a, const std::string& b, const std::string& fileA,
                 const std::string& fileB) {
  if (a != b)
    throw InvalidInput("review summary: " + fileB + " compares something else than " + fileA + ": " + field + " " +
                       quoted(b) + ", expected " + quoted(a));
}

}  // namespace

ReviewSummary summarizeReview(const std::vector<ReviewResults>& files, const std::vector<std::string>& names) {
  if (files.empty()) throw InvalidInput("review summary: expected at least one results file, got none");
  if (names.size() != files.size())
    throw InvalidInput("review summary: names: expected " + std::to_string(files.size()) + ", got " +
                       std::to_string(names.size()));
  ReviewSummary s;
  s.comparison = files[0].header;
  s.files = static_cast<int>(files.size());
  std::vector<const ReviewRow*> all;
  std::map<std::string, std::vector<const ReviewRow*>> byReviewer;
  std::set<std::tuple<std::uint64_t, int, std::string, std::string>> seen;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const ReviewHeader& h = files[f].header;
    requireSame("rig_fingerprint", s.comparison.rigFingerprint, h.rigFingerprint, names[0], names[f]);
    requireSame("A_fingerprint", s.comparison.aFingerprint, h.aFingerprint, names[0], names[f]);
    requireSame("B_fingerprint", s.comparison.bFingerprint, h.bFingerprint, names[0], names[f]);
    for (const ReviewRow& r : files[f].rows) {
      if (!seen.insert({r.seed, r.trial, r.reviewer, r.answeredAt}).second)
        throw InvalidInput("review summary: " + names[f] + ": trial " + std::to_string(r.trial) + " of seed " +
                           std::to_string(r.seed) + " by " + quoted(r.reviewer) + " at " + r.answeredAt +
                           " appears twice (the same file given twice?)");
      all.push_back(&r);
      byReviewer[r.reviewer].push_back(&r);
    }
  }
  for (const auto& [name, rows] : byReviewer) s.reviewers.push_back(tally(name, rows));
  s.overall = tally("", all);

  std::map<std::string, PoseTally> poses;
  for (const ReviewRow* r : all) {
    PoseTally& p = poses[r->poseId];
    p.poseId = r->poseId;
    ++p.shown;
    p.maxVertexError = std::max(p.maxVertexError, r->maxVertexError);
    if (const auto c = r->correct()) {
      ++p.sided;
      if (*c) ++p.correct;
    }
  }
  for (auto& [id, p] : poses) s.poses.push_back(p);
  auto rate = [](const PoseTally& p) { return p.sided > 0 ? static_cast<double>(p.correct) / p.sided : 0.0; };
  std::stable_sort(s.poses.begin(), s.poses.end(), [&](const PoseTally& a, const PoseTally& b) {
    if (a.correct != b.correct) return a.correct > b.correct;
    if (rate(a) != rate(b)) return rate(a) > rate(b);
    return a.maxVertexError > b.maxVertexError;
  });
  return s;
}

}  // namespace fplay::core
