// mesh_unit_test.cpp — which rigs read out in millimetres (mesh_unit.h).
#include <catch2/catch.hpp>

#include "core/mesh_unit.h"

using namespace fplay;

TEST_CASE("mesh_unit: known centimetre rigs read out in mm, others in mesh units", "[core]") {
  for (const char* cm : {"ICT-FaceKit", "ICT-FaceKit-default", "demo", "demo-small", "synth-ICT-FaceKit-42000-600-1",
                         "synth-demo-small-2000"}) {
    CAPTURE(cm);
    const core::ReportUnit u = core::reportUnit(cm);
    REQUIRE(u.known());
    REQUIRE(u.name == "mm");
    REQUIRE(u.perMeshUnit == 10.0);
  }
  const core::ReportUnit other = core::reportUnit("tiny");
  REQUIRE_FALSE(other.known());
  REQUIRE(other.perMeshUnit == 1.0);
  REQUIRE(other.name == "mesh units");
  REQUIRE(core::reportUnit("ICTFaceKit").perMeshUnit == 1.0);  // a prefix of the name is not enough
}

TEST_CASE("mesh_unit: an explicit unit wins; a bad one is named with the choices", "[core]") {
  REQUIRE(core::reportUnit("tiny", "m").perMeshUnit == 1000.0);
  REQUIRE(core::reportUnit("tiny", "mm").perMeshUnit == 1.0);
  REQUIRE(core::reportUnit("ICT-FaceKit", "none").perMeshUnit == 1.0);
  REQUIRE_FALSE(core::reportUnit("ICT-FaceKit", "none").known());
  REQUIRE_THROWS_WITH(core::reportUnit("tiny", "inch"), "--mesh-unit: expected one of mm, cm, m, none, got \"inch\"");
}
