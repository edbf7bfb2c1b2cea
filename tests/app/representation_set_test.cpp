// representation_set_test.cpp — app::RepresentationSet: blobs attach per name ("hss" and "hss-banded" side by
// side), lazy builds, origins and the HssMatrix the CUDA evaluator uploads; app::BackgroundHssBuild + adopt().
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <thread>

#include "app/faceplay/app_context.h"
#include "app/faceplay/background_build.h"
#include "app/faceplay/representation_set.h"
#include "app_test_rig.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "test_paths.h"

using namespace fplay;

namespace {
/// The tiny grid rig with every vertex moving in every target, so HSS bases are non-empty (and can be banded).
std::shared_ptr<const core::Rig> movingRig() {
  core::Rig r = test::tinyRig();
  for (Eigen::Index j = 0; j < r.B.cols(); ++j)
    for (Eigen::Index i = 0; i < r.B.rows(); ++i) r.B(i, j) = 0.1f * std::sin(1.0f + 0.7f * i + 1.9f * j);
  return std::make_shared<const core::Rig>(std::move(r));
}
}  // namespace

TEST_CASE("representation_set: an hss and an hss-banded blob stay attached side by side", "[app]") {
  const auto rig = movingRig();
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
  using R = core::Representation;
  REQUIRE(reps.hssMatrix(R::Hss) == nullptr);
  REQUIRE(reps.origin(R::Hss) == "built on first use");
  reps.attachBlob(plainPath);
  reps.attachBlob(bandedPath);  // must not drop the first one
  REQUIRE(reps.blobPath() == bandedPath);
  REQUIRE(reps.origin(R::Hss) == "blob " + plainPath);
  REQUIRE(reps.origin(R::HssBanded) == "blob " + bandedPath);
  const core::HssMatrix* Hp = reps.hssMatrix(R::Hss);
  const core::HssMatrix* Hb = reps.hssMatrix(R::HssBanded);
  REQUIRE(Hp != nullptr);
  REQUIRE(Hb != nullptr);
  REQUIRE(Hp != Hb);
  REQUIRE_FALSE(Hp->nodes[1].uBanded);
  REQUIRE(Hb->nodes[1].uBanded);
  // both operators still evaluate B w exactly (τ = 0)
  const Eigen::VectorXf w = Eigen::VectorXf::LinSpaced(rig->B.cols(), 0.2f, 0.9f);
  const Eigen::VectorXf ref = rig->B * w;
  for (const R r : {R::Hss, R::HssBanded}) {
    CAPTURE(core::representationName(r));
    Eigen::VectorXf d(rig->B.rows());
    reps.get(r).apply(w.data(), d.data());
    REQUIRE((d - ref).norm() <= 1e-5f * ref.norm());
  }
  REQUIRE(reps.hssMatrix(R::Dense) == nullptr);
  REQUIRE(reps.origin(R::Dense).empty());
}

TEST_CASE("background_build: builds off the calling thread, reports progress, and adopt() installs it", "[app]") {
  const auto rig = movingRig();
  using R = core::Representation;
  app::RepresentationSet reps(rig);
  app::BackgroundHssBuild b(rig, R::HssBanded);
  REQUIRE(b.name() == std::string("hss-banded"));
  REQUIRE(b.rig() == rig.get());
  const auto t0 = std::chrono::steady_clock::now();
  while (!b.done()) {
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto [stage, f] = b.progress();
  REQUIRE(stage != "starting");  // the build reported at least once
  REQUIRE(f == Approx(1.0));
  REQUIRE(b.seconds() >= 0.0);
  const std::shared_ptr<core::HssMatrix> H = b.result();
  REQUIRE(H);
  REQUIRE_FALSE(reps.built(R::HssBanded));
  reps.adopt(R::HssBanded, H);
  REQUIRE(reps.built(R::HssBanded));
  REQUIRE(reps.hssMatrix(R::HssBanded) == H.get());
  REQUIRE(reps.origin(R::HssBanded) == "built in-process (default options)");
  // a dense-basis matrix cannot be installed as hss-banded, and only HSS names are accepted
  const auto plain = std::make_shared<core::HssMatrix>(
      core::buildHss(rig->B, app::RepresentationSet::defaultHssOptions(R::Hss)));
  REQUIRE_THROWS_WITH(reps.adopt(R::HssBanded, plain), Catch::Contains("hss-banded"));
  REQUIRE(reps.hssMatrix(R::HssBanded) == H.get());  // unchanged after the refused adopt
  REQUIRE_THROWS_WITH(app::BackgroundHssBuild(rig, R::Pca), Catch::Contains("\"pca\""));
  REQUIRE_THROWS_WITH(reps.adopt(R::Csr, H), Catch::Contains("\"csr\""));
}

TEST_CASE("background_build: choosing an unbuilt HSS representation keeps the current one until the build is done",
          "[app]") {
  using R = core::Representation;
  app::AppContext c;
  c.session.openRig(core::Rig(*movingRig()), "moving");
  c.evaluatorChanged = false;
  REQUIRE(app::actionChooseRepresentation(c, R::Hss));
  REQUIRE(c.session.build());
  REQUIRE(c.session.representation() == R::Dense);  // still drawing the old one
  REQUIRE(app::actionChooseRepresentation(c, R::Hss));  // choosing it again does not start a second build
  const auto t0 = std::chrono::steady_clock::now();
  bool switched = false;
  while (!switched) {
    REQUIRE(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60));
    switched = app::pollBackgroundBuild(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE_FALSE(c.session.build());
  REQUIRE(c.session.representation() == R::Hss);
  REQUIRE(c.evaluatorChanged);
  REQUIRE_THAT(c.ui.status, Catch::Contains("built in"));
  REQUIRE(app::actionChooseRepresentation(c, R::Csr));  // non-HSS names switch at once
  REQUIRE(c.session.representation() == R::Csr);
  REQUIRE_FALSE(c.session.build());
  // a build for a rig that was replaced meanwhile is dropped
  REQUIRE(app::actionChooseRepresentation(c, R::HssBanded));
  c.session.openRig(core::Rig(*movingRig()), "moving again");
  REQUIRE_FALSE(app::pollBackgroundBuild(c));
  REQUIRE_FALSE(c.session.build());
  REQUIRE(c.session.representation() == R::Dense);
  REQUIRE_FALSE(c.session.representations().built(R::HssBanded));
  c.session.stopBuilds();  // the dropped build's thread has ended after this
  REQUIRE(c.session.stopBuilds() == 0);
}
