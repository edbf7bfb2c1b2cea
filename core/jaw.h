// jaw.h — the jaw of the rig (paper 4.1: "3 jaw parameters"): one joint, its transform T(x) and the linear blend
// skinning it drives.
//   open  = x[openControl]                      rotation by open * openAngle about openAxis through pivot
//   side  = x[leftControl] - x[rightControl]    rotation by side * sideAngle about sideAxis through pivot
//   fwd   = x[forwardControl]                   translation by fwd * forwardDistance along forwardDir
//   T(x)  = Translate(fwd·d·forwardDir) · Rot(pivot, sideAxis, side·α_s) · Rot(pivot, openAxis, open·α_o)
//   LBS:  p_v' = (1 - s_v) p_v + s_v T(x) p_v, s_v = skinWeights[v] in [0,1]
// A control index of -1 means that parameter is absent (held at 0). Cost: T(x) O(1); LBS O(V).
#pragma once
#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mesh_arrays.h"

namespace fplay::core {

/// The jaw joint and its skin (formulas above). Validated by Rig::validate (unit axes, weights in [0,1]).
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
  /// The controls the jaw parameters come from: open, left, right, forward (-1 where absent). The one list of the
  /// jaw's controls (the manipulator's jaw flags, the RBF's training bounds, the view's range box, activation).
  std::array<int, 4> controls() const { return {openControl, leftControl, rightControl, forwardControl}; }
  Eigen::VectorXf skinWeights;   ///< V values in [0,1]
  float fitRmsError = -1.0f;     ///< when derived by fitting (jaw_fit.h): RMS residual, mesh units; -1 if not fitted
  float fitMaxError = -1.0f;     ///< ditto, max per-vertex residual
};

/// Whether a skin joint's node name marks it as the jaw (contains "jaw", not "root", any case): how the glTF reader
/// finds the jaw joint of a skin without extras, and how the writer names it back.
bool isJawJointName(const std::string& name);

/// The three jaw parameters (open, side, forward) from the controls x; absent controls give 0.
Eigen::Vector3f jawParameters(const JawRig& jaw, const Eigen::VectorXf& x);

/// T for jaw parameters (open, side, forward).
Eigen::Affine3f jawTransform(const JawRig& jaw, const Eigen::Vector3f& params);

/// p_v ← (1 - s_v) p_v + s_v T p_v for all vertices (in place). No-op when !jaw.present.
void applyJawLbs(const JawRig& jaw, const Eigen::VectorXf& x, Positions& P);

}  // namespace fplay::core
