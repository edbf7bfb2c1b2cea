// camera.cpp — orbit camera matrices (right-handed, OpenGL clip conventions).
#include "render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace fplay::render {

void OrbitCamera::frame(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  target = 0.5f * (lo + hi);
  radius = std::max(0.5f * (hi - lo).norm(), 1e-4f);
  distance = radius / std::sin(0.5f * fovY) * 1.05f;
  yaw = 0.0f;
  pitch = 0.0f;
}

void OrbitCamera::frame(const core::Positions& points) {
  frame(points.colwise().minCoeff().transpose(), points.colwise().maxCoeff().transpose());
}

void OrbitCamera::orbit(float dx, float dy) {
  const float k = 0.3f * 3.14159265f / 180.0f;
  yaw -= dx * k;
  pitch = std::clamp(pitch + dy * k, -1.553f, 1.553f);
}

void OrbitCamera::pan(float dx, float dy, int viewportHeight) {
  const float pixelWorld = 2.0f * distance * std::tan(0.5f * fovY) / float(std::max(viewportHeight, 1));
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
  target += (-dx * right + dy * up) * pixelWorld;
}

void OrbitCamera::dolly(float dy) { distance = std::clamp(distance * std::exp(-0.01f * dy), 1e-4f * radius, 1e3f * radius); }

Eigen::Vector3f OrbitCamera::eye() const {
  return target + distance * Eigen::Vector3f(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                              std::cos(pitch) * std::cos(yaw));
}

Eigen::Vector3f OrbitCamera::forward() const { return (target - eye()).normalized(); }

Eigen::Vector3f OrbitCamera::rayDirection(float ndcX, float ndcY, float aspect) const {
  const Eigen::Vector3f f = forward();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitY()).normalized();  // as view()
  const Eigen::Vector3f u = s.cross(f);
  const float h = std::tan(0.5f * fovY);
  return (f + ndcX * h * std::max(aspect, 1e-6f) * s + ndcY * h * u).normalized();
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f f = (target - e).normalized();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitY()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  const float n = std::max(distance - 4.0f * radius, distance * 0.01f);
  const float fr = distance + 4.0f * radius;
  const float t = 1.0f / std::tan(0.5f * fovY);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / std::max(aspect, 1e-6f);
  p(1, 1) = t;
  p(2, 2) = -(fr + n) / (fr - n);
  p(2, 3) = -2.0f * fr * n / (fr - n);
  p(3, 2) = -1.0f;
  return p;
}

}  // namespace fplay::render
