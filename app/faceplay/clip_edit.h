// clip_edit.h — the timeline's editable clip: every clip is turned into a "control clip" on import (channels = the
// rig's controls in order, so a key row is a whole pose x), then keyed, un-keyed and exported.
//   toControlClip:  values(k, c) = sampleControls(clip, binding, C, t_k)  (exact at the keys for Step/Linear;
//                   CubicSpline clips are sampled at their keys and become Linear)
//   keyPose:        inserts (or replaces within 1e-4 s) the row x at time t, keeping times strictly increasing
//   deleteKey:      removes key k (a clip keeps >= 1 key)
#pragma once
#include <Eigen/Core>

#include "core/clip.h"
#include "core/livelink_csv.h"
#include "core/rig.h"

namespace fplay::app {

/// Tolerance (seconds) under which keyPose replaces an existing key instead of inserting a new one.
constexpr double kKeyTimeTolerance = 1e-4;

/// Clip over the rig's controls. Throws InvalidInput when clip has no keys.
core::Clip toControlClip(const core::Clip& clip, const core::ClipBinding& binding, const core::RigRules& rules);

/// An empty-timeline clip with one key of x at t = 0 (what "Key" makes when no clip is loaded).
core::Clip singleKeyClip(const core::RigRules& rules, const Eigen::VectorXf& x, const std::string& name);

/// Returns the index of the key written. Throws InvalidInput when x has the wrong size or t is not finite.
int keyPose(core::Clip& clip, double t, const Eigen::VectorXf& x);

/// Index of the key nearest to t within `tolerance`, or -1.
int keyNear(const core::Clip& clip, double t, double tolerance);

/// Throws InvalidInput for an index outside [0, K) or when it is the last key.
void deleteKey(core::Clip& clip, int k);

}  // namespace fplay::app
