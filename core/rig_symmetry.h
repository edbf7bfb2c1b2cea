// rig_symmetry.h — the left/right symmetry of a rig, for symmetric direct manipulation (manipulation.h):
//   plane    Π = { p : ⟨n̂, p⟩ = d }, reflection R(p) = p − 2(⟨n̂, p⟩ − d) n̂ (linear part I − 2 n̂n̂ᵀ)
//   vertices mirror(v) = the neutral vertex nearest to R(n_v) (kd_tree.h), when within `tolerance`; else −1
//   controls mirrorControl(c) = the control named like c with the side swapped (mirrorName), else c itself
//
// Finding the plane of the neutral mesh n (V x 3): candidates through the centroid with normals along the three
// principal axes and x, y, z; each is scored by the median distance from R(p) to the nearest vertex over a
// sample of vertices; the best is refined by an ICP-like iteration on mirror pairs (p, q = nearest(R(p))), kept
// when closer than 3 medians: n̂ ∥ Σ ±(p − q), d = mean ⟨n̂, (p + q)/2⟩.
//
// Control names (mirrorName): suffixes _L/_R, _l/_r, .L/.R, Left/Right, _left/_right, left/right and prefixes
// L_/R_, l_/r_, Left_/Right_, left_/right_ (ICT: eyeBlink_L ↔ eyeBlink_R; ARKit: eyeBlinkLeft ↔ eyeBlinkRight,
// mouthLeft ↔ mouthRight, whose mirror images are each other).
// Cost: O(V log V) (kd-tree build and one query per vertex) + O(samples · log V) per plane iteration.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rig.h"

namespace fplay::core {

struct SymmetryPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< unit
  double offset = 0.0;                                ///< d
  Eigen::Vector3d reflect(const Eigen::Vector3d& p) const { return p - 2.0 * (normal.dot(p) - offset) * normal; }
  /// The linear part I − 2 n̂n̂ᵀ (reflects displacements).
  Eigen::Matrix3d linear() const { return Eigen::Matrix3d::Identity() - 2.0 * normal * normal.transpose(); }
};

struct RigSymmetryOptions {
  double tolerance = -1.0;  ///< max distance from R(n_v) to its mirror vertex; < 0: the median edge length
  int samples = 4000;       ///< vertices used to find the plane (>= 3)
  int iterations = 10;      ///< refinement iterations (>= 0)
  void validate() const;
};

struct RigSymmetry {
  SymmetryPlane plane;
  std::vector<int> mirrorVertex;   ///< V entries, −1 where no vertex lies within tolerance of the reflection
  std::vector<int> mirrorControl;  ///< C entries, the control itself for centre or unpaired controls
  double tolerance = 0.0;          ///< the tolerance used (mesh units)
  double rmsError = 0.0;           ///< RMS of ‖R(n_v) − n_mirror(v)‖ over the matched vertices
  int matched = 0;                 ///< vertices with a mirror
};

/// The name with its side swapped ("eyeBlink_L" → "eyeBlink_R"), or "" when the name has no side.
std::string mirrorName(const std::string& name);

/// mirrorControl for a list of control names (see above).
std::vector<int> mirrorControls(const std::vector<std::string>& names);

/// The symmetry plane of points n (>= 3 rows, finite, else InvalidInput).
SymmetryPlane findSymmetryPlane(const Positions& n, const RigSymmetryOptions& options = RigSymmetryOptions());

/// Plane, vertex and control mirrors of the rig's neutral mesh (above).
RigSymmetry rigSymmetry(const Rig& rig, const RigSymmetryOptions& options = RigSymmetryOptions());

}  // namespace fplay::core
