// representation_choice_test.cpp — core/representation_choice.h, `--repr auto`'s rule: storage first among the
// candidates meeting the budget, then the measured apply time within the slack; budgets from a blob or the default.
#include <catch2/catch.hpp>

#include <limits>

#include "core/error.h"
#include "core/representation_choice.h"

using namespace fplay;
using core::Representation;

namespace {
core::ChoiceCandidate cand(Representation r, const std::string& label, std::size_t bytes, double rel, double maxV,
                           double ms = -1) {
  core::ChoiceCandidate c;
  c.representation = r;
  c.label = label;
  c.storageBytes = bytes;
  c.relativeError = rel;
  c.maxVertexError = maxV;
  c.errorSource = "test";
  c.matvecMs = ms;
  return c;
}
core::ChoiceBudget budget(double rel, double maxV) {
  core::ChoiceBudget b;
  b.relativeError = rel;
  b.maxVertexError = maxV;
  b.source = "test";
  return b;
}
}  // namespace

TEST_CASE("representation_choice: the smallest candidate within the budget wins, whatever its speed", "[core]") {
  const std::vector<core::ChoiceCandidate> c = {
      cand(Representation::Dense, "dense", 1000, 0, 0, 1.0),
      cand(Representation::HssBanded, "hss-banded", 250, 1.9e-3, 0.02, 5.0),
      cand(Representation::VBlockFp16, "vblock-fp16", 150, 1.9e-3, 0.004, 0.7)};
  // both meet 2e-3 / 0.03: the smaller one
  const core::RepresentationChoice a = core::chooseRepresentation(c, budget(2e-3, 0.03), 1000);
  REQUIRE(a.chosen == 2);
  CHECK(a.choice().representation == Representation::VBlockFp16);
  CHECK_THAT(a.reason, Catch::Contains("vblock-fp16: the smallest of 3 meeting relative error <= 0.002"));
  CHECK_THAT(a.reason, Catch::Contains("15.0% of dense"));
  // a tighter vertex limit rules out the smaller one: HSS is the smallest left
  const core::RepresentationChoice b = core::chooseRepresentation(c, budget(2e-3, 0.003), 1000);
  CHECK(b.choice().representation == Representation::Dense);
  const core::RepresentationChoice d = core::chooseRepresentation(c, budget(0, 0.01), 1000);
  CHECK(d.choice().representation == Representation::VBlockFp16);
  const core::RepresentationChoice e = core::chooseRepresentation(c, budget(1e-3, 0), 1000);
  CHECK(e.choice().representation == Representation::Dense);  // only exact dense meets 1e-3
  // the lines mark the choice and say what the others miss, in the given unit
  const std::vector<std::string> lines = core::choiceLines(b, 1000, 10.0, "mm");
  REQUIRE(lines.size() == 3);
  CHECK_THAT(lines[0], Catch::StartsWith("* dense") && Catch::Contains("meets the budget"));
  CHECK_THAT(lines[2], Catch::StartsWith("  vblock-fp16") &&
                           Catch::Contains("misses it, max vertex error 0.04 mm > 0.03 mm"));
  CHECK_THAT(lines[1], Catch::Contains("max vertex error 0.2 mm > 0.03 mm"));
}

TEST_CASE("representation_choice: within the slack of the smallest the fastest measured one wins", "[core]") {
  std::vector<core::ChoiceCandidate> c = {cand(Representation::Dense, "dense", 1000, 0, 0, 1.0),
                                          cand(Representation::Hss, "hss", 200, 1e-3, 0.01, 0.4),
                                          cand(Representation::VBlockFp16, "vblock-fp16", 196, 1e-3, 0.01, 0.9)};
  const core::ChoiceBudget b = budget(2e-3, 0);
  core::RepresentationChoice r = core::chooseRepresentation(c, b, 1000);  // 200 <= 1.05 · 196
  CHECK(r.choice().representation == Representation::Hss);
  CHECK_THAT(r.reason, Catch::Contains("within 5% of the smallest") && Catch::Contains("the fastest (0.4 ms) of 2"));
  // no slack: storage alone
  CHECK(core::chooseRepresentation(c, b, 1000, 1.0, "mesh units", 0.0).choice().representation ==
        Representation::VBlockFp16);
  // beyond the slack the speed does not matter
  c[1].storageBytes = 230;
  CHECK(core::chooseRepresentation(c, b, 1000).choice().representation == Representation::VBlockFp16);
  // an untimed candidate ranks after a timed one of about the same size
  c[1].storageBytes = 200;
  c[1].matvecMs = -1;
  CHECK(core::chooseRepresentation(c, b, 1000).choice().representation == Representation::VBlockFp16);
}

TEST_CASE("representation_choice: excluded candidates are never chosen; bad values are refused", "[core]") {
  std::vector<core::ChoiceCandidate> c = {cand(Representation::Dense, "dense", 1000, 0, 0),
                                          cand(Representation::HssBanded, "hss-banded (blob a.hss)", 100, 0, 0)};
  c[1].excluded = "errors not recorded";
  c[1].relativeError = std::numeric_limits<double>::quiet_NaN();  // unknown: not validated, not used
  const core::RepresentationChoice r = core::chooseRepresentation(c, budget(2e-3, 0), 1000);
  CHECK(r.choice().representation == Representation::Dense);
  CHECK_THAT(core::choiceLines(r, 1000)[1], Catch::Contains("excluded: errors not recorded"));
  // nothing admissible (no dense among the candidates): no choice, and the reason says so
  const core::RepresentationChoice none = core::chooseRepresentation({c[1]}, budget(2e-3, 0), 1000);
  CHECK(none.chosen == -1);
  CHECK_THAT(none.reason, Catch::Contains("no candidate meets relative error <= 0.002"));
  c[1].excluded.clear();
  REQUIRE_THROWS_AS(core::chooseRepresentation(c, budget(2e-3, 0), 1000), InvalidInput);
  REQUIRE_THROWS_WITH(core::chooseRepresentation(c, budget(2e-3, 0), 1000),
                      Catch::Contains("candidate \"hss-banded (blob a.hss)\": relative error: expected a finite value >= 0, got NaN"));
  c[1].relativeError = 0;
  REQUIRE_THROWS_WITH(core::chooseRepresentation(c, budget(2e-3, 0), 1000, 1.0, "mesh units", -0.1),
                      Catch::Contains("slack: expected a finite value >= 0, got -0.1"));
}

TEST_CASE("representation_choice: the default budget, and one recorded in a blob", "[core]") {
  const core::ChoiceBudget known = core::defaultChoiceBudget(core::reportUnit("ICT-FaceKit"));  // cm
  CHECK(known.relativeError == 2e-3);
  CHECK(known.maxVertexError == Approx(0.01));  // 0.1 mm in cm
  CHECK_THAT(core::describeBudget(known, 10.0, "mm"), Catch::Equals("relative error <= 0.002, max vertex error <= 0.1 mm (default)"));
  const core::ChoiceBudget unknown = core::defaultChoiceBudget(core::reportUnit("someone's rig"));
  CHECK(unknown.relativeError == 2e-3);
  CHECK(unknown.maxVertexError == 0);  // no mm limit without a unit
  CHECK_THAT(unknown.source, Catch::Contains("no mm limit"));
  core::ErrorBudget rec;
  rec.maxVertexError = 0.005f;
  rec.metMaxVertexError = 0.004f;
  const core::ChoiceBudget fromBlob = core::recordedChoiceBudget(rec, "face.hss");
  CHECK(fromBlob.relativeError == 0);
  CHECK(fromBlob.maxVertexError == Approx(0.005));
  CHECK_THAT(fromBlob.source, Catch::Contains("face.hss"));
  REQUIRE_THROWS_WITH(core::recordedChoiceBudget(core::ErrorBudget(), "x.hss"),
                      Catch::Contains("x.hss: error budget: expected a relative or max vertex error limit > 0, got none"));
}
