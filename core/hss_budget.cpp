// hss_budget.cpp — τ search for an error budget (hss_budget.h).
#include "core/hss_budget.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/hss_operator.h"
#include "core/hss_precision.h"
#include "core/text.h"

namespace fplay::core {
namespace {

constexpr float kMinTau = 1e-7f, kMaxTau = 0.5f;

}  // namespace

BudgetedHss buildHssToBudget(const Rig& rig, const HssOptions& base, const HssBudget& budget, int refinements,
                             const Progress& progress, const std::vector<Precision>& precisions) {
  const double rel = budget.relativeError, vtx = budget.maxVertexError;
  if (!std::isfinite(rel) || !std::isfinite(vtx) || rel < 0 || rel >= 1 || vtx < 0 || (rel == 0 && vtx == 0))
    throw InvalidInput("buildHssToBudget: budget: expected a relative error in (0, 1) and / or a max vertex error > 0, "
                       "got relative error " + describe(rel) + ", max vertex error " + describe(vtx));
  if (!(base.tau > 0.0f) || !std::isfinite(base.tau))
    throw InvalidInput("buildHssToBudget: tau: expected a starting tau > 0, got " + describe(base.tau));
  // the parameter searched: the global truncation when one is given (hss_build.h), else τ
  const bool global = base.globalTau > 0.0f;
  if (global && !std::isfinite(base.globalTau))
    throw InvalidInput("buildHssToBudget: globalTau: expected a finite value, got " + describe(base.globalTau));
  if (refinements < 0 || refinements > 20)
    throw InvalidInput("buildHssToBudget: refinements: expected 0..20, got " + std::to_string(refinements));
  ErrorOptions eo;
  eo.clipFrames = 1;
  eo.randomPoses = 0;
  BudgetedHss out;
  std::optional<std::size_t> best;  // index into out.trials
  std::map<float, HssMatrix> built;  // float32 builds by τ, shared by the candidates
  Precision precision = base.precision;
  auto trial = [&](float tau) {
    report(progress, std::string("budget: ") + (global ? "global tau " : "tau ") + describe(tau) + " " +
                         toString(precision), 0.0);
    HssOptions o = base;
    (global ? o.globalTau : o.tau) = tau;
    o.precision = Precision::F32;
    auto it = built.find(tau);
    if (it == built.end()) it = built.emplace(tau, buildHss(rig.B, o)).first;
    o.precision = precision;
    HssMatrix H = precision == Precision::F32 ? it->second : withPrecision(it->second, precision);
    BudgetTrial t;
    t.tau = o.tau;
    t.globalTau = o.globalTau;
    t.precision = precision;
    t.storageBytes = H.storageBytes();
    t.error = compareToDense(rig, *makeHssOperator(H), eo);
    t.met = budget.metBy(t.error);
    out.trials.push_back(t);
    if (t.met && (!best || t.storageBytes < out.trials[*best].storageBytes)) {
      best = out.trials.size() - 1;
      out.H = std::move(H);
      out.options = o;
      out.error = t.error;
    }
    return t.met;
  };
  const std::vector<Precision> candidates = precisions.empty() ? std::vector<Precision>{base.precision} : precisions;
  for (const Precision p : candidates) {
    precision = p;
    // Bracket: lo meets the budget, hi does not (or hi = kMaxTau meets it too).
    float lo = 0, hi = 0;
    float tau = std::clamp(global ? base.globalTau : base.tau, kMinTau, kMaxTau);
    if (trial(tau)) {
      lo = tau;
      while (hi == 0 && lo < kMaxTau) {
        const float up = std::min(kMaxTau, 4 * lo);
        if (trial(up))
          lo = up;
        else
          hi = up;
      }
    } else {
      hi = tau;
      while (lo == 0 && hi > kMinTau) {  // this candidate cannot meet it below kMinTau: the next one may
        const float down = std::max(kMinTau, hi / 4);
        if (trial(down))
          lo = down;
        else
          hi = down;
      }
    }
    for (int i = 0; i < refinements && hi > 0 && lo > 0; ++i) {
      const float mid = std::sqrt(lo * hi);
      if (trial(mid))
        lo = mid;
      else
        hi = mid;
    }
  }
  if (!best) {
    const BudgetTrial& t = out.trials.back();
    throw InvalidInput("buildHssToBudget: budget: not met at tau " + describe(t.tau) + ": relative error " +
                       describe(t.error.relativeError) + " (limit " + describe(rel) + "), max vertex error " +
                       describe(t.error.maxVertexError) + " (limit " + describe(vtx) + "), precision " +
                       toString(t.precision));
  }
  return out;
}

}  // namespace fplay::core
