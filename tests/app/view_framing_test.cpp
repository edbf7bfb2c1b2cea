// view_framing_test.cpp — where the camera looks (app/faceplay/view_framing.h): the range box holds every target at
// full weight and the jaw's extremes, --frame-all adds the clip's frames, every point of the box lies between the
// near and far planes from every view, named and AZ,EL,DIST views parse (bad ones are refused by name), and a flat
// plane the front view would see edge-on is looked at from above.
#include <catch2/catch.hpp>

#include "app/faceplay/view_framing.h"
#include "app_test_rig.h"
#include "core/dense_operator.h"
#include "core/error.h"

using namespace fplay;

namespace {
/// Clip-space depth z/w of p under the camera (inside the view volume when in [-1, 1]).
float clipDepth(const render::OrbitCamera& cam, const Eigen::Vector3f& p) {
  const Eigen::Vector4f c = cam.projection(1.0f) * cam.view() * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  return c.z() / c.w();
}
std::vector<Eigen::Vector3f> corners(const app::Bounds& b) {
  std::vector<Eigen::Vector3f> c;
  for (int k = 0; k < 8; ++k)
    c.emplace_back(k & 1 ? b.hi.x() : b.lo.x(), k & 2 ? b.hi.y() : b.lo.y(), k & 4 ? b.hi.z() : b.lo.z());
  return c;
}
}  // namespace

TEST_CASE("view_framing: the range box holds every target at full weight and the jaw's extremes", "[app]") {
  core::Rig rig = test::tinyRig();  // a flat quad in z = 0; jawOpen lifts vertex 1 by 1 along z
  rig.B(3 * 8 + 0, 3) = 5.0f;       // mouthSmile also pushes vertex 8 far along +x
  const app::Bounds box = app::rangeBounds(rig);
  CHECK(box.lo.x() == 0.0f);
  CHECK(box.hi.x() == 7.0f);  // 2 + 5
  CHECK(box.hi.z() == 1.0f);  // jawOpen's vertex
  CHECK(box.lo.z() == 0.0f);
  // a jaw: its open rotation swings vertices out of the neutral's box
  rig.jaw.present = true;
  rig.jaw.pivot = Eigen::Vector3f(0.0f, 0.0f, 0.0f);
  rig.jaw.openAxis = Eigen::Vector3f::UnitX();
  rig.jaw.openAngle = 1.0f;
  rig.jaw.openControl = 0;
  rig.jaw.skinWeights = Eigen::VectorXf::Ones(rig.nVertices());
  const app::Bounds withJaw = app::rangeBounds(rig);
  CHECK(withJaw.hi.z() > 1.5f);  // y = 2 rotated by 1 rad about x: z = 2 sin 1 = 1.68
}

TEST_CASE("view_framing: frame-all adds the clip's frames (shapes summed beyond single targets)", "[app]") {
  core::Rig rig = test::tinyRig();
  rig.B(3 * 4 + 2, 0) = 1.0f;  // jawOpen and mouthSmile both lift the centre by 1: together by 2
  rig.B(3 * 4 + 2, 3) = 1.0f;
  core::Clip clip;
  clip.name = "both";
  clip.channels = {"mouthSmile", "jawOpen"};
  clip.times = {0.0, 1.0};
  clip.values.resize(2, 2);
  clip.values << 0.0f, 0.0f, 1.0f, 1.0f;
  app::Bounds box = app::rangeBounds(rig);
  CHECK(box.hi.z() == 1.0f);  // one target at a time
  const core::DenseOperator dense(std::make_shared<const Eigen::MatrixXf>(rig.B));
  app::addClipBounds(box, rig, dense, clip, 1.0);
  CHECK(box.hi.z() == Approx(2.0f));  // the clip's last frame: both at 1
  CHECK(box.lo.z() == 0.0f);
}

TEST_CASE("view_framing: frame-all costs at most 2 kClipSamples + 1 evaluations, however many keys the clip has",
          "[app]") {
  core::Rig rig = test::tinyRig();
  rig.B(3 * 4 + 2, 0) = 1.0f;  // jawOpen and mouthSmile both lift the centre by 1: together by 2
  rig.B(3 * 4 + 2, 3) = 1.0f;
  /// dense, counting its products
  struct Counting final : core::BlendshapeOperator {
    core::DenseOperator M;
    mutable int applies = 0;
    explicit Counting(const Eigen::MatrixXf& B) : M(std::make_shared<const Eigen::MatrixXf>(B)) {}
    std::string name() const override { return "dense"; }
    Eigen::Index nRows() const override { return M.nRows(); }
    Eigen::Index nCols() const override { return M.nCols(); }
    std::size_t storageBytes() const override { return M.storageBytes(); }
    void apply(const float* w, float* d) const override {
      ++applies;
      M.apply(w, d);
    }
  } counted(rig.B);
  core::Clip clip;  // a capture-like clip: a key every 1/60 s for 100 s, both ramping 0 → 1 at the last key
  clip.name = "capture";
  clip.channels = {"mouthSmile", "jawOpen"};
  const int K = 6000;
  clip.values.resize(K, 2);
  for (int k = 0; k < K; ++k) {
    clip.times.push_back(k / 60.0);
    clip.values(k, 0) = clip.values(k, 1) = float(k) / float(K - 1);
  }
  app::Bounds box = app::rangeBounds(rig);
  app::addClipBounds(box, rig, counted, clip, clip.endTime());
  CHECK(counted.applies <= 2 * app::kClipSamples + 1);
  CHECK(counted.applies > app::kClipSamples);
  CHECK(box.hi.z() == Approx(2.0f));  // the last key (both at 1) is among the samples
}

TEST_CASE("view_framing: every view keeps the whole box between the near and far planes", "[app]") {
  app::Bounds box;
  box.add(Eigen::Vector3f(-1.0f, -2.0f, -0.5f));
  box.add(Eigen::Vector3f(3.0f, 1.0f, 4.0f));
  for (const char* v : {"front", "side", "three-quarter", "30,-20,12", "-170,80,3"}) {
    CAPTURE(v);
    render::OrbitCamera cam;
    app::applyView(cam, app::parseCameraView(v), box);
    CHECK(cam.target.isApprox(Eigen::Vector3f(1.0f, -0.5f, 1.75f)));
    for (const Eigen::Vector3f& p : corners(box)) {
      const float z = clipDepth(cam, p);
      CHECK(z > -1.0f);
      CHECK(z < 1.0f);
    }
  }
}

TEST_CASE("view_framing: named and AZ,EL,DIST views; bad ones are refused naming --camera", "[app]") {
  using K = app::CameraView::Kind;
  CHECK(app::parseCameraView("front").kind == K::Front);
  CHECK(app::parseCameraView("Side").azimuthDeg == 90.0f);
  CHECK(app::parseCameraView("three-quarter").kind == K::ThreeQuarter);
  const app::CameraView c = app::parseCameraView("45,10,30.5");
  CHECK(c.kind == K::Custom);
  CHECK(c.azimuthDeg == 45.0f);
  CHECK(c.elevationDeg == 10.0f);
  CHECK(c.distance == 30.5f);
  CHECK(app::cameraViewName(c) == "45,10,30.5");
  CHECK(app::cameraViewName(app::parseCameraView("side")) == "side");
  render::OrbitCamera cam;
  app::Bounds box;
  box.add(Eigen::Vector3f(Eigen::Vector3f::Zero()));
  box.add(Eigen::Vector3f(Eigen::Vector3f::Ones()));
  app::applyView(cam, c, box);
  CHECK(cam.distance == 30.5f);
  CHECK(cam.yaw == Approx(0.7853982f));
  for (const char* bad : {"top", "1,2", "1,2,3,4", "a,2,3", "0,90,3", "0,0,0", "0,0,-2", "0,nan,3", "0,0,inf"}) {
    CAPTURE(bad);
    REQUIRE_THROWS_WITH(app::parseCameraView(bad), Catch::Contains("--camera"));
  }
  REQUIRE_THROWS_WITH(app::parseCameraView("top"), Catch::Contains("front, side, three-quarter"));
  REQUIRE_THROWS_WITH(app::parseCameraView("0,95,3"), Catch::Contains("elevation"));
  REQUIRE_THROWS_WITH(app::parseCameraView("0,0,-2"), Catch::Contains("distance"));
}

TEST_CASE("view_framing: a flat plane the front view sees edge-on is looked at from above by default", "[app]") {
  app::Bounds plane;  // in xz: the front view (looking down -z) would see it edge-on
  plane.add(Eigen::Vector3f(-1.0f, 0.0f, -1.0f));
  plane.add(Eigen::Vector3f(1.0f, 0.0f, 1.0f));
  render::OrbitCamera cam;
  app::applyView(cam, app::CameraView{}, plane);
  CHECK(cam.pitch > 0.4f);  // raised: it sees the plane's face
  app::applyView(cam, app::parseCameraView("front"), plane);
  CHECK(cam.pitch == 0.0f);  // asked for: the front it is
  app::Bounds face;          // a face-like box: the default is the front view
  face.add(Eigen::Vector3f(-1.0f, -1.0f, 0.0f));
  face.add(Eigen::Vector3f(1.0f, 1.0f, 0.0f));
  app::applyView(cam, app::CameraView{}, face);
  CHECK(cam.pitch == 0.0f);
  CHECK(cam.yaw == 0.0f);
}
