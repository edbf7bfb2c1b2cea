// app_options.cpp — CLI11 definitions for faceplay.
#include "app/faceplay/app_options.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <regex>

#include "app/faceplay/evaluator_device.h"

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
  auto* reprOpt = cli.add_option("--repr", o.representation, "representation: dense, csr, vblock, vblock-fp16, active-dense, hss, hss-banded");
  cli.add_option("--device", o.device,
                 "evaluate on: cpu, cuda (dense / hss / hss-banded on the GPU), auto (cuda when a device is present)")
      ->check(CLI::IsMember(deviceChoices()));
  cli.add_option("--bench-frames", o.benchFrames, "headless: evaluate+draw N frames and print per-stage times")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--heatmap", o.heatmap, "error heatmap (distance to the dense result)");
  cli.add_flag("--wireframe", o.wireframe, "wireframe overlay");
  cli.add_option("--script", o.scriptPath, "windowed: replay timed input events from a JSON file, then quit");
  cli.add_flag("--demo-small", demoSmall, "use the small (~2k vertices) procedural demo rig");
  cli.add_flag("--demo-procedural", demoProcedural, "use the procedural demo rig (~23k vertices) instead of the default face");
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
  if (!demoSmall && !demoProcedural && o.rigPath.empty()) {
    o.rigPath = defaultRigPath();
    o.defaultRig = true;
    if (!*reprOpt) o.representation = "hss-banded";  // the blob beside it: no build
  }
  if (*timeOpt) o.time = time;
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
  return r;
}

}  // namespace fplay::app
