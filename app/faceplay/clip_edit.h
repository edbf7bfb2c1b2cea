// clip_edit.h — the timeline's editable clip: every clip is turned into a "control clip" on import
// (core::toControlClip with kTimelineClip: channels = the rig's controls in order, so a key row is a whole pose x;
// CubicSpline clips become Linear through their keys), then keyed, un-keyed and exported.
//   keyPose:        inserts (or replaces within 1e-4 s) the row x at time t, keeping times strictly increasing
//   deleteKey:      removes key k (a clip keeps >= 1 key)
#pragma once
#include <Eigen/Core>

#include "core/clip.h"
#include "core/clip_binding.h"
#include "core/rig.h"

namespace fplay::app {

/// Tolerance (seconds) under which keyPose replaces an existing key instead of inserting a new one.
constexpr double kKeyTimeTolerance = 1e-4;

/// The timeline's control-clip layout: every rig control in rig order, linear between keys.
inline constexpr core::ControlClipOptions kTimelineClip{/*allControls=*/true, /*linear=*/true};

/// An empty-timeline clip with one key of x at t = 0 (what "Key" makes when no clip is loaded).
core::Clip singleKeyClip(const core::RigRules& rules, const Eigen::VectorXf& x, const std::string& name);

/// Returns the index of the key written. Throws InvalidInput when x has the wrong size or t is not finite.
int keyPose(core::Clip& clip, double t, const Eigen::VectorXf& x);

/// Index of the key nearest to t within `tolerance`, or -1.
int keyNear(const core::Clip& clip, double t, double tolerance);

/// Throws InvalidInput for an index outside [0, K) or when it is the last key.
void deleteKey(core::Clip& clip, int k);

}  // namespace fplay::app
