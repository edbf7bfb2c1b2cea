// rig_animation.h — an animation file bound to a rig, whatever wrote it: each animation is a control clip (channels =
// rig controls, clip_binding.h) and a skeletal clip (tracks on the rig's skin nodes, skeletal_clip.h) of one name,
// either of which may be empty. Both programs import clips through this (`faceplay --clip` / File > Import clip,
// `facepack import --clip`), so "a clip that drives nothing" is the same error in both.
//   .csv   Live Link Face: the ARKit channels bind to controls (bindClip); HeadYaw … RightEyeRoll become rotation
//          tracks of the skin's head / eye joints when it has them (head_skin.h, headEyeTracks)
//   .json  authored control tracks (clip_json.h)
//   .glb / .gltf  every animation (loadGltfAnimations): weights → control clip; TRS channels → skeletal tracks on
//          the rig's skin node of the same name (channels on nodes the rig's skeleton lacks are unmapped)
// Unmapped: the source channels that drive neither a control nor a joint ("<clip>: <channel>" for glTF files with
// several animations). An animation none of whose channels drives anything is an InvalidInput naming the file, the
// clip and its channels — never an animation that plays nothing. Cost: the file's read, then O(K · C).
#pragma once
#include <string>
#include <vector>

#include "core/clip_binding.h"
#include "core/rig.h"

namespace fplay::core {

struct RigAnimation {
  Clip controls;          ///< a control clip of the rig; no keys (and no channels) when only joints move
  SkeletalClip skeletal;  ///< tracks on rig.skin's nodes; none when only controls move
  std::vector<std::string> unmapped;  ///< source channels that drive nothing (listed, never dropped silently)
  int sourceChannels = 0;             ///< the source's channels: its clip's, plus its TRS channels in a glTF

  const std::string& name() const { return controls.name; }
  double endTime() const;  ///< the later of the two parts' last keys
};

/// The animations of `path` bound to `rig` (above); `options` lays out the control clips (toControlClip). Throws
/// FileError for an unreadable file or another extension, InvalidInput for a file without animations or an
/// animation that drives nothing.
std::vector<RigAnimation> loadRigAnimations(const std::string& path, const Rig& rig,
                                            const ControlClipOptions& options = ControlClipOptions());

/// A skeletal clip of another file bound to `skin` by node name: each track's node (an index into `nodeNames`)
/// becomes the skin node of that name; tracks on other nodes go, their "<node> <path>" into `unmapped`.
SkeletalClip bindSkeletalClip(const SkeletalClip& clip, const std::vector<std::string>& nodeNames, const Skin& skin,
                              std::vector<std::string>& unmapped);

}  // namespace fplay::core
