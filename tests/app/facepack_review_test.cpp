// facepack_review_test.cpp — the facepack review-summary and report commands end to end: the summary of a
// hand-computed results file (9 of 12 correct: p = 0.1460) as text, JSON and PNG; the report of the small demo rig
// with a τ sweep and five heatmap renders by faceplay (EGL), whose images are non-empty and differ from each other.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "app_test_util.h"
#include "core/demo_rig.h"
#include "core/file_io.h"
#include "core/review_results.h"
#include "core/rig_io.h"
#include "render/image.h"
#include "test_paths.h"

using namespace fplay;
using Catch::Detail::Approx;

namespace {

int facepack(const std::string& args, const std::string& log) {
  const std::string cmd = std::string("\"") + FPLAY_FACEPACK_EXE + "\" " + args + " > \"" + log + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Distinct RGB colours in an image (a blank or flat image has 1).
std::size_t colours(const render::Image& im) {
  std::set<std::uint32_t> s;
  for (std::size_t i = 0; i + 3 < im.pixels.size(); i += 4)
    s.insert(im.pixels[i] | im.pixels[i + 1] << 8 | im.pixels[i + 2] << 16);
  return s.size();
}

}  // namespace

TEST_CASE("facepack review-summary: a hand-computed example as text, JSON and PNG", "[app]") {
  const std::string dir = test::tmpDir("facepack_review_summary");
  core::ReviewHeader h;
  h.program = "test";
  h.rig = "demo-small";
  h.rigFingerprint = "1x1:0";
  h.a = "dense";
  h.aFingerprint = "rig:0/dense";
  h.b = "x.hss";
  h.bFingerprint = "xxh64:1";
  h.seed = 3;
  h.trials = 14;
  h.source = "random:1";
  auto w = core::ReviewResultsWriter::create(dir + "/ann.csv", h);
  // 12 answers that chose a side, 9 of them right (A is on the left in even trials), then 2 can't tell
  for (int t = 1; t <= 14; ++t) {
    core::ReviewRow r;
    r.trial = t;
    r.seed = 3;
    r.poseId = "random:1:" + std::to_string(t % 4);
    r.aFirst = t % 2 == 0;
    const bool right = t <= 9;
    r.answer = t > 12 ? core::ReviewAnswer::CantTell
                      : (right == r.aFirst ? core::ReviewAnswer::First : core::ReviewAnswer::Second);
    r.confidence = 2;
    r.responseSeconds = t;
    r.reviewer = "ann";
    r.maxVertexError = 0.01 * (t % 4);
    r.answeredAt = std::to_string(t);
    w.append(r);
  }
  REQUIRE(facepack("review-summary " + dir + "/ann.csv --json --png " + dir + "/chart.png", dir + "/j.txt") == 0);
  const nlohmann::json j = nlohmann::json::parse(test::slurp(dir + "/j.txt"));
  REQUIRE(j["overall"]["answers"] == 14);
  REQUIRE(j["overall"]["sided"] == 12);
  REQUIRE(j["overall"]["correct"] == 9);
  REQUIRE(j["overall"]["accuracy"].get<double>() == Approx(0.75));
  REQUIRE(j["overall"]["cant_tell_rate"].get<double>() == Approx(2.0 / 14));
  REQUIRE(j["overall"]["p_value"].get<double>() == Approx(0.1460).margin(5e-5));
  REQUIRE(j["reviewers"].size() == 1);
  REQUIRE(j["unit"] == "mm");  // demo-small is in cm
  REQUIRE(j["poses"].size() == 4);
  REQUIRE(j["verdict"].get<std::string>().find("not distinguishable from chance") != std::string::npos);
  const render::Image chart = render::loadPng(dir + "/chart.png");
  REQUIRE(chart.width >= 520);
  REQUIRE(colours(chart) > 3);

  REQUIRE(facepack("review-summary " + dir + "/ann.csv", dir + "/t.txt") == 0);
  const std::string text = test::slurp(dir + "/t.txt");
  REQUIRE(text.find("0.1460") != std::string::npos);
  REQUIRE(text.find("75.0%") != std::string::npos);
  REQUIRE(text.find("poses reviewers got right most often") != std::string::npos);

  core::writeFileAtomic(dir + "/bad.csv", std::string("trial,seed\n1,2\n"));
  REQUIRE(facepack("review-summary " + dir + "/bad.csv", dir + "/b.txt") == 1);
  REQUIRE(test::slurp(dir + "/b.txt").find("bad.csv: line 1") != std::string::npos);
}

TEST_CASE("facepack report: one page with the table, histogram, tau sweep and five distinct heatmaps", "[app]") {
  const std::string dir = test::tmpDir("facepack_report");
  core::DemoRigOptions d;
  d.resolution = 0;
  core::saveRig(core::makeDemoRig(d), dir + "/demo.glb");
  REQUIRE(facepack("compress " + dir + "/demo.glb -o " + dir + "/demo.hss --banded all -q", dir + "/c.txt") == 0);
  const std::string out = dir + "/report";
  REQUIRE(facepack("report " + dir + "/demo.glb " + dir + "/demo.hss -o " + out +
                       " --tau-sweep --taus 1e-2 1e-3 --size 128 --only dense vblock --runs 2 -q --faceplay " +
                       test::faceplayExe(),
                   dir + "/r.txt") == 0);
  // the report's own per-pose maxima (core::frameDifference) agree with the heatmap the player rendered
  REQUIRE(test::slurp(dir + "/r.txt").find("warning") == std::string::npos);
  const std::string page = test::slurp(out + "/index.html");
  REQUIRE(page.rfind("<!doctype html>", 0) == 0);
  REQUIRE(page.find("</html>") != std::string::npos);
  REQUIRE(page.find("<td>vblock</td>") != std::string::npos);
  REQUIRE(page.find("<tr class=\"this\"><td>hss-banded</td>") != std::string::npos);
  REQUIRE(page.find("max vtx err (mm)") != std::string::npos);  // demo rigs are in cm
  REQUIRE(page.find("<script") == std::string::npos);          // self-contained, static
  std::vector<std::string> images = {"histogram.png", "tau_sweep.png"};
  for (int i = 1; i <= 5; ++i) images.push_back("pose_" + std::to_string(i) + ".png");
  std::vector<render::Image> loaded;
  for (const auto& name : images) {
    CAPTURE(name);
    REQUIRE(page.find("src=\"" + name + "\"") != std::string::npos);
    loaded.push_back(render::loadPng(out + "/" + name));
    REQUIRE(loaded.back().width > 0);
    REQUIRE(colours(loaded.back()) > 4);  // not blank: ink, grid, bars or lines on white
  }
  REQUIRE(loaded[2].width == 128 + 150);  // render + legend
  REQUIRE(loaded[2].height == 128);
  for (std::size_t a = 0; a < loaded.size(); ++a)
    for (std::size_t b = a + 1; b < loaded.size(); ++b) {
      CAPTURE(images[a], images[b]);
      REQUIRE(loaded[a].pixels != loaded[b].pixels);
    }
  for (int i = 2; i <= 6; ++i)  // the five renders differ in their pixels, not only in their legends
    for (int k = i + 1; k <= 6; ++k)
      REQUIRE(render::compareImages(loaded[i], loaded[k]).fractionDiffering > 0.001);
  const nlohmann::json table = nlohmann::json::parse(test::slurp(out + "/table.json"));
  REQUIRE(table["representations"].size() == 3);
  REQUIRE(std::filesystem::exists(out + "/poses/pose_1.json"));
  REQUIRE(!std::filesystem::exists(out + "/poses/pose_1_raw.png"));

  // without faceplay: an error that says what to do; --no-renders lists the poses instead
  REQUIRE(facepack("report " + dir + "/demo.glb " + dir + "/demo.hss -o " + dir + "/r2 -q --only dense --runs 1 "
                   "--faceplay /nonexistent/faceplay",
                   dir + "/e.txt") == 1);
  REQUIRE(test::slurp(dir + "/e.txt").find("--faceplay") != std::string::npos);
  REQUIRE(facepack("report " + dir + "/demo.glb " + dir + "/demo.hss -o " + dir + "/r3 -q --only dense --runs 1 "
                   "--no-renders",
                   dir + "/n.txt") == 0);
  REQUIRE(test::slurp(dir + "/r3/index.html").find("Renders skipped") != std::string::npos);
}
