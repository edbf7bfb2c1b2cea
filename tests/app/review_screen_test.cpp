// review_screen_test.cpp — app/faceplay/review_screen.h on render::NullRenderer: the answer form (an answer and a
// confidence before submit; the row on disk when submit returns, with the response time from the trial's first
// frame), keys, camera drags shared by both views, the flip clock, the final and stopped screens, --resume alone,
// and blindness: two sessions whose first trial puts A on opposite sides show the same texts and draw the same
// calls with the two sides' meshes swapped.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include "app/faceplay/review_screen.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/review_plan.h"
#include "render/null_renderer.h"
#include "review_test_fixture.h"

using namespace fplay;
using app::ReviewKey;
using app::ReviewSide;

namespace {

const app::FrameSize kSize{1280, 800, 1280, 800};

using test::reviewOptions;

std::unique_ptr<app::ReviewScreen> screen(const app::ReviewOptions& o, std::ostream* log = nullptr) {
  return std::make_unique<app::ReviewScreen>(std::make_unique<app::ReviewSession>(test::reviewFixture().rig, o), "cpu",
                                             log);
}

const render::NullMesh& nullMesh(const render::MeshBuffers* m) {
  REQUIRE(m);
  return dynamic_cast<const render::NullMesh&>(*m);
}

}  // namespace

TEST_CASE("review_screen: an answer and a confidence, then submit writes the row with the response time", "[app]") {
  const std::string dir = test::tmpDir("review_screen_form");
  std::ostringstream log;
  auto sp = screen(reviewOptions(dir + "/r.csv", 3, 3), &log);
  app::ReviewScreen& s = *sp;
  render::NullRenderer r;
  REQUIRE(s.phase() == app::ReviewPhase::Trial);
  REQUIRE(s.progressText() == "Trial 1 of 3");
  REQUIRE(s.resultsPath() == dir + "/r.csv");  // absolute, as the final screen shows it
  REQUIRE_FALSE(s.submit(1.0));                // not drawn yet: no response time to measure
  REQUIRE(s.message().find("not on screen") != std::string::npos);

  s.frame(r, kSize, 10.0);  // the trial's first frame: its clock starts
  REQUIRE(r.draws().size() == 2);
  REQUIRE_FALSE(s.canSubmit());
  REQUIRE_FALSE(s.submit(11.0));
  REQUIRE(s.message() == "Choose an answer and a confidence first.");
  REQUIRE(s.key(ReviewKey::Right, 11.0));
  REQUIRE(s.form().answer == core::ReviewAnswer::Second);
  REQUIRE_FALSE(s.submit(11.0));
  REQUIRE(s.message() == "Choose a confidence first.");
  REQUIRE(s.key(ReviewKey::Confidence3, 11.0));
  REQUIRE(s.key(ReviewKey::Left, 11.0));  // changing one's mind before submitting
  s.setComment("nose\nbridge");
  REQUIRE(s.canSubmit());
  s.frame(r, kSize, 11.5);  // later frames do not restart the clock
  REQUIRE(s.key(ReviewKey::Submit, 12.5));
  REQUIRE(s.message().empty());
  REQUIRE(s.nAnswered() == 1);
  // on disk as given
  const core::ReviewResults res = core::loadReviewResults(dir + "/r.csv");
  REQUIRE(res.rows.size() == 1);
  const core::ReviewRow& row = res.rows[0];
  REQUIRE(row.trial == 1);
  REQUIRE(row.answer == core::ReviewAnswer::First);
  REQUIRE(row.confidence == 3);
  REQUIRE(row.responseSeconds == Approx(2.5));
  REQUIRE(row.comment == "nose bridge");
  REQUIRE(row.reviewer == "ann");
  REQUIRE(row.aFirst == core::planReviewTrials(3, 3, 3)[0].aFirst);
  REQUIRE(log.str() == "faceplay: review: trial 1 answered (1 of 3 in " + dir + "/r.csv)\n");
  // the form is cleared for the next trial, whose clock starts at its own first frame
  REQUIRE_FALSE(s.form().answer);
  REQUIRE(s.form().confidence == 0);
  REQUIRE(s.form().comment.empty());
  REQUIRE(s.progressText() == "Trial 2 of 3");
  REQUIRE_FALSE(s.submit(13.0));
  s.frame(r, kSize, 20.0);
  s.choose(core::ReviewAnswer::CantTell);
  s.setConfidence(1);
  REQUIRE_THROWS_AS(s.setConfidence(4), InvalidInput);
  REQUIRE(s.submit(20.25));
  REQUIRE(core::loadReviewResults(dir + "/r.csv").rows.back().responseSeconds == Approx(0.25));

  // the last answer: the final screen, which draws no views and takes no answers
  s.frame(r, kSize, 30.0);
  s.choose(core::ReviewAnswer::Second);
  s.setConfidence(2);
  REQUIRE(s.submit(31.0));
  REQUIRE(s.phase() == app::ReviewPhase::Finished);
  REQUIRE(s.progressText().empty());
  r.forget();
  s.frame(r, kSize, 32.0);
  REQUIRE(r.clears() == 1);
  REQUIRE(r.draws().empty());
  REQUIRE_FALSE(s.key(ReviewKey::Left, 32.0));
  REQUIRE_FALSE(s.submit(32.0));
  REQUIRE_FALSE(s.quit);
  REQUIRE(s.key(ReviewKey::Quit, 32.0));
  REQUIRE(s.quit);
  REQUIRE(core::loadReviewResults(dir + "/r.csv").rows.size() == 3);
}

TEST_CASE("review_screen: drags and the wheel move the one camera of both views; F frames it again", "[app]") {
  const std::string dir = test::tmpDir("review_screen_camera");
  auto sp = screen(reviewOptions(dir + "/r.csv", 5, 2));
  app::ReviewScreen& s = *sp;
  render::NullRenderer r;
  s.frame(r, kSize, 0.0);
  const render::OrbitCamera framed = s.view().camera;
  s.press(app::ReviewButton::Left, false, 300, 300, /*overUi*/ true);  // on the answer panel: not a drag
  s.move(360, 320);
  s.release(app::ReviewButton::Left);
  REQUIRE(s.view().camera.yaw == framed.yaw);
  s.press(app::ReviewButton::Left, false, 300, 300, false);
  s.move(360, 320);
  s.release(app::ReviewButton::Left);
  s.move(500, 500);  // released: no longer orbiting
  const float yaw = s.view().camera.yaw;
  REQUIRE(yaw != framed.yaw);
  REQUIRE(s.view().camera.pitch != framed.pitch);
  s.scroll(2, false);
  REQUIRE(s.view().camera.distance < framed.distance);
  const float d = s.view().camera.distance;
  s.scroll(2, true);  // over the panel
  REQUIRE(s.view().camera.distance == d);
  r.forget();
  s.frame(r, kSize, 0.1);
  REQUIRE(r.draws().size() == 2);
  for (const auto& call : r.draws()) {
    REQUIRE(call.camera.yaw == yaw);
    REQUIRE(call.camera.distance == d);
  }
  REQUIRE(s.key(ReviewKey::Frame, 0.2));
  s.frame(r, kSize, 0.3);
  REQUIRE(s.view().camera.yaw == framed.yaw);
  REQUIRE(s.view().camera.distance == framed.distance);
}

TEST_CASE("review_screen: flip alternates the sides every kReviewFlipSeconds from the trial's first frame", "[app]") {
  const std::string dir = test::tmpDir("review_screen_flip");
  auto sp = screen(reviewOptions(dir + "/r.csv", 8, 2, core::ReviewMode::Flip));
  app::ReviewScreen& s = *sp;
  render::NullRenderer r;
  REQUIRE(std::string(s.answerLabel(core::ReviewAnswer::First)) == "First is the original");
  REQUIRE(std::string(s.answerLabel(core::ReviewAnswer::Second)) == "Second is the original");
  REQUIRE(s.flipShown(100.0) == ReviewSide::First);  // before the first frame
  const double t0 = 100.0, T = app::kReviewFlipSeconds;
  const std::pair<double, ReviewSide> timeline[] = {{0.0, ReviewSide::First},      {0.5 * T, ReviewSide::First},
                                                    {1.25 * T, ReviewSide::Second}, {1.9 * T, ReviewSide::Second},
                                                    {2.1 * T, ReviewSide::First},   {3.5 * T, ReviewSide::Second}};
  for (const auto& [dt, side] : timeline) {
    CAPTURE(dt);
    r.forget();
    s.frame(r, kSize, t0 + dt);
    REQUIRE(s.flipShown(t0 + dt) == side);
    REQUIRE(r.draws().size() == 1);
    REQUIRE(r.draws()[0].mesh == s.view().mesh(s.session(), side));
    // the side not shown is evaluated all the same: both meshes were written this frame
    REQUIRE(nullMesh(s.view().mesh(s.session(), ReviewSide::First)).mapCount() ==
            nullMesh(s.view().mesh(s.session(), ReviewSide::Second)).mapCount());
  }
  // a new trial starts with First again
  s.choose(core::ReviewAnswer::First);
  s.setConfidence(1);
  REQUIRE(s.submit(t0 + 3.6 * T));
  s.frame(r, kSize, 200.0);
  REQUIRE(s.flipShown(200.0 + 0.5 * T) == ReviewSide::First);
  // side-by-side has no flip clock
  auto sb = screen(reviewOptions(dir + "/s.csv", 8, 2));
  REQUIRE_FALSE(sb->flipShown(5.0));
}

TEST_CASE("review_screen: A on the left or on the right, the screen shows the same texts and draw calls", "[app]") {
  const std::string dir = test::tmpDir("review_screen_blind");
  // one pose, so both sessions' first trial shows the same stimulus and only the sides differ
  core::writeFileAtomic(dir + "/poses.json", R"({"version": 1, "poses": [
      {"name": "smile", "controls": {"mouthSmile_L": 1.0, "jawOpen": 0.4}}]})");
  const int N = 4;
  std::uint64_t seeds[2] = {0, 0};
  bool found[2] = {false, false};
  for (std::uint64_t seed = 1; seed < 100 && !(found[0] && found[1]); ++seed) {
    const bool aFirst = core::planReviewTrials(1, N, seed)[0].aFirst;
    if (!found[aFirst ? 0 : 1]) seeds[aFirst ? 0 : 1] = seed, found[aFirst ? 0 : 1] = true;
  }
  REQUIRE((found[0] && found[1]));
  std::unique_ptr<app::ReviewScreen> s[2];
  render::NullRenderer r[2];
  for (int i = 0; i < 2; ++i) {
    app::ReviewOptions o = reviewOptions(dir + "/r" + std::to_string(i) + ".csv", seeds[i], N);
    o.source = dir + "/poses.json";
    s[i] = screen(o);
    s[i]->view().camera.orbit(30, -12);  // the same orbit before the first frame (framing happens at it)
    s[i]->frame(r[i], kSize, 1.0);
    s[i]->press(app::ReviewButton::Left, false, 600, 400, false);
    s[i]->move(650, 380);
    s[i]->release(app::ReviewButton::Left);
    s[i]->frame(r[i], kSize, 2.0);
  }
  REQUIRE(s[0]->session().representation(ReviewSide::First) == "dense");        // A left
  REQUIRE(s[1]->session().representation(ReviewSide::First) == "hss-banded");   // B left
  // what the overlay reads
  REQUIRE(s[0]->progressText() == s[1]->progressText());
  for (core::ReviewAnswer a : {core::ReviewAnswer::First, core::ReviewAnswer::Second, core::ReviewAnswer::CantTell})
    REQUIRE(std::string(s[0]->answerLabel(a)) == s[1]->answerLabel(a));
  REQUIRE(s[0]->message() == s[1]->message());
  REQUIRE(s[0]->nTrials() == s[1]->nTrials());
  // what was drawn: the same calls, the meshes swapped
  REQUIRE(r[0].draws().size() == r[1].draws().size());
  REQUIRE(r[0].clears() == r[1].clears());
  REQUIRE(r[0].lastClearColor() == r[1].lastClearColor());
  for (std::size_t k = 0; k < r[0].draws().size(); ++k) {
    CAPTURE(k);
    const auto &a = r[0].draws()[k], &b = r[1].draws()[k];
    REQUIRE((a.viewport.x == b.viewport.x && a.viewport.y == b.viewport.y && a.viewport.width == b.viewport.width &&
             a.viewport.height == b.viewport.height));
    REQUIRE(a.camera.view() == b.camera.view());
    REQUIRE(a.camera.projection(1.0f) == b.camera.projection(1.0f));
    REQUIRE(a.options.wireframe == b.options.wireframe);
    REQUIRE(a.options.scalars.has_value() == b.options.scalars.has_value());
    REQUIRE(a.options.baseColor == b.options.baseColor);
  }
  for (ReviewSide side : {ReviewSide::First, ReviewSide::Second}) {
    const ReviewSide other = side == ReviewSide::First ? ReviewSide::Second : ReviewSide::First;
    REQUIRE(nullMesh(s[0]->view().mesh(s[0]->session(), side)).positions() ==
            nullMesh(s[1]->view().mesh(s[1]->session(), other)).positions());
  }
  REQUIRE(s[0]->view().device() == s[1]->view().device());
}

TEST_CASE("review_screen: a failing evaluation stops the review without naming a side; nothing is lost", "[app]") {
  const std::string dir = test::tmpDir("review_screen_stop");
  auto sp = screen(reviewOptions(dir + "/r.csv", 2, 3));
  app::ReviewScreen& s = *sp;
  render::NullRenderer r;
  s.frame(r, kSize, 0.0);
  s.choose(core::ReviewAnswer::First);
  s.setConfidence(2);
  REQUIRE(s.submit(1.0));
  // the second side's buffers fail to map from now on (a lost GL context, say)
  const_cast<render::NullMesh&>(nullMesh(s.view().mesh(s.session(), ReviewSide::Second))).failMaps = true;
  r.forget();
  s.frame(r, kSize, 2.0);
  REQUIRE(s.phase() == app::ReviewPhase::Stopped);
  REQUIRE(s.failure().find("mapHost") != std::string::npos);
  REQUIRE(r.draws().empty());  // neither view drawn: the first side is not shown alone
  REQUIRE_FALSE(s.key(ReviewKey::Left, 3.0));
  REQUIRE_FALSE(s.submit(3.0));
  REQUIRE(core::loadReviewResults(dir + "/r.csv").rows.size() == 1);
  REQUIRE(s.nAnswered() == 1);
}

TEST_CASE("review_screen: --resume alone takes the rig, A and B from the file; --device cuda needs both on CUDA",
          "[app]") {
  const std::string dir = test::tmpDir("review_screen_open");
  const test::ReviewFixture& f = test::reviewFixture();
  std::ostringstream err;
  app::AppOptions o;
  o.device = "cpu";
  app::ReviewArgs a;
  a.rigPath = f.glb;
  a.a = "dense";
  a.b = f.coarse;
  a.out = dir + "/r.csv";
  a.trials = 3;
  a.seed = 6;
  o.review = a;
  {
    auto s = app::openReviewScreen(o, nullptr, err);
    render::NullRenderer r;
    s->frame(r, kSize, 0.0);
    s->choose(core::ReviewAnswer::CantTell);
    s->setConfidence(1);
    REQUIRE(s->submit(0.5));
  }
  app::ReviewArgs resume;
  resume.resume = dir + "/r.csv";
  o.review = resume;
  auto s = app::openReviewScreen(o, nullptr, err);
  REQUIRE(s->nAnswered() == 1);
  REQUIRE(s->nTrials() == 3);
  REQUIRE(s->progressText() == "Trial 2 of 3");
  REQUIRE(s->session().header().a == "dense");
  REQUIRE(s->session().header().b == f.coarse);
  REQUIRE(s->session().header().rigPath == f.glb);
  // a session started elsewhere with relative paths: resumed from here, they are found beside the results file
  {
    namespace fs = std::filesystem;
    fs::create_directories(dir + "/there");
    fs::copy_file(f.glb, dir + "/there/face.glb");
    fs::copy_file(f.coarse, dir + "/there/face.hss");
    const fs::path here = fs::current_path();
    fs::current_path(dir + "/there");
    app::ReviewArgs rel;
    rel.rigPath = "face.glb";
    rel.a = "dense";
    rel.b = "face.hss";
    rel.out = "rel.csv";
    rel.trials = 2;
    o.review = rel;
    std::unique_ptr<app::ReviewScreen> started;
    try {
      started = app::openReviewScreen(o, nullptr, err);
    } catch (...) {
      fs::current_path(here);
      throw;
    }
    fs::current_path(here);
    REQUIRE(started->session().header().rigPath == "face.glb");
    started.reset();
    app::ReviewArgs back;
    back.resume = dir + "/there/rel.csv";
    o.review = back;
    auto resumed = app::openReviewScreen(o, nullptr, err);
    REQUIRE(resumed->nTrials() == 2);
    REQUIRE(resumed->session().header().b == "face.hss");  // the file's header is kept as it was
  }
  // a missing results file names itself
  resume.resume = dir + "/missing.csv";
  o.review = resume;
  REQUIRE_THROWS_WITH(app::openReviewScreen(o, nullptr, err), Catch::Contains("missing.csv"));
#ifdef FPLAY_HAVE_CUDA
  a.out = dir + "/c.csv";
  a.b = "vblock";
  o.review = a;
  o.device = "cuda";
  REQUIRE_THROWS_WITH(app::openReviewScreen(o, nullptr, err), Catch::Contains("both views of a review run on one device"));
#endif
}
