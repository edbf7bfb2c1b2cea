// representation_test.cpp — core/representation.h: the table is the one list of names (round trips, order),
// its traits, lookups by operator, and the unknown-name message facepack and faceplay print.
#include <catch2/catch.hpp>

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/representation.h"
#include "core/sparse_operators.h"

using namespace fplay;

TEST_CASE("representation: every name parses back to its entry, in table order", "[core]") {
  const std::vector<std::string> names = core::representationNames();
  REQUIRE(names == std::vector<std::string>{"dense", "csr", "vblock", "vblock-fp16", "pca", "local-pca", "active-dense",
                                             "hss", "hss-banded"});
  const std::vector<core::Representation> all = core::allRepresentations();
  REQUIRE(all.size() == core::kRepresentationCount);
  for (std::size_t i = 0; i < all.size(); ++i) {
    CAPTURE(names[i]);
    REQUIRE(core::parseRepresentation(names[i]) == all[i]);
    REQUIRE(core::representationName(all[i]) == names[i]);
    REQUIRE(core::traits(all[i]).id == all[i]);
    REQUIRE(std::string(core::traits(all[i]).description).size() > 10);
  }
  REQUIRE_FALSE(core::findRepresentation("HSS"));  // names are exact
  REQUIRE_FALSE(core::findRepresentation(""));
}

TEST_CASE("representation: traits say which are HSS, banded and run on CUDA", "[core]") {
  using R = core::Representation;
  for (const auto& t : core::kRepresentations) {
    CAPTURE(t.name);
    REQUIRE(t.isHss == (t.id == R::Hss || t.id == R::HssBanded));
    REQUIRE(t.banded == (t.id == R::HssBanded));
    REQUIRE_FALSE((t.banded && !t.isHss));
  }
  REQUIRE(core::cudaRepresentationNames() == "dense, hss, hss-banded");
  REQUIRE(core::hssRepresentation(false) == R::Hss);
  REQUIRE(core::hssRepresentation(true) == R::HssBanded);
}

TEST_CASE("representation: an operator's representation comes from its name; unknown names list the valid ones",
          "[core]") {
  const Eigen::MatrixXf B = Eigen::MatrixXf::Identity(6, 2);
  REQUIRE(core::representationOf(*core::makeDenseOperator(B)) == core::Representation::Dense);
  REQUIRE(core::representationOf(*core::makeVertexBlockFp16Operator(B, 0.0f)) == core::Representation::VBlockFp16);
  REQUIRE_THROWS_AS(core::parseRepresentation("nosuch"), InvalidInput);
  REQUIRE_THROWS_WITH(core::parseRepresentation("nosuch"),
                      "makeOperator: unknown operator \"nosuch\": expected one of dense, csr, vblock, vblock-fp16, pca, "
                      "local-pca, active-dense, hss, hss-banded");
}
