// representation_set_test.cpp — app::RepresentationSet: blobs attach per name ("hss" and "hss-banded" side by
// side), lazy builds, origins and the HssMatrix the CUDA evaluator uploads; app::BackgroundHssBuild + adopt();
// --repr auto (chooseAutomatically) on a rig where the tuned baseline wins and one where HSS wins.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <thread>

#include "app/faceplay/app_context.h"
#include "app/faceplay/background_build.h"
#include "app/faceplay/representation_set.h"
#include "app_test_rig.h"
#include "matrix_rig.h"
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

namespace {
/// V vertices x T targets: `sparse` — target j moves 8 vertices of its own with irregular values (what vertex blocks
/// with a drop threshold store best); else every vertex moves in every target, B of rank 2 (what HSS stores best).
std::shared_ptr<const core::Rig> choiceRig(bool sparse) {
  const int V = 1024, T = 32;
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(3 * V, T);
  for (int j = 0; j < T; ++j)
    for (int i = 0; i < 3 * V; ++i)
      if (!sparse)
        B(i, j) = std::sin(1.0f + 0.01f * static_cast<float>(i) + 0.3f * static_cast<float>(j));
      else if (i / 3 >= 32 * j && i / 3 < 32 * j + 8)
        B(i, j) = std::sin(12.9898f * static_cast<float>(i) + 78.233f * static_cast<float>(j));
  return std::make_shared<const core::Rig>(test::matrixRig(B, sparse ? "sparse" : "rank2"));
}
std::shared_ptr<const core::HssMatrix> bandedHss(const core::Rig& rig) {
  core::HssOptions o;
  o.banded = core::BandedMode::All;
  return std::make_shared<const core::HssMatrix>(core::buildHss(rig.B, o));
}
}  // namespace

TEST_CASE("representation_set: --repr auto picks the tuned vertex blocks where they are smaller at the budget", "[app]") {
  const auto rig = choiceRig(true);
  app::RepresentationSet reps(rig);
  const auto H = bandedHss(*rig);  // its blocks are too small to band: it may come out as plain hss
  reps.adopt(core::hssRepresentation(H->anyBanded()), H);
  const core::RepresentationChoice& c = reps.chooseAutomatically();
  CAPTURE(c.reason);
  CHECK(c.budget.relativeError == 2e-3);  // the default: the rig's unit is unknown, so no mm limit
  CHECK(c.budget.maxVertexError == 0);
  REQUIRE(c.candidates.size() == 4);  // dense, the HSS (built), vblock-fp16, vblock
  CHECK(c.choice().representation == core::Representation::VBlockFp16);
  CHECK(c.choice().relativeError <= 2e-3);
  CHECK(c.choice().matvecMs >= 0);  // timed
  for (const core::ChoiceCandidate& k : c.candidates)
    if (k.excluded.empty() && c.budget.admits(k.relativeError, k.maxVertexError))
      CHECK(k.storageBytes >= c.choice().storageBytes);
  // the tuned operator is installed as vblock-fp16 and says where it came from
  CHECK(reps.built(core::Representation::VBlockFp16));
  CHECK(reps.get(core::Representation::VBlockFp16).storageBytes() == c.choice().storageBytes);
  CHECK_THAT(reps.origin(core::Representation::VBlockFp16), Catch::Contains("--repr auto: vblock-fp16 (drop threshold"));
  REQUIRE(reps.autoChoice() == &c);
  CHECK_THAT(c.reason, Catch::StartsWith("vblock-fp16 (drop threshold"));
}

TEST_CASE("representation_set: --repr auto picks HSS where it is smaller, with the blob's recorded budget", "[app]") {
  const auto rig = choiceRig(false);
  const auto H = bandedHss(*rig);
  {
    app::RepresentationSet reps(rig);
    reps.adopt(core::Representation::HssBanded, H);
    const core::RepresentationChoice& c = reps.chooseAutomatically();
    CAPTURE(c.reason);
    CHECK(c.choice().representation == core::Representation::HssBanded);
    CHECK(c.choice().errorSource == "measured");
    CHECK_FALSE(reps.built(core::Representation::VBlockFp16));  // the losing baselines are not kept
    // on a CUDA device only its representations compete (no vertex blocks: no CUDA path)
    app::AutoChoiceOptions cuda;
    cuda.cudaDevice = true;
    const core::RepresentationChoice& g = reps.chooseAutomatically(cuda);
    CHECK(g.candidates.size() == 2);
    CHECK(g.choice().representation == core::Representation::HssBanded);
    CHECK_THAT(g.reason, Catch::Contains("device CUDA: only dense, hss, hss-banded"));
  }
  // a blob with a budget: its limits are the budget and its recorded errors are used, not re-measured
  const std::string dir = test::tmpDir("representation_set_auto");
  core::HssOptions o;
  o.banded = core::BandedMode::All;
  core::ErrorBudget rec;
  rec.relativeError = 1e-4f;
  rec.metRelativeError = 5e-5f;
  rec.metMaxVertexError = 1e-4f;
  core::saveHssBlob(dir + "/b.hss", *H, o, core::fingerprint(*rig), &rec);
  app::RepresentationSet reps(rig);
  reps.attachBlob(dir + "/b.hss");
  const core::RepresentationChoice& c = reps.chooseAutomatically();
  CAPTURE(c.reason);
  CHECK(c.budget.relativeError == Approx(1e-4));
  CHECK_THAT(c.budget.source, Catch::Contains("b.hss"));
  CHECK(c.choice().representation == core::Representation::HssBanded);
  CHECK(c.choice().errorSource == "recorded by facepack compress");
  CHECK(c.choice().relativeError == Approx(5e-5));
  // an unaffordable error measurement excludes a blob without a record instead of stalling the start
  core::saveHssBlob(dir + "/n.hss", *H, o, core::fingerprint(*rig));
  app::RepresentationSet plain(rig);
  plain.attachBlob(dir + "/n.hss");
  app::AutoChoiceOptions noTime;
  noTime.errorSeconds = 0;
  const core::RepresentationChoice& n = plain.chooseAutomatically(noTime);
  REQUIRE(n.candidates.size() == 4);
  CHECK_THAT(n.candidates[1].excluded, Catch::Contains("errors not recorded"));
  CHECK(n.choice().representation != core::Representation::HssBanded);
}
