// cmd_review_summary.cpp — `facepack review-summary results.csv [more.csv ...] [--json] [--png chart.png]`: the
// statistics of a blind A/B review (core/review_summary.h; docs/review.md): per reviewer and overall accuracy,
// can't-tell rate and the exact two-sided binomial test against chance, the poses reviewers got right most often
// with their max vertex error, and a bar chart of the accuracies.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/facepack/chart.h"
#include "app/facepack/command_registry.h"
#include "core/mesh_unit.h"
#include "core/review_summary.h"
#include "core/text.h"

namespace fplay::app {
namespace {

struct SummaryOptions {
  std::vector<std::string> files;
  bool json = false;
  std::string png, meshUnit;
  int top = 10;
  double alpha = 0.05;
};

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json tallyJson(const core::ReviewTally& t) {
  return {{"reviewer", t.reviewer.empty() ? nlohmann::json(nullptr) : nlohmann::json(t.reviewer)},
          {"answers", t.answers},
          {"sided", t.sided},
          {"correct", t.correct},
          {"cant_tell", t.cantTell},
          {"accuracy", number(t.accuracy)},
          {"cant_tell_rate", number(t.cantTellRate)},
          {"p_value", t.pValue},
          {"mean_confidence", number(t.meanConfidence)},
          {"median_response_s", number(t.medianResponseSeconds)}};
}

/// What the overall test says, in words.
std::string verdict(const core::ReviewTally& t, double alpha) {
  char p[32];
  std::snprintf(p, sizeof p, "%.4g", t.pValue);
  if (t.sided == 0) return "no answer chose a side";
  if (t.pValue >= alpha)
    return std::string("not distinguishable from chance at the ") + core::describe(100 * alpha) + "% level (p = " + p + ")";
  if (t.accuracy > 0.5) return std::string("reviewers tell the original from B (p = ") + p + ")";
  return std::string("reviewers take B for the original more often than chance (p = ") + p + ")";
}

std::string percent(double v) {
  if (!std::isfinite(v)) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * v);
  return b;
}

void printTally(const core::ReviewTally& t, const std::string& name) {
  std::printf("%-16s %7d %6d %8d %9s %11s %14.4f %5.2f %9.2f\n", name.c_str(), t.answers, t.sided, t.correct,
              percent(t.accuracy).c_str(), percent(t.cantTellRate).c_str(), t.pValue, t.meanConfidence,
              t.medianResponseSeconds);
}

void runSummary(const SummaryOptions& o) {
  std::vector<core::ReviewResults> files;
  for (const auto& f : o.files) files.push_back(core::loadReviewResults(f));
  const core::ReviewSummary s = core::summarizeReview(files, o.files);
  const core::ReviewHeader& h = s.comparison;
  const core::ReportUnit unit = core::reportUnit(h.rig, o.meshUnit);
  const std::size_t nPoses = std::min<std::size_t>(s.poses.size(), static_cast<std::size_t>(o.top));

  if (!o.png.empty()) {
    BarChartSpec spec;
    spec.title = "Blind review: " + h.a + " (original) vs " + h.b;
    spec.yLabel = "accuracy among answers that chose a side (original picked)";
    spec.yMax = 1.0;
    spec.percent = true;
    spec.referenceLine = 0.5;
    spec.referenceLabel = "chance";
    auto bar = [&](const core::ReviewTally& t, const std::string& label, Rgba colour) {
      char note[64];
      std::snprintf(note, sizeof note, "%d/%d p=%.3g", t.correct, t.sided, t.pValue);
      spec.bars.push_back({label + " (n=" + std::to_string(t.answers) + ")", t.accuracy, note, colour});
    };
    for (const auto& t : s.reviewers) bar(t, t.reviewer, Rgba{70, 110, 180, 255});
    bar(s.overall, "overall", Rgba{40, 40, 40, 255});
    spec.width = std::max(520, 130 * static_cast<int>(spec.bars.size()) + 140);
    barChart(spec).savePng(o.png);
  }

  if (o.json) {
    nlohmann::json j;
    j["rig"] = h.rig;
    j["rig_fingerprint"] = h.rigFingerprint;
    j["A"] = h.a;
    j["A_fingerprint"] = h.aFingerprint;
    j["B"] = h.b;
    j["B_fingerprint"] = h.bFingerprint;
    j["files"] = o.files;
    j["reviewers"] = nlohmann::json::array();
    for (const auto& t : s.reviewers) j["reviewers"].push_back(tallyJson(t));
    j["overall"] = tallyJson(s.overall);
    j["verdict"] = verdict(s.overall, o.alpha);
    j["unit"] = unit.name;
    j["poses"] = nlohmann::json::array();
    for (std::size_t i = 0; i < nPoses; ++i) {
      const core::PoseTally& p = s.poses[i];
      j["poses"].push_back({{"pose_id", p.poseId},
                            {"shown", p.shown},
                            {"sided", p.sided},
                            {"correct", p.correct},
                            {"max_vertex_error", p.maxVertexError * unit.perMeshUnit}});
    }
    if (!o.png.empty()) j["png"] = o.png;
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  auto operand = [](const std::string& spec, const std::string& repr) {
    return repr.empty() || repr == spec ? spec : spec + " [" + repr + "]";
  };
  std::printf("blind review of rig %s (%s): A = %s (the original) vs B = %s; %d file%s\n", h.rig.c_str(),
              h.rigFingerprint.c_str(), operand(h.a, h.aRepresentation).c_str(), operand(h.b, h.bRepresentation).c_str(),
              s.files, s.files == 1 ? "" : "s");
  std::printf("%-16s %7s %6s %8s %9s %11s %14s %5s %9s\n", "reviewer", "answers", "sided", "correct", "accuracy",
              "can't tell", "p (two-sided)", "conf", "median s");
  for (const auto& t : s.reviewers) printTally(t, t.reviewer);
  printTally(s.overall, "overall");
  std::printf("overall: %s\n", verdict(s.overall, o.alpha).c_str());
  std::printf("\nposes reviewers got right most often (max vertex error between A and B, %s):\n", unit.name.c_str());
  std::printf("%-32s %6s %6s %8s %17s\n", "pose", "shown", "sided", "correct", "max vertex error");
  for (std::size_t i = 0; i < nPoses; ++i) {
    const core::PoseTally& p = s.poses[i];
    std::printf("%-32s %6d %6d %8d %17.4e\n", p.poseId.c_str(), p.shown, p.sided, p.correct,
                p.maxVertexError * unit.perMeshUnit);
  }
  if (!o.png.empty()) std::printf("\nchart: %s\n", o.png.c_str());
}

const RegisterCommand kReviewSummary{
    "review-summary", "Statistics of blind A/B review results: accuracy, can't-tell rate, exact binomial test, poses",
    [](CLI::App& sub) {
      auto o = std::make_shared<SummaryOptions>();
      sub.add_option("results", o->files, "review results .csv file(s) of one comparison (faceplay --review)")
          ->required();
      sub.add_flag("--json", o->json, "machine-readable output");
      sub.add_option("--png", o->png, "write a bar chart of the accuracies (PNG)");
      sub.add_option("--top", o->top, "poses to list (default 10)")->check(CLI::Range(0, 100000));
      sub.add_option("--alpha", o->alpha, "significance level of the verdict line (default 0.05)")
          ->check(CLI::Range(1e-9, 0.5));
      sub.add_option("--mesh-unit", o->meshUnit, "the rig's unit for the max vertex error: mm, cm, m, none "
                                                  "(default: known rigs, else mesh units)");
      sub.callback([o] { runSummary(*o); });
    }};

}  // namespace
}  // namespace fplay::app
