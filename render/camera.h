// camera.h — the viewport's orbit camera (Maya-like tumble / track / dolly around a target point). Pure math on
// Eigen (no GL): the app feeds mouse deltas in pixels, the renderer reads view and projection matrices.
//   eye  = target + distance · (cos(pitch)·sin(yaw), sin(pitch), cos(pitch)·cos(yaw))     (+y up, yaw 0 looks −z)
//   view = lookAt(eye, target, +y);  proj = perspective(fovY, aspect, near, far), near/far from distance and radius
#pragma once
#include <Eigen/Core>

#include "core/rig.h"

namespace fplay::render {

class OrbitCamera {
 public:
  /// Frames the axis-aligned box [lo, hi]: target at its centre, distance so the bounding sphere fills the view,
  /// yaw/pitch reset to the front view. The F key calls this.
  void frame(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);
  /// Frames the bounding box of points (V x 3, e.g. the rig's neutral n): the F key, the first frame of the window
  /// and every headless render, so renders of different poses line up. O(V).
  void frame(const core::Positions& points);

  /// Mouse drags in pixels. orbit: 0.3°/px (pitch clamped to ±89°); pan: moves the target in the view plane by
  /// the world size of a pixel at the target; dolly: distance · exp(−0.01·dy) (dy > 0 moves closer).
  void orbit(float dxPixels, float dyPixels);
  void pan(float dxPixels, float dyPixels, int viewportHeight);
  void dolly(float dyPixels);
  /// Mouse wheel: one notch = dolly(30 px).
  void zoomWheel(float notches) { dolly(30.0f * notches); }

  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
  Eigen::Vector3f eye() const;
  /// The unit vector from the eye to the target (the view direction).
  Eigen::Vector3f forward() const;
  /// The ray from the eye through a point of the view given in normalized device coordinates (ndcX, ndcY in
  /// [-1, 1], x right, y up) of a viewport of this aspect (width / height): direction = normalize(f + ndcX·tan(fovY/2)·
  /// aspect·s + ndcY·tan(fovY/2)·u), s, u the view's right and up axes — the inverse of view() and projection().
  /// Picking (app/faceplay/direct_manipulation.h) casts it into the mesh.
  Eigen::Vector3f rayDirection(float ndcX, float ndcY, float aspect) const;

  // [SECTION] state (public for tests and the stats panel)
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float distance = 3.0f;
  float yaw = 0.0f;      ///< radians
  float pitch = 0.0f;    ///< radians
  float fovY = 0.6f;     ///< radians (~34°)
  float radius = 1.0f;   ///< scene radius, sets near/far
};

}  // namespace fplay::render
