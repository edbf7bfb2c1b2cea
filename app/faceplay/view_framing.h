// view_framing.h — where the camera looks: the box of everything the rig can show, and the named views.
//
//   range box  = box( n  ∪  {n + b_j : every target j at weight 1}  ∪  {LBS_jaw(n, e_c) : every jaw control c at 1} )
//   frame-all  = range box  ∪  box( {o(clip(t_k))} )     o = LBS_skin(LBS_jaw(n + B f(x))), t_k = up to
//                                                        kClipSamples of the clip's keys (evenly through the key
//                                                        list, first and last included) and kClipSamples + 1
//                                                        uniform times over [0, length]; the skin at the clip's
//                                                        joint tracks when it has them
//
// The camera (render::OrbitCamera) looks at the box's centre from the view's direction at the distance where the
// box's bounding sphere fills the view; near/far follow the sphere, so no pose of the range is clipped. The range
// box depends on the rig only: renders of any pose or clip of one rig line up (the goldens rely on it); --frame-all
// adds what a clip moves beyond single targets (correctives summed, head turns of a skin). Boxes are axis-aligned
// in world space (glTF node transforms are applied at import), so a node-rotated face and the same face
// pre-transformed frame alike.
//
// Views (`--camera`, the window's View menu): front (azimuth 0: looking down −z at a +z-facing face), side
// (azimuth 90°, from +x), three-quarter (azimuth 35°, elevation 12°), or "AZ,EL,DIST" (degrees, degrees, mesh
// units from the box's centre; |EL| <= 89, DIST > 0). With no --camera (Default), a box that is flat along either
// screen axis of the front view (e.g. a plane in xz, which the front sees edge-on) is looked at from the
// three-quarter view raised to 30° instead, so it never renders blank.
//
// Cost: rangeBounds O(V·T) (one pass over B's columns, no evaluation) + one O(V) LBS per jaw control; addClipBounds
// one dense evaluation (f(x), M w, LBS) per sample, at most 2·kClipSamples + 1 whatever the clip's key count (a
// Live Link capture has a key per frame). The trade: a pose held by fewer keys than the stride between sampled keys
// (a one-frame spike of a long capture) may fall outside the box.
#pragma once
#include <Eigen/Core>
#include <string>

#include "core/blendshape_operator.h"
#include "core/clip.h"
#include "core/rig.h"
#include "core/skeletal_clip.h"
#include "render/camera.h"

namespace fplay::app {

class PlayerSession;

/// An axis-aligned box; empty until the first point.
struct Bounds {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  bool empty() const { return !(lo.array() <= hi.array()).all(); }
  void add(const Eigen::Vector3f& p);
  void add(const core::Positions& points);  ///< V x 3; non-finite rows are skipped
};

/// The rig's range box (above).
Bounds rangeBounds(const core::Rig& rig);
/// Adds the frames of a control clip (channels = the rig's controls, by name) evaluated with M (dense), at the
/// sampled times above; `skeletal` (may be null): the clip's joint tracks on the rig's skin, sampled at the same times.
constexpr int kClipSamples = 120;
void addClipBounds(Bounds& box, const core::Rig& rig, const core::BlendshapeOperator& M, const core::Clip& clip,
                   double length, const core::SkeletalClip* skeletal = nullptr);
/// The box the camera frames for a session: rangeBounds of its rig, plus (frameAll) its timeline clip's frames. The
/// one framing of the window (F, View menu) and headless renders.
Bounds viewBounds(PlayerSession& session, bool frameAll);

/// A view direction, and optionally a distance.
struct CameraView {
  enum class Kind { Default, Front, Side, ThreeQuarter, Custom };
  Kind kind = Kind::Default;
  float azimuthDeg = 0.0f, elevationDeg = 0.0f;
  float distance = 0.0f;  ///< Custom only: mesh units from the box's centre
};

/// "front", "side", "three-quarter" (also "threequarter", "3/4"), or "AZ,EL,DIST". Throws InvalidInput naming
/// --camera and the value (the valid names, or which number is bad).
CameraView parseCameraView(const std::string& text);
/// "front", "side", "three-quarter", "AZ,EL,DIST" with the numbers, "default".
std::string cameraViewName(const CameraView& view);

/// Points the camera: target = the box's centre, radius = its half diagonal, yaw / pitch from the view, distance
/// fitted (or the Custom one). An empty box frames the unit cube.
void applyView(render::OrbitCamera& camera, const CameraView& view, const Bounds& box);

}  // namespace fplay::app
