// app_options.cpp — CLI11 definitions for faceplay.
#include "app/faceplay/app_options.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>

#include "app/faceplay/evaluator_device.h"
#include "app/faceplay/view_framing.h"
#include "core/review_results.h"
#include "core/text.h"

namespace fplay::app {

std::string defaultRigPath() { return std::string(FPLAY_ASSETS_DIR) + "/ict-face.glb"; }

ParsedArgs parseAppOptions(int argc, char** argv) {
  ParsedArgs r;
  AppOptions& o = r.options;
  CLI::App cli{"faceplay — real-time player for compressed (HSS) blendshape rigs. No rig: the default face "
               "(ICT-FaceKit, assets/)."};
  std::string size;
  double time = 0.0;
  bool demoSmall = false, demoProcedural = false;
  cli.add_option("rig", o.rigPath, "rig: .glb / .gltf file or a folder of OBJ targets (default: the ICT face in assets/)");
  cli.add_option("hss", o.hssPath, ".hss blob made by `facepack compress` (default: <rig stem>.hss beside the rig)");
  cli.add_flag("--headless", o.headless, "render without a window through EGL and write a PNG");
  auto* pose = cli.add_option("--pose", o.posePath, "pose JSON to render (headless)");
  auto* clip = cli.add_option("--clip", o.clipPath, "clip to sample (Live Link Face .csv or .glb/.gltf)");
  pose->excludes(clip);
  auto* timeOpt = cli.add_option("--time", time, "clip time in seconds (default: the clip's midpoint)");
  cli.add_option("-o,--output", o.outPath, "output PNG (headless)");
  auto* sizeOpt = cli.add_option("--size", size, "image / window size WxH (default 512x512 headless, 1280x800 window)");
  auto* reprOpt = cli.add_option("--repr", o.representation,
                                 "representation: dense, csr, vblock, vblock-fp16, pca, local-pca, active-dense, hss, "
                                 "hss-banded, or auto (the smallest meeting the blob's error budget, default relative "
                                 "error 2e-3 and 0.1 mm, then the fastest; shown in the stats panel / headless output)");
  cli.add_option("--device", o.device,
                 "evaluate on: cpu, cuda (dense / hss / hss-banded on the GPU), auto (cuda when a device is present)")
      ->check(CLI::IsMember(deviceChoices()));
  cli.add_option("--bench-frames", o.benchFrames, "headless: evaluate+draw N frames and print per-stage times")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--heatmap", o.heatmap, "error heatmap (distance to the dense result)");
  cli.add_option("--heatmap-range", o.heatmapRange,
                 "heatmap colour-scale top in the readout unit (mm when the rig's unit is known), or auto (the "
                 "frame's max error); default: a fixed range (error_heatmap.h)");
  cli.add_option("--mesh-unit", o.meshUnit, "the rig's unit for readouts: mm, cm, m, none (default: known rigs)")
      ->check(CLI::IsMember({"mm", "cm", "m", "none"}));
  cli.add_flag("--no-legend", o.noLegend, "headless: no heatmap legend drawn into the image");
  cli.add_flag("--wireframe", o.wireframe, "wireframe overlay");
  cli.add_option("--camera", o.camera,
                 "view: front, side, three-quarter, or AZ,EL,DIST (degrees, degrees, mesh units from the centre); "
                 "default: front, fitted to every target's range");
  cli.add_flag("--frame-all", o.frameAll, "frame the clip's frames too (head turns, summed shapes), not only the rig's targets");
  cli.add_option("--recovery-file", o.recoveryPath,
                 "windowed: the crash journal of unsaved work (default ~/.local/state/faceplay/recovery.json; "
                 "scripted runs keep none unless given)");
  cli.add_option("--script", o.scriptPath, "windowed: replay timed input events from a JSON file, then quit");
  cli.add_flag("--demo-small", demoSmall, "use the small (~2k vertices) procedural demo rig");
  cli.add_flag("--demo-procedural", demoProcedural, "use the procedural demo rig (~23k vertices) instead of the default face");
  // the blind A/B review window (docs/review.md)
  std::vector<std::string> review;
  ReviewArgs ra;
  int trials = 0;
  std::string source, mode;
  std::uint64_t seed = 0;
  double segment = 0.0;
  auto* reviewOpt = cli.add_option("--review", review,
                                   "blind A/B review: RIG A B (A the original; A, B: a representation name or a .hss "
                                   "blob); needs --out or --resume")
                        ->expected(3);
  auto* outOpt = cli.add_option("--out", ra.out, "review: the results CSV to create (one row per answer)");
  auto* resumeOpt = cli.add_option("--resume", ra.resume,
                                   "review: continue this results file (alone: rig, A and B from the file)");
  const std::vector<CLI::Option*> reviewOnly = {
      cli.add_option("--trials", trials, "review: number of trials (default 20)")->check(CLI::PositiveNumber),
      cli.add_option("--source", source, "review: random, random:<pose seed>, a poses .json file or a clip name"),
      cli.add_option("--seed", seed, "review: the session seed (order and sides; default: drawn and recorded)"),
      cli.add_option("--reviewer", ra.reviewer, "review: the reviewer's name, on every row"),
      cli.add_option("--mode", mode, "review: side-by-side (default) or flip")
          ->check(CLI::IsMember(core::enumNames(core::kReviewModeNames))),
      cli.add_option("--segment", segment, "review: clip segment length in seconds (default 2)")
          ->check(CLI::PositiveNumber),
      outOpt};
  cli.add_option("--alpha", o.alpha, "direct manipulation: weight of |x - x0|^2, x0 = the pose at the click (0.3)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--beta", o.beta, "direct manipulation: weight of |x - xd|^2, xd = the previous drag event's pose (0.6)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--mu", o.mu, "direct manipulation: weight of |x|^2 (0.001)")->check(CLI::NonNegativeNumber);
  cli.add_option("--influence", o.influence, "direct manipulation: region of influence t in [0, 1] (1: every shape)")
      ->check(CLI::Range(0.0, 1.0));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    r.exitCode = e.get_exit_code() == 0 ? 0 : 2;
    r.message = e.get_exit_code() == 0 ? cli.help() : std::string("faceplay: ") + e.what() + "\n" + cli.help();
    return r;
  }
  o.demoResolution = demoSmall ? 0 : 1;
  if ((demoSmall || demoProcedural) && !o.rigPath.empty()) {
    r.exitCode = 2;
    r.message = "faceplay: --demo-procedural / --demo-small replace the rig: expected no rig argument, got \"" +
                o.rigPath + "\"\n";
    return r;
  }
  if (!demoSmall && !demoProcedural && o.rigPath.empty() && !*reviewOpt && !*resumeOpt) {  // a review names its rig
    o.rigPath = defaultRigPath();
    o.defaultRig = true;
    if (!*reprOpt) o.representation = "hss-banded";  // the blob beside it: no build
  }
  if (*timeOpt) {
    if (!std::isfinite(time)) {  // CLI11 parses "nan" and "inf" as doubles
      r.exitCode = 2;
      r.message = "faceplay: --time: expected a finite number of seconds, got " + core::describe(time) + "\n";
      return r;
    }
    o.time = time;
  }
  if (*sizeOpt) {
    std::smatch m;
    if (!std::regex_match(size, m, std::regex("([0-9]{1,5})x([0-9]{1,5})")) || std::stoi(m[1]) < 1 ||
        std::stoi(m[2]) < 1 || std::stoi(m[1]) > 16384 || std::stoi(m[2]) > 16384) {
      r.exitCode = 2;
      r.message = "faceplay: --size: expected WxH with 1 <= W,H <= 16384 (e.g. 512x512), got \"" + size + "\"\n";
      return r;
    }
    o.width = std::stoi(m[1]);
    o.height = std::stoi(m[2]);
    o.sizeGiven = true;
  } else if (o.headless) {
    o.width = o.height = 512;
  }
  const bool reviewing = *reviewOpt || *resumeOpt;
  if (reviewing) {
    auto usage = [&](const std::string& what) {
      r.exitCode = 2;
      r.message = "faceplay: " + what + "\n";
      return r;
    };
    if (o.headless) return usage("--review / --resume open the review window: expected no --headless");
    if (!o.rigPath.empty())
      return usage("--review / --resume: expected the rig as --review RIG A B (or none with --resume), got \"" +
                   o.rigPath + "\" as well");
    // the player's view options would show one side differently or name it: a review has none of them
    for (const char* player : {"--repr", "--heatmap", "--wireframe", "--clip", "--demo-small", "--demo-procedural",
                               "--camera", "--frame-all"})
      if (cli.count(player) > 0)
        return usage(std::string(player) + " is the player's: a review shows both sides alike (expected none of "
                     "--repr, --heatmap, --wireframe, --clip, --demo-small, --demo-procedural, --camera, --frame-all with "
                     "--review / --resume)");
    if (*reviewOpt && !*outOpt && !*resumeOpt) return usage("--review: expected --out results.csv or --resume results.csv");
    if (*outOpt && *resumeOpt) return usage("--out and --resume: expected one (a resumed review appends to its file)");
    if (*reviewOpt) {
      ra.rigPath = review[0];
      ra.a = review[1];
      ra.b = review[2];
    }
    if (*reviewOnly[0]) ra.trials = trials;
    if (*reviewOnly[1]) ra.source = source;
    if (*reviewOnly[2]) ra.seed = seed;
    if (*reviewOnly[4]) ra.mode = mode;
    if (*reviewOnly[5]) ra.segmentSeconds = segment;
    o.review = ra;
  } else {
    for (const CLI::Option* opt : reviewOnly)
      if (*opt) {
        r.exitCode = 2;
        r.message = "faceplay: " + opt->get_name() + " is a review option: expected --review RIG A B or --resume\n";
        return r;
      }
  }
  if (o.headless && o.outPath.empty() && o.benchFrames == 0) {
    r.exitCode = 2;
    r.message = "faceplay: --headless: expected -o out.png (or --bench-frames N), got neither\n";
    return r;
  }
  if (!o.headless && (!o.outPath.empty() || !o.posePath.empty() || o.benchFrames > 0)) {
    r.exitCode = 2;
    r.message = "faceplay: -o, --pose and --bench-frames need --headless\n";
    return r;
  }
  if (o.headless && !o.scriptPath.empty()) {
    r.exitCode = 2;
    r.message = "faceplay: --script drives the windowed app: expected no --headless\n";
    return r;
  }
  if (!o.heatmapRange.empty() && o.heatmapRange != "auto") {
    char* end = nullptr;
    const float v = std::strtof(o.heatmapRange.c_str(), &end);  // as configureHeatmap reads it (headless.cpp)
    if (end == o.heatmapRange.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) {
      r.exitCode = 2;
      r.message = "faceplay: --heatmap-range: expected auto or a number > 0, got \"" + o.heatmapRange + "\"\n";
      return r;
    }
  }
  if (!o.camera.empty()) {
    try {
      parseCameraView(o.camera);
    } catch (const std::exception& e) {
      r.exitCode = 2;
      r.message = std::string("faceplay: ") + e.what() + "\n";
      return r;
    }
  }
  return r;
}

}  // namespace fplay::app
