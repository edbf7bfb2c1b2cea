// baseline_tuning.h — a lossy baseline of B (3V x T) tuned to a target relative error, so tables compare every
// representation at equal error (issue 14: fair tables).
//
//   find p such that  e(p) = ‖B − M_p‖_F / ‖B‖_F  is within tolerance of the target t: |e(p) − t| <= tol·t
//
// The tunable baselines and their parameter p (larger p → smaller storage, larger error; e is non-decreasing in p):
//   vblock       drop threshold eps (sparse_operators.h: blocks with ‖b‖_∞ <= eps dropped). The drop error is
//                exact from the sorted block norms: e(eps)² = Σ_{‖b‖_∞ <= eps} ‖b‖² / ‖B‖², so eps is found by
//                bisection over the sorted norms without building an operator; one build at the end.
//   vblock-fp16  the same threshold; its error adds fp16 rounding r0 (measured at eps = 0), so the first guess is the
//                fp32 threshold for sqrt(t² − r0²), refined by bisection over the sorted norms with measured errors.
//                When t < r0 no threshold reaches t: eps = 0 and met = false.
//   pca          τ = t: the fewest components with e <= t (pca_operators.h). Rank-quantized: e may fall below t by
//                more than tol (one component more or less is the finest step); `quantized` says so.
//   local-pca    the per-region τ, bisected over [t, 2t] (widened while e(2t) < t): per-region ranks give a finer
//                step than pca, but still quantized.
// Cost: vblock O(nb log nb) + one build and one error pass; vblock-fp16 up to ~24 builds + error passes (O(3V·T)
// each); pca one build; local-pca up to ~10 builds (each a Gram matrix per region, O(3V·T²)).
#pragma once
#include <Eigen/Core>
#include <memory>

#include "core/blendshape_operator.h"
#include "core/representation.h"
#include "core/rig.h"

namespace fplay::core {

struct TunedBaseline {
  Representation representation = Representation::VBlock;
  std::unique_ptr<BlendshapeOperator> op;
  double target = 0;          ///< the relative error asked for
  double relativeError = 0;   ///< what op achieves, measured against B
  double parameter = 0;       ///< eps (vblock, vblock-fp16) or τ (pca, local-pca)
  bool met = false;           ///< |relativeError − target| <= tolerance·target
  bool quantized = false;     ///< not met because the parameter moves the error in steps larger than the tolerance
  int evaluations = 0;        ///< operators built and measured while tuning
};

/// Whether r has a parameter tuneToRelativeError can move (vblock, vblock-fp16, pca, local-pca).
bool isTunable(Representation r);

/// Tunes representation r over rig.B to relative error `target` in (0, 1) within `tolerance` (relative, in (0, 1)).
/// InvalidInput for an untunable r, a target or tolerance out of range, or B = 0.
TunedBaseline tuneToRelativeError(Representation r, const Rig& rig, double target, double tolerance = 0.02);

}  // namespace fplay::core
