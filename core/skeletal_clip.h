// skeletal_clip.h — a glTF animation's translation / rotation / scale channels on skeleton nodes (skin.h), sampled
// into a SkinPose (glTF 2.0 §3.11, Appendix C):
//   each track is a Clip (clip.h) whose channels are the components (x, y, z; rotation x, y, z, w), so STEP, LINEAR
//   and CUBICSPLINE sample as for weights; a LINEAR rotation is the spherical interpolation
//   slerp(q_k, q_{k+1}, s) instead (taking the shorter arc), and every sampled rotation is normalized.
// Nodes without a track keep their rest TRS. A skeletal clip has the name of its glTF animation; a control clip
// (weights) of the same animation has the same name, and the player plays both on one timeline.
// Cost: sampleSkinPose O(tracks · log K).
#pragma once
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/enum_names.h"
#include "core/skin.h"

namespace fplay::core {

enum class NodePath { Translation, Rotation, Scale };

/// glTF 2.0's animation target paths for nodes.
inline constexpr EnumName<NodePath> kNodePathNames[] = {
    {NodePath::Translation, "translation"}, {NodePath::Rotation, "rotation"}, {NodePath::Scale, "scale"}};

struct NodeTrack {
  int node = -1;  ///< index into Skin::nodes
  NodePath path = NodePath::Rotation;
  Clip keys;      ///< channels x, y, z (+ w for rotation); values K x 3 or K x 4
};

struct SkeletalClip {
  std::string name;
  std::vector<NodeTrack> tracks;

  double startTime() const;  ///< smallest first key time over the tracks (0 without tracks)
  double endTime() const;    ///< largest last key time
  /// Throws InvalidInput naming `where`: no tracks, a node outside the skin, a track whose component count does not
  /// match its path, and what Clip::validate finds in its keys.
  void validate(const Skin& skin, const std::string& where) const;
};

/// The skin's pose at time t: rest TRS, overridden by each track sampled at t.
SkinPose sampleSkinPose(const Skin& skin, const SkeletalClip& clip, double t);

}  // namespace fplay::core
