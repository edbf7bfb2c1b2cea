// clip_edit_test.cpp — control clips, keying (insert / replace, order kept) and key deletion.
#include <catch2/catch.hpp>

#include "app/faceplay/clip_edit.h"
#include "app_test_rig.h"

using namespace fplay;

TEST_CASE("clip_edit: toControlClip holds every control at the source keys", "[app]") {
  const core::Rig rig = test::tinyRig();
  const core::Clip& src = rig.clips[0];
  const core::Clip c = core::toControlClip(src, core::bindClip(src, rig.rules), rig.rules, app::kTimelineClip);
  REQUIRE(c.channels == rig.rules.controls);
  REQUIRE(c.times == src.times);
  REQUIRE(c.values(1, 0) == Approx(1.0f));   // jawOpen at t=1
  REQUIRE(c.values(2, 1) == Approx(1.0f));   // eyeBlink_L at t=2
  REQUIRE(c.values.col(2).isZero());          // eyeBlink_R undriven
  REQUIRE(c.sample(0.5)[0] == Approx(0.5f));  // linear between keys
  core::Clip empty;
  REQUIRE_THROWS_WITH(core::toControlClip(empty, core::ClipBinding(), rig.rules, app::kTimelineClip),
                      Catch::Contains("expected at least one key, got 0"));
}

TEST_CASE("clip_edit: keyPose inserts in time order and replaces a key at the same time", "[app]") {
  const core::Rig rig = test::tinyRig();
  core::Clip c =
      core::toControlClip(rig.clips[0], core::bindClip(rig.clips[0], rig.rules), rig.rules, app::kTimelineClip);
  Eigen::VectorXf x = Eigen::VectorXf::Constant(4, 0.3f);
  REQUIRE(app::keyPose(c, 1.5, x) == 2);
  REQUIRE(c.nKeys() == 4);
  REQUIRE(c.times == std::vector<double>{0.0, 1.0, 1.5, 2.0});
  REQUIRE(c.values.row(2).transpose().isApprox(x));
  REQUIRE(c.values(3, 1) == Approx(1.0f));  // the old last key moved down intact
  x.setConstant(0.9f);
  REQUIRE(app::keyPose(c, 1.0 + 0.5 * app::kKeyTimeTolerance, x) == 1);  // replace
  REQUIRE(c.nKeys() == 4);
  REQUIRE(c.values(1, 3) == Approx(0.9f));
  REQUIRE(app::keyPose(c, 3.0, x) == 4);  // append after the end
  REQUIRE_THROWS_WITH(app::keyPose(c, 0.5, Eigen::VectorXf::Zero(2)), Catch::Contains("expected 4 values, got 2"));
  REQUIRE_THROWS_WITH(app::keyPose(c, std::nan(""), x), Catch::Contains("time: expected a finite number"));
}

TEST_CASE("clip_edit: deleteKey removes one key and keeps the others", "[app]") {
  core::Clip c;  // one key of 0.1 at t = 0 on every control
  c.name = "k";
  c.channels = test::tinyRig().rules.controls;
  c.times = {0.0};
  c.values = Eigen::RowVectorXf::Constant(4, 0.1f);
  app::keyPose(c, 1.0, Eigen::VectorXf::Constant(4, 0.2f));
  app::keyPose(c, 2.0, Eigen::VectorXf::Constant(4, 0.3f));
  app::deleteKey(c, 1);
  REQUIRE(c.times == std::vector<double>{0.0, 2.0});
  REQUIRE(c.values(1, 0) == Approx(0.3f));
  REQUIRE(app::keyNear(c, 2.01, 0.05) == 1);
  REQUIRE(app::keyNear(c, 1.0, 0.05) == -1);
  REQUIRE_THROWS_WITH(app::deleteKey(c, 5), Catch::Contains("key: expected 0..1, got 5"));
  app::deleteKey(c, 0);
  REQUIRE_THROWS_WITH(app::deleteKey(c, 0), Catch::Contains("cannot delete its only key"));
}

TEST_CASE("clip_edit: moveKey re-sorts the keys and refuses to land on another", "[app]") {
  const core::Rig rig = test::tinyRig();
  core::Clip c =
      core::toControlClip(rig.clips[0], core::bindClip(rig.clips[0], rig.rules), rig.rules, app::kTimelineClip);
  const Eigen::VectorXf first = c.values.row(0).transpose();
  REQUIRE(app::moveKey(c, 0, 2.5) == 2);  // t = 0 → after the others
  REQUIRE(c.times == std::vector<double>{1.0, 2.0, 2.5});
  REQUIRE(c.values.row(2).transpose().isApprox(first));
  REQUIRE(c.values(0, 0) == Approx(1.0f));  // the old key at t=1 is first now
  REQUIRE_THROWS_WITH(app::moveKey(c, 0, 2.0), Catch::Contains("key 1 is already there"));
  REQUIRE_THROWS_WITH(app::moveKey(c, 5, 1.0), Catch::Contains("key: expected 0..2, got 5"));
  REQUIRE_THROWS_WITH(app::moveKey(c, 0, -1.0), Catch::Contains("expected a finite number of seconds >= 0"));
  REQUIRE(c.times == std::vector<double>{1.0, 2.0, 2.5});  // unchanged by the refusals
}

TEST_CASE("clip_edit: interpolation step / linear / cubic changes the samples between keys", "[app]") {
  const core::Rig rig = test::tinyRig();
  core::Clip c =
      core::toControlClip(rig.clips[0], core::bindClip(rig.clips[0], rig.rules), rig.rules, app::kTimelineClip);
  REQUIRE(c.sample(0.5)[0] == Approx(0.5f));  // linear: jawOpen 0 → 1 over [0, 1]
  app::setInterpolation(c, core::Interpolation::Step);
  REQUIRE(c.sample(0.5)[0] == 0.0f);
  REQUIRE(c.inTangents.size() == 0);
  app::setInterpolation(c, core::Interpolation::CubicSpline);
  REQUIRE(c.inTangents.rows() == c.nKeys());
  // Catmull-Rom: jawOpen keys 0, 1, 0 at t = 0, 1, 2 → m_1 = (0 − 0) / 2 = 0, m_0 = (1 − 0) / 1 = 1
  REQUIRE(c.outTangents(1, 0) == Approx(0.0f));
  REQUIRE(c.outTangents(0, 0) == Approx(1.0f));
  REQUIRE(c.sample(1.0)[0] == Approx(1.0f));
  REQUIRE(c.sample(0.5)[0] != Approx(0.5f));  // not the straight line
  c.validate("cubic clip");
  app::keyPose(c, 1.5, Eigen::VectorXf::Zero(4));  // tangents follow key edits
  REQUIRE(c.inTangents.rows() == 4);
}

TEST_CASE("clip_edit: new clips take the length and rate set; imported ones infer them", "[app]") {
  const core::Rig rig = test::tinyRig();
  const app::TimelineClip t = app::newClip(rig.rules, "take", 4.0, 24.0);
  REQUIRE(t.keys.nKeys() == 0);
  REQUIRE(t.keys.channels == rig.rules.controls);
  REQUIRE(t.length == 4.0);
  REQUIRE(t.fps == 24.0);
  REQUIRE_FALSE(t.sample(1.0).has_value());
  REQUIRE(t.snap(1.02) == Approx(1.0));
  REQUIRE(t.snap(1.03) == Approx(25.0 / 24.0));
  REQUIRE_THROWS_WITH(app::newClip(rig.rules, "x", 0.0, 30.0), Catch::Contains("length: expected a finite number"));
  REQUIRE_THROWS_WITH(app::newClip(rig.rules, "x", 1.0, 29.0), Catch::Contains("frame rate: expected one of 24"));

  core::Clip dense;  // a capture: a key every 1/60 s
  dense.channels = rig.rules.controls;
  for (int k = 0; k < 120; ++k) dense.times.push_back(k / 60.0);
  dense.values = Eigen::MatrixXf::Zero(120, 4);
  const app::TimelineClip d = app::importedClip(dense);
  REQUIRE(d.dense);
  REQUIRE(d.fps == 60.0);
  REQUIRE(d.length == Approx(119.0 / 60.0));
  const app::TimelineClip hand = app::importedClip(
      core::toControlClip(rig.clips[0], core::bindClip(rig.clips[0], rig.rules), rig.rules, app::kTimelineClip));
  REQUIRE_FALSE(hand.dense);
  REQUIRE(hand.fps == app::kDefaultClipFps);
  REQUIRE(hand.length == 2.0);
}
