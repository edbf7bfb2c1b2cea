// rig_rules_test.cpp — w = f(x) on hand-computed cases (rig_rules.h): primaries, in-between hats, correctives,
// and every validateRules / activate error path.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rig_rules.h"

using namespace fplay;
using core::RigRules;
using core::TargetKind;
using core::TargetRule;

namespace {
TargetRule primary(int c) {
  TargetRule r;
  r.kind = TargetKind::Primary;
  r.control = c;
  return r;
}
TargetRule inBetween(int c, float w0) {
  TargetRule r;
  r.kind = TargetKind::InBetween;
  r.control = c;
  r.w0 = w0;
  return r;
}
TargetRule corrective(std::vector<int> d) {
  TargetRule r;
  r.kind = TargetKind::Corrective;
  r.drivers = std::move(d);
  return r;
}
Eigen::VectorXf vec(std::initializer_list<float> v) {
  Eigen::VectorXf x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (float f : v) x[i++] = f;
  return x;
}
std::vector<std::string> names(int T) {
  std::vector<std::string> n;
  for (int j = 0; j < T; ++j) n.push_back("t" + std::to_string(j));
  return n;
}
}  // namespace

TEST_CASE("rig_rules: primaries pass controls through, extrapolating outside [0,1]", "[core]") {
  RigRules r;
  r.controls = {"a", "b"};
  r.targets = {primary(1), primary(0)};
  const Eigen::VectorXf w = core::activate(r, vec({0.25f, 1.5f}));
  REQUIRE(w.size() == 2);
  CHECK(w[0] == 1.5f);
  CHECK(w[1] == 0.25f);
}

TEST_CASE("rig_rules: one in-between is a hat on {0, w0, 1}", "[core]") {
  RigRules r;
  r.controls = {"blink"};
  r.targets = {primary(0), inBetween(0, 0.5f)};
  auto h = [&](float x) { return core::activate(r, vec({x}))[1]; };
  CHECK(h(0.5f) == Approx(1.0f));
  CHECK(h(0.25f) == Approx(0.5f));
  CHECK(h(0.75f) == Approx(0.5f));
  CHECK(h(0.0f) == Approx(0.0f).margin(1e-7));
  CHECK(h(1.0f) == Approx(0.0f).margin(1e-7));
  CHECK(h(1.3f) == 0.0f);   // outside [a,b]: 0, no extrapolation
  CHECK(h(-0.2f) == 0.0f);
  CHECK(core::activate(r, vec({0.25f}))[0] == 0.25f);  // the primary is untouched

  RigRules r2;  // asymmetric w0
  r2.controls = {"c"};
  r2.targets = {inBetween(0, 0.3f)};
  CHECK(core::activate(r2, vec({0.15f}))[0] == Approx(0.5f));
  CHECK(core::activate(r2, vec({0.65f}))[0] == Approx(0.5f));
  CHECK(core::activate(r2, vec({0.3f}))[0] == Approx(1.0f));
}

TEST_CASE("rig_rules: two in-betweens on one control are hats between neighbouring keys", "[core]") {
  RigRules r;
  r.controls = {"x", "other"};
  // Declared out of order, with an unrelated in-between on another control in between.
  r.targets = {inBetween(0, 0.75f), inBetween(1, 0.5f), inBetween(0, 0.25f), primary(0)};
  auto w = [&](float x) { return core::activate(r, vec({x, 0.0f})); };
  // keys of control 0: {0, 0.25, 0.75, 1}
  CHECK(w(0.25f)[2] == Approx(1.0f));
  CHECK(w(0.25f)[0] == Approx(0.0f).margin(1e-7));
  CHECK(w(0.125f)[2] == Approx(0.5f));
  CHECK(w(0.125f)[0] == 0.0f);
  CHECK(w(0.5f)[2] == Approx(0.5f));  // (0.75 - 0.5) / (0.75 - 0.25)
  CHECK(w(0.5f)[0] == Approx(0.5f));  // (0.5 - 0.25) / (0.75 - 0.25)
  CHECK(w(0.75f)[0] == Approx(1.0f));
  CHECK(w(0.875f)[0] == Approx(0.5f));  // (1 - 0.875) / (1 - 0.75)
  CHECK(w(0.875f)[2] == 0.0f);
  CHECK(w(0.875f)[1] == 0.0f);  // control 1 is 0 → its hat is 0
  CHECK(w(0.875f)[3] == 0.875f);
}

TEST_CASE("rig_rules: an in-between column S - w0 B_c interpolates the sculpt piecewise-linearly", "[core]") {
  // One vertex. B_c moves it to (1,0,0) at x = 1; the sculpted in-between at w0 = 0.5 is S = (0.3, 0.2, 0).
  RigRules r;
  r.controls = {"c"};
  r.targets = {primary(0), inBetween(0, 0.5f)};
  Eigen::MatrixXf B(3, 2);
  B.col(0) << 1, 0, 0;
  B.col(1) << 0.3f - 0.5f, 0.2f, 0.0f;  // S - w0 B_c
  auto d = [&](float x) -> Eigen::Vector3f { return B * core::activate(r, vec({x})); };
  CHECK((d(0.5f) - Eigen::Vector3f(0.3f, 0.2f, 0.0f)).norm() < 1e-6f);
  CHECK((d(1.0f) - Eigen::Vector3f(1.0f, 0.0f, 0.0f)).norm() < 1e-6f);
  CHECK((d(0.75f) - Eigen::Vector3f(0.65f, 0.1f, 0.0f)).norm() < 1e-6f);   // midpoint of S and B_c
  CHECK((d(0.25f) - Eigen::Vector3f(0.15f, 0.1f, 0.0f)).norm() < 1e-6f);   // midpoint of 0 and S
}

TEST_CASE("rig_rules: correctives are products of their drivers (2-way, 3-way, driven by an in-between)", "[core]") {
  RigRules r;
  r.controls = {"a", "b", "c"};
  r.targets = {primary(0), primary(1), primary(2), corrective({0, 1}), corrective({0, 1, 2}), inBetween(0, 0.5f),
               corrective({5, 1})};
  const Eigen::VectorXf w = core::activate(r, vec({0.25f, 0.8f, 0.5f}));
  CHECK(w[3] == Approx(0.2f));        // 0.25 * 0.8
  CHECK(w[4] == Approx(0.1f));        // 0.25 * 0.8 * 0.5
  CHECK(w[5] == Approx(0.5f));        // hat at 0.25 with w0 = 0.5
  CHECK(w[6] == Approx(0.4f));        // 0.5 * 0.8
  const Eigen::VectorXf w0 = core::activate(r, vec({0.0f, 1.0f, 1.0f}));
  CHECK(w0[3] == 0.0f);
  CHECK(w0[4] == 0.0f);
  CHECK(w0[6] == 0.0f);
}

TEST_CASE("rig_rules: the in-place overload matches and reuses storage", "[core]") {
  RigRules r;
  r.controls = {"a", "b"};
  r.targets = {primary(0), primary(1), inBetween(1, 0.4f), corrective({0, 2})};
  Eigen::VectorXf w;
  for (float t = -0.5f; t <= 1.5f; t += 0.125f) {
    const Eigen::VectorXf x = vec({t, 1.0f - t});
    core::activate(r, x, w);
    const float* data = w.data();
    core::activate(r, x, w);
    CHECK(w.data() == data);
    CHECK(w == core::activate(r, x));
  }
}

TEST_CASE("rig_rules: activate rejects a non-finite control, naming it, and a wrong-sized x", "[core]") {
  RigRules r;
  r.controls = {"jawOpen", "eyeBlink_L"};
  r.targets = {primary(0), primary(1)};
  REQUIRE_THROWS_AS(core::activate(r, vec({0.0f, std::numeric_limits<float>::quiet_NaN()})), InvalidInput);
  REQUIRE_THROWS_WITH(core::activate(r, vec({0.0f, std::numeric_limits<float>::quiet_NaN()})),
                      Catch::Contains("eyeBlink_L") && Catch::Contains("NaN") && Catch::Contains("control 1"));
  REQUIRE_THROWS_WITH(core::activate(r, vec({std::numeric_limits<float>::infinity(), 0.0f})),
                      Catch::Contains("jawOpen") && Catch::Contains("finite"));
  REQUIRE_THROWS_WITH(core::activate(r, vec({0.0f})), Catch::Contains("expected 2 control values, got 1"));
  RigRules bad = r;  // unvalidated rules must not index out of range
  bad.targets[1].control = 7;
  REQUIRE_THROWS_WITH(core::activate(bad, vec({0.0f, 0.0f})), Catch::Contains("control index") && Catch::Contains("7"));
  bad = r;
  bad.targets.push_back(corrective({0, 9}));
  REQUIRE_THROWS_WITH(core::activate(bad, vec({0.0f, 0.0f})), Catch::Contains("driver 9"));
}

TEST_CASE("rig_rules: validateRules accepts a well-formed rig", "[core]") {
  RigRules r;
  r.controls = {"a", "b"};
  r.targets = {primary(0), primary(1), inBetween(0, 0.5f), inBetween(0, 0.25f), corrective({0, 1}), corrective({2, 1})};
  REQUIRE_NOTHROW(core::validateRules(r, names(6), "ok.glb"));
}

TEST_CASE("rig_rules: validateRules error cases name the file, the target and the value", "[core]") {
  RigRules base;
  base.controls = {"a", "b"};
  base.targets = {primary(0), primary(1), inBetween(0, 0.5f), corrective({0, 1})};
  const auto n = names(4);

  RigRules r = base;
  REQUIRE_THROWS_WITH(core::validateRules(r, names(3), "rig.glb"),
                      Catch::Contains("rig.glb") && Catch::Contains("expected 3") && Catch::Contains("got 4"));
  r = base;
  r.targets[1].control = 2;
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"),
                      Catch::Contains("rig.glb") && Catch::Contains("target 1 't1'") && Catch::Contains("got 2"));
  r = base;
  r.targets[0].control = -1;
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("target 0 't0'") && Catch::Contains("got -1"));
  r = base;
  r.targets[2].control = 5;
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("target 2") && Catch::Contains("got 5"));
  for (float bad : {0.0f, 1.0f, -0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    CAPTURE(bad);
    r = base;
    r.targets[2].w0 = bad;
    REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("target 2 't2'") && Catch::Contains("w0 expected in (0,1)"));
  }
  r = base;
  r.targets.push_back(inBetween(0, 0.5f));
  REQUIRE_THROWS_WITH(core::validateRules(r, names(5), "rig.glb"),
                      Catch::Contains("target 4") && Catch::Contains("duplicates target 2") && Catch::Contains("'a'"));
  r = base;
  r.targets[3].drivers = {0};
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("target 3") && Catch::Contains(">= 2 drivers, got 1"));
  r = base;
  r.targets[3].drivers = {0, 4};
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("driver index") && Catch::Contains("got 4"));
  r = base;
  r.targets.push_back(corrective({3, 0}));
  REQUIRE_THROWS_WITH(core::validateRules(r, names(5), "rig.glb"),
                      Catch::Contains("target 4") && Catch::Contains("target 3 't3'") && Catch::Contains("got a Corrective"));
  r = base;
  r.controls = {"a", "a"};
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("control 1") && Catch::Contains("duplicate 'a'"));
  r = base;
  r.controls = {"a", ""};
  REQUIRE_THROWS_WITH(core::validateRules(r, n, "rig.glb"), Catch::Contains("control 1: expected a name"));
}
