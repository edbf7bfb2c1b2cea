// camera_test.cpp — orbit camera: framing, orbit keeps the distance, pan moves the target, dolly scales distance, the
// picking ray inverts view and projection.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "app/faceplay/camera_drag.h"
#include "render/camera.h"

using namespace fplay;

TEST_CASE("camera: frame centres the box and sees all of it", "[app]") {
  render::OrbitCamera c;
  c.frame(Eigen::Vector3f(-1, -2, -1), Eigen::Vector3f(3, 2, 1));
  REQUIRE(c.target.isApprox(Eigen::Vector3f(1, 0, 0)));
  const Eigen::Matrix4f pv = c.projection(1.0f) * c.view();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector4f p((corner & 1) ? 3.f : -1.f, (corner & 2) ? 2.f : -2.f, (corner & 4) ? 1.f : -1.f, 1.f);
    const Eigen::Vector4f q = pv * p;
    REQUIRE(std::abs(q.x() / q.w()) <= 1.0f);
    REQUIRE(std::abs(q.y() / q.w()) <= 1.0f);
    REQUIRE(q.z() / q.w() > -1.0f);
    REQUIRE(q.z() / q.w() < 1.0f);
  }
  // the target projects to the centre of the view
  const Eigen::Vector4f t = pv * Eigen::Vector4f(1, 0, 0, 1);
  REQUIRE(std::abs(t.x() / t.w()) < 1e-5f);
}

TEST_CASE("camera: orbit, pan and dolly", "[app]") {
  render::OrbitCamera c;
  c.frame(Eigen::Vector3f(-1, -1, -1), Eigen::Vector3f(1, 1, 1));
  const float d = c.distance;
  const Eigen::Vector3f e0 = c.eye();
  c.orbit(100, 0);
  REQUIRE((c.eye() - c.target).norm() == Approx(d));
  REQUIRE_FALSE(c.eye().isApprox(e0));
  c.orbit(0, 1e6f);  // pitch clamps below the pole
  REQUIRE(c.pitch < 1.5708f);
  const Eigen::Vector3f t0 = c.target;
  c.pan(10, 0, 100);
  REQUIRE((c.target - t0).norm() > 0.0f);
  REQUIRE((c.eye() - c.target).norm() == Approx(d));
  c.dolly(50);
  REQUIRE(c.distance < d);
  c.zoomWheel(-2);
  REQUIRE(c.distance == Approx(d * std::exp(-0.5f) * std::exp(0.6f)).epsilon(1e-4));
}

TEST_CASE("camera: framing points frames their bounding box", "[app]") {
  core::Positions p(3, 3);
  p << -1, 0, 2,  //
      3, -2, 1,   //
      0, 2, -1;
  render::OrbitCamera a, b;
  a.yaw = 1.0f;  // framing resets the view to the front
  a.frame(p);
  b.frame(Eigen::Vector3f(-1, -2, -1), Eigen::Vector3f(3, 2, 2));
  REQUIRE(a.target.isApprox(b.target));
  REQUIRE(a.distance == b.distance);
  REQUIRE(a.radius == b.radius);
  REQUIRE(a.yaw == 0.0f);
  REQUIRE(a.pitch == 0.0f);
}

TEST_CASE("camera: the ray through a projected point passes through it (picking)", "[app]") {
  render::OrbitCamera c;
  c.frame(Eigen::Vector3f(-1, -2, -1), Eigen::Vector3f(3, 2, 1));
  c.orbit(40, -25);
  const float aspect = 1.6f;
  REQUIRE(c.rayDirection(0, 0, aspect).isApprox(c.forward()));
  REQUIRE(c.forward().isApprox((c.target - c.eye()).normalized()));
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(0.5f, 1.0f, -0.3f), Eigen::Vector3f(-1, -2, 1)}) {
    const Eigen::Vector4f q = c.projection(aspect) * c.view() * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
    const Eigen::Vector3f d = c.rayDirection(q.x() / q.w(), q.y() / q.w(), aspect);
    REQUIRE(d.norm() == Approx(1.0f));
    const Eigen::Vector3f toP = (p - c.eye()).normalized();
    REQUIRE((d - toP).norm() < 1e-5f);
  }
}

TEST_CASE("camera_drag: one press table and one move rule for the player and the review screen", "[app]") {
  using app::CameraDrag;
  using app::MouseButton;
  using K = CameraDrag::Kind;
  for (const K plainRight : {K::None, K::Dolly}) {  // the player's RMB, the review's
    CAPTURE(static_cast<int>(plainRight));
    REQUIRE(CameraDrag::forPress(MouseButton::Left, false, false, plainRight) == K::Orbit);
    REQUIRE(CameraDrag::forPress(MouseButton::Middle, false, false, plainRight) == K::Pan);
    REQUIRE(CameraDrag::forPress(MouseButton::Right, false, false, plainRight) == plainRight);
    REQUIRE(CameraDrag::forPress(MouseButton::Left, false, true, plainRight) == K::None);  // over a panel
    REQUIRE(CameraDrag::forPress(MouseButton::Left, true, true, plainRight) == K::Orbit);  // Alt: even over one
    REQUIRE(CameraDrag::forPress(MouseButton::Middle, true, false, plainRight) == K::Pan);
    REQUIRE(CameraDrag::forPress(MouseButton::Right, true, false, plainRight) == K::Dolly);
  }
  render::OrbitCamera cam, expected;
  CameraDrag d;
  d.move(cam, 50, 50, 600);  // no drag: the camera stays
  REQUIRE(cam.yaw == expected.yaw);
  d.begin(K::Orbit, MouseButton::Left, 10, 20);
  d.move(cam, 30, 25, 600);
  expected.orbit(20, 5);
  REQUIRE(cam.yaw == expected.yaw);
  REQUIRE(cam.pitch == expected.pitch);
  REQUIRE_FALSE(d.end(MouseButton::Middle));  // not its button
  REQUIRE(d.end(MouseButton::Left));
  d.begin(K::Dolly, MouseButton::Right, 0, 0);
  d.move(cam, 4, -6, 600);
  expected.dolly(4 - -6);
  REQUIRE(cam.distance == expected.distance);
  d.end(MouseButton::Right);
  d.begin(K::Pan, MouseButton::Middle, 0, 0);
  d.move(cam, 7, 3, 600);
  expected.pan(7, 3, 600);
  REQUIRE(cam.target == expected.target);
}
