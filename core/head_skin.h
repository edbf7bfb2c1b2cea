// head_skin.h — a generated head and eye skeleton for a rig that has eyeballs but no skeleton (ICT-FaceKit), and
// Live Link Face's head and eye rotation channels as rotation tracks of a skeleton's head and eye joints. Both are
// the skin machinery of skin.h / skeletal_clip.h: the pivots are joints of an ordinary glTF skin (any glTF tool
// sees the head rig), Live Link's rotations are skeletal tracks (they play, scrub and export like a file's).
//
// The skeleton makeHeadSkin builds (rest rotations identity, every node a joint, IBM_j = Translate(−c_j)):
//   root                 at the origin, never animated: what the neck blends towards
//   └ head               at the neck pivot q
//     ├ jaw              at the jaw pivot (only with a jaw; the JawRig keeps driving it: its slot weight is s_v)
//     ├ eye_L            at the left eyeball's centre c_L (the least-squares sphere through its shell vertices)
//     └ eye_R            at the right eyeball's centre c_R
// Neck pivot (a documented choice, in units of the interocular distance d = ‖c_L − c_R‖, ICT: 6.23 cm):
//   q = ½(c_L + c_R) + d · (0, −1.45, −1.4)          below and behind the eyes: the top of the neck (y up, face +z)
// Weights: eyeball vertices 1 on their eye joint. Every other vertex v blends by height,
//   h_v = smoothstep((y_v − (q_y − 1.0 d)) / (0.55 d))  (0 at the neck's base, 1 from q_y − 0.45 d up: the chin too)
//   h'_v = max(h_v, s_v)   (a vertex the jaw moves turns wholly with the head)
//   root 1 − h'_v,  head h'_v − s_v,  jaw s_v
// so the head above the chin turns rigidly about q, the neck bends over the band, its base stays.
//
// Live Link (headEyeTracks): yaw / pitch / roll in radians (the captures' eye ranges are ±0.5) become the rotation
//   r = r_rest · R_y(yaw) · R_x(pitch) · R_z(roll)   (y up, x the character's left, z forward: positive yaw turns
// the face towards +x, positive pitch down, positive roll tilts the top of the head towards −x) on the skin node
// named (ignoring case) "head" for Head*, "eye_L" / "lefteye" / "eyeleft" / "eye.l" for LeftEye*, likewise for the
// right eye; one LINEAR (slerp) track per joint over the clip's keys. Cost: O(V) and O(K) respectively.
#pragma once
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/rig.h"

namespace fplay::core {

/// The vertices of each eyeball: `all` turn with it, `shell` (a sphere's vertices, e.g. the sclera) give its centre.
struct EyeVertices {
  std::vector<int> all, shell;
};

/// Centre of the least-squares sphere through the vertices (|p − c|² = r² solved linearly in c and r² − |c|², in
/// double). Throws InvalidInput naming `where` for fewer than 4 vertices, an index out of range, or coplanar points.
Eigen::Vector3f sphereCentre(const Positions& n, const std::vector<int>& vertices, const std::string& where);

/// The skeleton above for `rig` (its neutral n, and its jaw when present). Throws InvalidInput naming `where` for a
/// rig that already has a skin, an eye without vertices, or eyes whose centres coincide.
Skin makeHeadSkin(const Rig& rig, const EyeVertices& leftEye, const EyeVertices& rightEye, const std::string& where);

/// The head / eye joints of `skin` that Live Link drives: skin node indices, -1 when absent.
struct HeadEyeJoints {
  int head = -1, leftEye = -1, rightEye = -1;
};
HeadEyeJoints headEyeJoints(const Skin& skin);

/// The rotation tracks Live Link's HeadYaw … RightEyeRoll channels of `clip` (any letter case; an absent one of a
/// triple reads 0) give on the skin's head / eye joints (formula above); `used` receives the channels it consumed.
/// An empty clip (no tracks) when the skin has none of those joints or the clip none of those channels.
SkeletalClip headEyeTracks(const Clip& clip, const Skin& skin, std::vector<std::string>* used);

/// The inverse of headEyeTracks, for Live Link export: (yaw, pitch, roll) with r_rest⁻¹ · r = R_y(yaw) R_x(pitch)
/// R_z(roll), i.e. for R = the matrix of r_rest⁻¹ · r: pitch = asin(−R₁₂), yaw = atan2(R₀₂, R₂₂),
/// roll = atan2(R₁₀, R₁₁) (exact for |pitch| < π/2; Live Link's ranges are far inside).
Eigen::Vector3f liveLinkAngles(const Eigen::Quaternionf& rest, const Eigen::Quaternionf& r);

/// Live Link's HeadYaw … RightEyeRoll (the casing of livelink_csv.h's liveLinkChannels) at `times` from `clip`'s
/// tracks on the skin's head / eye joints (sampleSkinPose, then liveLinkAngles): three channels per joint the clip
/// turns, none for joints it leaves at rest (an empty clip when it turns none). STEP when every such track is STEP,
/// else LINEAR.
Clip headEyeChannels(const SkeletalClip& clip, const Skin& skin, const std::vector<double>& times);

}  // namespace fplay::core
