// jaw_fit.h — derive an LBS jaw joint (rig.h JawRig) for a rig that has jaw targets but no joint (ICT-FaceKit).
//
// For the jawOpen target (n, n + b_open), the rigid motion of the most-moving vertices is estimated by
// Kabsch/Procrustes:  (R, t) = argmin Σ_v∈M ‖R n_v + t − (n_v + b_v)‖²  over the vertices M whose displacement
// exceeds `movingFraction` of the largest one. R gives the hinge axis a and angle α (angle-axis); the pivot p is
// the least-squares point with (I − R) p = t projected orthogonally to a (the hinge line closest to the
// centroid of M). jawLeft / jawRight give the side axis and angle the same way (side = left − right, so the
// right target is fitted with the negated angle), jawForward a translation (direction and distance = mean
// displacement of M). Per-vertex skin weight:
//   s_v = argmin_s ‖(1 − s) n_v + s T n_v − (n_v + b_v)‖² = clamp(⟨T n_v − n_v, b_v⟩ / ‖T n_v − n_v‖², 0, 1),
// summed over the fitted jaw targets (one s per vertex shared by all: the normal equations add up).
// Each fitted target's B column is then replaced by its residual r_v, solving LBS(n_v + r_v) = n_v + b_v with the
// jaw at that target alone (open = 1, or side = ±1, or fwd = 1; T = (L, t)):
//   (I + s_v (L − I)) r_v = b_v − s_v (T n_v − n_v)        (3x3 per vertex)
// so LBS(n + B f(x)) reproduces each original jaw target exactly (to float rounding) at x = e_target; mixes of
// jaw and other targets are what LBS makes of them.
// RMS values are over the (vertex, target) pairs the original targets move (‖b_v‖ > 1e-6 mesh units).
// Cost: O(V) per jaw target (plus a 3x3 SVD).
#pragma once
#include "core/rig.h"

namespace fplay::core {

struct JawFitOptions {
  float movingFraction = 0.5f;  ///< M = vertices moving more than this fraction of the max displacement, (0,1)
  bool replaceTargets = true;   ///< replace the jaw targets' B columns by their residuals
};

/// What the fit achieved, in mesh units (cm for ICT), over all vertices of the fitted targets.
struct JawFitReport {
  std::vector<std::string> fittedTargets;  ///< e.g. jawOpen, jawLeft, jawRight, jawForward
  float openAngle = 0;                     ///< radians
  float rmsBefore = 0, maxBefore = 0;      ///< ‖b_v‖ of the original targets: the error with no jaw at all
  float rmsAfter = 0, maxAfter = 0;        ///< ‖r_v‖: what the joint alone does not explain (the new columns)
  float rmsRebuilt = 0, maxRebuilt = 0;    ///< ‖LBS(n + r) − (n + b)‖ at x = e_target: the fitted rig's error
  int nMoving = 0;                         ///< vertex-target pairs the RMS values average over (‖b_v‖ > 1e-6)
};

/// Fits rig.jaw from the targets named jawOpen (required), jawLeft/jawRight, jawForward (optional), sets the
/// JawRig fields (controls, fitRmsError/fitMaxError = rmsAfter/maxAfter) and, with replaceTargets, writes the
/// residuals into B. Throws InvalidInput when there is no jawOpen target, it does not move, or the options are
/// out of range.
JawFitReport fitJaw(Rig& rig, const JawFitOptions& options = JawFitOptions());

}  // namespace fplay::core
