// representation_set_test.cpp — app::RepresentationSet: blobs attach per name ("hss" and "hss-banded" side by
// side), lazy builds, origins and the HssMatrix the CUDA evaluator uploads.
#include <catch2/catch.hpp>
#include <cmath>

#include "app/faceplay/representation_set.h"
#include "app_test_rig.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("representation_set: an hss and an hss-banded blob stay attached side by side", "[app]") {
  core::Rig r = test::tinyRig();
  for (Eigen::Index j = 0; j < r.B.cols(); ++j)  // every vertex moves: non-empty bases to band
    for (Eigen::Index i = 0; i < r.B.rows(); ++i) r.B(i, j) = 0.1f * std::sin(1.0f + 0.7f * i + 1.9f * j);
  const auto rig = std::make_shared<const core::Rig>(std::move(r));
  const std::string dir = test::tmpDir("representation_set");
  const std::string plainPath = dir + "/plain.hss", bandedPath = dir + "/banded.hss";
  for (core::BandedMode m : {core::BandedMode::None, core::BandedMode::All}) {
    core::HssOptions o;
    o.tau = 0.0f;
    o.banded = m;
    o.levels = 2;
    core::saveHssBlob(m == core::BandedMode::None ? plainPath : bandedPath, core::buildHss(rig->B, o), o,
                      core::fingerprint(*rig));
  }
  app::RepresentationSet reps(rig);
  REQUIRE(reps.hssMatrix("hss") == nullptr);
  REQUIRE(reps.origin("hss") == "built on first use");
  reps.attachBlob(plainPath);
  reps.attachBlob(bandedPath);  // must not drop the first one
  REQUIRE(reps.blobPath() == bandedPath);
  REQUIRE(reps.origin("hss") == "blob " + plainPath);
  REQUIRE(reps.origin("hss-banded") == "blob " + bandedPath);
  const core::HssMatrix* Hp = reps.hssMatrix("hss");
  const core::HssMatrix* Hb = reps.hssMatrix("hss-banded");
  REQUIRE(Hp != nullptr);
  REQUIRE(Hb != nullptr);
  REQUIRE(Hp != Hb);
  REQUIRE_FALSE(Hp->nodes[1].uBanded);
  REQUIRE(Hb->nodes[1].uBanded);
  // both operators still evaluate B w exactly (τ = 0)
  const Eigen::VectorXf w = Eigen::VectorXf::LinSpaced(rig->B.cols(), 0.2f, 0.9f);
  const Eigen::VectorXf ref = rig->B * w;
  for (const char* name : {"hss", "hss-banded"}) {
    CAPTURE(name);
    Eigen::VectorXf d(rig->B.rows());
    reps.get(name).apply(w.data(), d.data());
    REQUIRE((d - ref).norm() <= 1e-5f * ref.norm());
  }
  REQUIRE(reps.hssMatrix("dense") == nullptr);
  REQUIRE(reps.origin("dense").empty());
}
