// clip_binding.h — which rig controls a clip's channels drive, whatever file the clip came from (a Live Link Face
// CSV, a glTF animation, the player's keys), and the one conversion of a clip into a *control clip*: a clip whose
// channels are rig controls (rig.h: Rig::clips, the glTF writer's extras.fplay.clips[i].channels, the player's
// timeline).
//
//   bindClip:        channel c → controlsOfChannel[c] (name matching below); unmapped / undriven listed, never dropped
//   sampleControls:  x(t)[ci] = clip.sample(t)[c] for the first channel c that drives control ci, else 0
//   toControlClip:   the same at every key: values(k, j) = clip.values(k, c) of the first channel c driving the j-th
//                    output control (tangents likewise); exact, no resampling
// "First channel wins" everywhere: when several channels drive one control, the earliest in clip-channel order.
// Cost: bindClip O(C + N) hash lookups for C channels and N controls; toControlClip O(K · N).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/rig_rules.h"

namespace fplay::core {

/// How clip channels drive rig controls. A channel may drive several controls (ICT splits browInnerUp and
/// cheekPuff into _L/_R); channels that drive nothing are listed in `unmapped`, never silently dropped.
struct ClipBinding {
  std::vector<std::vector<int>> controlsOfChannel;  ///< per clip channel: rig control indices it drives
  std::vector<std::string> unmapped;                ///< clip channel names that drive no control
  std::vector<std::string> undriven;                ///< rig controls no channel drives (informational)
};

/// Name matching: exact, then case-insensitive, then ARKit "…Left"/"…Right" ↔ "…_L"/"…_R", then a channel whose
/// control is split in two drives both "<name>_L" and "<name>_R". Live Link's head/eye rotation channels
/// (HeadYaw … RightEyeRoll) are not blendshapes and stay unmapped.
ClipBinding bindClip(const Clip& clip, const RigRules& rules);

/// Controls x at time t (nControls values; undriven controls are 0). Throws InvalidInput when the binding does not
/// match the clip (one entry per channel) or names a control outside [0, nControls).
Eigen::VectorXf sampleControls(const Clip& clip, const ClipBinding& binding, int nControls, double t);

/// Which controls become the channels of a control clip, and what happens to CUBICSPLINE tangents.
struct ControlClipOptions {
  /// false: the controls the binding drives, in clip-channel order (a file's clip: no all-zero columns).
  /// true:  every rig control in rig order, undriven ones 0 (a key row is then a whole pose x).
  bool allControls = false;
  /// false: the interpolation and the CUBICSPLINE tangents are kept.
  /// true:  a CUBICSPLINE clip becomes LINEAR through its keys (tangents dropped); STEP and LINEAR are kept.
  bool linear = false;
};

/// The control clip of `clip` (same name and key times). Throws InvalidInput when the clip has no keys, when its
/// values (and, kept, tangents) are not K x C, or when the binding does not match it (see sampleControls).
Clip toControlClip(const Clip& clip, const ClipBinding& binding, const RigRules& rules,
                   const ControlClipOptions& options = ControlClipOptions());

/// The control index of each channel of a control clip. Throws InvalidInput "<where>: clip channel "<name>" names
/// no rig control (controls: …)" for a channel that names none.
std::vector<int> controlIndices(const std::vector<std::string>& channels, const RigRules& rules,
                                const std::string& where);

}  // namespace fplay::core
