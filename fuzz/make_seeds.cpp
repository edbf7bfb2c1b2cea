// make_seeds.cpp — writes the fuzz harnesses' seed corpus (docs/fuzzing.md): `fplay_fuzz_seeds <folder>` creates
// <folder>/<harness>/ with small valid inputs FacePlay itself produces (the io-test rig as GLB and glTF, its HSS blob
// with dense and banded bases, OBJ, Live Link CSV, pose and script files). Deterministic: same build, same bytes.
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/faceplay/pose_io.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "io_test_rig.h"

using namespace fplay;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fplay_fuzz_seeds <output folder>\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const std::string out = argv[1];
  auto dir = [&](const char* h) {
    fs::create_directories(out + "/" + h);
    return out + "/" + h + "/";
  };
  try {
    const core::Rig rig = test::makeIoTestRig();
    const std::string g = dir("gltf");
    core::writeFileAtomic(g + "io_test.glb", core::gltfBytes(rig, true));
    core::writeFileAtomic(g + "io_test.gltf", core::gltfBytes(rig, false));

    const std::string h = dir("hss");
    for (const auto& [name, banded] : {std::pair<const char*, core::BandedMode>{"dense", core::BandedMode::None},
                                       {"banded", core::BandedMode::All}}) {
      core::HssOptions o;
      o.levels = 2;
      o.banded = banded;
      core::saveHssBlob(h + "io_test_" + name + ".hss", core::buildHss(rig.B, o), o, core::fingerprint(rig));
    }

    const std::string obj = dir("obj");
    std::string grid = "# 3x2 grid, quads, UVs\nmtllib grid.mtl\n";
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) grid += "v " + std::to_string(x) + " " + std::to_string(y) + " 0.5\n";
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) grid += "vt " + std::to_string(x * 0.5) + " " + std::to_string(y) + "\n";
    grid += "f 1/1 2/2 5/5 4/4\nf 2/2 3/3 6/6 5/5\n";
    core::writeFileAtomic(obj + "grid.obj", grid);
    core::writeFileAtomic(obj + "triangles.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 -1e-3\nf 1 2 3\nf 2 4 3\n"));

    core::writeFileAtomic(dir("livelink_csv") + "capture.csv",
                          std::string("Timecode,BlendshapeCount,EyeBlinkLeft,JawOpen,HeadYaw\n"
                                      "10:00:00:01.000,3,0.1,0.2,-0.05\n10:00:00:02.016,3,0.3,0.4,0.0\n"
                                      "10:00:01:00.032,3,1.0,0.0,0.1\n"));

    Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
    x[0] = 0.25f;
    core::writeFileAtomic(dir("pose") + "pose.json", app::poseJson(rig, x));

    core::writeFileAtomic(dir("script") + "script.json", std::string(R"({"events": [
  {"t": 0.1, "do": "set_slider", "control": "jawOpen", "value": 0.5},
  {"t": 0.2, "do": "step", "frames": 3}, {"t": 0.3, "do": "seek", "time": 1.5},
  {"t": 0.4, "do": "mouse_drag", "button": "left", "from": [10, 20], "to": [30, 40], "steps": 4},
  {"t": 0.5, "do": "save_pose", "path": "pose.json"}, {"t": 0.6, "do": "open_rig", "path": "rig.glb", "hss": "rig.hss"},
  {"t": 0.7, "do": "toggle", "what": "wireframe"}, {"t": 0.8, "do": "scroll", "notches": -1.5},
  {"t": 0.9, "do": "press_key", "key": "K", "ctrl": true}, {"t": 1.0, "do": "quit"}]}
)"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fplay_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
