// representation_choice.cpp — `--repr auto`'s rule (representation_choice.h).
#include "core/representation_choice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/format_number.h"
#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {
std::string fmt(const char* f, double v) { return formatNumber(f, v); }
std::string lengthText(double meshUnits, double lengthScale, const std::string& unitName) {
  return fmt("%.3g", meshUnits * lengthScale) + " " + unitName;
}
/// What c misses of b ("max vertex error 0.214 mm > 0.1 mm"), "" when it meets it.
std::string misses(const ChoiceCandidate& c, const ChoiceBudget& b, double lengthScale, const std::string& unitName) {
  std::string m;
  if (b.relativeError > 0 && c.relativeError > b.relativeError)
    m = "relative error " + fmt("%.3g", c.relativeError) + " > " + fmt("%.3g", b.relativeError);
  if (b.maxVertexError > 0 && c.maxVertexError > b.maxVertexError)
    m += (m.empty() ? "" : ", ") + std::string("max vertex error ") + lengthText(c.maxVertexError, lengthScale, unitName) +
         " > " + lengthText(b.maxVertexError, lengthScale, unitName);
  return m;
}
}  // namespace

ChoiceBudget defaultChoiceBudget(const ReportUnit& unit) {
  ChoiceBudget b;
  b.relativeError = kDefaultRelativeError;
  b.maxVertexError = unit.known() ? kDefaultMaxErrorMm / unit.perMeshUnit : 0.0;
  b.source = unit.known() ? "default" : "default; no mm limit: " + unit.source;
  return b;
}

ChoiceBudget recordedChoiceBudget(const ErrorBudget& recorded, const std::string& path) {
  if (!(recorded.relativeError > 0) && !(recorded.maxVertexError > 0))
    throw InvalidInput(path + ": error budget: expected a relative or max vertex error limit > 0, got none");
  ChoiceBudget b;
  b.relativeError = recorded.relativeError;
  b.maxVertexError = recorded.maxVertexError;
  b.source = "recorded in " + path + " by facepack compress";
  return b;
}

std::string describeBudget(const ChoiceBudget& b, double lengthScale, const std::string& unitName) {
  std::string s;
  if (b.relativeError > 0) s = "relative error <= " + fmt("%.3g", b.relativeError);
  if (b.maxVertexError > 0)
    s += (s.empty() ? "" : ", ") + std::string("max vertex error <= ") + lengthText(b.maxVertexError, lengthScale, unitName);
  if (s.empty()) s = "no limit";
  return s + " (" + b.source + ")";
}

RepresentationChoice chooseRepresentation(std::vector<ChoiceCandidate> candidates, const ChoiceBudget& budget,
                                          double denseBytes, double lengthScale, const std::string& unitName,
                                          double slack) {
  if (!(slack >= 0) || !std::isfinite(slack))
    throw InvalidInput("chooseRepresentation: slack: expected a finite value >= 0, got " + describe(slack));
  for (const ChoiceCandidate& c : candidates)
    for (const auto& [field, v] : {std::pair{"relative error", c.relativeError}, std::pair{"max vertex error", c.maxVertexError}})
      if (c.excluded.empty() && (!std::isfinite(v) || v < 0))
        throw InvalidInput("chooseRepresentation: candidate " + quoted(c.label) + ": " + field +
                           ": expected a finite value >= 0, got " + describe(v));
  RepresentationChoice out;
  out.budget = budget;
  out.candidates = std::move(candidates);
  std::vector<int> ok;
  for (int i = 0; i < static_cast<int>(out.candidates.size()); ++i) {
    const ChoiceCandidate& c = out.candidates[static_cast<std::size_t>(i)];
    if (c.excluded.empty() && budget.admits(c.relativeError, c.maxVertexError)) ok.push_back(i);
  }
  if (ok.empty()) {
    out.reason = "no candidate meets " + describeBudget(budget, lengthScale, unitName);
    return out;
  }
  auto cand = [&](int i) -> const ChoiceCandidate& { return out.candidates[static_cast<std::size_t>(i)]; };
  std::size_t smallest = cand(ok[0]).storageBytes;
  for (int i : ok) smallest = std::min(smallest, cand(i).storageBytes);
  const double cap = (1.0 + slack) * static_cast<double>(smallest);
  std::vector<int> near;
  for (int i : ok)
    if (static_cast<double>(cand(i).storageBytes) <= cap) near.push_back(i);
  // measured first, fastest first; then by storage; then the candidates' order (stable)
  std::stable_sort(near.begin(), near.end(), [&](int a, int b) {
    const ChoiceCandidate &x = cand(a), &y = cand(b);
    const bool mx = x.matvecMs >= 0, my = y.matvecMs >= 0;
    if (mx != my) return mx;
    if (mx && x.matvecMs != y.matvecMs) return x.matvecMs < y.matvecMs;
    return x.storageBytes < y.storageBytes;
  });
  out.chosen = near.front();
  const ChoiceCandidate& c = cand(out.chosen);
  out.reason = c.label + ": " + (c.storageBytes == smallest ? "the smallest" : "within " + fmt("%.0f", 100 * slack) +
                                                                                    "% of the smallest") +
               " of " + std::to_string(ok.size()) + " meeting " + describeBudget(budget, lengthScale, unitName) + ", " +
               fmt("%.1f", denseBytes > 0 ? 100.0 * static_cast<double>(c.storageBytes) / denseBytes : 0.0) +
               "% of dense";
  if (near.size() > 1)
    out.reason += c.matvecMs >= 0 ? ", the fastest (" + fmt("%.3g", c.matvecMs) + " ms) of " +
                                        std::to_string(near.size()) + " that size"
                                  : ", none of " + std::to_string(near.size()) + " that size timed";
  return out;
}

std::vector<std::string> choiceLines(const RepresentationChoice& r, double denseBytes, double lengthScale,
                                     const std::string& unitName) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    const ChoiceCandidate& c = r.candidates[i];
    std::string s = (static_cast<int>(i) == r.chosen ? "* " : "  ") + c.label + ": " +
                    fmt("%.2f MB", static_cast<double>(c.storageBytes) / 1e6) + " " +
                    fmt("%.1f%%", denseBytes > 0 ? 100.0 * static_cast<double>(c.storageBytes) / denseBytes : 0.0);
    if (!c.excluded.empty()) {
      lines.push_back(s + ", excluded: " + c.excluded);
      continue;
    }
    s += ", rel " + fmt("%.3g", c.relativeError) + ", max " + lengthText(c.maxVertexError, lengthScale, unitName) + " (" +
         c.errorSource + ")";
    s += c.matvecMs >= 0 ? ", " + fmt("%.3g", c.matvecMs) + " ms" : ", not timed";
    const std::string m = misses(c, r.budget, lengthScale, unitName);
    lines.push_back(s + (m.empty() ? ": meets the budget" : ": misses it, " + m));
  }
  return lines;
}

}  // namespace fplay::core
