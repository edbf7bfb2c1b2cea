// rig.h — the blendshape rig model (the paper's eq. 1 and section 4.1).
//
//   o = LBS_jaw( n + B f(x) )
//
//   n     neutral positions, V x 3 (mesh units, e.g. cm for ICT)
//   B     delta blendshape matrix, 3V x T float32, column j = target j, rows xyz-interleaved per vertex
//         (row 3v+0 = x of vertex v, 3v+1 = y, 3v+2 = z), exactly the layout of eq. 1
//   x     primary controls (what the user animates), nControls() values, nominal range [0, 1]
//   f(x)  secondary activation (rig_rules.h): maps controls to all T target weights w
//   LBS   jaw joint, skin weights per vertex (jaw.h)
//
// Targets are of three kinds (RigRules): Primary (weight = its control), InBetween (a hat function of its
// control around w0, Maya-style), Corrective (product of driver target weights). Identity modes (ICT's PCA
// identities) are kept separately from B: they shape the neutral of a character, not its expressions.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/clip.h"

namespace fplay::core {

using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;   ///< V x 3
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;     ///< F x 3 vertex indices
using TexCoords = Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor>;   ///< V x 2 (optional)

enum class TargetKind { Primary, InBetween, Corrective };

/// How one target's weight w_j is computed from the controls x (see rig_rules.h for the formulas).
struct TargetRule {
  TargetKind kind = TargetKind::Primary;
  int control = -1;           ///< Primary / InBetween: index into RigRules::controls
  float w0 = 0.5f;            ///< InBetween: the control value in (0,1) where this shape is fully on
  std::vector<int> drivers;   ///< Corrective: >= 2 target indices (Primary or InBetween), weight = product
};

/// The rig's rules: controls and one TargetRule per column of B.
struct RigRules {
  std::vector<std::string> controls;  ///< primary control names (x), e.g. "jawOpen", "eyeBlink_L"
  std::vector<TargetRule> targets;    ///< T rules, one per column of B
  int nControls() const { return static_cast<int>(controls.size()); }
  int nTargets() const { return static_cast<int>(targets.size()); }
};

/// Jaw: one joint driven by three jaw parameters derived from controls (paper 4.1: "3 jaw parameters").
///   open  = x[openControl]                      rotation by open * openAngle about openAxis through pivot
///   side  = x[leftControl] - x[rightControl]    rotation by side * sideAngle about sideAxis through pivot
///   fwd   = x[forwardControl]                   translation by fwd * forwardDistance along forwardDir
///   T(x)  = Translate(fwd·d·forwardDir) · Rot(pivot, sideAxis, side·α_s) · Rot(pivot, openAxis, open·α_o)
///   LBS:  p_v' = (1 - s_v) p_v + s_v T(x) p_v, s_v = skinWeights[v] in [0,1]
/// A control index of -1 means that parameter is absent (held at 0).
struct JawRig {
  bool present = false;
  Eigen::Vector3f pivot = Eigen::Vector3f::Zero();
  Eigen::Vector3f openAxis = Eigen::Vector3f::UnitX();
  Eigen::Vector3f sideAxis = Eigen::Vector3f::UnitY();
  Eigen::Vector3f forwardDir = Eigen::Vector3f::UnitZ();
  float openAngle = 0.0f;        ///< radians at open = 1
  float sideAngle = 0.0f;        ///< radians at side = 1
  float forwardDistance = 0.0f;  ///< mesh units at fwd = 1
  int openControl = -1, leftControl = -1, rightControl = -1, forwardControl = -1;
  Eigen::VectorXf skinWeights;   ///< V values in [0,1]
  float fitRmsError = -1.0f;     ///< when derived by fitting (jaw_fit.h): RMS residual, mesh units; -1 if not fitted
  float fitMaxError = -1.0f;     ///< ditto, max per-vertex residual
};

/// Identity basis (e.g. ICT's 100 PCA identity modes): neutral of a character = n + I·c.
struct IdentityBasis {
  std::vector<std::string> names;  ///< K mode names
  Eigen::MatrixXf I;               ///< 3V x K, same row layout as B
  int nModes() const { return static_cast<int>(names.size()); }
};

struct Rig {
  std::string name;
  Positions n;                 ///< neutral, V x 3
  Triangles triangles;         ///< F x 3
  TexCoords uv;                ///< V x 2, or 0 rows when absent
  Eigen::MatrixXf B;           ///< 3V x T, column-major (one contiguous column per target)
  std::vector<std::string> targetNames;  ///< T names
  RigRules rules;
  JawRig jaw;
  IdentityBasis identity;
  std::vector<Clip> clips;
  bool synthetic = false;      ///< generated content (demo rig, facepack synth): reports must say so

  int nVertices() const { return static_cast<int>(n.rows()); }
  int nTriangles() const { return static_cast<int>(triangles.rows()); }
  int nTargets() const { return static_cast<int>(B.cols()); }
  int nControls() const { return rules.nControls(); }

  /// Index of the target / control with that exact name, or -1.
  int targetIndex(const std::string& name) const;
  int controlIndex(const std::string& name) const;

  /// Checks every invariant (sizes, index ranges, finiteness, rule well-formedness); throws InvalidInput naming
  /// `where` (usually the file name) and the offending element and value.
  void validate(const std::string& where) const;
};

/// Rules for a rig whose targets are all primaries (one control per target, same names).
RigRules allPrimaryRules(const std::vector<std::string>& targetNames);

/// Fraction of (vertex, target) pairs whose 3-vector delta has norm > eps: the density the paper quotes (~30%).
double blockDensity(const Eigen::MatrixXf& B, float eps = 1e-6f);

}  // namespace fplay::core
