// headless_render_test.cpp — `faceplay --headless` end to end (EGL, no window): the demo rig at two poses matches
// the golden PNGs (tests/app/golden, made by this program: see docs/player.md to regenerate) within a tolerance,
// the default face (no arguments) at rest and at its clip's jaw-open time matches its goldens and shows its eyes,
// teeth, gums and tongue, a node-rotated face renders like the same face pre-transformed, --camera turns the view, a
// flat plane seen edge-on and a shape far outside the neutral's box show,
// the two poses differ, the demo clip is the default, --bench-frames prints every stage, and bad input exits
// nonzero with a message on stderr; --clip skel.glb turns a skinned rig's head and a clip driving nothing exits 1;
// Live Link's HeadYaw turns the default face's head towards +x.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>


#include "app_test_rig.h"
#include "app_test_util.h"
#include "gltf_corpus.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/rig_io.h"
#include "core/file_io.h"
#include "render/colormap.h"
#include "render/image.h"
#include "test_paths.h"

using namespace fplay;

namespace {
// Tolerance for "same image": llvmpipe vs another rasterizer may differ along silhouettes.
constexpr double kMaxMeanAbs = 2.5;
constexpr double kMaxFractionDiffering = 0.02;

/// Runs `faceplay <args> -o <dir>/<name>.png --size 256x256` and requires the image to match golden (a file in
/// tests/app/golden) within the tolerance above; returns the render.
render::Image renderMatchingGolden(const std::string& args, const std::string& dir, const std::string& name,
                                   const std::string& golden) {
  const std::string out = dir + "/" + name + ".png";
  const int rc = test::runFaceplay(args + " -o \"" + out + "\" --size 256x256", dir + "/" + name + ".log");
  INFO(test::slurp(dir + "/" + name + ".log"));
  REQUIRE(rc == 0);
  const render::Image img = render::loadPng(out);
  const render::ImageDiff d = render::compareImages(render::loadPng(test::goldenDir() + "/" + golden), img, 24);
  CAPTURE(name, d.meanAbs, d.fractionDiffering);
  REQUIRE(d.meanAbs <= kMaxMeanAbs);
  REQUIRE(d.fractionDiffering <= kMaxFractionDiffering);
  return img;
}
}  // namespace

TEST_CASE("headless_render: demo rig poses match the goldens and differ from each other", "[app]") {
  const std::string dir = test::tmpDir("headless_golden");
  std::vector<render::Image> renders;
  for (const std::string pose : {"neutral", "expression"})
    renders.push_back(renderMatchingGolden(
        "--demo-procedural --headless --pose \"" + test::goldenDir() + "/pose_" + pose + ".json\"", dir, pose,
        "demo_" + pose + "_256.png"));
  // the expression visibly changes the face: far more pixels change than the golden tolerance allows
  const render::ImageDiff between = render::compareImages(renders[0], renders[1], 8);
  CAPTURE(between.meanAbs, between.fractionDiffering);
  REQUIRE(between.fractionDiffering > 2 * kMaxFractionDiffering);
}

namespace {
/// Pixels of the default face's materials (assets/, scripts/make-assets.sh): the sclera is bright and neutral
/// (|r - b| small), the skin warm (r well above b), the gums and tongue deep red (r > 2 g).
struct MaterialPixels {
  int neutralBright = 0, gumRed = 0;
};
MaterialPixels materialPixels(const render::Image& img) {
  MaterialPixels m;
  for (size_t p = 0; p + 3 < img.pixels.size(); p += 4) {
    const int r = img.pixels[p], g = img.pixels[p + 1], b = img.pixels[p + 2];
    if (r > 110 && std::abs(r - b) < 14 && std::abs(r - g) < 14) ++m.neutralBright;
    if (r > 40 && r > 2 * g && r > 2 * b) ++m.gumRed;
  }
  return m;
}
}  // namespace

TEST_CASE("headless_render: no arguments render the default face; eyes, and an open mouth at the jaw-open time",
          "[app]") {
  // assets/src/default_clip.json: at 0 s the face rests with the eyes open; jawOpen holds 0.85 over 3.7 .. 4.1 s.
  const std::string dir = test::tmpDir("headless_default_face");
  std::vector<render::Image> renders;
  for (const auto& [name, time] : {std::pair<std::string, const char*>{"rest", "0"}, {"jawopen", "3.9"}})
    renders.push_back(renderMatchingGolden("--headless --time " + std::string(time), dir, name,
                                           "default_face_" + name + "_256.png"));
  const MaterialPixels rest = materialPixels(renders[0]), open = materialPixels(renders[1]);
  CAPTURE(rest.neutralBright, rest.gumRed, open.neutralBright, open.gumRed);
  REQUIRE(rest.neutralBright >= 25);              // the whites of both eyes
  REQUIRE(open.gumRed >= 40);                     // the mouth's inside: gums and tongue
  REQUIRE(open.gumRed >= 4 * (rest.gumRed + 5));  // ... which the closed mouth hides
  REQUIRE(open.neutralBright >= 25);              // the eyes stay open
  // and the teeth show: the clip draws the lips back from them while the jaw is open (assets/src/default_clip.json)
  REQUIRE(open.neutralBright >= rest.neutralBright + 20);
}

TEST_CASE("headless_render: no pose plays the rig's own clip, at its midpoint by default", "[app]") {
  const std::string dir = test::tmpDir("headless_clip");
  REQUIRE(test::runFaceplay("--headless --demo-small -o " + dir + "/mid.png --size 96x96", dir + "/a.log") == 0);
  REQUIRE(test::runFaceplay("--headless --demo-small --time 4.0 -o " + dir + "/t4.png --size 96x96", dir + "/b.log") == 0);
  REQUIRE(test::runFaceplay("--headless --demo-small --time 3 -o " + dir + "/t3.png --size 96x96", dir + "/c.log") == 0);
  const render::Image mid = render::loadPng(dir + "/mid.png");
  REQUIRE(render::compareImages(mid, render::loadPng(dir + "/t4.png")).meanAbs == 0.0);  // demo clip: 0..8 s
  REQUIRE(render::compareImages(mid, render::loadPng(dir + "/t3.png"), 8).fractionDiffering > 0.001);
}

TEST_CASE("headless_render: --bench-frames prints every stage and fps; --heatmap reports the error", "[app]") {
  const std::string dir = test::tmpDir("headless_bench");
  REQUIRE(test::runFaceplay("--headless --demo-small --bench-frames 5 --size 64x64", dir + "/bench.log") == 0);
  const std::string log = test::slurp(dir + "/bench.log");
  for (const char* stage : {"weights", "matvec", "lbs", "normals", "upload", "draw", "total", "fps:"})
    REQUIRE_THAT(log, Catch::Contains(stage));
  REQUIRE_THAT(log, Catch::Contains("5 frames"));
  REQUIRE(test::runFaceplay("--headless --demo-small --repr vblock-fp16 --heatmap -o " + dir + "/h.png --size 64x64",
                            dir + "/heat.log") == 0);
  REQUIRE_THAT(test::slurp(dir + "/heat.log"), Catch::Contains("heatmap: max |o - o_dense| = "));
}

TEST_CASE("headless_render: a --heatmap PNG carries the legend, in mm on a cm rig, over a fixed range", "[app]") {
  const std::string dir = test::tmpDir("headless_legend");
  const std::string common = "--headless --demo-small --repr vblock-fp16 --heatmap --size 256x256 -o ";
  REQUIRE(test::runFaceplay(common + dir + "/legend.png", dir + "/legend.log") == 0);
  REQUIRE(test::runFaceplay(common + dir + "/bare.png --no-legend", dir + "/bare.log") == 0);
  const std::string log = test::slurp(dir + "/legend.log");
  INFO(log);
  REQUIRE_THAT(log, Catch::Contains(" mm; colour scale 0..0.5 mm (fixed)"));  // demo rigs are cm (core/mesh_unit.h)
  const render::Image a = render::loadPng(dir + "/legend.png"), b = render::loadPng(dir + "/bare.png");
  REQUIRE(a.width == 256);
  // the two images differ only in the legend's box along the bottom edge
  int above = 0, inBox = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * 256 + x) * 4;
      const bool differs = a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] || a.pixels[i + 2] != b.pixels[i + 2];
      (y < 200 ? above : inBox) += differs;
    }
  REQUIRE(above == 0);
  REQUIRE(inBox > 500);
  // the colour bar runs through the colour map: its two ends are in the legend rows
  auto found = [&](float t) {
    const auto c = render::colormap(t);
    for (int y = 200; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        const std::uint8_t* p = &a.pixels[(static_cast<std::size_t>(y) * 256 + x) * 4];
        if (std::abs(p[0] - 255.0f * c[0]) <= 3 && std::abs(p[1] - 255.0f * c[1]) <= 3 && std::abs(p[2] - 255.0f * c[2]) <= 3)
          return true;
      }
    return false;
  };
  REQUIRE(found(0.0f));
  REQUIRE(found(1.0f));
  // auto range follows the frame's error instead
  REQUIRE(test::runFaceplay(common + dir + "/auto.png --heatmap-range auto", dir + "/auto.log") == 0);
  REQUIRE_THAT(test::slurp(dir + "/auto.log"), Catch::Contains("(auto range)"));
  REQUIRE(test::runFaceplay(common + dir + "/x.png --heatmap-range -1", dir + "/bad.log") == 2);
  REQUIRE_THAT(test::slurp(dir + "/bad.log"), Catch::Contains("--heatmap-range: expected auto or a number > 0"));
}

TEST_CASE("headless_render: bad input exits nonzero with the reason on stderr", "[app]") {
  const std::string dir = test::tmpDir("headless_errors");
  REQUIRE(test::runFaceplay("--headless --demo-small --pose /nonexistent/p.json -o " + dir + "/x.png", dir + "/1.log") == 1);
  REQUIRE_THAT(test::slurp(dir + "/1.log"), Catch::Contains("/nonexistent/p.json"));
  REQUIRE(test::runFaceplay("--headless --demo-small --repr nope -o " + dir + "/x.png", dir + "/2.log") == 1);
  REQUIRE_THAT(test::slurp(dir + "/2.log"), Catch::Contains("\"nope\""));
  REQUIRE(test::runFaceplay("--headless --size 0x5 -o " + dir + "/x.png", dir + "/3.log") == 2);
  REQUIRE(test::runFaceplay("/nonexistent/rig.glb --headless -o " + dir + "/x.png", dir + "/4.log") == 1);
  REQUIRE_THAT(test::slurp(dir + "/4.log"), Catch::Contains("/nonexistent/rig.glb"));
  REQUIRE_FALSE(std::filesystem::exists(dir + "/x.png"));

  // a blob made for another rig
  const core::Rig rig = test::tinyRig();
  core::saveRig(rig, dir + "/tiny.glb");
  core::Rig other = rig;
  other.B(0, 1) = 0.75f;
  core::saveHssBlob(dir + "/other.hss", core::buildHss(other.B), core::HssOptions(), core::fingerprint(other));
  REQUIRE(test::runFaceplay(dir + "/tiny.glb " + dir + "/other.hss --headless -o " + dir + "/y.png", dir + "/5.log") == 1);
  REQUIRE_THAT(test::slurp(dir + "/5.log"), Catch::Contains("made for another rig"));
  // the matching blob loads and renders with --repr hss
  core::saveHssBlob(dir + "/tiny.hss", core::buildHss(rig.B), core::HssOptions(), core::fingerprint(rig));
  const int rc = test::runFaceplay(dir + "/tiny.glb --headless --repr hss -o " + dir + "/z.png --size 32x32", dir + "/6.log");
  INFO(test::slurp(dir + "/6.log"));
  REQUIRE(rc == 0);
}

TEST_CASE("headless_render: --clip skel.glb plays its joint tracks; a clip that drives nothing exits 1", "[app]") {
  const std::string dir = test::tmpDir("headless_skeletal");
  core::Rig file = test::makeSkinnedTestRig();
  file.clips.clear();
  core::saveRig(file, dir + "/skel.glb");
  const std::string common = dir + "/skel.glb --headless --clip " + dir + "/skel.glb --size 64x64 -o ";
  REQUIRE(test::runFaceplay(common + dir + "/rest.png --time 0", dir + "/rest.log") == 0);
  const int rc = test::runFaceplay(common + dir + "/turned.png --time 0.5", dir + "/turned.log");
  INFO(test::slurp(dir + "/turned.log"));
  REQUIRE(rc == 0);
  // the head turned by 0.6 rad at 0.5 s: the image changes
  const render::ImageDiff d = render::compareImages(render::loadPng(dir + "/rest.png"), render::loadPng(dir + "/turned.png"), 8);
  REQUIRE(d.fractionDiffering > 0.01);
  // on a rig without a skeleton the same file drives nothing
  core::saveRig(test::tinyRig(), dir + "/tiny.glb");
  REQUIRE(test::runFaceplay(dir + "/tiny.glb --headless --clip " + dir + "/skel.glb -o " + dir + "/x.png",
                            dir + "/none.log") == 1);
  REQUIRE_THAT(test::slurp(dir + "/none.log"),
               Catch::Contains("faceplay: error: " + dir + "/skel.glb: no clip channel drives a control of rig \"tiny\"") &&
                   Catch::Contains("clip \"turn\", channels: head rotation, neck translation"));
  REQUIRE_FALSE(std::filesystem::exists(dir + "/x.png"));
}

namespace {
/// Mean column of the default face's sclera pixels (bright and neutral, materialPixels' test).
double scleraColumn(const render::Image& img) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::size_t p = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x));
      const int r = img.pixels[p], g = img.pixels[p + 1], b = img.pixels[p + 2];
      if (r > 110 && std::abs(r - b) < 14 && std::abs(r - g) < 14) {
        sum += x;
        ++n;
      }
    }
  return n > 0 ? sum / n : -1.0;
}
}  // namespace

TEST_CASE("headless_render: the default face turns its head with Live Link's HeadYaw, towards +x for yaw > 0",
          "[app]") {
  const std::string dir = test::tmpDir("headless_head_turn");
  // 0.4 rad of head yaw over a second, nothing else (the head joint of assets/ict-face.glb's head skin)
  core::writeFileAtomic(dir + "/turn.csv", "Timecode,BlendshapeCount,HeadYaw\n10:00:00:00.000,1,0.4\n"
                                           "10:00:00:30.000,1,0.4\n10:00:01:00.000,1,0.4\n");
  REQUIRE(test::runFaceplay("--headless --time 0 --size 256x256 -o " + dir + "/rest.png", dir + "/rest.log") == 0);
  const int rc = test::runFaceplay("--headless --clip " + dir + "/turn.csv --time 0.5 --size 256x256 -o " + dir +
                                       "/turned.png",
                                   dir + "/turned.log");
  INFO(test::slurp(dir + "/turned.log"));
  REQUIRE(rc == 0);
  const render::Image rest = render::loadPng(dir + "/rest.png"), turned = render::loadPng(dir + "/turned.png");
  const double a = scleraColumn(rest), b = scleraColumn(turned);
  CAPTURE(a, b);
  REQUIRE(a > 0.0);
  REQUIRE(b > 0.0);
  // the front view puts +x on the right: the eyes (8 cm in front of the neck pivot) move right by ~3 cm
  REQUIRE(b - a > 0.05 * rest.width);
  REQUIRE_THAT(test::slurp(dir + "/turned.log"), !Catch::Contains("drive no control"));
}

TEST_CASE("headless_render: a node-rotated face renders as the same face pre-transformed; --camera views", "[app]") {
  // issue 13: the rig is the mesh in world space — a node transform applied at import frames like geometry that
  // was moved beforehand. Here the test rig's mesh node turns it 0.7 rad about x (the writer keeps n, B in the
  // node's space and the rotation on the node); the other file holds the rotated geometry with no node transform.
  const std::string dir = test::tmpDir("headless_node_rotated");
  // Rig::n and B are world space; meshTransform is the node's matrix the writer stores (with n, B brought into
  // the node's space): node.glb holds the quad as made and the rotation on its node, moved.glb the rotated quad
  core::Rig moved = test::tinyRig();
  moved.clips.clear();
  const Eigen::Matrix4f G = test::rotationX(0.7f);
  const Eigen::Matrix3f R = G.topLeftCorner<3, 3>();
  for (int v = 0; v < moved.nVertices(); ++v) {
    moved.n.row(v) = (R * moved.n.row(v).transpose()).transpose();
    for (int j = 0; j < moved.nTargets(); ++j) moved.B.block<3, 1>(3 * v, j) = R * moved.B.block<3, 1>(3 * v, j);
  }
  core::saveRig(moved, dir + "/moved.glb");
  core::Rig rig = moved;
  rig.meshTransform = G;
  core::saveRig(rig, dir + "/node.glb");
  {  // the file does hold the quad unrotated, and the rotation on its node
    const std::vector<std::uint8_t> glb = core::readFileBytes(dir + "/node.glb");
    std::uint32_t length = 0;
    std::memcpy(&length, glb.data() + 12, 4);
    REQUIRE_THAT(std::string(glb.begin() + 20, glb.begin() + 20 + length), Catch::Contains("\"rotation\""));
  }
  const std::string pose = dir + "/pose.json";
  core::writeFileAtomic(pose, R"({"version": 1, "rig": "tiny", "controls": {"jawOpen": 1.0}})");
  std::vector<render::Image> renders;
  for (const char* name : {"node", "moved"}) {
    const std::string out = dir + "/" + name + ".png";
    REQUIRE(test::runFaceplay("\"" + dir + "/" + name + ".glb\" --headless --pose \"" + pose + "\" -o \"" + out +
                                  "\" --size 128x128",
                              dir + "/" + name + ".log") == 0);
    renders.push_back(render::loadPng(out));
  }
  const render::ImageDiff same = render::compareImages(renders[0], renders[1], 24);
  CAPTURE(same.meanAbs, same.fractionDiffering);
  REQUIRE(same.meanAbs <= 0.5);
  REQUIRE(same.fractionDiffering <= 0.002);
  // the view options turn the camera: a side view of the same pose differs; bad values exit 2 naming --camera
  const std::string side = dir + "/side.png";
  REQUIRE(test::runFaceplay("\"" + dir + "/node.glb\" --headless --pose \"" + pose + "\" --camera side -o \"" + side +
                                "\" --size 128x128",
                            dir + "/side.log") == 0);
  CHECK(render::compareImages(renders[0], render::loadPng(side), 24).fractionDiffering > 0.02);
  REQUIRE(test::runFaceplay("--headless --demo-small --camera 0,95,3 -o \"" + dir + "/bad.png\"", dir + "/bad.log") == 2);
  REQUIRE_THAT(test::slurp(dir + "/bad.log"), Catch::Contains("--camera") && Catch::Contains("elevation"));
}

TEST_CASE("headless_render: a flat plane the front would see edge-on, and a shape far outside the neutral, show",
          "[app]") {
  const std::string dir = test::tmpDir("headless_framing");
  // the test quad laid into the xz plane: the front view sees it edge-on (blank before the framing looked at the
  // range box); the default view now looks from above
  core::Rig flat = test::tinyRig();
  for (int v = 0; v < flat.nVertices(); ++v) {
    const float x = flat.n(v, 0), y = flat.n(v, 1);
    flat.n.row(v) << x, 0.0f, y;
  }
  flat.B.setZero();
  core::saveRig(flat, dir + "/flat.glb");
  // a target that moves the quad 20 units towards the camera: outside the neutral's box and its near plane
  core::Rig far = test::tinyRig();
  far.clips.clear();
  for (int v = 0; v < far.nVertices(); ++v) far.B(3 * v + 2, 3) = 20.0f;  // mouthSmile
  core::saveRig(far, dir + "/far.glb");
  core::writeFileAtomic(dir + "/smile.json", R"({"version": 1, "rig": "tiny", "controls": {"mouthSmile": 1.0}})");
  auto covered = [](const render::Image& img) {  // pixels that are not the background (the corner's colour)
    int n = 0;
    for (size_t p = 0; p + 3 < img.pixels.size(); p += 4)
      n += std::abs(img.pixels[p] - img.pixels[0]) + std::abs(img.pixels[p + 1] - img.pixels[1]) +
                   std::abs(img.pixels[p + 2] - img.pixels[2]) > 24 ? 1 : 0;
    return n;
  };
  REQUIRE(test::runFaceplay("\"" + dir + "/flat.glb\" --headless -o \"" + dir + "/flat.png\" --size 128x128",
                            dir + "/flat.log") == 0);
  CHECK(covered(render::loadPng(dir + "/flat.png")) > 500);
  REQUIRE(test::runFaceplay("\"" + dir + "/far.glb\" --headless --pose \"" + dir + "/smile.json\" -o \"" + dir +
                                "/far.png\" --size 128x128",
                            dir + "/far.log") == 0);
  CHECK(covered(render::loadPng(dir + "/far.png")) > 30);
}
