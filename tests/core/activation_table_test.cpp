// activation_table_test.cpp — core/activation_table.h against its references: core::activate (bit-identical) and
// core::jawTransform (float rounding), on the demo rig (in-betweens, correctives, jaw) and hand-made rules.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "core/activation_table.h"
#include "core/demo_rig.h"
#include "core/jaw.h"
#include "core/rig_rules.h"

using namespace fplay;

namespace {

Eigen::VectorXf randomControls(int C, std::mt19937& rng, float lo, float hi) {
  std::uniform_real_distribution<float> u(lo, hi);
  Eigen::VectorXf x(C);
  for (int c = 0; c < C; ++c) x[c] = u(rng);
  return x;
}

bool bitEqual(const Eigen::VectorXf& a, const std::vector<float>& b) {
  return a.size() == static_cast<Eigen::Index>(b.size()) && std::memcmp(a.data(), b.data(), b.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("activation_table: f(x) through the table is bit-identical to core::activate on the demo rig", "[core]") {
  const core::Rig rig = core::makeDemoRig({0});
  const core::ActivationTable t = core::compileActivation(rig.rules, rig.jaw);
  REQUIRE(t.nTargets == rig.nTargets());
  int nInBetween = 0, nCorrective = 0;
  for (int k : t.kind) {
    nInBetween += k == static_cast<int>(core::ActivationKind::InBetween);
    nCorrective += k == static_cast<int>(core::ActivationKind::Corrective);
  }
  REQUIRE(nInBetween > 0);
  REQUIRE(nCorrective > 0);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    CAPTURE(trial);
    // inside the nominal range, and beyond it (primaries extrapolate, hats are 0 outside [a, b])
    const Eigen::VectorXf x = randomControls(rig.nControls(), rng, trial < 40 ? 0.0f : -0.5f, trial < 40 ? 1.0f : 1.5f);
    std::vector<float> w(t.nTargets, -1.0f);
    core::activate(t, x.data(), w.data());
    REQUIRE(bitEqual(core::activate(rig.rules, x), w));
  }
}

TEST_CASE("activation_table: in-between neighbours and corrective drivers are resolved per target", "[core]") {
  core::RigRules rules;
  rules.controls = {"c0", "c1"};
  core::TargetRule p0, p1, ib25, ib75, corr;
  p0.control = 0;
  p1.control = 1;
  ib25.kind = ib75.kind = core::TargetKind::InBetween;
  ib25.control = ib75.control = 0;
  ib25.w0 = 0.25f;
  ib75.w0 = 0.75f;
  corr.kind = core::TargetKind::Corrective;
  corr.drivers = {1, 3};  // p1 · ib75
  rules.targets = {p0, p1, ib25, ib75, corr};
  const core::ActivationTable t = core::compileActivation(rules, core::JawRig());
  REQUIRE(t.a[2] == 0.0f);
  REQUIRE(t.b[2] == 0.75f);
  REQUIRE(t.a[3] == 0.25f);
  REQUIRE(t.b[3] == 1.0f);
  REQUIRE(t.driverBegin == std::vector<std::int32_t>{0, 0, 0, 0, 0, 2});
  for (float x0 : {0.0f, 0.1f, 0.25f, 0.5f, 0.75f, 0.9f, 1.0f, 1.2f}) {
    const Eigen::Vector2f x(x0, 0.6f);
    std::vector<float> w(5);
    core::activate(t, x.data(), w.data());
    CAPTURE(x0);
    REQUIRE(bitEqual(core::activate(rules, x), w));
  }
  corr.drivers = {1, 4};  // a corrective driving a corrective
  rules.targets[4] = corr;
  REQUIRE_THROWS_WITH(core::compileActivation(rules, core::JawRig()),
                      Catch::Contains("target 4") && Catch::Contains("driver 4"));
}

TEST_CASE("activation_table: jawAffine matches core::jawTransform and is exactly the identity at rest", "[core]") {
  const core::Rig rig = core::makeDemoRig({0});
  REQUIRE(rig.jaw.present);
  const core::ActivationTable t = core::compileActivation(rig.rules, rig.jaw);
  const Eigen::VectorXf rest = Eigen::VectorXf::Zero(rig.nControls());
  REQUIRE(core::jawAffine(t.jaw, rest.data()).identity == 1);
  std::mt19937 rng(11);
  const float scale = std::max(1.0f, rig.jaw.pivot.norm());
  for (int trial = 0; trial < 30; ++trial) {
    CAPTURE(trial);
    const Eigen::VectorXf x = randomControls(rig.nControls(), rng, 0.0f, 1.0f);
    const Eigen::Affine3f ref = core::jawTransform(rig.jaw, core::jawParameters(rig.jaw, x));
    const core::JawAffineF T = core::jawAffine(t.jaw, x.data());
    REQUIRE(T.identity == 0);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) REQUIRE(T.L[3 * r + c] == Approx(ref.linear()(r, c)).margin(2e-6));
      REQUIRE(T.t[r] == Approx(ref.translation()[r]).margin(4e-6 * scale));
    }
  }
  core::JawRig none;
  REQUIRE(core::jawAffine(core::compileActivation(rig.rules, none).jaw, rest.data()).identity == 1);
}
