// hss_budget.h — the HSS of a rig built to an error budget: the τ (hss_build.h) that meets every limit of the budget
// with the least storage (issue 14: `facepack compress --rel-error e` / `--max-error-mm d`).
//
//   minimize storageBytes(H_τ)  subject to  ‖B − P H_τ Q‖_F / ‖B‖_F <= relativeError
//                                           max_v max_j ‖(B − P H_τ Q)(v, j)‖ <= maxVertexError   (report.h, mesh units)
//
// Storage falls and both errors rise with τ, but not strictly (truncation ranks are integers), so the search keeps
// every trial: from the starting τ it steps by ×4 up while the budget holds (or down until it holds), then bisects
// log τ between the last τ that met it and the first that did not (`refinements` times, default 5: τ within a
// factor 4^(1/32) ≈ 1.044 of the boundary), and returns the smallest trial that met the budget. Every other option
// (levels, banded mode, reordering) is the caller's. HSS has no drop threshold: τ is the only parameter.
// With base.globalTau > 0 the parameter searched is the global truncation globalTau (σ_i <= globalTau·‖B‖_F
// dropped in every compression, hss_build.h) from base.globalTau, τ staying base.tau; else τ from base.tau.
// Precision (hss_precision.h): the search runs once per candidate storage precision (default: base.precision
// only), each τ built once in float32 and re-encoded per candidate; the smallest trial over all candidates that met
// the budget wins (fp16 halves the bytes at a slightly smaller τ; fp32 wins only when fp16 rounding alone would
// spend most of the budget).
// Cost: one buildHss per distinct τ + one compareToDense (T applies; clips / poses skipped) per trial and candidate,
// typically 8–12 trials per candidate.
#pragma once
#include <vector>

#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/hss_matrix.h"
#include "core/progress.h"
#include "core/report.h"
#include "core/rig.h"

namespace fplay::core {

struct HssBudget {
  double relativeError = 0;    ///< limit on ‖B − PHQ‖_F/‖B‖_F (0 = none)
  double maxVertexError = 0;   ///< limit on the max vertex error, mesh units (0 = none)
  /// Whether e meets every limit that is set.
  bool metBy(const ErrorReport& e) const {
    return meetsErrorLimits(relativeError, maxVertexError, e.relativeError, e.maxVertexError);
  }
};

struct BudgetTrial {
  float tau = 0;
  float globalTau = 0;  ///< the global truncation (hss_build.h; 0 = off)
  Precision precision = Precision::F32;
  std::size_t storageBytes = 0;
  ErrorReport error;   ///< relative and vertex errors (no clip or pose frames)
  bool met = false;
};

struct BudgetedHss {
  HssMatrix H;                      ///< the smallest trial that met the budget
  HssOptions options;               ///< its options (options.tau = its τ, options.precision its precision)
  ErrorReport error;                ///< its errors
  std::vector<BudgetTrial> trials;  ///< every τ tried, in order
};

/// Searches τ as above, starting at base.tau (> 0). budget: at least one limit > 0, each in [0, 1) for the
/// relative error and >= 0 (finite) for the vertex error (else InvalidInput). Throws InvalidInput when no τ down to
/// 1e-7 meets it ("budget: not met at tau 1e-07: relative error ..."). Progress stage "budget: tau <τ>".
/// `precisions`: the candidate storage precisions (empty = {base.precision}).
BudgetedHss buildHssToBudget(const Rig& rig, const HssOptions& base, const HssBudget& budget, int refinements = 5,
                             const Progress& progress = Progress(), const std::vector<Precision>& precisions = {});

}  // namespace fplay::core
