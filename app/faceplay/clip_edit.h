// clip_edit.h — the timeline's editable clip. Every clip is turned into a "control clip" on import
// (core::toControlClip with kTimelineClip: channels = the rig's controls in order, so a key row is a whole pose x;
// the interpolation and a CUBICSPLINE file's tangents are kept until a key edit recomputes them) and wrapped in a TimelineClip: the keys, the clip's length and
// frame rate (set by the user for a new clip, inferred from the key spacing for an imported one) and, for a dense
// capture, its offset layer (offset_layer.h).
//   keyPose:         inserts (or replaces within 1e-4 s) the row x at time t, keeping times strictly increasing
//   deleteKey:       removes key k (a clip keeps >= 1 key)
//   moveKey:         moves key k to time t (re-sorted; refused onto another key)
//   setInterpolation STEP / LINEAR / CUBICSPLINE (glTF's three), one per clip: a clip's weights are one glTF channel
//                    (the mesh node's `weights`: one sampler drives every morph target), so a per-control or per-key
//                    choice could reach a glTF file only resampled; one per clip exports and re-imports exactly
//                    (clip file, rig export, journal). Joint tracks keep their own (one sampler each). Cubic keys
//                    get Catmull-Rom tangents m_k = (v_{k+1} − v_{k−1}) / (t_{k+1} − t_{k−1}) (one-sided at the
//                    ends), recomputed after every key edit
//   TimelineClip:    x(t) = keys(t) + layer(t); the playhead range is [0, length], length >= the last key
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include "app/faceplay/offset_layer.h"
#include "core/clip.h"
#include "core/clip_binding.h"
#include "core/livelink_csv.h"
#include "core/rig.h"

namespace fplay::app {

/// Tolerance (seconds) under which keyPose replaces an existing key instead of inserting a new one.
constexpr double kKeyTimeTolerance = 1e-4;

/// The timeline's control-clip layout: every rig control in rig order, the file's interpolation and tangents kept
/// (so a clip the player exported comes back as it was keyed).
inline constexpr core::ControlClipOptions kTimelineClip{/*allControls=*/true, /*linear=*/false};

/// A new clip's defaults (the New clip dialog starts with these) and the frame rates it offers: the ones a Live
/// Link CSV can carry (core::isLiveLinkRate).
constexpr double kDefaultClipLength = 5.0;
constexpr double kDefaultClipFps = 30.0;
inline constexpr const auto& kClipFrameRates = core::kLiveLinkRates;

/// Returns the index of the key written. Throws InvalidInput when x has the wrong size or t is not finite.
int keyPose(core::Clip& clip, double t, const Eigen::VectorXf& x);

/// Index of the key nearest to t within `tolerance`, or -1.
int keyNear(const core::Clip& clip, double t, double tolerance);

/// Throws InvalidInput for an index outside [0, K) or when it is the last key.
void deleteKey(core::Clip& clip, int k);

/// Moves key k to time t (>= 0): the key's row goes with it and the keys are re-sorted. Returns its new index.
/// Throws InvalidInput for k outside [0, K), a t that is negative or not finite, or another key within
/// kKeyTimeTolerance of t.
int moveKey(core::Clip& clip, int k, double t);

/// Sets the interpolation; CUBICSPLINE gets automatic (Catmull-Rom) tangents, the others none.
void setInterpolation(core::Clip& clip, core::Interpolation interpolation);

/// A clip's frame rate from its key spacing: the standard rate (kClipFrameRates) within 2% of 1 / (median interval)
/// when there is one, else none (hand-placed keys).
std::optional<double> captureFrameRate(const core::Clip& clip);

struct TimelineClip {
  core::Clip keys;                ///< a control clip (channels = the rig's controls); may have no keys (new clip)
  double length = 0.0;            ///< seconds, >= keys.endTime(): the playhead moves over [0, length]
  double fps = kDefaultClipFps;   ///< frame steps, key snapping, the layer's ease, Live Link export
  bool dense = false;             ///< a capture with a key every frame: editing adds offsets (offset_layer.h)
  OffsetLayer layer;
  /// The clip's joint tracks on the rig's skin (skeletal_clip.h; none for most clips): played, scrubbed and
  /// exported with the keys (head turns, Live Link head / eye rotations); the keys' edits leave it as it is.
  core::SkeletalClip skeletal;

  const std::string& name() const { return keys.name; }
  /// keys(t) + layer(t); none while the clip has no keys (the pose is then left as it is).
  std::optional<Eigen::VectorXf> sample(double t) const;
  /// t on the clip's frame grid (round(t · fps) / fps).
  double snap(double t) const;
  /// The keys with the layer added at every key time (what export writes; exact at the keys of a dense capture,
  /// which sit at every frame).
  core::Clip baked() const;
};

/// The timeline clip of an imported control clip and its skeletal part: length = the last key of either, fps =
/// captureFrameRate (else kDefaultClipFps), dense when it has a capture rate and >= 10 keys. A control clip without
/// keys (only joints move) becomes a keyless clip over every control of `rules`.
TimelineClip importedClip(core::Clip controlClip, core::SkeletalClip skeletal = {},
                          const core::RigRules* rules = nullptr);

/// A new, keyless clip over every control of `rules`. Throws InvalidInput for a length that is not finite and
/// positive or a frame rate outside kClipFrameRates.
TimelineClip newClip(const core::RigRules& rules, const std::string& name, double length, double fps);

}  // namespace fplay::app
