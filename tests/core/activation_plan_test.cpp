// activation_plan_test.cpp — core/activation_plan.h: the double-precision f(x) over a subset of targets equals
// rig_rules.h activate() (the float reference) on the demo rig's in-betweens and correctives, on hand-made rules,
// and its errors name the offending index.
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "core/activation_plan.h"
#include "core/error.h"
#include "core/rig_rules.h"
#include "manipulation_fixture.h"

using namespace fplay;

TEST_CASE("activation_plan: matches activate() on every demo-rig target, for random poses", "[core]") {
  const core::Rig& rig = test::smallDemoRig();
  std::vector<int> all(static_cast<std::size_t>(rig.nTargets()));
  std::iota(all.begin(), all.end(), 0);
  const core::ActivationPlan plan(rig.rules, all);
  int inBetweens = 0, correctives = 0;
  for (const core::TargetRule& r : rig.rules.targets) {
    inBetweens += r.kind == core::TargetKind::InBetween;
    correctives += r.kind == core::TargetKind::Corrective;
  }
  REQUIRE(inBetweens > 0);
  REQUIRE(correctives > 0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 1.2);  // also outside [0, 1]: primaries extrapolate, hats are 0
  for (int trial = 0; trial < 50; ++trial) {
    CAPTURE(trial);
    Eigen::VectorXd x(rig.nControls());
    for (Eigen::Index c = 0; c < x.size(); ++c) x[c] = u(rng);
    if (trial == 0) x.setConstant(0.5);  // exactly at the demo in-betweens' w0
    const Eigen::VectorXf ref = core::activate(rig.rules, x.cast<float>());
    const Eigen::VectorXd w = plan.evaluate(x.cast<float>().cast<double>());
    REQUIRE(ref.cwiseAbs().maxCoeff() > 0.1f);
    REQUIRE((w - ref.cast<double>()).cwiseAbs().maxCoeff() < 1e-5);
  }
}

TEST_CASE("activation_plan: a subset in any order, dependencies, hand-computed hats", "[core]") {
  core::RigRules r;
  r.controls = {"a", "b"};
  auto rule = [](core::TargetKind k, int c, float w0, std::vector<int> d = {}) {
    core::TargetRule t;
    t.kind = k;
    t.control = c;
    t.w0 = w0;
    t.drivers = std::move(d);
    return t;
  };
  r.targets = {rule(core::TargetKind::Primary, 0, 0.5f), rule(core::TargetKind::Primary, 1, 0.5f),
               rule(core::TargetKind::InBetween, 0, 0.25f), rule(core::TargetKind::InBetween, 0, 0.75f),
               rule(core::TargetKind::Corrective, -1, 0.5f, {1, 2})};
  const core::ActivationPlan plan(r, {4, 3, 1});
  REQUIRE(plan.nTargets() == 3);
  Eigen::VectorXd x(2);
  x << 0.5, 0.8;
  // in-between 2 (w0 .25, neighbours 0 and .75) at 0.5: (0.75 − 0.5)/(0.75 − 0.25) = 0.5; in-between 3 (w0 .75,
  // neighbours .25 and 1) at 0.5: (0.5 − 0.25)/(0.75 − 0.25) = 0.5; corrective 4 = x_b · hat_2 = 0.8 · 0.5.
  const Eigen::VectorXd w = plan.evaluate(x);
  REQUIRE(w[0] == Approx(0.4));
  REQUIRE(w[1] == Approx(0.5));
  REQUIRE(w[2] == Approx(0.8));
  REQUIRE(plan.dependsOn(0, 0));
  REQUIRE(plan.dependsOn(0, 1));
  REQUIRE(plan.dependsOn(1, 0));
  REQUIRE_FALSE(plan.dependsOn(1, 1));
  REQUIRE_FALSE(plan.dependsOn(2, 0));

  REQUIRE_THROWS_WITH(core::ActivationPlan(r, {5}), Catch::Contains("target index: expected 0..4, got 5"));
  REQUIRE_THROWS_WITH(core::ActivationPlan(r, {1, 1}), Catch::Contains("target 1: expected each target once"));
  REQUIRE_THROWS_WITH(plan.evaluate(Eigen::VectorXd(3)), Catch::Contains("expected 2 control values, got 3"));
  x[1] = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(plan.evaluate(x), Catch::Contains("control 1: expected a finite value, got NaN"));
  r.targets[4].drivers = {1, 4};
  REQUIRE_THROWS_WITH(core::ActivationPlan(r, {4}), Catch::Contains("driver 4 is not a Primary/InBetween"));
}
